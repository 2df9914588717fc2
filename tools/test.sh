#!/usr/bin/env bash
# Run the test suite: bash tools/test.sh [pytest arguments...]
# Sets up the environments with tools/_env.sh's ensure_venv (VENV=... uses
# another main environment). With no arguments it runs, each in its own
# process so that one Blender session's state never leaks into the next part:
#   1. the pure tests in .venv-pure (requirements-pure.txt: no bpy at all,
#      so a pure test that needed Blender would fail here),
#   2. the tests under the real bpy 5.0 module (.venv, requirements.txt),
#   3. the Action-API tests again under bpy 4.2 LTS (.venv-lts from
#      requirements-lts.txt; SCRIPT_SKIP_LTS=1 skips this part).
# With arguments it runs `python -m pytest -q ARGS` once, in .venv. Exit
# status is the first failing part's; "no tests collected" (pytest's 5)
# counts as a failure.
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

PURE="$ROOT/.venv-pure"
ensure_venv "$PURE" requirements-pure.txt
if "$PURE/bin/python" -c 'import importlib.util, sys; sys.exit(importlib.util.find_spec("bpy") is None)'; then
    echo "error: $PURE has bpy installed; the pure tests must run without it" >&2
    exit 1
fi
echo "== pure tests (no bpy installed)" >&2
run "$PURE/bin/python" -m pytest -q -p no:cacheprovider -m "not bpy"
echo "== tests under bpy $("$PY" -c 'import importlib.metadata as m; print(m.version("bpy"))')" >&2
run "$PY" -m pytest -q -m bpy

if [ "${SCRIPT_SKIP_LTS:-0}" != "1" ]; then
    LTS="$ROOT/.venv-lts"
    ensure_venv "$LTS" requirements-lts.txt
    echo "== Action API tests under bpy 4.2 LTS" >&2
    run "$LTS/bin/python" -m pytest -q -p no:cacheprovider \
        tests/test_bridge_bake.py tests/test_bridge_bake_skip.py tests/test_bridge_timeline.py tests/test_bridge_objects.py tests/test_mirror_batch.py \
        tests/test_fcurve_tracks.py tests/test_fcurve_property.py tests/test_fcurve_edits.py \
        tests/test_graph_operators.py tests/test_graph_io.py
fi
