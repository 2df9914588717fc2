"""The demo's single entry point (run by tools/demo.sh).

The demo is the thesis's Figure 3-1 animation, ``samples/dm.s``: the robot
arm grasps the ball, throws it against a wall, and the ball bounces until it
rests. The demo runs it through a list of steps, in order; each step prints
the command it runs and the files it wrote:

1. ``regis``: the terminal interpreter draws every frame through the Script
   camera as a DEC VT125 ReGIS stream, ``out/dm.rgs`` (replay it with
   ``python -m script_addon.devices.replay out/dm.rgs`` on a ReGIS terminal).
2. ``vs100``: the same frames as DEC VS100 bitmaps, ``out/vs100/frame_NNNN.xbm``.
3. ``render``: the program run inside Blender's ``bpy`` module, rendered
   headless frame by frame, ``out/frames/frame_NNNN.png`` (and the motion file
   ``out/frames/motion.json``).
4. ``mp4``: those frames encoded by Blender's FFmpeg, ``out/dm.mp4``.
5. ``sheet``: a contact sheet of the sequence like Figure 3-1, ``out/dm_sheet.png``
   (twelve frames sampled evenly, one of them the frame in which the ball
   first hits a wall).

A step is a name, a one-line description and a function
``fn(ctx) -> [paths written]``, listed in :data:`STEPS`.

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


def step_render(ctx: Context) -> list:
    """Headless render of every frame in the bpy module."""
    folder = ctx.out / "frames"
    folder.mkdir(parents=True, exist_ok=True)
    for old in folder.glob("frame_*.png"):
        old.unlink()
    frames = ctx.frames if ctx.frames is not None else _play_length()
    cmd = [sys.executable, "-m", "script_addon", PROGRAM, "--render", str(folder),
           "--frames", f"1:{frames}", *ctx.extra]
    print("demo: " + " ".join(["python", *cmd[1:]]), flush=True)
    code = subprocess.run(cmd, cwd=ROOT).returncode
    if code:
        raise StepFailed(code)
    return sorted(folder.glob("frame_*.png")) + [folder / "motion.json"]


def terminal_run(frames=None) -> dict:
    """The demo in the terminal interpreter, untrusted and without user
    Python built-ins (dm.s needs none): how many frames it plays before it
    stops by itself (``frames``), and the frame of the ball's first contact
    with a wall (``wall_contact``: the first cycle in which an objcollision
    hit a face whose normal is horizontal; None if none). Cycle F is frame F,
    as in the render."""
    import io
    sys.path.insert(0, str(ROOT))
    from script_addon.runtime.interp import Runtime
    seen = {"contact": None, "wall": None}

    def after(rt, root, count):
        hit = rt.world.contact
        if hit is not None and hit is not seen["contact"]:
            seen["contact"] = hit
            if seen["wall"] is None and abs(hit.normal[2]) < 0.5:
                seen["wall"] = count
    options = {"no_signals": True, "after_cycle": after}
    if frames is not None:
        options["frames"] = frames
    rt = Runtime(out=io.StringIO().write, options=options, trusted=False)
    rt.current_dir = str((ROOT / PROGRAM).parent)
    rt.run_file(ROOT / PROGRAM)
    return {"frames": max(1, rt.frames_played), "wall_contact": seen["wall"]}


def _play_length() -> int:
    """How many frames the demo plays before it stops by itself."""
    return terminal_run()["frames"]


def _bpy_step(code: str, *args) -> None:
    cmd = [sys.executable, "-c", code, *map(str, args)]
    print(f"demo: python -c <{code.split(';')[1].strip()}> " + " ".join(map(str, args)),
          flush=True)
    status = subprocess.run(cmd, cwd=ROOT).returncode
    if status:
        raise StepFailed(status)


def step_mp4(ctx: Context) -> list:
    """The rendered frames as an MP4, through Blender's FFmpeg."""
    path = ctx.out / "dm.mp4"
    _bpy_step("import sys; from script_addon.bridge.movie import encode_mp4; "
              "encode_mp4(sys.argv[1], sys.argv[2], 24)", ctx.out / "frames", path)
    return [path]


def step_sheet(ctx: Context) -> list:
    """A contact sheet of the rendered sequence, like the thesis's Figure 3-1,
    with the frame of the ball's first wall contact among its pictures."""
    path = ctx.out / "dm_sheet.png"
    contact = terminal_run(ctx.frames)["wall_contact"]
    include = f"frame_{contact:04d}.png" if contact is not None else ""
    _bpy_step("import sys; from script_addon.bridge.movie import contact_sheet; "
              "contact_sheet(sys.argv[1], sys.argv[2], columns=4, count=12, "
              "include=[n for n in sys.argv[3:] if n])",
              ctx.out / "frames", path, include)
    return [path]


@dataclass(frozen=True)
class Step:
    name: str
    what: str
    fn: object


#: The demo's steps, run in this order.
STEPS = [
    Step("regis", "ReGIS stream (DEC VT125)", step_regis),
    Step("vs100", "XBM frames (DEC VS100)", step_vs100),
    Step("render", "frames rendered headless in Blender", step_render),
    Step("mp4", "MP4 through Blender's FFmpeg", step_mp4),
    Step("sheet", "contact sheet like Figure 3-1", step_sheet),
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
