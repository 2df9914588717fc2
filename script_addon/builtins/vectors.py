"""Vector built-ins (SPEC §14): vec, dot, cross, norm, unit, dist; and len of arrays.

A vector arrives and leaves as a tuple of three floats. These names are not
reserved: a Script variable or procedure of the same name hides them.
"""

from __future__ import annotations

import math

from ..errors import ScriptRuntimeError
from .registry import builtin

GROUP = "vectors"


@builtin("vec", "r r r", "The vector (x, y, z).", GROUP, returns="v", rt=False,
         reserved=False)
def vec(x, y, z):
    return (x, y, z)


@builtin("dot", "v v", "Dot product of two vectors.", GROUP, rt=False, reserved=False)
def dot(a, b):
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]


@builtin("cross", "v v", "Cross product of two vectors (right-handed).", GROUP,
         returns="v", rt=False, reserved=False)
def cross(a, b):
    return (a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0])


@builtin("norm", "v", "Length of a vector.", GROUP, rt=False, reserved=False)
def norm(v):
    return math.sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2])


@builtin("unit", "v", "The vector of length 1 in the direction of v (error for the "
         "zero vector).", GROUP, returns="v", rt=False, reserved=False)
def unit(v):
    n = math.sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2])
    if n == 0.0:
        raise ScriptRuntimeError("unit() of the zero vector")
    return (v[0] / n, v[1] / n, v[2] / n)


@builtin("dist", "v v", "Distance between two points.", GROUP, rt=False, reserved=False)
def dist(a, b):
    x, y, z = a[0] - b[0], a[1] - b[1], a[2] - b[2]
    return math.sqrt(x * x + y * y + z * z)


@builtin("len", "x", "Number of elements of an array's first dimension.", "arrays",
         rt=False, reserved=False)
def len_(a):
    return float(len(a))
