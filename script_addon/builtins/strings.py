"""String built-ins (SPEC §14): strcat strcmp strlen substr strindex sprintf atof.

No string made here may exceed :data:`MAX_STRING` characters (16 MiB), so a
doubling loop ends with an error instead of exhausting memory. These names
are not reserved: a Script variable or procedure of the same name hides them.
"""

from __future__ import annotations

import re

from ..errors import ScriptRuntimeError
from .printf import format_c
from .registry import builtin

GROUP = "strings"
MAX_STRING = 16 * 1024 * 1024
_NUMBER = re.compile(r"\s*([-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?|[-+]?(?:inf(?:inity)?|nan))",
                     re.IGNORECASE)


def bounded(s: str, what: str) -> str:
    if len(s) > MAX_STRING:
        raise ScriptRuntimeError(f"{what}: the string would have {len(s)} characters "
                                 f"(at most {MAX_STRING}, 16 MiB)")
    return s


def _whole(x, what, arg):
    if x != x or not float(x).is_integer():
        raise ScriptRuntimeError(f"{what}: {arg} {x:g} is not a whole number")
    if x < 0:
        raise ScriptRuntimeError(f"{what}: {arg} {x:g} is negative")
    return int(x) if x < 1e18 else 10 ** 18


@builtin("strcat", "s s*", "The strings joined in order (any number of them).", GROUP,
         returns="s", rt=False, reserved=False)
def strcat(*parts):
    if sum(len(p) for p in parts) > MAX_STRING:
        bounded(" " * (MAX_STRING + 1), "strcat")
    return "".join(parts)


@builtin("strcmp", "s s", "-1, 0 or 1 as a is before, equal to or after b (by code "
         "point).", GROUP, rt=False, reserved=False)
def strcmp(a, b):
    return -1.0 if a < b else 1.0 if a > b else 0.0


@builtin("strlen", "s", "Number of characters of a string.", GROUP, rt=False,
         reserved=False)
def strlen(s):
    return float(len(s))


@builtin("substr", "s r r", "n characters of s from index i (0-based), clipped to the "
         "string.", GROUP, returns="s", rt=False, reserved=False)
def substr(s, i, n):
    i = _whole(i, "substr", "index")
    n = _whole(n, "substr", "length")
    return s[i:i + n]


@builtin("strindex", "s s", "Index of the first occurrence of sub in s, or -1.", GROUP,
         rt=False, reserved=False)
def strindex(s, sub):
    return float(s.find(sub))


@builtin("sprintf", "s a*", "The string print would write with this format and "
         "arguments.", GROUP, returns="s", rt=False, reserved=False)
def sprintf(fmt, *args):
    return bounded(format_c(fmt, args), "sprintf")


@builtin("atof", "s", "The number at the start of s (after blanks), else 0.", GROUP,
         rt=False, reserved=False)
def atof(s):
    m = _NUMBER.match(s)
    return float(m.group(1)) if m else 0.0
