"""What the scripts did, frame by frame, as arrays: the bake's recording.

A :class:`Recorder` reads the pure World once per evaluated frame. While the
world's structure stays the same (``World.structure`` counts structure
events and restores), the nodes are walked once, and each frame costs one
C-level gather of every node's location, rotation, scale and colour and one
of its visibility flag, appended to the flat buffers of the current
*segment* (a run of frames with one structure). :meth:`Recorder.samples`
turns the segments into one :class:`Sample` per Script name, and
:class:`Series` spreads a sample over every frame of the range.

Effective visibility (a node is visible when it and every joint above it
are) is computed from the flags afterwards, per segment, level by level.

Owns the recording and its arrays; it imports no ``bpy`` and writes nothing.
"""

from __future__ import annotations

from itertools import chain
from operator import attrgetter

import numpy as np

_FIELDS = attrgetter("loc", "rot", "scale", "color")
_VISIBLE = attrgetter("visible")
_WIDTH = 12                        # loc, rot, scale, colour: 3 floats each
_flat = chain.from_iterable


class _Segment:
    """Frames recorded with one structure of the world."""

    __slots__ = ("nodes", "names", "parent_names", "parent", "idx", "values", "vis")

    def __init__(self, nodes):
        self.nodes = nodes         # the walk: parents before children
        # the structure as it is now (the nodes change parents later)
        self.names = [n.name for n in nodes]
        self.parent_names = [n.parent.name if n.parent is not None else None
                             for n in nodes]
        where = {id(node): j for j, node in enumerate(nodes)}
        self.parent = [where.get(id(n.parent), -1) for n in nodes]
        self.idx = []              # frame indices
        self.values = []           # _WIDTH floats per node per frame
        self.vis = []              # node.visible per node per frame

    def arrays(self):
        """(values[frames, nodes, 12], effective visibility[frames, nodes])."""
        m, k = len(self.idx), len(self.nodes)
        values = np.fromiter(self.values, dtype=np.float64,
                             count=len(self.values)).reshape(m, k, _WIDTH)
        vis = np.array(self.vis, dtype=bool).reshape(m, k)
        parent = np.array(self.parent, dtype=np.intp)
        depth = np.zeros(k, dtype=np.intp)
        for j in range(k):          # parents come first in the walk
            if parent[j] >= 0:
                depth[j] = depth[parent[j]] + 1
        for d in range(1, int(depth.max(initial=0)) + 1):
            cols = np.flatnonzero(depth == d)
            vis[:, cols] &= vis[:, parent[cols]]
        return values, vis


def _walk(world):
    """Every node of ``world``, each root's tree in turn, parents first."""
    return [n for root in world.roots() for n in root.walk()]


class Recorder:
    """Records ``world`` at frame indices given in increasing order."""

    def __init__(self, world):
        self.world = world
        self.segments = []
        self._seg = None
        self._structure = None

    def frame(self, i):
        """Record every node of the world at frame index ``i``."""
        world = self.world
        seg = self._seg
        if seg is None or world.structure != self._structure:
            seg = self._seg = _Segment(_walk(world))
            self.segments.append(seg)
            self._structure = world.structure
        nodes = seg.nodes
        seg.idx.append(i)
        seg.values += _flat(_flat(map(_FIELDS, nodes)))
        seg.vis += map(_VISIBLE, nodes)

    def samples(self):
        """Script name -> :class:`Sample`, in the order first seen."""
        out = {}
        for seg in self.segments:
            if not seg.idx:
                continue
            values, vis = seg.arrays()
            idx = np.asarray(seg.idx, dtype=np.intp)
            for j, (node, name) in enumerate(zip(seg.nodes, seg.names)):
                s = out.get(name)
                if s is None:
                    s = out[name] = Sample(node)
                s.chunks.append((idx, values[:, j], vis[:, j], seg.parent_names[j]))
        return out


class Sample:
    """What one Script object did over the frames where it existed: chunks
    of (frame indices, values[frames, 12], effective visibility, parent's
    Script name or None), in frame order."""

    __slots__ = ("node", "chunks")

    def __init__(self, node):
        self.node = node           # the first Node seen with this name
        self.chunks = []


class Series:
    """A :class:`Sample` as arrays over every frame of the range: absent
    frames hold the nearest present value; ``present`` says which exist."""

    def __init__(self, s, n):
        chunks = s.chunks
        if len(chunks) == 1:
            idx, values, vis_p, pname = chunks[0]
            parent = [pname] * len(idx)
        else:
            idx = np.concatenate([c[0] for c in chunks])
            values = np.concatenate([c[1] for c in chunks])
            vis_p = np.concatenate([c[2] for c in chunks])
            parent = [c[3] for c in chunks for _ in range(len(c[0]))]
        m = len(idx)
        if m == n:
            sel = None
        else:
            sel = np.searchsorted(idx, np.arange(n), side="right") - 1
            sel[sel < 0] = 0
            values = values[sel]
        self.present = np.zeros(n, dtype=bool)
        self.present[idx] = True
        # which of the 12 components change over the range, in one pass
        self.changes = (values != values[0]).any(axis=0) if n else np.zeros(12, dtype=bool)
        self.loc, self.rot = values[:, 0:3], values[:, 3:6]
        self.scale, self.color = values[:, 6:9], values[:, 9:12]
        vis = np.zeros(n, dtype=bool)
        vis[idx] = vis_p
        self.hidden = ~(vis & self.present)
        self.parents = set(c[3] for c in chunks)
        self.parent = parent if sel is None else [parent[j] for j in sel]
