"""The Script camera is the Blender scene camera: a program's view, in a real
Blender scene, puts every vertex where Blender's own camera projection does."""

from pathlib import Path

import numpy as np
import pytest

import bpy
from bpy_extras.object_utils import world_to_camera_view  # noqa: E402
from mathutils import Vector  # noqa: E402

pytestmark = pytest.mark.bpy

DATA = Path(__file__).resolve().parent / "data"

PROGRAM = """
ldobj("tet");
lookat(4, -3, 2.5, 0.3, 0.3, 0.3, 0.2);
perspective(0.9, 4/3, 0.5, 200);
script orbit()
{
    setobj("tet", "rz", t * 0.2);
    if (t >= 3) polarview(5 * cos(t / 4), 5 * sin(t / 4), 2, t / 4 + PI, -0.3, 0);
    if (t == 6) { window(-0.2, 0.3, -0.1, 0.25); viewport(40, 600, 30, 400); }
}
play orbit();
"""


@pytest.fixture
def session_of(addon, tmp_path):
    from script_addon.bridge import session as S

    scene = bpy.context.scene
    scene.render.resolution_x, scene.render.resolution_y = 640, 480
    scene.frame_start, scene.frame_end = 1, 20

    def run(source, name="cam.s", **options):
        text = bpy.data.texts.get(name) or bpy.data.texts.new(name)
        text.from_string(source)
        options.setdefault("path", [str(DATA)])
        return S.run_text(text, scene, options=options)

    yield run
    S.clear()


def mesh_points(obj):
    """World coordinates of a Blender mesh object's vertices (as Blender has them)."""
    bpy.context.view_layer.update()
    return np.array([tuple(obj.matrix_world @ v.co) for v in obj.data.vertices])


def blender_pixels(scene, cam, pts):
    """Where Blender's camera puts the points, as pixels of a 640 x 480 image."""
    bpy.context.view_layer.update()
    out = [world_to_camera_view(scene, cam, Vector(p)) for p in pts]
    return np.array([(c.x * 640, c.y * 480) for c in out])


def tet_object(scene):
    return next(o for o in scene.objects if o.get("script_name") == "tet")


def assert_same_picture(session, scene):
    cam = scene.camera
    assert cam is not None and cam.get("script_camera")
    pts = mesh_points(tet_object(scene))
    ours = session.rt.view.project(pts)        # display units = pixels at 640x480
    theirs = blender_pixels(scene, cam, pts)
    assert np.all(np.isfinite(ours))
    assert np.abs(ours - theirs).max() < 0.5
    return ours


def script_cameras():
    return [o for o in bpy.data.objects if o.get("script_camera")]


def test_program_view_is_the_scene_camera(session_of):
    scene = bpy.context.scene
    s = session_of(PROGRAM)
    assert s.error is None, list(s.log)
    cam = scene.camera
    assert cam.name == "Script Camera" and cam.type == "CAMERA"
    assert cam.name in s.mirror.collection.objects
    assert (scene.render.resolution_x, scene.render.resolution_y) == (640, 480)
    first = assert_same_picture(s, scene)
    # the picture is the one the thesis-style view gives, not some default
    assert np.ptp(first[:, 0]) > 20


def test_seeking_keeps_the_camera_right(session_of):
    scene = bpy.context.scene
    s = session_of(PROGRAM)
    seen = {}
    for frame in (5, 9, 2, 7, 12, 1, 8):
        scene.frame_set(frame)
        seen[frame] = assert_same_picture(s, scene)
    # the program really moved the camera (frames 5..7 orbit, 8 has a window)
    assert np.abs(seen[5] - seen[1]).max() > 5
    assert np.abs(seen[9] - seen[8]).max() > 1
    assert len(script_cameras()) == 1
    # the off-centre window and the distorting viewport (frames >= 7 of t >= 6)
    assert scene.camera.data.shift_x != 0.0
    assert scene.render.pixel_aspect_x != scene.render.pixel_aspect_y


def test_camera_is_written_only_when_the_view_changes(session_of):
    scene = bpy.context.scene
    s = session_of(PROGRAM)
    scene.frame_set(2)                 # view of t < 3: still the top-level lookat
    cam = scene.camera
    cam.data.lens = 99.0               # a hand edit survives while the view stays
    scene.frame_set(3)
    assert cam.data.lens == pytest.approx(99.0)
    scene.frame_set(6)                 # polarview from t == 3 on: written again
    assert cam.data.lens != pytest.approx(99.0)
    assert_same_picture(s, scene)


def test_program_without_a_view_leaves_the_camera_alone(session_of):
    scene = bpy.context.scene
    user_cam = bpy.data.objects.new("Mine", bpy.data.cameras.new("Mine"))
    scene.collection.objects.link(user_cam)
    scene.camera = user_cam
    s = session_of('ldobj("tet"); script s() { setobj("tet", "rz", t); } play s();')
    scene.frame_set(4)
    assert s.error is None
    assert scene.camera == user_cam
    assert script_cameras() == []


def test_rerun_reuses_the_camera_and_reset_gives_the_scene_back(session_of):
    scene = bpy.context.scene
    scene.render.resolution_x, scene.render.resolution_y = 1920, 1080
    user_cam = bpy.data.objects.new("Mine", bpy.data.cameras.new("Mine"))
    scene.collection.objects.link(user_cam)
    scene.camera = user_cam
    session_of(PROGRAM)
    # the render takes the display's 4:3 shape, keeping its width
    assert (scene.render.resolution_x, scene.render.resolution_y) == (1920, 1440)
    s = session_of(PROGRAM)                     # run again: same camera object
    assert len(script_cameras()) == 1
    scene.frame_set(4)
    assert_same_picture(s, scene)               # 1920 x 1440: still the same place
    s.reset()
    assert script_cameras() == []
    assert scene.camera == user_cam
    assert (scene.render.resolution_x, scene.render.resolution_y) == (1920, 1080)


def test_deleted_camera_comes_back_when_the_view_changes(session_of):
    scene = bpy.context.scene
    s = session_of(PROGRAM)
    bpy.data.objects.remove(scene.camera)
    scene.frame_set(2)                          # same view: not recreated
    assert script_cameras() == []
    scene.frame_set(5)                          # the view changed: back
    assert len(script_cameras()) == 1
    assert_same_picture(s, scene)


def test_seeking_back_before_the_first_view_shows_the_default_view(session_of):
    from script_addon.view.pipeline import Viewing

    scene = bpy.context.scene
    s = session_of('ldobj("tet");\n'
                   'script s() { if (t >= 2) lookat(3, 2, 1, 0, 0, 0, 0); }\n'
                   'play s();')
    assert s.rt.view is None and script_cameras() == []     # frame 1: no view yet
    scene.frame_set(4)
    assert_same_picture(s, scene)
    scene.frame_set(1)                                       # back to no view
    assert s.rt.view is None and len(script_cameras()) == 1
    pts = mesh_points(tet_object(scene))
    theirs = blender_pixels(scene, scene.camera, pts)
    assert np.abs(Viewing().project(pts) - theirs).max() < 0.5
