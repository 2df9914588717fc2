"""Collision of a moving sphere with a plane (behind the ``pscollision`` built-in).

The plane is ``a*x + b*y + c*z + d = 0``; its normal is normalised, so any
non-zero ``(a, b, c)`` works. The sphere of radius ``r`` moves in a straight line
from centre ``p0`` (fraction 0) to centre ``p1`` (fraction 1). The result is the
smallest fraction ``f`` in [0, 1] at which the sphere's distance to the plane is
``r`` (it first touches the plane), or ``None`` when it does not touch it during
the step. Cases:

- approaching and reaching the plane within the step: ``f`` in (0, 1]
  (``f == 1`` when it just touches at the end);
- passing through the plane within one step: the fraction of the first touch,
  on the side it comes from;
- either side of the plane: symmetric (the side is the side of the centre);
- receding, or moving parallel to the plane without touching: ``None``;
- already touching or penetrating at the start (distance <= r): ``0``, unless
  the centre is off the plane and moves strictly away from it on its own side
  (a contact that is separating, e.g. right after a bounce): ``None``;
- zero radius: the fraction at which the centre reaches the plane.
"""

from __future__ import annotations

import math


def sphere_plane_contact(plane, p0, p1, r):
    """First-contact fraction of the sphere moving from ``p0`` to ``p1``, or None.

    ``plane`` is ``(a, b, c, d)``; ``p0`` and ``p1`` are ``(x, y, z)``. Raises
    ``ValueError`` for a zero normal, a negative radius or a non-finite input.
    """
    a, b, c, d = plane
    values = (a, b, c, d, *p0, *p1, r)
    if not all(math.isfinite(v) for v in values):
        raise ValueError("arguments must be finite numbers")
    if r < 0:
        raise ValueError(f"radius {r!r} is negative")
    norm = math.sqrt(a * a + b * b + c * c)
    if norm == 0.0:
        raise ValueError("the plane's normal (a, b, c) is zero")
    s0 = (a * p0[0] + b * p0[1] + c * p0[2] + d) / norm     # signed distances
    s1 = (a * p1[0] + b * p1[1] + c * p1[2] + d) / norm
    side = 1.0 if s0 >= 0.0 else -1.0
    g0 = side * s0 - r          # gap to touching at the start (>0: clear of the plane)
    g1 = side * s1 - r          # the same gap at the end, on the start side
    if g0 <= 0.0:
        if s0 != 0.0 and side * (s1 - s0) > 0.0:
            return None         # separating contact
        return 0.0
    if g1 > 0.0:
        return None             # stays clear: receding, parallel or too short a step
    f = g0 / (g0 - g1)
    return min(1.0, max(0.0, f))
