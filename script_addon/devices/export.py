"""Drawing a scene into a display device, frame by frame (the export targets).

The Blender side (``script_addon.bridge.export``) gathers, for each frame of
the range, a :class:`~script_addon.view.pipeline.Viewing` made from the scene
camera and the geometry of the scene's visible objects; this module, which
knows nothing of Blender, turns that into frames of a device: each frame is
the screen erased, the wireframes of all the geometry through the view (the
same :func:`~script_addon.view.wireframe.wireframe_colored` that
``displayobj`` uses, so backface culling, clipping and colours are the same),
and one ``flush``. ReGIS export writes one ``.rgs`` stream (the setup, then a
frame per line); VS100 export writes one XBM file per frame, numbered from 1
(see docs/display.md).
"""

from __future__ import annotations

from ..errors import ScriptRuntimeError
from ..view.wireframe import wireframe_colored
from . import open_device

#: Device kinds that can be exported to a file.
EXPORT_KINDS = ("regis", "vs100")


def draw_frame(device, view, geometries):
    """One frame: erase, draw the wireframes of ``geometries`` seen through
    ``view``, flush. The segments are computed before the device is touched,
    so an error leaves no half-drawn frame. Returns the segments (m, 4)."""
    segs, colors = wireframe_colored(view, geometries)
    device.clear()
    device.lines(segs, colors)
    device.flush()
    return segs


def export_frames(kind, output, frames, step=None, mono=False):
    """Write ``frames`` (an iterable of ``(view, geometries)``) to a new device.

    ``kind`` is ``"regis"`` (``output``: the ``.rgs`` file) or ``"vs100"``
    (``output``: a folder or file pattern, see :func:`.vs100.frame_path`);
    ``mono``: regis draws every line white.
    The iterable is consumed lazily, one frame at a time, so a caller may
    change the scene between frames. The device is closed even on an error.
    Returns the closed device (``frames``: how many were written; vs100:
    ``paths``, the files). ``step(n)``, if given, is called after each frame
    with the number written so far (progress).
    """
    if kind not in EXPORT_KINDS:
        raise ScriptRuntimeError(
            f"cannot export to the display {kind!r}; use regis or vs100")
    if not output or output == "-":
        raise ScriptRuntimeError(f"{kind} export needs an output file")
    device = open_device(kind, output, mono=mono)
    try:
        for view, geometries in frames:
            draw_frame(device, view, geometries)
            if step is not None:
                step(device.frames)
    finally:
        device.close()
    return device
