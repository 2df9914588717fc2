"""C ``printf`` formatting for Script's ``print`` built-in.

Supported conversions: ``%d %i %f %e %E %g %G %s %c %x %X %o %%`` with the
flags ``-+ #0``, width and precision (``*`` is not supported). Parsed formats
are cached, so a ``print`` in a loop does not parse its format again. As in C,
arguments beyond those the format uses are ignored; too few is an error.
"""

from __future__ import annotations

import math
import re
from functools import lru_cache

from ..errors import ScriptRuntimeError

_SPEC = re.compile(r"%([-+ #0]*)(\d+)?(?:\.(\d+))?([diouxXeEfFgGcs%])")


@lru_cache(maxsize=256)
def _parse(fmt):
    parts = []          # literal strings and (flags, width, prec, conv) tuples
    pos = 0
    for m in _SPEC.finditer(fmt):
        if m.start() > pos:
            parts.append(fmt[pos:m.start()])
        if m.group(4) == "%":
            parts.append("%")
        else:
            parts.append((m.group(1), m.group(2), m.group(3), m.group(4)))
        pos = m.end()
    rest = fmt[pos:]
    if "%" in rest:
        raise ScriptRuntimeError(f"bad conversion in print format at {rest[rest.index('%'):]!r}")
    if rest:
        parts.append(rest)
    return tuple(parts)


def _num(value, conv):
    if isinstance(value, str):
        raise ScriptRuntimeError(f"print: %{conv} needs a number, not a string")
    if not isinstance(value, float):
        raise ScriptRuntimeError(f"print: %{conv} needs a number")
    return value


def _int(value, conv):
    v = _num(value, conv)
    if math.isnan(v) or math.isinf(v):
        return v
    return int(v)


def format_c(fmt: str, args) -> str:
    """``sprintf(fmt, args...)`` with C semantics for the supported subset."""
    parts = _parse(fmt)
    out = []
    i = 0
    for p in parts:
        if p.__class__ is str:
            out.append(p)
            continue
        flags, width, prec, conv = p
        if i >= len(args):
            raise ScriptRuntimeError(f"print: too few arguments for format {fmt!r}")
        value = args[i]
        i += 1
        spec = "%" + flags + (width or "") + ("." + prec if prec is not None else "")
        if conv in "di":
            v = _int(value, conv)
            out.append((spec + ("d" if isinstance(v, int) else "f")) % v)
        elif conv in "ouxX":
            v = _int(value, conv)
            if isinstance(v, int) and v < 0:
                v &= (1 << 32) - 1            # C's unsigned view of a negative int
            out.append((spec + ("d" if conv == "u" else conv)) % v if isinstance(v, int)
                       else "%f" % v)
        elif conv in "eEfFgG":
            out.append((spec + conv) % _num(value, conv))
        elif conv == "c":
            if isinstance(value, str):
                out.append((spec + "s") % value[:1])
            else:
                code = int(_num(value, conv)) & 0x10FFFF
                out.append((spec + "c") % chr(code))
        else:  # s
            if isinstance(value, float):
                value = "%g" % value
            elif not isinstance(value, str):
                value = str(value)
            out.append((spec + "s") % value)
    return "".join(out)
