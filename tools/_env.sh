# Sourced by tools/test.sh, tools/demo.sh and tools/build_extension.sh.
#
# Defines ensure_venv (below) and uses it to make sure the main environment
# exists with requirements.txt installed and this checkout installed in
# editable mode (`pip install -e .`), then sets
#   ROOT  the repository root (also the current directory afterwards)
#   PY    the main environment's python
# Environment:
#   VENV    the main virtual environment (default: ROOT/.venv, created with
#           python3.11 -m venv when missing)
#   PYTHON  the interpreter that creates environments (default: python3.11;
#           bpy 5.0 needs exactly Python 3.11)

ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$ROOT"

VENV="${VENV:-$ROOT/.venv}"
PYTHON="${PYTHON:-python3.11}"

# ensure_venv DIR REQUIREMENTS: create the virtual environment DIR with
# $PYTHON if it is missing, install REQUIREMENTS (a file of the repository
# root) and this checkout (editable, no dependencies) into it. The installs
# run again only when REQUIREMENTS, pyproject.toml or the checkout's path
# changed (a stamp file in the environment records them).
ensure_venv() {
    local venv="$1" requirements="$2"
    if [ ! -x "$venv/bin/python" ]; then
        if ! command -v "$PYTHON" >/dev/null 2>&1; then
            echo "error: $PYTHON not found; bpy 5.0 needs Python 3.11 (set PYTHON=/path/to/python3.11)" >&2
            exit 1
        fi
        echo "setup: creating $venv with $PYTHON" >&2
        "$PYTHON" -m venv "$venv"
    fi
    local stamp="$venv/.script-for-blender-installed"
    local want
    want="$( { echo "$ROOT"; cat "$requirements" pyproject.toml; } | sha256sum | cut -d' ' -f1)"
    if [ "$(cat "$stamp" 2>/dev/null)" != "$want" ]; then
        echo "setup: pip install -r $requirements into $venv (pip's cache serves repeats)" >&2
        "$venv/bin/python" -m pip install --disable-pip-version-check --progress-bar off -r "$requirements"
        echo "setup: pip install --no-deps -e . into $venv" >&2
        "$venv/bin/python" -m pip install --disable-pip-version-check --progress-bar off -q --no-deps -e .
        echo "$want" > "$stamp"
    fi
}

ensure_venv "$VENV" requirements.txt
PY="$VENV/bin/python"
