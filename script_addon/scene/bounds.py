"""Motion constraints of a node (SPEC §17): bounds on the components of its
local transform, as ``{ PARAM lo hi ... }`` in an ``.obj`` file gives them.

A node's ``bounds`` is None (unbounded) or a dict ``attr -> ((lo, hi),
(lo, hi), (lo, hi))`` for the transform attributes ``loc``, ``rot``
(radians) and ``scale`` that have any bound; an unbounded component is
``(-inf, inf)``. ``setobj`` clamps into them the way Blender's Limit
Location/Rotation/Scale constraints do (each component on its own), and a
component whose bounds are equal is locked. Pure: no bpy, no World.
"""

from __future__ import annotations

import math

from ..formats.objfile import BOUND_PARAMS

FREE = (-math.inf, math.inf)
ATTRS = ("loc", "rot", "scale")


def node_bounds(decl_bounds: dict):
    """The node form of a declaration's bounds (``"ry" -> (lo, hi)``), or
    None when there are none."""
    if not decl_bounds:
        return None
    out = {}
    for param, (lo, hi) in decl_bounds.items():
        attr, i = BOUND_PARAMS[param]
        comps = list(out.get(attr, (FREE, FREE, FREE)))
        comps[i] = (float(lo), float(hi))
        out[attr] = tuple(comps)
    return out


def clamp(bounds, attr, values) -> tuple:
    """``values`` (a 3-tuple of ``attr``) clamped into ``bounds``."""
    lims = bounds.get(attr) if bounds else None
    if lims is None:
        return tuple(values)
    return tuple(min(max(v, lo), hi) for v, (lo, hi) in zip(values, lims))


def limits(bounds, attr, i) -> tuple:
    """``(lo, hi)`` of one component (``(-inf, inf)`` when unbounded)."""
    lims = bounds.get(attr) if bounds else None
    return FREE if lims is None else lims[i]


def is_locked(bounds, attr, i) -> bool:
    lo, hi = limits(bounds, attr, i)
    return lo == hi


def as_params(bounds) -> dict:
    """``"ry" -> (lo, hi)`` of every bounded component (radians for r*)."""
    out = {}
    for param, (attr, i) in BOUND_PARAMS.items():
        lo, hi = limits(bounds, attr, i)
        if (lo, hi) != FREE:
            out[param] = (lo, hi)
    return out
