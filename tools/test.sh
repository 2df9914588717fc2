#!/usr/bin/env bash
# Run the test suite: bash tools/test.sh [pytest arguments...]
# Sets up .venv (see tools/_env.sh; VENV=... uses another environment), then
# runs `python -m pytest -q` from the repository root. Exit status is pytest's,
# except that "no tests collected" (pytest's 5) counts as a failure.
set -euo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/_env.sh"

set +e
"$PY" -m pytest -q "$@"
status=$?
set -e
if [ "$status" -eq 5 ]; then
    echo "error: pytest collected no tests" >&2
    exit 1
fi
exit "$status"
