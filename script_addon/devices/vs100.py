"""The DEC VS100 device: a 1088 x 864 one-bit raster, one X11 XBM file per frame.

Display coordinates map with aspect preserved onto square pixels: the display's
640 x 480 becomes 1088 x 816 pixels (scale 1.7), centred vertically (24 blank
rows above and below)::

    column = floor(1.7 * x)              clamped to 0..1087  (x = 640 -> 1087)
    row    = floor(24 + 1.7 * (480 - y))  clamped to 24..839  (y = 0 -> 839)

(pixel (c, r) covers the display square of side 1/1.7 whose top left corner
maps to (c, r); the right and bottom borders of the display fall in the last
column and row). Lines are drawn with Bresenham between those pixels;
a drawn pixel is a 1 bit (X11 foreground).

Each ``flushdisplay`` writes one XBM file: rows top to bottom, each row padded
to whole bytes (1088 = 136 bytes), the least significant bit of a byte is the
leftmost pixel; ``#define <name>_width 1088``, ``#define <name>_height 864``,
``static unsigned char <name>_bits[] = { 0x.., ... };`` with ``<name>`` the file
name without ``.xbm`` (made a C identifier).

Where the frames go (``options["output"]``), frame numbers counting from 1:

- a path containing a run of ``#`` (Blender style, ``out/f_####.xbm``): the last
  run becomes the zero-padded frame number;
- a path containing ``%`` (C style, ``out/f%03d.xbm``): ``path % n``;
- a path ending in ``.xbm`` otherwise: ``<stem>_0001.xbm`` next to it;
- anything else is a folder (created if missing): ``<folder>/frame_0001.xbm``;
- no output: the current folder.
"""

from __future__ import annotations

import os
import re

import numpy as np

from ..errors import ScriptRuntimeError
from ..uninterrupted import uninterrupted
from ..view.raster import line_pixels
from .base import DISPLAY_HEIGHT, Device

WIDTH = 1088
HEIGHT = 864
SCALE = 1.7
OFFSET_Y = (HEIGHT - SCALE * DISPLAY_HEIGHT) / 2.0   # 24.0
FIRST_ROW = int(OFFSET_Y)                             # 24: display top
LAST_ROW = int(OFFSET_Y + SCALE * DISPLAY_HEIGHT) - 1  # 839: display bottom

_PER_LINE = 12
_TOKENS = np.frombuffer("".join(f"0x{i:02x}, " for i in range(256)).encode("ascii"),
                        dtype=np.uint8).reshape(256, 6)
_HASHES = re.compile(r"#+")


def to_pixels(x, y):
    """Display coordinates -> integer (column, row) of the VS100 raster (arrays)."""
    col = np.floor(SCALE * np.asarray(x, dtype=float)).astype(np.int64)
    row = np.floor(OFFSET_Y + SCALE * (DISPLAY_HEIGHT - np.asarray(y, dtype=float)))
    row = row.astype(np.int64)
    return np.clip(col, 0, WIDTH - 1), np.clip(row, FIRST_ROW, LAST_ROW)


def draw_segments(raster, segs):
    """Set the pixels of (m, 4) display segments in the bool raster (H, W)."""
    segs = np.asarray(segs, dtype=float).reshape(-1, 4)
    if len(segs) == 0:
        return
    c0, r0 = to_pixels(segs[:, 0], segs[:, 1])
    c1, r1 = to_pixels(segs[:, 2], segs[:, 3])
    xs, ys = line_pixels(c0, r0, c1, r1)
    raster[ys, xs] = True


def c_name(path) -> str:
    """The XBM identifier for a file: its stem, made a C identifier."""
    stem = os.path.splitext(os.path.basename(str(path)))[0]
    name = re.sub(r"\W", "_", stem, flags=re.ASCII) or "frame"
    if name[0].isdigit():
        name = "_" + name
    return name


def xbm_text(raster, name) -> str:
    """The XBM file text for a bool raster (H, W): 12 bytes a line."""
    raster = np.asarray(raster, dtype=bool)
    h, w = raster.shape
    data = np.packbits(raster, axis=1, bitorder="little").ravel()
    head = (f"#define {name}_width {w}\n#define {name}_height {h}\n"
            f"static unsigned char {name}_bits[] = {{\n")
    if len(data) == 0:
        return head + " };\n"
    flat = _TOKENS[data].tobytes()            # b"0x00, 0x1f, ..."
    step = 6 * _PER_LINE
    lines = [flat[i:i + step - 1] for i in range(0, len(flat), step)]
    lines[-1] = lines[-1].rstrip(b", ")       # no comma after the last byte
    body = b"\n   ".join(lines).decode("ascii")
    return f"{head}   {body} }};\n"


def write_xbm(path, raster, name=None):
    """Write ``raster`` as an XBM file at ``path``."""
    text = xbm_text(raster, name or c_name(path))
    with uninterrupted(), open(path, "w", encoding="ascii", newline="\n") as fh:
        fh.write(text)


def frame_path(output, n) -> str:
    """The file of frame ``n`` (from 1) for the ``output`` setting (module docstring)."""
    if output is None or output == "":
        output = "."
    output = str(output)
    runs = list(_HASHES.finditer(output))
    if runs:
        m = runs[-1]
        return output[:m.start()] + str(n).zfill(m.end() - m.start()) + output[m.end():]
    if "%" in output:
        try:
            return output % n
        except (TypeError, ValueError) as exc:
            raise ScriptRuntimeError(
                f"vs100: bad frame file pattern {output!r}: {exc}") from None
    if output.lower().endswith(".xbm"):
        return f"{output[:-4]}_{n:04d}.xbm"
    return os.path.join(output, f"frame_{n:04d}.xbm")


_SIZES = {}                 # length of an XBM frame's name -> bytes of the file


class VS100Device(Device):
    """The VS100 raster; each flush writes the next XBM frame file."""

    kind = "vs100"

    def __init__(self, output=None, check_write=None):
        super().__init__()
        self.output = output
        self.check_write = check_write   # the runtime's file rules, or None
        self.raster = np.zeros((HEIGHT, WIDTH), dtype=bool)
        self.paths = []          # files written, in order
        first = frame_path(output, 1)
        if check_write is not None:
            check_write(first)
        folder = os.path.dirname(first)
        if folder:
            try:
                os.makedirs(folder, exist_ok=True)
            except OSError as exc:
                raise ScriptRuntimeError(
                    f"vs100: cannot create the folder {folder!r}: {exc.strerror}") \
                    from None

    def _erase(self):
        self.raster[:] = False

    def _draw(self, segs, colors=None):
        draw_segments(self.raster, segs)

    def frame_bytes(self):
        name = c_name(frame_path(self.output, self.frames + 1))
        if _SIZES.get(len(name)) is None:     # the text's size depends on the name only
            _SIZES[len(name)] = len(xbm_text(np.zeros_like(self.raster), name))
        return _SIZES[len(name)]

    def _emit(self):
        path = frame_path(self.output, self.frames + 1)
        if self.check_write is not None:
            self.check_write(path)
        try:
            write_xbm(path, self.raster)
        except OSError as exc:
            raise ScriptRuntimeError(
                f"vs100: cannot write {path!r}: {exc.strerror}") from None
        self.paths.append(path)
