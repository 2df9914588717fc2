"""Viewing built-ins (group "viewing"): the Core-style synthetic camera.

They set the runtime's viewing state ``rt.view`` (a
:class:`script_addon.view.pipeline.Viewing`, created with the defaults on first
use). Angles are radians. See docs/display.md.
"""

from __future__ import annotations

from ..view.pipeline import view_of
from .registry import builtin

G = "viewing"


@builtin("initview", "", "Reset every viewing parameter to its default "
         "(lookat(0,0,10, 0,0,0, 0), perspective(PI/4, 4/3, 1, 1e5), default "
         "viewport, no backface culling).", G)
def initview(rt):
    view_of(rt).reset()
    return 0.0


@builtin("lookat", "r r r r r r r", "Viewpoint (vx,vy,vz) looking at (rx,ry,rz); "
         "view up = world +z rolled by roll about the view normal.", G)
def lookat(rt, vx, vy, vz, rx, ry, rz, roll):
    view_of(rt).lookat(vx, vy, vz, rx, ry, rz, roll)
    return 0.0


@builtin("polarview", "r r r r r r", "Viewpoint (vx,vy,vz); view direction from "
         "azimuth (about +z, from +x) and pitch (elevation), then roll.", G)
def polarview(rt, vx, vy, vz, azimuth, pitch, roll):
    view_of(rt).polarview(vx, vy, vz, azimuth, pitch, roll)
    return 0.0


@builtin("camera", "r r r r r r r r r r", "Reference point, view normal (towards "
         "the viewer) and view up; the viewpoint is deye from the reference point "
         "along the normal.", G)
def camera(rt, rx, ry, rz, nx, ny, nz, ux, uy, uz, deye):
    view_of(rt).camera(rx, ry, rz, nx, ny, nz, ux, uy, uz, deye)
    return 0.0


@builtin("perspective", "r r r r", "Centred viewing pyramid: full horizontal field "
         "of view, aspect (width/height), near and far distances.", G)
def perspective(rt, fov, aspect, near, far):
    view_of(rt).perspective(fov, aspect, near, far)
    return 0.0


@builtin("window", "r r r r", "Explicit window (left, right, bottom, top) on the "
         "near plane, in eye units.", G)
def window(rt, left, right, bottom, top):
    view_of(rt).window(left, right, bottom, top)
    return 0.0


@builtin("viewport", "r r r r", "Display rectangle (left, right, bottom, top) the "
         "window maps onto, in display coordinates 0..640 x 0..480.", G)
def viewport(rt, left, right, bottom, top):
    view_of(rt).set_viewport(left, right, bottom, top)
    return 0.0


@builtin("setbackface", "r", "Backface culling on (non-zero) or off (0) for "
         "displayobj.", G)
def setbackface(rt, on):
    view_of(rt).set_backface(on != 0.0)
    return 0.0
