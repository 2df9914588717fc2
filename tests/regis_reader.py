"""An independent, small ReGIS reader and terminal model, for the tests.

It knows nothing of script_addon. :class:`Terminal` reads a ReGIS stream as a
VT125-class terminal (modelled on xterm's ReGIS, run as ``xterm -ti vt125``)
does, keeping its state from one ``ESC P ... p`` ... ``ESC \\`` unit to the next:

- the screen addressing ``S(A[x0,y0][x1,y1])`` (before one: xterm's VT125
  screen of 768 x 460 pixels for addresses 0..767 x 0..459), an address
  becomes the pixel ``(X - x0) * (width - 1) / (x1 - x0)`` (truncated), a
  relative step ``dX * (width - 1) / (x1 - x0)``; the current position is kept
  in pixels, as xterm keeps it;
- ``S(E)`` erase, ``S(I n)`` background register, ``S(M n(spec)...)`` the
  colour map (a colour letter ``D R G B C Y M W`` or ``H.. L.. S..``);
- ``W(I n)`` writing register, ``W(V)``, ``W(P1)``, ``W(M n)`` (pixel-vector
  multiplier);
- ``P`` position and ``V`` vector with absolute ``[x,y]``, relative ``[+dx,-dy]``
  and partial ``[,y]`` / ``[x]`` coordinates, several after one command, and
  pixel-vector digits ``0``..``7`` (one unit step each: 0 right, 2 up, 4 left,
  6 down); whitespace and control characters (line feeds) are ignored.

Lines are drawn into the screen (an array of register numbers) with xterm's
line algorithm: the endpoints are ordered along the major axis, and the minor
coordinate of step ``k`` of ``n`` is ``floor(k * d_minor / n)``, so a line's
pixels do not depend on its direction. Anything else is an error: the
reader is strict about what the device may write.

The VS100 helpers map the lines' addresses onto the VS100 bitmap by sampling
densely (not Bresenham), using the mappings written down in docs/display.md:

    VT125 -> display:  x = (X - OX) / S,  y = (479 - Y) / S,
                       S = 479/480, OX = (767 - 640 S) / 2
    display -> VS100:  column = floor(1.7 x), row = floor(24 + 1.7 (480 - y))
"""

from __future__ import annotations

import math
import re

import numpy as np

ESC = "\x1b"
S = 479.0 / 480.0
OX = (767.0 - 640.0 * S) / 2.0
VS_W, VS_H = 1088, 864

_ENTER = re.compile(r"\x1bP(\d*)p")
_COORD = re.compile(r"\[([^\]]*)\]")
LETTERS = {"D": (0, 0, 0), "R": (1, 0, 0), "G": (0, 1, 0), "B": (0, 0, 1),
           "C": (0, 1, 1), "Y": (1, 1, 0), "M": (1, 0, 1), "W": (1, 1, 1)}
#: xterm -ti vt125 before any S(M): register 3 (the default writing one) is red
XTERM_VT125_MAP = {0: (0, 0, 0), 1: (0, 0, 1), 2: (0, 1, 0), 3: (1, 0, 0)}
_DIGITS = {"0": (1, 0), "1": (1, -1), "2": (0, -1), "3": (-1, -1), "4": (-1, 0),
           "5": (-1, 1), "6": (0, 1), "7": (1, 1)}


def _trunc_div(a, b):
    q = abs(a) // abs(b)
    return q if (a >= 0) == (b > 0) else -q


