"""Collision built-in (group "collision"): pscollision."""

from __future__ import annotations

import sys

from ..errors import ScriptRuntimeError
from ..scene.collision import sphere_plane_contact
from .registry import builtin

HUGE = sys.float_info.max


@builtin("pscollision", "r r r r r r r r r r r",
         "Fraction in [0, 1] of the step from centre 0 to centre 1 at which a sphere "
         "of radius r first touches the plane ax+by+cz+d=0, or HUGE if it does not.",
         "collision", rt=False)
def pscollision(a, b, c, d, x0, y0, z0, x1, y1, z1, r):
    try:
        f = sphere_plane_contact((a, b, c, d), (x0, y0, z0), (x1, y1, z1), r)
    except ValueError as exc:
        raise ScriptRuntimeError(f"pscollision: {exc}") from None
    return HUGE if f is None else float(f)
