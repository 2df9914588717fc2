"""Benchmark of farm rendering: run ``python benchmarks/farm.py`` from the repo root.

(a) Speed-up of ``--farm local:2`` (2 local Dask workers, the default
    chunks) over one process, on a 100-frame render of the demo
    (``samples/dm.s``, frames 1..100, 640 x 480, Workbench). Both make the
    same outputs: the frames, ``motion.json`` and the MP4 (the one process
    encodes it after rendering, in the same process). On 2 cores expect
    about 1.8x; the cores must be free for that.
(b) The overhead of one chunk: ``--farm local:1`` rendering the 100 frames
    in 10 chunks against in 1 chunk, (T10 - T1) / 9: a chunk's task, its
    payload, the program run from cycle 0 up to its first frame, the scene
    set up again. Also the farm's fixed cost: ``--farm local:1`` in 1 chunk
    against the one process (cluster start, the client's run that finds the
    data files, the frames carried back, the MP4 encoded on a worker).

Each configuration is a fresh process, timed wall-clock, best of
``--repeat`` runs (default 1: a run takes tens of seconds). ``--frames N``
renders frames 1..N instead of 1..100 (the chunks scale with it: one chunk
of N, ten of N/10); ``tools/bench.sh`` runs it with 40 frames to keep the
whole run under five minutes. Needs ``bpy``
and ``dask.distributed`` (requirements.txt) in the Python that runs it.
"""

import argparse
import os
import shutil
import subprocess
import sys
import tempfile

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, os.path.join(ROOT, "benchmarks"))

from timing import best  # noqa: E402  (benchmarks/timing.py)

PROGRAM = os.path.join("samples", "dm.s")
FRAMES = 100

ONE_PROCESS = """
import sys
from script_addon import cli
out = sys.argv[1]
code = cli.main([{program!r}, "--render", out, "--frames", {frames!r}])
if code:
    sys.exit(code)
from script_addon.bridge import movie
movie.encode_mp4(out, out + "/dm.mp4")
"""


def run(cmd):
    proc = subprocess.run(cmd, cwd=ROOT, capture_output=True, text=True)
    if proc.returncode:
        sys.exit(f"benchmark: {' '.join(cmd)} failed ({proc.returncode}):\n"
                 f"{proc.stderr[-3000:]}")


def timed(make_cmd, repeat):
    def once():
        out = tempfile.mkdtemp(prefix="script-farm-bench-")
        try:
            run(make_cmd(out))
        finally:
            shutil.rmtree(out, ignore_errors=True)
    return best(once, repeat)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeat", type=int, default=1)
    ap.add_argument("--frames", type=int, default=FRAMES,
                    help="render frames 1..N (a multiple of 10; default 100)")
    ns = ap.parse_args()
    if ns.frames < 10 or ns.frames % 10:
        ap.error("--frames must be a multiple of 10")
    n, frames = ns.frames, f"1:{ns.frames}"
    py = sys.executable
    script = [py, "-m", "script_addon", PROGRAM, "--frames", frames]

    one = timed(lambda out: [py, "-c", ONE_PROCESS.format(program=PROGRAM, frames=frames),
                             out], ns.repeat)
    print(f"one process, {n} frames + MP4:      {one:7.2f} s")
    two = timed(lambda out: script + ["--render", out, "--farm", "local:2"], ns.repeat)
    print(f"--farm local:2 (default chunks):    {two:7.2f} s")
    print(f"speed-up of 2 workers:              {one / two:7.2f}x  (2 cores: expect ~1.8x)")

    c1 = timed(lambda out: script + ["--render", out, "--farm", "local:1", "--chunk", str(n)],
               ns.repeat)
    print(f"--farm local:1, 1 chunk of {n}:     {c1:7.2f} s")
    c10 = timed(lambda out: script + ["--render", out, "--farm", "local:1",
                                      "--chunk", str(n // 10)], ns.repeat)
    print(f"--farm local:1, 10 chunks of {n // 10}:    {c10:7.2f} s")
    print(f"overhead per chunk:                 {(c10 - c1) / 9:7.2f} s")
    print(f"farm fixed cost (1 chunk vs one process): {c1 - one:7.2f} s")


if __name__ == "__main__":
    main()
