"""What the scripts did, frame by frame, as arrays: the bake's recording.

A :class:`Recorder` reads the pure World once per evaluated frame. While the
world's structure stays the same (``World.structure`` counts structure
events and restores), the nodes are walked once, and each frame gathers, per
attribute (location, rotation, scale, colour, visibility), every node's
value into the current *segment* (a run of frames with one structure). The
frames are taken in blocks of :data:`BLOCK`: an attribute most nodes changed
between a block's first two frames is converted to doubles as each frame
comes (the values are still in the cache then); the others are kept as
references to the nodes' tuples, and at the end of the block an attribute
that held is one broadcast, and only what changed is converted (see
:func:`_attribute`). "Held" is bit for bit, so the arrays are exactly what
the world held at every frame. A segment's arrays are allocated once for
the frames left in the range. :meth:`Recorder.samples` turns the segments
into one :class:`Sample` per Script name, and :class:`Series` spreads a
sample over every frame of the range.

Effective visibility (a node is visible when it and every joint above it
are) is computed from the flags afterwards, per segment, level by level.

Owns the recording and its arrays; it imports no ``bpy`` and writes nothing.
"""

from __future__ import annotations

import struct
from itertools import chain, repeat
from operator import is_

import numpy as np

_ATTRS = ("loc", "rot", "scale", "color")   # 3 floats each, in this order
_WIDTH = 12                        # loc, rot, scale, colour: 3 floats each
BLOCK = 256                        # frames gathered as tuples before they become arrays
_SPARE = 64 << 20                  # bytes a segment may leave allocated and unused
_flat = chain.from_iterable
_PACK = {}                         # value count -> struct.Struct of that many doubles


def _floats(column, m):
    """``column`` (a tuple of m floats) as a float64 array."""
    packer = _PACK.get(m)
    if packer is None:
        packer = _PACK[m] = struct.Struct(f"{m}d")
    return np.frombuffer(packer.pack(*column), dtype=np.float64)


def _held(column, m):
    """Whether the m 3-tuples of ``column`` are one value, bit for bit: all
    equal (``==``), and the same object when the value has a zero component
    (``0.0 == -0.0``; a NaN is equal only to itself)."""
    first = column[0]
    if column[-1] != first or column.count(first) != m:
        return False
    return 0.0 not in first or all(map(is_, column, repeat(first, m)))


def _component(floats, m):
    """One component (a tuple of m floats) as what to write into its
    column: one float when all are one non-zero value (equal non-zero floats
    are the same bits; a NaN is not equal to itself), else the array."""
    first = floats[0]
    if first != 0.0 and floats[-1] == first and floats.count(first) == m:
        return first
    return _floats(floats, m)


def _column(out, column, m):
    """Write node values ``column`` (m 3-tuples) into ``out`` (m x 3)."""
    if _held(column, m):
        out[:] = column[0]
        return
    for c, floats in enumerate(zip(*column)):   # each component in turn
        out[:, c] = _component(floats, m)


def _attribute(out, rows, m, k):
    """Write one attribute of the block, ``rows`` (per frame the 3-tuples of
    the k nodes), into ``out`` (nodes x frames x 3), the cheapest way that
    is exact: when every row equals the first, that row broadcast (a node
    whose value has a zero component must hold the same object, see
    :func:`_held`); when most nodes moved between the first and the last
    frame, everything converted frame by frame; else node by node."""
    first = rows[0]
    if rows.count(first) == m:                  # every node held its value (==)
        out[:] = np.array(first, dtype=np.float64)[:, None, :]
        for j, value in enumerate(first):
            if 0.0 in value and not all([row[j] is value for row in rows]):
                _column(out[j], [row[j] for row in rows], m)
        return
    if 4 * (k - sum(map(is_, first, rows[-1]))) >= k:
        pack = struct.Struct(f"{3 * k}d").pack
        flat = b"".join([pack(*_flat(row)) for row in rows])
        out[:] = np.frombuffer(flat, dtype=np.float64).reshape(m, k, 3).transpose(1, 0, 2)
        return
    for j, column in enumerate(zip(*rows)):     # node j's value per frame
        _column(out[j], column, m)


