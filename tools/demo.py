"""The demo's single entry point (run by tools/demo.sh).

The demo is the thesis's Figure 3-1 animation, ``samples/dm.s``: the robot
arm grasps the ball, throws it against a wall, and the ball bounces until it
rests. The demo runs it through a list of steps, in order; each step prints
the command it runs and the files it wrote:

1. ``regis``: the terminal interpreter draws every frame through the Script
   camera as a DEC VT125 ReGIS stream, ``out/dm.rgs`` (replay it with
   ``python -m script_addon.devices.replay out/dm.rgs`` on a ReGIS terminal).
2. ``vs100``: the same frames as DEC VS100 bitmaps, ``out/vs100/frame_NNNN.xbm``.

More steps (a Blender render, an MP4, a contact sheet) are added to
:data:`STEPS`; a step is a name, a one-line description and a function
``fn(ctx) -> [paths written]``.

Usage: ``python tools/demo.py [--out DIR] [--frames N] [--only STEP,...]
[interpreter options...]``; options the demo does not know are passed on to
the interpreter (e.g. ``--set``). Exit status: 0, or the first failing step's.
"""

from __future__ import annotations

import argparse
import subprocess
import sys
from dataclasses import dataclass, field
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent

#: The demo program, relative to the repository root.
PROGRAM = "samples/dm.s"


class StepFailed(Exception):
    """A step's command failed; ``code`` is its exit status."""

    def __init__(self, code: int):
        super().__init__(code)
        self.code = code


@dataclass
class Context:
    """What every step gets: where to write, and the run's options."""

    out: Path
    frames: int | None = None
    extra: list = field(default_factory=list)

    def interpreter(self, *args) -> list:
        """Run the terminal interpreter on the demo program (from the repo root)."""
        cmd = [sys.executable, "-m", "script_addon", PROGRAM, *args, *self.extra]
        if self.frames is not None:
            cmd += ["--frames", str(self.frames)]
        print("demo: " + " ".join(["python", *cmd[1:]]), flush=True)
        code = subprocess.run(cmd, cwd=ROOT).returncode
        if code:
            raise StepFailed(code)
        return cmd


def step_regis(ctx: Context) -> list:
    """The ReGIS (VT125) stream of every frame."""
    path = ctx.out / "dm.rgs"
    ctx.out.mkdir(parents=True, exist_ok=True)
    ctx.interpreter("--display", "regis", "--output", str(path))
    return [path]


def step_vs100(ctx: Context) -> list:
    """The VS100 bitmap (XBM) of every frame."""
    folder = ctx.out / "vs100"
    folder.mkdir(parents=True, exist_ok=True)
    for old in folder.glob("frame_*.xbm"):     # frames of an earlier, longer run
        old.unlink()
    ctx.interpreter("--display", "vs100", "--output", str(folder) + "/")
    return sorted(folder.glob("frame_*.xbm"))


@dataclass(frozen=True)
class Step:
    name: str
    what: str
    fn: object


#: The demo's steps, run in this order.
STEPS = [
    Step("regis", "ReGIS stream (DEC VT125)", step_regis),
    Step("vs100", "XBM frames (DEC VS100)", step_vs100),
]


def _describe(paths: list) -> str:
    shown = [_rel(p) for p in paths]
    if len(shown) > 3:
        shown = [shown[0], "...", shown[-1], f"({len(paths)} files)"]
    return " ".join(shown) or "(nothing)"


def _rel(path: Path) -> str:
    try:
        return str(Path(path).resolve().relative_to(ROOT))
    except ValueError:
        return str(path)


def parse_args(argv):
    p = argparse.ArgumentParser(prog="demo", description=__doc__.split("\n\n")[1])
    p.add_argument("--out", type=Path, default=ROOT / "out",
                   help="folder for the demo's output (default: out/)")
    p.add_argument("--frames", type=int, metavar="N",
                   help="stop after N frames (default: the demo ends by itself)")
    p.add_argument("--only", metavar="STEP,...",
                   help="run only these steps: " + ", ".join(s.name for s in STEPS))
    return p.parse_known_args(argv)


def main(argv: list) -> int:
    args, extra = parse_args(argv)
    if not (ROOT / PROGRAM).is_file():
        print(f"demo: error: {PROGRAM} not found", file=sys.stderr)
        return 1
    steps = STEPS
    if args.only:
        wanted = [w.strip() for w in args.only.split(",") if w.strip()]
        unknown = [w for w in wanted if w not in {s.name for s in STEPS}]
        if unknown:
            print(f"demo: error: unknown step {unknown[0]!r}", file=sys.stderr)
            return 2
        steps = [s for s in STEPS if s.name in wanted]
    ctx = Context(out=args.out.resolve(), frames=args.frames, extra=extra)
    for step in steps:
        print(f"demo: [{step.name}] {step.what}", flush=True)
        try:
            written = step.fn(ctx)
        except StepFailed as e:
            print(f"demo: step {step.name} failed (exit status {e.code})", file=sys.stderr)
            return e.code
        print(f"demo: [{step.name}] wrote {_describe(written)}", flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
