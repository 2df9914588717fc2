"""Replay a ``.rgs`` ReGIS file into a terminal, frame by frame, at a frame rate.

    python -m script_addon.devices.replay FILE.rgs [--fps N] [--loop]

A frame is everything from one ``ESC P`` to the ``ESC \\`` that ends it (the
newline after it included). Frames are written to standard output one at a time;
frame ``i`` (from 0) is written at ``i / fps`` seconds after the start, so a slow
terminal drops behind but never makes the replay run fast. The terminal must
understand ReGIS (a VT125/VT240/VT340, or ``xterm -ti vt340``, mlterm...).
Ctrl-C stops. Exit status: 0, 1 if the file cannot be read, 2 on a bad command line.
"""

from __future__ import annotations

import argparse
import sys
import time

START = "\x1bP"
END = "\x1b\\"


def split_frames(text: str) -> list:
    """The frames of a ReGIS stream (text between frames, such as newlines, is kept
    with the frame before it; anything before the first frame is dropped)."""
    frames = []
    i = text.find(START)
    while i >= 0:
        j = text.find(END, i)
        if j < 0:
            frames.append(text[i:])
            break
        j += len(END)
        k = text.find(START, j)
        frames.append(text[i:k if k >= 0 else len(text)])
        i = k
    return frames


def replay(frames, fps=12.0, out=None, loop=False, clock=time.monotonic,
           sleep=time.sleep):
    """Write ``frames`` (a list of str, or the text of a stream) to ``out`` at ``fps``.

    Returns the number of frames written. ``loop`` repeats until interrupted.
    """
    if isinstance(frames, str):
        frames = split_frames(frames)
    if fps <= 0:
        raise ValueError("fps must be positive")
    out = sys.stdout if out is None else out
    period = 1.0 / fps
    written = 0
    t0 = clock()
    while True:
        for frame in frames:
            due = t0 + written * period
            wait = due - clock()
            if wait > 0:
                sleep(wait)
            out.write(frame)
            out.flush()
            written += 1
        if not loop or not frames:
            return written


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(
        prog="python -m script_addon.devices.replay",
        description="Replay a ReGIS (.rgs) file into the terminal at a frame rate.")
    ap.add_argument("file", help="the .rgs file written by the regis display")
    ap.add_argument("--fps", type=float, default=12.0,
                    help="frames per second (default 12)")
    ap.add_argument("--loop", action="store_true", help="repeat until Ctrl-C")
    args = ap.parse_args(argv)
    if not args.fps > 0:
        ap.error("--fps must be positive")
    try:
        with open(args.file, encoding="ascii", errors="replace", newline="") as fh:
            text = fh.read()
    except OSError as exc:
        print(f"replay: cannot read {args.file}: {exc.strerror}", file=sys.stderr)
        return 1
    try:
        replay(text, args.fps, loop=args.loop)
    except KeyboardInterrupt:
        sys.stdout.write(END)   # leave ReGIS mode if interrupted inside a frame
        sys.stdout.flush()
    return 0


if __name__ == "__main__":
    sys.exit(main())
