"""C ``printf`` formatting for Script's ``print`` built-in.

Supported conversions: ``%d %i %u %f %F %e %E %g %G %s %c %x %X %o %%`` and
``%v`` (a vector as ``(x, y, z)``, each component as ``%g`` would write it, with
the flags, width and precision applied to each component) with
the flags ``-+ #0``, width and precision (``*`` is not supported); C length
modifiers (``l``, ``ll``, ``h``, ``L``...) are accepted and ignored, so ``%ld``
and ``%lf`` work. Integer conversions truncate the number toward zero and follow
C's rules for ``#``, signs and precision (Python's own ``%`` differs there).
Parsed formats are cached, so a ``print`` in a loop does not parse its format
again. As in C, arguments beyond those the format uses are ignored; too few is
an error.

Owns the C format language only, at the floor of the built-ins (``io``'s
``print``, ``ui``'s prompts use it): it imports nothing of the package but
``errors`` and registers no built-in; it must not import the runtime, which
sits above the built-ins.
"""

from __future__ import annotations

import math
import re
from functools import lru_cache

from ..errors import ScriptRuntimeError

_SPEC = re.compile(r"%([-+ #0]*)(\d+)?(?:\.(\d*))?(?:hh|h|ll|l|L|q|j|z|t)?"
                   r"([diouxXeEfFgGcsv%])")
MAX_FIELD = 100000      # largest width or precision (a bigger one is surely a mistake)


@lru_cache(maxsize=256)
def _parse(fmt):
    parts = []          # literal strings and (flags, width, prec, conv) tuples
    pos = 0
    for m in _SPEC.finditer(fmt):
        if m.start() > pos:
            parts.append(_literal(fmt[pos:m.start()]))
        if m.group(4) == "%":
            parts.append("%")
        else:
            flags, width, prec, conv = m.groups()
            if prec == "":
                prec = "0"               # C: "%.f" means precision 0
            for n in (width, prec):
                if n is not None and int(n) > MAX_FIELD:
                    raise ScriptRuntimeError(f"print: field width or precision {int(n)} is "
                                             f"too large (at most {MAX_FIELD})")
            parts.append((flags, width, prec, conv))
        pos = m.end()
    rest = fmt[pos:]
    if rest:
        parts.append(_literal(rest))
    return tuple(parts)


def _literal(text):
    """Text between conversions; a '%' left in it starts no valid conversion."""
    if "%" in text:
        raise ScriptRuntimeError(f"bad conversion in print format at {text[text.index('%'):]!r}")
    return text


def _num(value, conv):
    if isinstance(value, str):
        raise ScriptRuntimeError(f"print: %{conv} needs a number, not a string")
    if isinstance(value, tuple):
        raise ScriptRuntimeError(f"print: %{conv} needs a number, not a vector (use %v)")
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
        if conv in "diouxX":
            v = _int(value, conv)
            if isinstance(v, int):
                out.append(_format_int(v, flags, width, prec, conv))
            else:                              # inf or nan, as %f prints them
                out.append(_format_float(v, flags, width, None, "f"))
        elif conv in "eEfFgG":
            out.append(_format_float(_num(value, conv), flags, width, prec, conv))
        elif conv == "v":
            if not isinstance(value, tuple):
                raise ScriptRuntimeError("print: %v needs a vector")
            out.append(_format_vector(value, flags, width, prec))
        elif conv == "c":
            spec = "%" + flags + (width or "")
            if isinstance(value, str):
                out.append((spec + "s") % value[:1])
            else:
                out.append((spec + "c") % _char(_num(value, conv)))
        else:  # s
            spec = "%" + flags + (width or "") + ("." + prec if prec is not None else "")
            if isinstance(value, float):
                value = "%g" % value
            elif isinstance(value, tuple):
                value = _format_vector(value, "", None, None)
            elif not isinstance(value, str):
                raise ScriptRuntimeError(f"print: %s needs a string or a number, not "
                                         f"{_what(value)}")
            out.append((spec + "s") % value)
    return "".join(out)


def _char(v):
    """The character of code ``v`` (C's %c: the code is taken modulo 0x110000)."""
    if not math.isfinite(v):
        raise ScriptRuntimeError(f"print: %c needs a character code, not {v:g}")
    code = int(v) & 0x10FFFF
    if 0xD800 <= code <= 0xDFFF:
        raise ScriptRuntimeError(f"print: %c of {code} is not a character (it is half "
                                 "of a UTF-16 surrogate pair)")
    return chr(code)


def _what(value):
    if value is None:
        return "an unset event"
    return "an event" if hasattr(value, "script") and hasattr(value, "m") else "a track"


_BASES = {"d": "%d", "i": "%d", "u": "%d", "o": "%o", "x": "%x", "X": "%X"}


def _format_int(v, flags, width, prec, conv):
    """One integer conversion with C's rules (Python's % differs for # + and .0)."""
    signed = conv in "di"
    if v < 0 and not signed:
        v &= (1 << 32) - 1                # C's unsigned view of a negative int
    digits = _BASES[conv] % abs(v)
    if prec is not None:
        p = int(prec)
        digits = "" if p == 0 and v == 0 else digits.rjust(p, "0")
    prefix = ""
    if signed:
        if v < 0:
            prefix = "-"
        elif "+" in flags:
            prefix = "+"
        elif " " in flags:
            prefix = " "
    elif "#" in flags:
        if conv == "o" and not digits.startswith("0"):
            digits = "0" + digits
        elif conv in "xX" and v != 0:
            prefix = "0" + conv
    w = int(width) if width else 0
    pad = w - len(prefix) - len(digits)
    if pad <= 0:
        return prefix + digits
    if "-" in flags:
        return prefix + digits + " " * pad
    if "0" in flags and prec is None:
        return prefix + "0" * pad + digits
    return " " * pad + prefix + digits


def _format_float(v, flags, width, prec, conv):
    if "0" in flags and not math.isfinite(v):
        flags = flags.replace("0", "")    # C pads inf and nan with blanks
    spec = "%" + flags + (width or "") + ("." + prec if prec is not None else "")
    return (spec + conv) % v


def _format_vector(v, flags, width, prec):
    return "(" + ", ".join(_format_float(c, flags, width, prec, "g") for c in v) + ")"
