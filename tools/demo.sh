#!/usr/bin/env bash
# Run the demo: bash tools/demo.sh [arguments passed to tools/demo.py...]
# Sets up .venv (see tools/_env.sh), then runs tools/demo.py, the single entry
# point that decides what the demo is.
set -euo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/_env.sh"
exec "$PY" tools/demo.py "$@"
