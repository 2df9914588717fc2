#!/usr/bin/env bash
# Run the benchmarks: bash tools/bench.sh [NAME...]   (NAME: lang, blender, ...)
# Sets up the main environment (.venv: bpy 5.0, numpy, lark, dask) with
# tools/_env.sh's ensure_venv and runs every benchmarks/NAME.py in it, each
# in its own process (a Blender session's state never leaks into the next),
# under a timeout (BENCH_TIMEOUT seconds each, default 300). Prints each
# benchmark's figures (benchmarks/README.md lists them with their targets),
# its wall time, and the total. farm.py renders BENCH_FARM_FRAMES frames
# (default 40; the benchmark's own default is 100). Exit status: 1 if any
# benchmark failed.
set -euo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/_env.sh"

ALL=(lang tracks collision ik interface devices blender checkpoints farm)
if [ "$#" -gt 0 ]; then
    NAMES=("$@")
else
    NAMES=("${ALL[@]}")
fi

status=0
total=$SECONDS
for name in "${NAMES[@]}"; do
    if [ ! -f "benchmarks/$name.py" ]; then
        echo "error: no benchmark benchmarks/$name.py" >&2
        status=1
        continue
    fi
    echo "== benchmarks/$name.py"
    start=$SECONDS
    set +e
    args=()
    if [ "$name" = farm ]; then
        args=(--frames "${BENCH_FARM_FRAMES:-40}")   # 100 frames x 4 runs alone take minutes
    fi
    timeout "${BENCH_TIMEOUT:-300}" "$PY" "benchmarks/$name.py" "${args[@]}"
    rc=$?
    set -e
    if [ "$rc" -ne 0 ]; then
        echo "error: benchmarks/$name.py failed (exit status $rc)" >&2
        status=1
    fi
    echo "   [$name: $((SECONDS - start)) s]"
done
echo "== ${#NAMES[@]} benchmarks in $((SECONDS - total)) s"
exit "$status"
