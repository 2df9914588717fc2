#!/usr/bin/env bash
# Build the installable extension: dist/script_animation-<version>.zip
# Sets up .venv (see tools/_env.sh; Blender's builder ships in the bpy wheel),
# downloads the bundled wheels (tools/fetch_wheels.py), builds with Blender's
# own builder, validates the zip and checks its contents (tools/extension.py).
# BLENDER=/path/to/blender uses a real Blender's `--command extension` instead.
set -euo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/_env.sh"
"$PY" tools/extension.py validate "$ROOT"
"$PY" tools/extension.py build --output-dir "$ROOT/dist" "$@"
