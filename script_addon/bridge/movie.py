"""Rendered frames to an MP4 (Blender's FFmpeg) and to a contact sheet PNG.

Both read the PNG frames a render wrote: the MP4 goes through a scratch scene's
sequencer (no 3D work, only encoding), the contact sheet lays a sample of the
frames out in a grid, like the sequence of the thesis's Figure 3-1.
"""

from __future__ import annotations

import os

import bpy
import numpy as np

SCRATCH = "Script Movie"


def _frames(folder):
    return sorted(f for f in os.listdir(folder) if f.lower().endswith(".png"))


def encode_mp4(folder, out_path, fps=24):
    """Encode the PNG frames of ``folder`` (in name order) to ``out_path``."""
    files = _frames(folder)
    if not files:
        raise ValueError(f"no PNG frames in {folder}")
    first = bpy.data.images.load(os.path.join(folder, files[0]), check_existing=False)
    width, height = first.size
    bpy.data.images.remove(first)
    scene = bpy.data.scenes.new(SCRATCH)
    try:
        se = scene.sequence_editor_create()
        strips = se.strips if hasattr(se, "strips") else se.sequences
        strip = strips.new_image("frames", os.path.join(folder, files[0]), 1, 1)
        for f in files[1:]:
            strip.elements.append(f)
        scene.frame_start, scene.frame_end = 1, len(files)
        r = scene.render
        r.resolution_x, r.resolution_y, r.resolution_percentage = width, height, 100
        r.fps = int(fps)
        imf = r.image_settings
        if hasattr(imf, "media_type"):      # Blender 5.0 splits images and video
            imf.media_type = "VIDEO"
        imf.file_format = "FFMPEG"
        r.ffmpeg.format = "MPEG4"
        r.ffmpeg.codec = "H264"
        r.ffmpeg.constant_rate_factor = "HIGH"
        r.use_sequencer = True
        r.use_file_extension = False
        r.filepath = os.path.abspath(out_path)
        with bpy.context.temp_override(scene=scene):
            bpy.ops.render.render(animation=True, scene=scene.name)
    finally:
        bpy.data.scenes.remove(scene)
    return out_path


def pick_frames(files, count, include=()):
    """``count`` names of ``files`` (in order) sampled evenly, first and last
    included; each name of ``include`` that is in ``files`` replaces the
    nearest sampled one that is not itself included (so a sheet can show a
    given moment, e.g. the first wall contact of the demo)."""
    count = min(count, len(files))
    idx = [round(i * (len(files) - 1) / max(count - 1, 1)) for i in range(count)]
    fixed = set()
    for name in include:
        if name not in files:
            continue
        want = files.index(name)
        if want in idx:
            fixed.add(want)
            continue
        free = [k for k in range(len(idx)) if idx[k] not in fixed]
        if not free:
            break
        k = min(free, key=lambda k: (abs(idx[k] - want), k))
        idx[k] = want
        fixed.add(want)
    return [files[i] for i in sorted(set(idx))]


def contact_sheet(folder, out_path, columns=4, count=12, thumb_width=320, border=4,
                  include=()):
    """A grid of ``count`` frames sampled evenly from ``folder`` (with the
    frame files named in ``include``, see :func:`pick_frames`); returns the
    path."""
    files = _frames(folder)
    if not files:
        raise ValueError(f"no PNG frames in {folder}")
    picks = pick_frames(files, count, include)
    count = len(picks)
    thumbs = []
    for name in picks:
        img = bpy.data.images.load(os.path.join(folder, name), check_existing=False)
        w, h = img.size
        px = np.empty(w * h * 4, np.float32)
        img.pixels.foreach_get(px)
        bpy.data.images.remove(img)
        px = px.reshape(h, w, 4)
        step = max(1, w // thumb_width)
        thumbs.append(px[::step, ::step])
    th, tw = thumbs[0].shape[:2]
    rows = (count + columns - 1) // columns
    H = rows * th + (rows + 1) * border
    W = columns * tw + (columns + 1) * border
    sheet = np.ones((H, W, 4), np.float32)
    sheet[..., :3] = 0.1
    for i, t in enumerate(thumbs):
        r, c = divmod(i, columns)
        # Blender images are stored bottom row first: the first frame goes top left
        y0 = H - border - (r + 1) * th - r * border
        x0 = border + c * (tw + border)
        sheet[y0:y0 + th, x0:x0 + tw] = t[:th, :tw]
    img = bpy.data.images.new("Script contact sheet", W, H, alpha=False)
    img.pixels.foreach_set(sheet.ravel())
    img.filepath_raw = os.path.abspath(out_path)
    img.file_format = "PNG"
    img.save()
    bpy.data.images.remove(img)
    return out_path


def encode_movie_bytes(frames, fps=24):
    """The MP4 of ``frames`` (``{file name: PNG bytes}``, in name order) as
    bytes: a farm worker encodes what other workers rendered."""
    import tempfile
    with tempfile.TemporaryDirectory(prefix="script-movie-") as folder:
        for name, data in frames.items():
            with open(os.path.join(folder, os.path.basename(name)), "wb") as f:
                f.write(data)
        out = os.path.join(folder, "movie.mp4")
        encode_mp4(folder, out, fps)
        with open(out, "rb") as f:
            return f.read()
