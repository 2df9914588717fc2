#!/usr/bin/env bash
# Run the test suite: bash tools/test.sh [pytest arguments...]
# Sets up .venv (see tools/_env.sh; VENV=... uses another environment).
# With no arguments it runs, each in its own process so that one Blender
# session's state never leaks into the next part:
#   1. the pure tests (no bpy),
#   2. the tests under the real bpy 5.0 module,
#   3. the Action-API tests again under bpy 4.2 LTS (.venv-lts from
#      requirements-lts.txt; SCRIPT_SKIP_LTS=1 skips this part).
# With arguments it runs `python -m pytest -q ARGS` once. Exit status is the
# first failing part's; "no tests collected" (pytest's 5) counts as a failure.
set -euo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/_env.sh"

run() {
    set +e
    "$@"
    local status=$?
    set -e
    if [ "$status" -eq 5 ]; then
        echo "error: pytest collected no tests" >&2
        return 1
    fi
    return "$status"
}

if [ "$#" -gt 0 ]; then
    run "$PY" -m pytest -q "$@"
    exit $?
fi

echo "== pure tests (no bpy)" >&2
run "$PY" -m pytest -q -m "not bpy"
echo "== tests under bpy $("$PY" -c 'import importlib.metadata as m; print(m.version("bpy"))')" >&2
run "$PY" -m pytest -q -m bpy

if [ "${SCRIPT_SKIP_LTS:-0}" != "1" ]; then
    LTS="$ROOT/.venv-lts"
    if [ ! -x "$LTS/bin/python" ]; then
        echo "setup: creating $LTS with $PYTHON (Blender 4.2 LTS check)" >&2
        "$PYTHON" -m venv "$LTS"
    fi
    stamp="$LTS/.script-for-blender-installed"
    want="$(sha256sum requirements-lts.txt | cut -d' ' -f1)"
    if [ "$(cat "$stamp" 2>/dev/null)" != "$want" ]; then
        echo "setup: pip install -r requirements-lts.txt" >&2
        "$LTS/bin/python" -m pip install --disable-pip-version-check --progress-bar off -r requirements-lts.txt
        echo "$want" > "$stamp"
    fi
    echo "== Action API tests under bpy 4.2 LTS" >&2
    run "$LTS/bin/python" -m pytest -q -p no:cacheprovider \
        tests/test_bridge_bake.py tests/test_bridge_timeline.py tests/test_bridge_objects.py \
        tests/test_fcurve_tracks.py tests/test_fcurve_property.py tests/test_fcurve_edits.py \
        tests/test_graph_operators.py tests/test_graph_io.py
fi
