"""Math built-ins: the C library subset of SPEC §8, plus abs, min, max, int.

Most are the ``math`` module's functions themselves, bound without a wrapper;
domain errors (``sqrt(-1)``, ``log(0)``) surface as ``ValueError`` and the
interpreter reports them as Script errors at the call.
"""

from __future__ import annotations

import math

from ..errors import ScriptRuntimeError
from .registry import builtin

_DIRECT = [
    ("sin", "r", "Sine of an angle in radians."),
    ("cos", "r", "Cosine of an angle in radians."),
    ("tan", "r", "Tangent of an angle in radians."),
    ("asin", "r", "Arc sine, in radians."),
    ("acos", "r", "Arc cosine, in radians."),
    ("atan", "r", "Arc tangent, in radians."),
    ("atan2", "r r", "atan2(y, x): angle of the point (x, y), in radians."),
    ("sqrt", "r", "Square root."),
    ("exp", "r", "e raised to the argument."),
    ("log", "r", "Natural logarithm."),
    ("log10", "r", "Base-10 logarithm."),
    ("pow", "r r", "pow(x, y): x raised to y."),
    ("fabs", "r", "Absolute value."),
    ("fmod", "r r", "fmod(x, y): remainder of x / y with the sign of x."),
]

for _name, _sig, _doc in _DIRECT:
    builtin(_name, _sig, _doc, "math", rt=False)(getattr(math, _name))


@builtin("floor", "r", "Largest integral value not greater than the argument.", "math", rt=False)
def floor(x):
    return float(math.floor(x)) if math.isfinite(x) else x


@builtin("ceil", "r", "Smallest integral value not less than the argument.", "math", rt=False)
def ceil(x):
    return float(math.ceil(x)) if math.isfinite(x) else x


@builtin("abs", "r", "Absolute value (same as fabs).", "math", rt=False)
def abs_(x):
    return math.fabs(x)


@builtin("int", "r", "The argument truncated toward zero.", "math", rt=False)
def int_(x):
    if not math.isfinite(x):
        raise ScriptRuntimeError("int() of an infinite or undefined number")
    return float(math.trunc(x))


@builtin("min", "r r+", "The smallest of its arguments.", "math", rt=False)
def min_(*xs):
    return min(xs)


@builtin("max", "r r+", "The largest of its arguments.", "math", rt=False)
def max_(*xs):
    return max(xs)
