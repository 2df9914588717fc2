"""``.trk`` track files: reader and writer (SPEC section 9).

Format::

    # comments run from '#' to the end of the line, anywhere
    trk                 the word trk
    3                   n, the number of values per mark
    0    1.5 0 0        then one mark per line: key v1 ... vn
    10   4   0.5 0

The header words may share a line (``trk 3``); nothing else may follow the
value count on its line. Numbers are C decimal literals with an optional sign
(``1``, ``-1.5``, ``.5``, ``2e-3``); values may also be ``inf``, ``-inf`` or
``nan``; keys must be finite and unique (marks may come in any order; they are
sorted on reading). The writer writes the shortest text that reads back as the
same double (``repr``), so writing and reading gives the same marks bit for bit.

Reading parses the whole file before anything is returned, so a malformed
file never half-replaces a track. Errors are :class:`DataFileError` naming the
file, line and column.
"""

from __future__ import annotations

import math
import os
import re

from ..errors import ScriptRuntimeError, data_error
from ..uninterrupted import uninterrupted
from .track import Track, fmt_num

_TOKEN = re.compile(r"\S+")
_NUMBER = re.compile(
    r"[+-]?(?:(?:\d+\.?\d*|\.\d+)(?:[eE][+-]?\d+)?|inf|infinity|nan)\Z", re.IGNORECASE)
_COUNT = re.compile(r"\d+\Z")
MAX_VALUES = 65536          # values per mark a track file may declare


def _tokens(line):
    """(column, text) of each token of ``line`` before any ``#`` comment."""
    code = line.split("#", 1)[0]
    return [(m.start() + 1, m.group()) for m in _TOKEN.finditer(code)]


def _end_position(text):
    lines = text.splitlines()
    if not lines:
        return 1, 1
    if text.endswith(("\n", "\r")):
        return len(lines) + 1, 1
    return len(lines), len(lines[-1]) + 1


def parse_trk(text: str, path="<track>"):
    """Parse ``.trk`` text; returns ``(marks, nvalues)`` with ``marks`` a list
    of ``(key, values)`` sorted by key. Raises DataFileError."""

    def fail(line, col, msg):
        raise data_error(path, text, line, col, msg)

    header = []                 # the 'trk' word and the value count, once found
    n = None
    marks = []
    seen = {}                   # key -> line of its mark
    for lineno, line in enumerate(text.splitlines(), 1):
        toks = _tokens(line)
        while toks and n is None:
            col, tok = toks.pop(0)
            if not header:
                if tok != "trk":
                    fail(lineno, col, f"expected the word 'trk', found '{tok}': "
                                      "a track file starts with 'trk'")
                header.append(tok)
                continue
            if not _COUNT.match(tok):
                fail(lineno, col, "expected the number of values per mark (a whole "
                                  f"number) after 'trk', found '{tok}'")
            n = int(tok)
            if n > MAX_VALUES:
                fail(lineno, col, f"{tok} values per mark is too many (at most "
                                  f"{MAX_VALUES})")
            if toks:
                col, tok = toks[0]
                fail(lineno, col, f"unexpected '{tok}' after the value count: "
                                  "marks start on the next line")
        if not toks:
            continue
        col, tok = toks[0]
        if not _NUMBER.match(tok):
            fail(lineno, col, f"key '{tok}' is not a number")
        key = float(tok)
        if not math.isfinite(key):
            fail(lineno, col, f"key '{tok}' is not a finite number")
        key += 0.0
        values = []
        for col, tok in toks[1:]:
            if len(values) == n:
                fail(lineno, col, f"too many values: expected {n} after the key, "
                                  f"found '{tok}'")
            if not _NUMBER.match(tok):
                fail(lineno, col, f"value '{tok}' is not a number")
            value = float(tok)
            if math.isinf(value) and any(ch.isdigit() for ch in tok):
                # 'inf' may be written as such; a number too big for a double
                # must not quietly become it
                fail(lineno, col, f"value '{tok}' is too large (write inf for infinity)")
            values.append(value)
        if len(values) != n:
            fail(lineno, len(line.split("#", 1)[0].rstrip()) + 1,
                 f"wrong value count: mark at key {fmt_num(key)} has {len(values)} "
                 f"value{'s' if len(values) != 1 else ''}, expected {n}")
        if key in seen:
            fail(lineno, toks[0][0],
                 f"duplicate key {fmt_num(key)} (already at line {seen[key]})")
        seen[key] = lineno
        marks.append((key, tuple(values)))
    if n is None:
        line, col = _end_position(text)
        if not header:
            fail(line, col, "truncated track file: expected the word 'trk'")
        fail(line, col, "truncated track file: expected the number of values per "
                        "mark after 'trk'")
    marks.sort(key=lambda m: m[0])
    return marks, n


def read_trk(path):
    """Read the ``.trk`` file at ``path``: ``(marks, nvalues)``."""
    try:
        with uninterrupted(), open(path, encoding="utf-8-sig", errors="replace",
                                   newline="") as f:
            text = f.read()
    except OSError as exc:
        raise ScriptRuntimeError(
            f"cannot read track file '{path}': {exc.strerror or exc}") from None
    return parse_trk(text, path)


def load_trk(path, name=None) -> Track:
    """A new :class:`Track` (named ``name``, or after the file) from ``path``."""
    marks, n = read_trk(path)
    if name is None:
        name = os.path.splitext(os.path.basename(str(path)))[0]
    return Track(name, marks, n)


def format_trk(marks, nvalues, name=None) -> str:
    """The ``.trk`` text of ``marks`` (sorted ``(key, values)`` pairs)."""
    lines = []
    if name:
        lines.append("# track " + " ".join(str(name).split()))
    lines.append("trk")
    lines.append(str(nvalues))
    for key, values in marks:
        lines.append(" ".join([fmt_num(key)] + [fmt_num(v) for v in values]))
    return "\n".join(lines) + "\n"


def write_trk(path, marks, nvalues, name=None):
    """Write ``marks`` to the file ``path``."""
    text = format_trk(marks, nvalues, name)
    try:
        with uninterrupted(), open(path, "w", encoding="utf-8", newline="\n") as f:
            f.write(text)
    except OSError as exc:
        raise ScriptRuntimeError(
            f"cannot write track file '{path}': {exc.strerror or exc}") from None


def save_trk(track: Track, path):
    """Write ``track`` to the file ``path``; returns its number of marks."""
    marks = track.marks()
    write_trk(path, marks, track.nvalues, track.name)
    return len(marks)