def line_pixels(x0, y0, x1, y1):
    """xterm's pixels of a line, as (xs, ys) arrays."""
    dx, dy = abs(x1 - x0), abs(y1 - y0)
    if dx > dy:
        if x0 > x1:
            x0, y0, x1, y1 = x1, y1, x0, y0
        k = np.arange(dx + 1)
        return x0 + k, y0 + np.sign(y1 - y0) * (k * dy // dx)
    if y0 > y1:
        x0, y0, x1, y1 = x1, y1, x0, y0
    k = np.arange(dy + 1)
    return x0 + np.sign(x1 - x0) * (k * dx // max(dy, 1)), y0 + k


class Frame:
    """One unit that erased or drew: its lines in addresses and its screen."""

    def __init__(self):
        self.erased = False
        self.lines = []     # (X0, Y0, X1, Y1) in addresses
        self.colors = []    # the writing register of each line
        self.positions = 0
        self.vectors = 0
        self.screen = None  # the terminal's screen after the unit (registers)
        self.background = 0

    def lit(self):
        """Bool image of the screen's pixels that are not the background."""
        return self.screen != self.background


class Terminal:
    """A ReGIS terminal's state across a stream (module docstring)."""

    def __init__(self, width=768, height=460):
        self.units = 0
        self.setups = []                 # the option strings of S(A) / S(M) seen
        self.colormap = dict(XTERM_VT125_MAP)
        self.background = 0
        self.foreground = 3
        self.multiplier = 1
        self._address(0, 0, width - 1, height - 1, width, height)
        self.addr = (0, 0)               # current position in addresses
        self.pix = (0, 0)                # ... and in pixels

    def _address(self, x0, y0, x1, y1, width, height):
        self.x_off, self.y_off, self.x_div, self.y_div = x0, y0, x1 - x0, y1 - y0
        self.width, self.height = width, height
        self.screen = np.zeros((height, width), dtype=np.uint8)

    # coordinates ---------------------------------------------------------
    def _abs_px(self, X, Y):
        return (_trunc_div((X - self.x_off) * (self.width - 1), self.x_div),
                _trunc_div((Y - self.y_off) * (self.height - 1), self.y_div))

    def _rel_px(self, dX, dY):
        return (_trunc_div(dX * (self.width - 1), self.x_div),
                _trunc_div(dY * (self.height - 1), self.y_div))

    def _bracket(self, text):
        parts = text.split(",")
        if len(parts) > 2:
            raise ValueError(f"bad coordinate [{text}]")
        parts += [""] * (2 - len(parts))
        addr, pix = list(self.addr), list(self.pix)
        for axis, s in enumerate(parts):
            s = s.strip()
            if s == "":
                continue
            if s[0] in "+-":
                d = int(s)
                addr[axis] += d
                pix[axis] += self._rel_px(*((d, 0) if axis == 0 else (0, d)))[axis]
            else:
                addr[axis] = int(s)
                pix[axis] = self._abs_px(int(s), int(s))[axis]
        return tuple(addr), tuple(pix)

    def _draw(self, p0, p1):
        xs, ys = line_pixels(p0[0], p0[1], p1[0], p1[1])
        ok = (xs >= 0) & (xs < self.width) & (ys >= 0) & (ys < self.height)
        self.screen[ys[ok], xs[ok]] = self.foreground

    def _move(self, cmd, addr, pix, fr):
        if cmd == "V":
            self._draw(self.pix, pix)
            fr.lines.append(self.addr + addr)
            fr.colors.append(self.foreground)
            fr.vectors += 1
        else:
            fr.positions += 1
        self.addr, self.pix = addr, pix

    # options -------------------------------------------------------------
    def _screen_option(self, opts, fr):
        body = opts.strip()
        key = body[:1].upper()
        if key == "E":
            self.screen[:] = self.background
            fr.erased = True
            fr.lines, fr.colors = [], []
        elif key == "A":
            pts = [tuple(int(v) for v in m.split(",")) for m in _COORD.findall(body)]
            if len(pts) != 2:
                raise ValueError(f"bad screen addressing S({opts})")
            (x0, y0), (x1, y1) = pts
            self._address(x0, y0, x1, y1, abs(x1 - x0) + 1, abs(y1 - y0) + 1)
            self.setups.append("A")
        elif key == "I":
            self.background = int(body[1:])
        elif key == "M":
            for reg, spec in re.findall(r"(\d+)\s*\(([^)]*)\)", body[1:]):
                spec = spec.strip().upper()
                self.colormap[int(reg)] = LETTERS[spec] if spec in LETTERS else spec
            self.setups.append("M")
        else:
            raise ValueError(f"unsupported screen option S({opts})")

    def _write_option(self, opts):
        body = opts.strip().upper()
        if body.startswith("I"):
            self.foreground = int(body[1:])
        elif body.startswith("M"):
            self.multiplier = int(body[1:])
        elif body not in ("V", "P1"):
            raise ValueError(f"unsupported write option W({opts})")

    # the stream ----------------------------------------------------------
    def feed(self, stream: str) -> list:
        """Read every unit of ``stream``; return the frames (units that erase
        or draw), each with a copy of the screen after it."""
        frames = []
        pos = 0
        while True:
            m = _ENTER.search(stream, pos)
            if not m:
                return frames
            end = stream.find(ESC + "\\", m.end())
            if end < 0:
                raise ValueError("unterminated ReGIS unit")
            fr = self._unit(stream[m.end():end])
            self.units += 1
            if fr.erased or fr.lines or fr.positions:
                fr.screen = self.screen.copy()
                fr.background = self.background
                frames.append(fr)
            pos = end + 2

    def _unit(self, body: str) -> Frame:
        fr = Frame()
        i, n = 0, len(body)
        cmd = None
        while i < n:
            ch = body[i]
            if ch.isspace() or ord(ch) < 32:
                i += 1
            elif ch == "(":
                j = body.index(")", i)
                if body.count("(", i + 1, j):          # nested: S(M0(D)1(R)...)
                    depth, j = 0, i
                    while True:
                        depth += {"(": 1, ")": -1}.get(body[j], 0)
                        if depth == 0:
                            break
                        j += 1
                opts = body[i + 1:j]
                if cmd == "S":
                    self._screen_option(opts, fr)
                elif cmd == "W":
                    self._write_option(opts)
                else:
                    raise ValueError(f"options outside S or W at {i}")
                i = j + 1
            elif ch == "[":
                m = _COORD.match(body, i)
                if not m or cmd not in ("P", "V"):
                    raise ValueError(f"coordinates outside P or V at {i}")
                self._move(cmd, *self._bracket(m.group(1)), fr)
                i = m.end()
            elif ch in _DIGITS and cmd in ("P", "V"):
                ux, uy = _DIGITS[ch]
                d = self.multiplier
                rx, ry = self._rel_px(ux * d, uy * d)
                self._move(cmd, (self.addr[0] + ux * d, self.addr[1] + uy * d),
                           (self.pix[0] + rx, self.pix[1] + ry), fr)
                i += 1
            elif ch.isalpha():
                cmd = ch.upper()
                if cmd not in "PVSW":
                    raise ValueError(f"unsupported ReGIS command {ch!r}")
                i += 1
            else:
                raise ValueError(f"unexpected {ch!r} at {i}")
        return fr


def read_frames(stream: str, terminal=None) -> list:
    """The frames of a ReGIS text stream, read by a fresh (or the given) terminal."""
    return (terminal or Terminal()).feed(stream)


def vt_to_display(X, Y):
    return (np.asarray(X, float) - OX) / S, (479.0 - np.asarray(Y, float)) / S


def display_to_vs(x, y):
    return 1.7 * np.asarray(x, float), 24.0 + 1.7 * (480.0 - np.asarray(y, float))


def rasterise(lines, shape=(VS_H, VS_W)) -> np.ndarray:
    """Bool raster of VT125 lines on the VS100 bitmap, by dense sampling."""
    img = np.zeros(shape, dtype=bool)
    for X0, Y0, X1, Y1 in lines:
        x0, y0 = display_to_vs(*vt_to_display(X0, Y0))
        x1, y1 = display_to_vs(*vt_to_display(X1, Y1))
        k = max(2, int(math.ceil(4 * max(abs(x1 - x0), abs(y1 - y0)))) + 1)
        t = np.linspace(0.0, 1.0, k)
        cols = np.clip(np.floor(x0 + t * (x1 - x0)).astype(int), 0, shape[1] - 1)
        rows = np.clip(np.floor(y0 + t * (y1 - y0)).astype(int), 0, shape[0] - 1)
        img[rows, cols] = True
    return img


def dilate(img, r=1):
    """Chessboard dilation by ``r`` pixels."""
    out = img.copy()
    h, w = img.shape
    for dy in range(-r, r + 1):
        for dx in range(-r, r + 1):
            ys = slice(max(0, dy), h + min(0, dy))
            yd = slice(max(0, -dy), h + min(0, -dy))
            xs = slice(max(0, dx), w + min(0, dx))
            xd = slice(max(0, -dx), w + min(0, -dx))
            out[yd, xd] |= img[ys, xs]
    return out
