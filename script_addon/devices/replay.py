"""Play a ``.rgs`` ReGIS stream on the terminal it runs in, paced as a program or a line.

    python -m script_addon.devices.replay FILE.rgs [--fps N | --baud N] [--loop]
    python -m script_addon.devices.replay FILE.rgs --frame N

A stream is ReGIS units, each from an ``ESC P`` to the ``ESC \\`` that ends it
(text after it up to the next ``ESC P`` is kept with it). The units before the
first one that erases the screen (``S(E)``) are the stream's *setup* (screen
addressing, colour map: what ``initdisplay`` sends); every unit from there on
is a *frame*. The setup is written first, then the frames:

- ``--fps N`` (default 24, the rate Script programs and Blender scenes run at):
  frame ``i`` (from 0) is written ``i / N`` seconds after the start;
- ``--baud N``: as a serial line of N baud would deliver it (10 bits a
  character: start, 8 data bits, stop), in pieces of about 1/100 s;
- ``--frame N``: only the setup and frame N (from 1), at once.

A slow terminal drops behind but never makes the replay run fast. ``--loop``
repeats the frames until interrupted. Ctrl-C stops and leaves the terminal in
text mode (``ESC \\`` ends a unit cut short). The terminal must understand
ReGIS: docs/display.md says how to watch in xterm. Exit status: 0, 1 if the file
cannot be read, 2 on a bad command line (also for a frame number the file does
not have).
"""

from __future__ import annotations

import argparse
import sys
import time

START = "\x1bP"
END = "\x1b\\"
ERASE = "S(E)"
BITS_PER_CHAR = 10
DEFAULT_FPS = 24.0


def split_units(text: str) -> list:
    """The ReGIS units of a stream (text before the first is dropped)."""
    units = []
    i = text.find(START)
    while i >= 0:
        j = text.find(END, i)
        if j < 0:
            units.append(text[i:])
            break
        k = text.find(START, j + len(END))
        units.append(text[i:k if k >= 0 else len(text)])
        i = k
    return units


def split_stream(text: str):
    """``(setup, frames)``: the setup text and the list of frame texts."""
    units = split_units(text)
    n = 0
    while n < len(units) and ERASE not in units[n].upper():
        n += 1
    return "".join(units[:n]), units[n:]


def split_frames(text: str) -> list:
    """The frames of a stream (its setup left out)."""
    return split_stream(text)[1]


def schedule(frames, fps=None, baud=None, setup=""):
    """Yield ``(due, text)`` pieces of one pass over ``frames``: ``due`` in seconds
    from the start, ``setup`` at 0 with the first frame. ``fps`` paces frames,
    ``baud`` characters (pieces of about 1/100 s); one of them."""
    if baud is not None:
        cps = baud / BITS_PER_CHAR
        piece = max(1, int(cps / 100))
        sent = 0
        for frame in [setup + f if k == 0 else f for k, f in enumerate(frames)]:
            for i in range(0, len(frame), piece):
                yield sent / cps, frame[i:i + piece]
                sent += len(frame[i:i + piece])
        return
    for k, frame in enumerate(frames):
        yield k / fps, (setup + frame if k == 0 else frame)


def replay(frames, fps=DEFAULT_FPS, out=None, loop=False, clock=time.monotonic,
           sleep=time.sleep, baud=None, setup=None):
    """Write ``frames`` (a list of str, or the text of a stream) to ``out``, paced
    at ``fps`` frames or ``baud`` bits a second, ``setup`` first (for a stream
    text: its own). Returns the number of frames written; ``loop`` repeats the
    frames (not the setup) until interrupted."""
    if isinstance(frames, str):
        own_setup, frames = split_stream(frames)
        setup = own_setup if setup is None else setup
    setup = setup or ""
    if baud is not None:
        if not baud > 0:
            raise ValueError("baud must be positive")
    elif not fps > 0:
        raise ValueError("fps must be positive")
    out = sys.stdout if out is None else out
    written = 0
    t0 = clock()
    offset = 0.0
    while True:
        end = 0.0
        for due, text in schedule(frames, fps, baud, setup if written == 0 else ""):
            wait = t0 + offset + due - clock()
            if wait > 0:
                sleep(wait)
            out.write(text)
            out.flush()
            end = due + (len(text) * BITS_PER_CHAR / baud if baud is not None
                         else 1.0 / fps)
        written += len(frames)
        if not loop or not frames:
            return written
        offset += end               # the next pass starts when this one is over


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(
        prog="python -m script_addon.devices.replay",
        description="Play a ReGIS (.rgs) stream on this terminal at a frame rate "
                    "or a line speed.")
    ap.add_argument("file", help="the .rgs file written by the regis display")
    pace = ap.add_mutually_exclusive_group()
    pace.add_argument("--fps", type=float,
                      help=f"frames per second (default {DEFAULT_FPS:g})")
    pace.add_argument("--baud", type=float,
                      help="play at the speed of a serial line of this many baud")
    pace.add_argument("--frame", type=int, metavar="N",
                      help="show frame N (from 1) only")
    ap.add_argument("--loop", action="store_true", help="repeat until Ctrl-C")
    args = ap.parse_args(argv)
    if args.fps is not None and not args.fps > 0:
        ap.error("--fps must be positive")
    if args.baud is not None and not args.baud > 0:
        ap.error("--baud must be positive")
    try:
        with open(args.file, encoding="ascii", errors="replace", newline="") as fh:
            text = fh.read()
    except OSError as exc:
        print(f"replay: cannot read {args.file}: {exc.strerror}", file=sys.stderr)
        return 1
    setup, frames = split_stream(text)
    if args.frame is not None:
        if not 1 <= args.frame <= len(frames):
            ap.error(f"--frame {args.frame}: {args.file} has {len(frames)} frame(s)")
        frames = frames[args.frame - 1:args.frame]
    try:
        replay(frames, args.fps or DEFAULT_FPS, loop=args.loop and args.frame is None,
               baud=args.baud, setup=setup)
    except KeyboardInterrupt:
        sys.stdout.write(END)   # leave ReGIS mode if interrupted inside a unit
        sys.stdout.flush()
    return 0


if __name__ == "__main__":
    sys.exit(main())
