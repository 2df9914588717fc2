"""What a farm worker runs: one chunk rendered headless, one movie encoded.

:func:`render_chunk` unpacks the program and its data files (a
:mod:`.payload`) into a scratch folder and calls the existing headless
renderer (:func:`..bridge.headless.render_main`, the ``--render`` mode) for
frames A..B in this process's bpy module, then hands back the frames' bytes
and the chunk's ``motion.json``: the worker's disk is scratch only. A worker
is one process with one thread (bpy holds one scene per process).

Results (plain data, so any Dask transport carries them):

- ``{"status": "ok", "frames": {name: bytes}, "motion": {...}, "log": str}``;
- ``{"status": "script-error", "message": str, "frame": int | None}``: a
  Script error is deterministic, so it is returned, not raised (not retried);
- ``{"status": "usage", "message": str}``: a bad option, likewise.

Anything else (a failed render, a full disk, ...) raises :class:`ChunkFailed`
and the scheduler runs the chunk again; a worker that dies mid-chunk is
replaced and its chunk rescheduled by the scheduler itself.
"""

from __future__ import annotations

import io
import json
import os
import shutil
import tempfile
from pathlib import Path

from ..errors import UsageError
from . import payload as _payload


class ChunkFailed(RuntimeError):
    """A chunk that did not render for a reason other than the program."""


def _client_paths(text, rename):
    """Worker paths in ``text`` written as the client's (errors name files)."""
    for worker, client in sorted(rename.items(), key=lambda kv: -len(kv[0])):
        text = text.replace(worker + os.sep, client.rstrip(os.sep) + os.sep)
    return text


def render_chunk(payload, a, b, span_end):
    """Render frames ``a..b`` of ``payload``'s program (see the module
    docstring); ``span_end`` is the whole farm range's last frame."""
    from ..bridge.headless import render_main   # bpy: the worker's only
    scratch = tempfile.mkdtemp(prefix="script-farm-")
    saved_path = os.environ.get("SCRIPT_PATH")
    os.environ["SCRIPT_PATH"] = ""          # the client's folders came along
    try:
        program, roots, builtins, rename = _payload.unpack(payload, scratch)
        out_dir = Path(scratch) / "out"
        args = _payload.chunk_args(payload, program, roots, builtins, out_dir, a, b)
        args.span_end = span_end
        out, err, report = io.StringIO(), io.StringIO(), {}
        try:
            status = render_main(args, out, err, report=report)
        except UsageError as e:
            return {"status": "usage", "message": str(e)}
        if status == 0:
            frames = {p.name: p.read_bytes() for p in sorted(out_dir.glob("frame_*.png"))}
            with open(out_dir / "motion.json", encoding="utf-8") as f:
                motion = json.load(f)
            return {"status": "ok", "frames": frames, "motion": motion,
                    "log": _client_paths(out.getvalue(), rename)}
        if "error" in report:
            return {"status": "script-error", "frame": report["frame"],
                    "message": _client_paths(report["error"], rename)}
        raise ChunkFailed(_client_paths(err.getvalue().strip(), rename)
                          or f"exit status {status}")
    finally:
        if saved_path is None:
            os.environ.pop("SCRIPT_PATH", None)
        else:
            os.environ["SCRIPT_PATH"] = saved_path
        shutil.rmtree(scratch, ignore_errors=True)


def encode_movie(frames, fps):
    """The MP4 (bytes) of ``frames`` (``{name: PNG bytes}``, in name order),
    encoded by this worker's Blender FFmpeg."""
    from ..bridge.movie import encode_movie_bytes
    return encode_movie_bytes(frames, fps)
