"""The pure scheduling of chunked renders (no bpy, no Dask).

A Script animation is deterministic and every chunk starts its cycles at the
scene's first frame, so frames A..B split into chunks render in any order on
any machine and give what one process gives. This module splits ranges,
merges the chunks' ``motion.json``, reports a Script error once however many
chunks hit it, and writes the command lines of other farms.
"""

from __future__ import annotations

import math
import shlex

#: Chunks per worker when ``--chunk`` is not given (a few each, so a slow
#: chunk does not keep the others waiting at the end).
CHUNKS_PER_WORKER = 4


def split(first, last, size):
    """Frames ``first..last`` as ``[(a, b), ...]`` chunks of ``size`` frames
    (the last one may be shorter)."""
    if size < 1:
        raise ValueError(f"chunk size must be at least 1, not {size}")
    if last < first:
        raise ValueError(f"empty frame range {first}..{last}")
    return [(a, min(a + size - 1, last)) for a in range(first, last + 1, size)]


def default_size(first, last, workers):
    """The chunk size for ``workers`` workers: about CHUNKS_PER_WORKER chunks
    each (at least one frame)."""
    n = last - first + 1
    return max(1, math.ceil(n / (max(1, workers) * CHUNKS_PER_WORKER)))


def merge_motion(parts, program):
    """One ``motion.json`` document from the chunks' ones (any order): the
    frames in order, ``frame_start``/``frame_end`` the whole span, ``program``
    the client's path (a worker's copy lives in a scratch folder)."""
    parts = sorted(parts, key=lambda m: m["frame_start"])
    if not parts:
        raise ValueError("no chunk to merge")
    frames = []
    for m in parts:
        if frames and m["frames"] and m["frames"][0]["frame"] <= frames[-1]["frame"]:
            raise ValueError(f"chunks overlap at frame {m['frames'][0]['frame']}")
        frames.extend(m["frames"])
    out = dict(parts[0])
    out.update(program=program, frame_start=parts[0]["frame_start"],
               frame_end=parts[-1]["frame_end"], frames=frames)
    return out


class Failure:
    """What went wrong in a chunk: a Script error (``message`` is its
    ``FILE:LINE:COL: error:`` text, ``frame`` the frame whose cycle raised it,
    None at the program's top level) or a failed task (``script=False``)."""

    __slots__ = ("chunk", "message", "frame", "script")

    def __init__(self, chunk, message, frame=None, script=True):
        self.chunk = tuple(chunk)
        self.message = message
        self.frame = frame
        self.script = script


def report(failures):
    """The lines to print for ``failures``: each Script error once (the
    chunks that start past it hit it too, on their way to their first frame),
    with its frame and the frames it kept from being rendered; each failed
    task with its frames."""
    lines = []
    seen = {}
    for f in sorted(failures, key=lambda f: f.chunk):
        if not f.script:
            lines.append(f"script: farm: frames {f.chunk[0]}..{f.chunk[1]} failed: "
                         f"{f.message}")
            continue
        key = (f.message, f.frame)
        if key in seen:
            seen[key].append(f.chunk)
            continue
        seen[key] = [f.chunk]
    for (message, frame), chunks in seen.items():
        lines.append(message)
        where = "at the program's top level" if frame is None else f"at frame {frame}"
        frames = ", ".join(f"{a}..{b}" for a, b in chunks)
        lines.append(f"script: farm: the error happened {where}; frames {frames} "
                     f"not rendered")
    return lines


def blender_commands(blend, chunks, output=None, blender="blender"):
    """The command line that renders each chunk of a baked .blend with plain
    Blender (any farm, no add-on): ``blender -b FILE [-o OUT] -s A -e B -a``."""
    out = []
    for a, b in chunks:
        cmd = [blender, "-b", str(blend)]
        if output:
            cmd += ["-o", str(output)]
        cmd += ["-s", str(a), "-e", str(b), "-a"]
        out.append(shlex.join(cmd))
    return out