class _Segment:
    """Frames recorded with one structure of the world, at most ``capacity``
    of them: the arrays are allocated for that many at the first block
    (``np.empty`` touches no memory; the frames a segment did not use cost
    none, and a large unused rest is given back when the segment ends)."""

    __slots__ = ("nodes", "names", "parent_names", "parent", "idx", "frames",
                 "packed", "pack", "capacity", "values", "vis", "changes")

    def __init__(self, nodes, capacity):
        self.nodes = nodes         # the walk: parents before children
        # the structure as it is now (the nodes change parents later)
        self.names = [n.name for n in nodes]
        self.parent_names = [n.parent.name if n.parent is not None else None
                             for n in nodes]
        where = {id(node): j for j, node in enumerate(nodes)}
        self.parent = [where.get(id(n.parent), -1) for n in nodes]
        self.idx = []              # frame indices
        # per attribute (_ATTRS, then visible), per frame not yet in a block:
        # every node's value
        self.frames = [[] for _ in range(len(_ATTRS) + 1)]
        # per attribute: None (kept as references), or the block's frames
        # converted as they came (bytes of 3 doubles per node)
        self.packed = [None] * len(_ATTRS)
        self.pack = struct.Struct(f"{3 * len(nodes)}d").pack
        self.capacity = capacity
        self.values = None         # [nodes, capacity, 12], filled block by block
        self.vis = None            # [capacity, nodes]: the nodes' own flags
        self.changes = None        # [nodes, 12]: differs from the segment's first frame

    def add(self):
        """Gather every node's values now. An attribute most nodes changed
        between the block's first two frames is converted right away, while
        the values are fresh in the cache; the others are kept as references."""
        nodes = self.nodes
        frames, packed = self.frames, self.packed
        rows = ([n.loc for n in nodes], [n.rot for n in nodes],    # (comprehensions
                [n.scale for n in nodes], [n.color for n in nodes])  # read slots fast)
        frames[-1].append([n.visible for n in nodes])
        for a, row in enumerate(rows):
            if packed[a] is None:
                frames[a].append(row)
            else:
                packed[a].append(self.pack(*_flat(row)))
        m = len(frames[-1])
        if m == 2:
            k = len(nodes)
            for a in range(len(_ATTRS)):
                first, second = frames[a]
                if 4 * (k - sum(map(is_, first, second))) >= k:
                    packed[a] = [self.pack(*_flat(first)), self.pack(*_flat(second))]
                    frames[a] = None
        elif m >= BLOCK:
            self.flush()

    def flush(self):
        """Turn the frames gathered since the last block into arrays."""
        m = len(self.frames[-1])
        if not m:
            return
        k = len(self.nodes)
        if self.values is None:
            self.values = np.empty((k, self.capacity, _WIDTH), dtype=np.float64)
            self.vis = np.empty((self.capacity, k), dtype=bool)
        f0 = len(self.idx) - m
        block = self.values[:, f0:f0 + m]
        for a in range(len(_ATTRS)):
            out = block[:, :, 3 * a:3 * a + 3]
            if self.packed[a] is not None:
                flat = np.frombuffer(b"".join(self.packed[a]), dtype=np.float64)
                out[:] = flat.reshape(m, k, 3).transpose(1, 0, 2)
            else:
                _attribute(out, self.frames[a], m, k)
        rows = self.frames[-1]
        self.vis[f0:f0 + m] = rows[0] if rows.count(rows[0]) == m else rows
        self.frames = [[] for _ in range(len(_ATTRS) + 1)]
        self.packed = [None] * len(_ATTRS)
        changes = (block != self.values[:, 0:1]).any(axis=1)   # while the block is hot
        self.changes = changes if self.changes is None else self.changes | changes

    def arrays(self):
        """(values[nodes, frames, 12], effective visibility[frames, nodes],
        changes[nodes, 12]: which components differ from the first frame)."""
        self.flush()
        m = len(self.idx)
        values, vis = self.values[:, :m], self.vis[:m]
        if (self.capacity - m) * len(self.nodes) * _WIDTH * 8 > _SPARE:
            values, vis = values.copy(), vis.copy()
        changes = self.changes
        self.values = self.vis = self.changes = None
        k = len(self.nodes)
        parent = np.array(self.parent, dtype=np.intp)
        depth = np.zeros(k, dtype=np.intp)
        for j in range(k):          # parents come first in the walk
            if parent[j] >= 0:
                depth[j] = depth[parent[j]] + 1
        for d in range(1, int(depth.max(initial=0)) + 1):
            cols = np.flatnonzero(depth == d)
            vis[:, cols] &= vis[:, parent[cols]]
        return values, vis, changes


