"""Collision built-ins (group "collision"): pscollision (a sphere against a
plane), objcollision / colnormal / colpoint (a sphere against an object's
polygons; colnormalc / colpointc their components as reals) and sscollision
(two spheres), SPEC §8 and §17.

Points are vectors (3-tuples of floats) or three reals in a row; the last
``objcollision`` hit is kept in ``rt.world.contact`` (part of the world's
snapshots, so a Blender seek restores it)."""

from __future__ import annotations

import sys

from ..errors import ScriptRuntimeError
from ..scene.collision import sphere_plane_contact
from ..scene.meshcollision import (object_mesh, sphere_mesh_contact, sphere_sphere_contact,
                                   sweep_box)
from .registry import builtin

HUGE = sys.float_info.max
GROUP = "collision"


@builtin("pscollision", "r r r r r r r r r r r",
         "Fraction in [0, 1] of the step from centre 0 to centre 1 at which a sphere "
         "of radius r first touches the plane ax+by+cz+d=0, or HUGE if it does not.",
         GROUP, rt=False)
def pscollision(a, b, c, d, x0, y0, z0, x1, y1, z1, r):
    try:
        f = sphere_plane_contact((a, b, c, d), (x0, y0, z0), (x1, y1, z1), r)
    except ValueError as exc:
        raise ScriptRuntimeError(f"pscollision: {exc}") from None
    return HUGE if f is None else float(f)


def points(who, args, layout):
    """Split ``args`` by ``layout`` (a string of ``p`` points and ``r`` reals):
    each point is a vector or three reals. Returns the list of values."""
    n_points = layout.count("p")
    vector_form = len(args) == len(layout)
    reals_form = len(args) == len(layout) + 2 * n_points
    if not (vector_form or reals_form):
        raise ScriptRuntimeError(
            f"{who} takes {len(layout)} arguments (points as vectors) or "
            f"{len(layout) + 2 * n_points} (points as three reals), not {len(args)}")
    out, i = [], 0
    for what in layout:
        if what == "p" and vector_form:
            v = args[i]
            if not (isinstance(v, tuple) and len(v) == 3):
                raise ScriptRuntimeError(f"{who}: argument {i + 1} must be a vector "
                                         f"(or give three reals)")
            out.append(tuple(float(c) for c in v))
            i += 1
            continue
        width = 3 if what == "p" else 1
        vals = args[i:i + width]
        for k, v in enumerate(vals):
            if isinstance(v, bool) or not isinstance(v, float):
                raise ScriptRuntimeError(f"{who}: argument {i + k + 1} must be a real")
        out.append(tuple(vals) if what == "p" else vals[0])
        i += width
    return out


@builtin("objcollision", "s a a a a? a? a? a?",
         "objcollision(obj, p0, p1, r) (or six reals for p0, p1): fraction in [0, 1] "
         "of the step at which a sphere of radius r moving from p0 to p1 first "
         "touches a face, edge or corner of a polygon of obj, or HUGE.", GROUP, reserved=False)
def objcollision(rt, name, *args):
    p0, p1, r = points("objcollision", args, "ppr")
    mesh = object_mesh(rt.world, name, sweep_box(p0, p1, r))
    try:
        hit = sphere_mesh_contact(mesh, p0, p1, r, near=True)
    except ValueError as exc:
        raise ScriptRuntimeError(f"objcollision: {exc}") from None
    if hit is None:
        return HUGE
    rt.world.contact = hit
    return hit.fraction


def _contact(rt, who):
    hit = rt.world.contact
    if hit is None:
        raise ScriptRuntimeError(f"{who}: no objcollision has hit anything yet")
    return hit


@builtin("colnormal", "", "The unit normal, pointing towards the sphere, of the "
         "contact of the last objcollision that hit.", GROUP, returns="v", reserved=False)
def colnormal(rt):
    return _contact(rt, "colnormal").normal


@builtin("colpoint", "", "The point of the object's surface touched by the last "
         "objcollision that hit.", GROUP, returns="v", reserved=False)
def colpoint(rt):
    return _contact(rt, "colpoint").point


def _component(who, vec, i):
    if not (float(i).is_integer() and 0 <= i <= 2):
        raise ScriptRuntimeError(f"{who}: component {i:g} is not 0, 1 or 2 (x, y, z)")
    return float(vec[int(i)])


@builtin("colnormalc", "r", "Component I (0 x, 1 y, 2 z) of colnormal(), for programs "
         "without vectors.", GROUP, reserved=False)
def colnormalc(rt, i):
    return _component("colnormalc", _contact(rt, "colnormalc").normal, i)


@builtin("colpointc", "r", "Component I (0 x, 1 y, 2 z) of colpoint(), for programs "
         "without vectors.", GROUP, reserved=False)
def colpointc(rt, i):
    return _component("colpointc", _contact(rt, "colpointc").point, i)


@builtin("sscollision", "a a a a a a a*",
         "sscollision(p0, p1, r1, q0, q1, r2) (or three reals per point): fraction "
         "in [0, 1] of the step at which a sphere moving from p0 to p1 first touches "
         "one moving from q0 to q1, or HUGE.", GROUP, rt=False, reserved=False)
def sscollision(*args):
    p0, p1, r1, q0, q1, r2 = points("sscollision", args, "pprppr")
    try:
        f = sphere_sphere_contact(p0, p1, r1, q0, q1, r2)
    except ValueError as exc:
        raise ScriptRuntimeError(f"sscollision: {exc}") from None
    return HUGE if f is None else f
