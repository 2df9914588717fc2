"""What the exports gather from Blender: the view of any scene camera (checked
with Blender's own ``world_to_camera_view``) and the geometry of any visible
mesh object (evaluated, in world space)."""

import math

import numpy as np
import pytest

import bpy
from bpy_extras.object_utils import world_to_camera_view  # noqa: E402
from mathutils import Euler, Vector  # noqa: E402

from script_addon.bridge import export as E  # noqa: E402
from script_addon.errors import ScriptRuntimeError  # noqa: E402

pytestmark = pytest.mark.bpy

CAMERAS = [
    # lens, sensor fit, sensor w/h, shift, resolution, pixel aspect
    (50.0, "AUTO", (36.0, 24.0), (0.0, 0.0), (640, 480), (1.0, 1.0)),
    (28.0, "HORIZONTAL", (36.0, 24.0), (0.1, -0.05), (640, 480), (1.0, 1.0)),
    (35.0, "VERTICAL", (36.0, 20.0), (-0.2, 0.15), (640, 480), (1.0, 1.0)),
    (40.0, "AUTO", (36.0, 24.0), (0.05, 0.1), (400, 600), (1.0, 1.0)),
    (30.0, "AUTO", (36.0, 24.0), (0.0, 0.2), (1920, 1080), (1.0, 1.0)),
    (45.0, "AUTO", (32.0, 24.0), (0.1, 0.0), (640, 480), (1.0, 1.3)),
]


def user_camera(scene, lens, fit, sensor, shift, res, aspect):
    cam = bpy.data.cameras.new("Cam")
    cam.lens, cam.sensor_fit = lens, fit
    cam.sensor_width, cam.sensor_height = sensor
    cam.shift_x, cam.shift_y = shift
    cam.clip_start, cam.clip_end = 0.2, 300.0
    obj = bpy.data.objects.new("Cam", cam)
    scene.collection.objects.link(obj)
    obj.location = (7.0, -6.0, 4.0)
    obj.rotation_euler = Euler((1.1, 0.05, 0.85))
    obj.scale = (2.0, 2.0, 2.0)          # a scaled camera sees the same
    r = scene.render
    r.resolution_x, r.resolution_y = res
    r.resolution_percentage = 50
    r.pixel_aspect_x, r.pixel_aspect_y = aspect
    scene.camera = obj
    bpy.context.view_layer.update()
    return obj


@pytest.mark.parametrize("setup", range(len(CAMERAS)))
def test_camera_view_sees_what_blender_sees(setup, empty_scene):
    scene = empty_scene
    cam = user_camera(scene, *CAMERAS[setup])
    view = E.camera_view(scene)
    rx, ry = CAMERAS[setup][4]
    vl, vr, vb, vt = view.effective_viewport()
    # the image keeps its shape on the display: largest centred rectangle
    assert (vr - vl) / (vt - vb) == pytest.approx(rx / ry)
    assert min(vl, vb) == pytest.approx(0.0) and (vr, vt) <= (640.0, 480.0)
    rng = np.random.default_rng(setup)
    pts = rng.uniform(-3, 3, (30, 3))
    ours = view.project(pts)
    for p, o in zip(pts, ours):
        c = world_to_camera_view(scene, cam, Vector(p))
        want = (vl + c.x * (vr - vl), vb + c.y * (vt - vb))
        assert tuple(o) == pytest.approx(want, abs=1e-3)
    assert (view.near, view.far) == pytest.approx((0.2, 300.0))


def test_no_camera_or_an_ortho_camera_is_a_clear_error(empty_scene):
    scene = empty_scene
    with pytest.raises(ScriptRuntimeError, match="no camera"):
        E.camera_view(scene)
    cam = user_camera(scene, *CAMERAS[0])
    cam.data.type = "ORTHO"
    with pytest.raises(ScriptRuntimeError, match="perspective"):
        E.camera_view(scene)


def cube_object(scene, name="Cube", location=(0, 0, 0)):
    verts = [(x, y, z) for z in (-1, 1) for y in (-1, 1) for x in (-1, 1)]
    faces = [(0, 2, 3, 1), (4, 5, 7, 6), (0, 1, 5, 4), (2, 6, 7, 3), (0, 4, 6, 2),
             (1, 3, 7, 5)]
    me = bpy.data.meshes.new(name)
    me.from_pydata(verts, [], faces)
    me.update()
    obj = bpy.data.objects.new(name, me)
    scene.collection.objects.link(obj)
    obj.location = location
    return obj


def test_scene_geometry_is_evaluated_world_space(empty_scene):
    scene = empty_scene
    a = cube_object(scene, "A", (3, 0, 0))
    a.rotation_euler = (0, 0, math.pi / 2)
    a.modifiers.new("sub", "SUBSURF").levels = 1        # evaluated: 26 vertices
    hidden = cube_object(scene, "Hidden")
    hidden.hide_render = True
    off = cube_object(scene, "Off")
    off.hide_set(True)
    wire = bpy.data.meshes.new("Wire")
    wire.from_pydata([(0, 0, 0), (1, 0, 0), (1, 1, 0)], [(0, 1), (1, 2)], [])
    w = bpy.data.objects.new("Wire", wire)
    scene.collection.objects.link(w)
    w.location = (0, 0, 5)
    empty = bpy.data.objects.new("Empty", None)
    scene.collection.objects.link(empty)
    bpy.context.view_layer.update()

    geoms = E.scene_geometry(scene)
    assert len(geoms) == 2                   # A and Wire, by name
    ga, gw = geoms
    assert ga.verts.shape == (26, 3) and len(ga.polygons) == 24
    bpy.context.view_layer.update()
    # world space: the modified cube around (3, 0, 0)
    assert ga.verts.mean(axis=0) == pytest.approx((3, 0, 0), abs=1e-6)
    # loose edges become two-vertex polygons (drawn, never culled)
    assert [tuple(map(int, p)) for p in gw.polygons] == [(0, 1), (1, 2)]
    assert gw.verts[2] == pytest.approx((1, 1, 5))
