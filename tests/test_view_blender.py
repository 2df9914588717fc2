"""The Blender camera made from ``blender_camera_params()`` by the bridge's
``camera.apply_params`` sees every point where our pipeline puts it (checked
with Blender's own ``world_to_camera_view``)."""

import numpy as np
import pytest

import bpy
from bpy_extras.object_utils import world_to_camera_view  # noqa: E402
from mathutils import Vector  # noqa: E402

from script_addon.bridge.camera import apply_params  # noqa: E402
from script_addon.view.pipeline import Viewing  # noqa: E402

pytestmark = pytest.mark.bpy


def apply(scene, params):
    """A new camera object set up by the bridge's own ``camera.apply_params``."""
    cam = bpy.data.cameras.new("ScriptCam")
    obj = bpy.data.objects.new("ScriptCam", cam)
    scene.collection.objects.link(obj)
    scene.render.resolution_percentage = 100
    apply_params(obj, scene, params)
    bpy.context.view_layer.update()
    return scene, obj


@pytest.mark.parametrize("setup", range(5))
def test_blender_camera_matches_pipeline(setup, empty_scene):
    v = Viewing()
    v.lookat(50, 30, 10, 0, 0, 0, 0.0 if setup < 4 else 0.7)
    if setup >= 1:
        v.perspective(1.1, 1.2, 0.5, 500)
    if setup >= 2:
        v.window(-0.2, 0.5, -0.1, 0.4)
    if setup >= 3:
        v.set_viewport(100, 500, 60, 300)
    if setup == 4:
        v.polarview(3, -20, 8, 1.7, -0.3, 0.7)
    p = v.blender_camera_params()
    scene, obj = apply(empty_scene, p)
    quat = obj.matrix_world.to_quaternion()
    assert np.allclose(tuple(quat), p["rotation_quaternion"], atol=1e-6) or \
        np.allclose(tuple(quat), -np.array(p["rotation_quaternion"]), atol=1e-6)
    pts = np.random.default_rng(setup).uniform(-5, 5, (25, 3))
    ours = v.project(pts)
    for q, o in zip(pts, ours):
        c = world_to_camera_view(scene, obj, Vector(q))
        assert (c.x * 640, c.y * 480) == pytest.approx(tuple(o), abs=1e-3)