def _walk(world):
    """Every node of ``world``, each root's tree in turn, parents first."""
    return [n for root in world.roots() for n in root.walk()]


class Recorder:
    """Records ``world`` at frame indices ``0 .. frames - 1``, given in
    increasing order."""

    def __init__(self, world, frames):
        self.world = world
        self.n = frames
        self.segments = []
        self._seg = None
        self._structure = None

    def frame(self, i):
        """Record every node of the world at frame index ``i``."""
        world = self.world
        seg = self._seg
        if seg is None or world.structure != self._structure:
            if seg is not None:
                seg.flush()
            seg = self._seg = _Segment(_walk(world), self.n - i)
            self.segments.append(seg)
            self._structure = world.structure
        seg.idx.append(i)
        seg.add()

    def samples(self):
        """Script name -> :class:`Sample`, in the order first seen."""
        out = {}
        for seg in self.segments:
            if not seg.idx:
                continue
            values, vis, changes = seg.arrays()
            idx = np.asarray(seg.idx, dtype=np.intp)
            for j, (node, name) in enumerate(zip(seg.nodes, seg.names)):
                s = out.get(name)
                if s is None:
                    s = out[name] = Sample(node)
                s.chunks.append((idx, values[j], vis[:, j], seg.parent_names[j], changes[j]))
        return out


class Sample:
    """What one Script object did over the frames where it existed: chunks
    of (frame indices, values[frames, 12], effective visibility, parent's
    Script name or None, which of the 12 components change in the chunk),
    in frame order."""

    __slots__ = ("node", "chunks")

    def __init__(self, node):
        self.node = node           # the first Node seen with this name
        self.chunks = []


class Series:
    """A :class:`Sample` as arrays over every frame of the range: absent
    frames hold the nearest present value; ``present`` says which exist."""

    def __init__(self, s, n):
        chunks = s.chunks
        if len(chunks) == 1 and len(chunks[0][0]) == n:    # there at every frame
            _idx, values, vis, pname, self.changes = chunks[0]
            self.present = np.ones(n, dtype=bool)
            self.hidden = ~vis
            self.parents = {pname}
            self.parent = [pname] * n
        else:
            values = self._spread(chunks, n)
            # which of the 12 components change over the range, in one pass
            self.changes = (values != values[0]).any(axis=0) if n else np.zeros(12, dtype=bool)
        self.loc, self.rot = values[:, 0:3], values[:, 3:6]
        self.scale, self.color = values[:, 6:9], values[:, 9:12]

    def _spread(self, chunks, n):
        """Set present, hidden and the parents from chunks that miss frames
        (or are several); returns the values over every frame."""
        if len(chunks) == 1:
            idx, values, vis_p, pname, _changes = chunks[0]
            parent = [pname] * len(idx)
        else:
            idx = np.concatenate([c[0] for c in chunks])
            values = np.concatenate([c[1] for c in chunks])
            vis_p = np.concatenate([c[2] for c in chunks])
            parent = [c[3] for c in chunks for _ in range(len(c[0]))]
        sel = np.searchsorted(idx, np.arange(n), side="right") - 1
        sel[sel < 0] = 0
        self.present = np.zeros(n, dtype=bool)
        self.present[idx] = True
        vis = np.zeros(n, dtype=bool)
        vis[idx] = vis_p
        self.hidden = ~(vis & self.present)
        self.parents = set(c[3] for c in chunks)
        self.parent = [parent[j] for j in sel]
        return values[sel]
