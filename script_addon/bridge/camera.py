"""The Script camera is the Blender scene camera (SPEC §12).

When a program running in a :class:`~script_addon.bridge.session.Session` has
a viewing state (it called a viewing built-in, or ``displayobj``, which sees
through the default view), :func:`sync_camera` keeps one camera object per
session, "Script Camera", in the session's collection, in step with
``rt.view`` and makes it ``scene.camera``. Its settings come from
``Viewing.blender_camera_params``, so a vertex the Script pipeline puts at
display ``(x, y)`` renders at ``(x / 640, y / 480)`` of the image.

Render size: the camera frames the whole 640 x 480 display, a 4:3 picture.
The render keeps its width; if its height is not the 4:3 one
(``round(width * 3 / 4)``) the height is set to it (1920 x 1080 becomes
1920 x 1440; 640 x 480 and 1280 x 960 stay). The pixel aspect comes from the
view (1 : 1 unless the Script viewport's shape differs from its window's: the
Core distortion). What the scene had before (its camera, resolution, pixel
aspect) is kept on the camera object and given back by
:func:`release_camera` when the session is reset.

The camera is written only when the view changed since the last write
(a tuple comparison), after ``run()`` and after every seek; the viewing state
is part of the runtime's snapshots, so seeking backward keeps it right. A
camera the user deleted comes back when the program runs again or its view
changes (not at every frame). Nothing here raises into Blender: an unexpected
failure is printed once per session.
"""

from __future__ import annotations

import weakref

import bpy
from mathutils import Matrix

from ..view.pipeline import Viewing
from .mirror import PROP_PROGRAM

CAMERA_NAME = "Script Camera"
PROP_CAMERA = "script_camera"          # marks the object as a session's camera
PROP_PREVIOUS = "script_previous"      # what the scene had before (a dict)

_state = weakref.WeakKeyDictionary()   # session -> _State
_reported = weakref.WeakSet()          # sessions whose failure was printed


class _State:
    """What :func:`sync_camera` remembers of one session."""

    __slots__ = ("obj", "sig")

    def __init__(self):
        self.obj = None          # the camera object (may have been deleted)
        self.sig = None          # signature of the view last written (None: never)


def signature(view):
    """A cheap tuple that changes whenever the camera settings would."""
    return (tuple(view.eye.tolist()), tuple(view.forward.tolist()),
            tuple(view.up.tolist()), tuple(view.window_tangents), view.near,
            view.far, tuple(view.effective_viewport()))


def render_size(render):
    """The render size the camera is written for: the width kept, the height
    made the display's 4:3 (see the module docstring)."""
    rx = max(1, int(render.resolution_x))
    return rx, max(1, round(rx * 3 / 4))


def _alive(obj):
    """``obj`` if it still exists, else None."""
    if obj is None:
        return None
    try:
        obj.name
        return obj
    except ReferenceError:
        return None


def find_camera(session):
    """The session's camera object (marked with its program key), or None."""
    st = _state.get(session)
    obj = _alive(st.obj) if st is not None else None
    if obj is not None:
        return obj
    for obj in bpy.data.objects:
        if obj.get(PROP_CAMERA) and obj.get(PROP_PROGRAM) == session.key \
                and obj.type == "CAMERA":
            return obj
    return None


def _new_camera(session, scene):
    data = bpy.data.cameras.new(CAMERA_NAME)
    obj = bpy.data.objects.new(CAMERA_NAME, data)
    obj[PROP_PROGRAM] = session.key
    obj[PROP_CAMERA] = 1
    r = scene.render
    obj[PROP_PREVIOUS] = {
        "camera": scene.camera.name if scene.camera is not None else "",
        "resolution": [r.resolution_x, r.resolution_y],
        "pixel_aspect": [r.pixel_aspect_x, r.pixel_aspect_y],
    }
    coll = session.mirror.collection if session.mirror is not None \
        else scene.collection
    coll.objects.link(obj)
    return obj


def apply_params(obj, scene, params):
    """Write ``blender_camera_params`` numbers to a camera object and the render."""
    obj.rotation_mode = "QUATERNION"
    obj.matrix_world = Matrix(params["matrix_world"])
    cam = obj.data
    cam.type = params["type"]
    cam.sensor_fit = params["sensor_fit"]
    cam.sensor_width = params["sensor_width"]
    cam.angle = params["angle"]
    cam.shift_x, cam.shift_y = params["shift_x"], params["shift_y"]
    cam.clip_start, cam.clip_end = params["clip_start"], params["clip_end"]
    r = scene.render
    if (r.resolution_x, r.resolution_y) != (params["resolution_x"],
                                            params["resolution_y"]):
        r.resolution_x, r.resolution_y = params["resolution_x"], params["resolution_y"]
    aspect = (params["pixel_aspect_x"], params["pixel_aspect_y"])
    if abs(r.pixel_aspect_x - aspect[0]) > 1e-6 or abs(r.pixel_aspect_y - aspect[1]) > 1e-6:
        r.pixel_aspect_x, r.pixel_aspect_y = aspect


def _sync(session):
    rt, scene = session.rt, session.scene
    if rt is None or scene is None:
        return None
    st = _state.get(session)
    if st is None:
        st = _state[session] = _State()
    obj = _alive(st.obj)
    view = rt.view
    if view is None:
        if st.sig is None:
            return None          # no view yet in this run: leave the scene alone
        view = Viewing()         # seeking back before the first viewing call
    sig = signature(view)
    if sig == st.sig:
        return obj               # unchanged (None if the user deleted the camera)
    if obj is None:              # reuse the camera of an earlier run, or make one
        obj = find_camera(session) or _new_camera(session, scene)
    st.obj = obj
    apply_params(obj, scene, view.blender_camera_params(render_size(scene.render)))
    if scene.camera != obj:
        scene.camera = obj
    st.sig = sig
    return obj


def sync_camera(session):
    """Make the session's camera show its program's view (see the module
    docstring). Returns the camera object or None. Never raises."""
    try:
        return _sync(session)
    except Exception as exc:  # noqa: BLE001 - never raise into Blender
        if session not in _reported:
            _reported.add(session)
            print(f"Script: cannot update the Script camera: "
                  f"{type(exc).__name__}: {exc}")
        return None


def release_camera(session):
    """Remove the session's camera and give the scene back what it had."""
    _state.pop(session, None)
    try:
        obj = find_camera(session)
        if obj is None:
            return
        prev = obj.get(PROP_PREVIOUS)
        prev = prev.to_dict() if hasattr(prev, "to_dict") else {}   # before removal
        data = obj.data
        scene = session.scene
        ours = scene is not None and scene.camera == obj
        bpy.data.objects.remove(obj)
        if data is not None and data.users == 0:
            bpy.data.cameras.remove(data)
        if ours:
            old = bpy.data.objects.get(prev.get("camera", ""))
            if old is not None and old.name in scene.objects:
                scene.camera = old
            res = list(prev.get("resolution", ()))
            if len(res) == 2:
                scene.render.resolution_x, scene.render.resolution_y = res
            asp = list(prev.get("pixel_aspect", ()))
            if len(asp) == 2:
                scene.render.pixel_aspect_x, scene.render.pixel_aspect_y = asp
    except ReferenceError:
        return
    except Exception as exc:  # noqa: BLE001 - never raise into Blender
        print(f"Script: cannot remove the Script camera: {type(exc).__name__}: {exc}")
