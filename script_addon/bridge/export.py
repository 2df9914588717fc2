"""Gathering a Blender scene for the ReGIS and VS100 exports (SPEC §12).

The drawing itself is pure (:mod:`script_addon.devices.export`); this module
only reads Blender: for each frame of the range it sets the frame (so the
Script sessions bound to the scene seek, and animation, drivers and modifiers
are evaluated), makes a :class:`~script_addon.view.pipeline.Viewing` from the
scene camera (:func:`camera_view`, the inverse of the Script camera's
``blender_camera_params``) and takes the evaluated world-space geometry of
every visible object that has a mesh (:func:`scene_geometry`). Afterwards the
scene is put back on the frame it was on.
"""

from __future__ import annotations

import numpy as np

import bpy

from ..devices.export import export_frames
from ..errors import ScriptRuntimeError
from ..scene.model import Geometry
from ..view.pipeline import Viewing
from .progress import progress as make_progress

#: Object types whose evaluated geometry can be turned into a mesh.
DRAWABLE = frozenset({"MESH", "CURVE", "SURFACE", "META", "FONT"})


def _depsgraph(scene):
    """The evaluated depsgraph of ``scene`` (the context's when it is current)."""
    ctx = bpy.context
    if getattr(ctx, "scene", None) == scene:
        return ctx.evaluated_depsgraph_get()
    return scene.view_layers[0].depsgraph


def camera_params(scene, camera=None, depsgraph=None) -> dict:
    """Plain numbers of the (evaluated) scene camera and the render size, in the
    form ``Viewing.from_camera_params`` takes."""
    obj = camera if camera is not None else scene.camera
    if obj is None:
        raise ScriptRuntimeError(
            "the scene has no camera: add one, or run a Script program that "
            "sets a view")
    if obj.type != "CAMERA":
        raise ScriptRuntimeError(f"the scene camera {obj.name!r} is not a camera")
    if depsgraph is not None:
        obj = obj.evaluated_get(depsgraph)
    cam = obj.data
    r = scene.render
    return {
        "matrix_world": [list(row) for row in obj.matrix_world],
        "type": cam.type,
        "lens": cam.lens,
        "sensor_width": cam.sensor_width,
        "sensor_height": cam.sensor_height,
        "sensor_fit": cam.sensor_fit,
        "shift_x": cam.shift_x,
        "shift_y": cam.shift_y,
        "clip_start": cam.clip_start,
        "clip_end": cam.clip_end,
        "resolution_x": r.resolution_x,
        "resolution_y": r.resolution_y,
        "pixel_aspect_x": r.pixel_aspect_x,
        "pixel_aspect_y": r.pixel_aspect_y,
    }


def camera_view(scene, camera=None, depsgraph=None, backface=False) -> Viewing:
    """The Script view of what the scene camera sees (see
    ``Viewing.from_camera_params``: a 4:3 render fills the display)."""
    if depsgraph is None:
        depsgraph = _depsgraph(scene)
    return Viewing.from_camera_params(camera_params(scene, camera, depsgraph),
                                      backface=backface)


def _visible(obj, view_layer):
    try:
        return obj.visible_get(view_layer=view_layer) and not obj.hide_render
    except RuntimeError:           # not in this view layer
        return False


def mesh_geometry(mesh, matrix, color=(1.0, 1.0, 1.0)) -> Geometry | None:
    """A :class:`Geometry` of a mesh in world space (``matrix``: its object's
    world matrix): the polygons, plus each loose edge as a two-vertex polygon."""
    n = len(mesh.vertices)
    if n == 0:
        return None
    co = np.empty(n * 3, dtype=np.float32)
    mesh.vertices.foreach_get("co", co)
    m = np.array(matrix, dtype=float)
    verts = co.reshape(-1, 3).astype(float) @ m[:3, :3].T + m[:3, 3]
    npoly = len(mesh.polygons)
    polygons = []
    if npoly:
        totals = np.empty(npoly, dtype=np.int32)
        mesh.polygons.foreach_get("loop_total", totals)
        flat = np.empty(int(totals.sum()), dtype=np.int32)
        mesh.polygons.foreach_get("vertices", flat)
        polygons = np.split(flat.astype(np.int64), np.cumsum(totals)[:-1])
    nedge = len(mesh.edges)
    if nedge:
        loose = np.empty(nedge, dtype=bool)
        mesh.edges.foreach_get("is_loose", loose)
        if loose.any():
            ev = np.empty(nedge * 2, dtype=np.int32)
            mesh.edges.foreach_get("vertices", ev)
            polygons = list(polygons) + list(ev.reshape(-1, 2)[loose].astype(np.int64))
    if len(polygons) == 0:
        return None
    return Geometry(verts, list(polygons), color)


def scene_geometry(scene, depsgraph=None) -> list:
    """The world-space geometry of every visible drawable object of ``scene``
    (evaluated: modifiers, shape keys, Script transforms), by object name."""
    if depsgraph is None:
        depsgraph = _depsgraph(scene)
    layer = depsgraph.view_layer
    out = []
    for obj in sorted(scene.objects, key=lambda o: o.name):
        if obj.type not in DRAWABLE or not _visible(obj, layer):
            continue
        ev = obj.evaluated_get(depsgraph)
        try:
            mesh = ev.to_mesh()
        except RuntimeError:
            continue
        try:
            if mesh is None:
                continue
            g = mesh_geometry(mesh, ev.matrix_world, tuple(obj.color[:3]))
        finally:
            ev.to_mesh_clear()
        if g is not None:
            out.append(g)
    return out


def frame_range(scene, frame_start=None, frame_end=None):
    """The frames to export: the scene's range unless given; checked."""
    start = scene.frame_start if frame_start is None else int(frame_start)
    end = scene.frame_end if frame_end is None else int(frame_end)
    if end < start:
        raise ScriptRuntimeError(
            f"the frame range is empty: it ends ({end}) before it starts ({start})")
    return range(start, end + 1)


def export_scene(scene, kind, output, frame_start=None, frame_end=None,
                 backface=False, mono=False, progress=None):
    """Draw frames ``frame_start..frame_end`` (default: the scene's range) of
    ``scene`` from its camera into a ``kind`` device ("regis" or "vs100")
    writing to ``output``; the scene is put back on its frame afterwards.
    ``mono``: regis draws every line white instead of in the nearest VT125
    colour of the object's colour.
    Returns the closed device (``frames``, and ``paths`` for vs100).
    ``progress`` (``step(done)``/``end()``, bridge/progress.py) counts the
    frames written; by default one is made for the range."""
    frames = frame_range(scene, frame_start, frame_end)
    camera_params(scene)                      # no camera: fail before any file
    current, subframe = scene.frame_current, scene.frame_subframe

    def gather():
        for f in frames:
            scene.frame_set(f)
            dg = _depsgraph(scene)
            yield camera_view(scene, None, dg, backface), scene_geometry(scene, dg)

    if progress is None:
        progress = make_progress(f"exporting {kind}", len(frames))
    try:
        return export_frames(kind, output, gather(), progress.step, mono=mono)
    finally:
        progress.end()
        scene.frame_set(current, subframe=subframe)
