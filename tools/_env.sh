# Sourced by tools/test.sh, tools/demo.sh and tools/build_extension.sh.
#
# Makes sure a virtual environment exists with requirements.txt installed and
# this checkout installed in editable mode (`pip install -e .`), then sets
#   ROOT  the repository root (also the current directory afterwards)
#   PY    the environment's python
# Environment:
#   VENV    the virtual environment to use (default: ROOT/.venv, created with
#           python3.11 -m venv when missing)
#   PYTHON  the interpreter that creates it (default: python3.11; bpy 5.0
#           needs exactly Python 3.11)
# The installs run again only when requirements.txt, pyproject.toml or the
# checkout's path changed (a stamp file in the environment records them).

ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$ROOT"

VENV="${VENV:-$ROOT/.venv}"
PYTHON="${PYTHON:-python3.11}"

if [ ! -x "$VENV/bin/python" ]; then
    if ! command -v "$PYTHON" >/dev/null 2>&1; then
        echo "error: $PYTHON not found; bpy 5.0 needs Python 3.11 (set PYTHON=/path/to/python3.11)" >&2
        exit 1
    fi
    echo "setup: creating $VENV with $PYTHON" >&2
    "$PYTHON" -m venv "$VENV"
fi
PY="$VENV/bin/python"

_stamp="$VENV/.script-for-blender-installed"
_want="$( { echo "$ROOT"; cat requirements.txt pyproject.toml; } | sha256sum | cut -d' ' -f1)"
if [ "$(cat "$_stamp" 2>/dev/null)" != "$_want" ]; then
    echo "setup: pip install -r requirements.txt (bpy is large; pip's cache serves repeats)" >&2
    "$PY" -m pip install --disable-pip-version-check --progress-bar off -r requirements.txt
    echo "setup: pip install --no-deps -e ." >&2
    "$PY" -m pip install --disable-pip-version-check --progress-bar off -q --no-deps -e .
    echo "$_want" > "$_stamp"
fi
unset _stamp _want
