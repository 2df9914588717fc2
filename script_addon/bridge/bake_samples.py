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
the world held at every frame. A segment keeps one frame-major array per
attribute, allocated once for the frames left in the range (what it did not
use is given back when it ends). :meth:`Recorder.samples` turns the segments
into one :class:`Sample` per Script name (one segment over the whole range:
its columns as they are), and :class:`Series` spreads a sample over every
frame of the range.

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
BLOCK = 256                        # frames of a block (see the module docstring)
_SPARE = 1 << 20                   # bytes an ended segment may keep allocated and unused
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


def _attribute(out, rows, pack_into):
    """Write one attribute of a block, ``rows`` (per frame the 3-tuples of
    the k nodes), into ``out`` (frames x nodes x 3, contiguous), the
    cheapest way that is exact: when every row equals the first, that row
    broadcast (a node whose value has a zero component must hold the same
    object, see :func:`_held`); when most nodes moved between the first and
    the last frame, every row converted (``pack_into``: one row's doubles);
    else node by node."""
    m, k = out.shape[0], out.shape[1]
    first = rows[0]
    if rows.count(first) == m:                  # every node held its value (==)
        out[:] = np.array(first, dtype=np.float64).reshape(k, 3)   # (k may be 0)
        for j, value in enumerate(first):
            if 0.0 in value and not all([row[j] is value for row in rows]):
                _column(out[:, j], [row[j] for row in rows], m)
        return
    if 4 * (k - sum(map(is_, first, rows[-1]))) >= k:
        step = 3 * k * 8
        for f, row in enumerate(rows):
            pack_into(out, f * step, *_flat(row))
        return
    for j, column in enumerate(zip(*rows)):     # node j's value per frame
        _column(out[:, j], column, m)


class _Segment:
    """Frames recorded with one structure of the world, at most ``capacity``
    of them. Each attribute is one array [capacity, nodes, 3], allocated at
    the start (``np.empty`` touches no memory: the frames a segment does not
    use cost none, and a large unused rest is given back as soon as the
    segment ends, :meth:`finish`); a frame's values of all nodes are one
    contiguous row."""

    __slots__ = ("nodes", "names", "parent_names", "parent", "idx", "frames",
                 "dense", "pack_into", "capacity", "values", "vis", "changes")

    def __init__(self, nodes, capacity):
        self.nodes = nodes         # the walk: parents before children
        # the structure as it is now (the nodes change parents later)
        self.names = [n.name for n in nodes]
        self.parent_names = [n.parent.name if n.parent is not None else None
                             for n in nodes]
        where = {id(node): j for j, node in enumerate(nodes)}
        self.parent = [where.get(id(n.parent), -1) for n in nodes]
        self.idx = []              # frame indices
        # per attribute (_ATTRS, then visible), per frame of the block so far:
        # every node's value (None for an attribute converted as it comes)
        self.frames = [[] for _ in range(len(_ATTRS) + 1)]
        self.dense = [False] * len(_ATTRS)   # converted as it comes, this block
        self.pack_into = struct.Struct(f"{3 * len(nodes)}d").pack_into
        self.capacity = capacity
        k = len(nodes)
        self.values = [np.empty((capacity, k, 3), dtype=np.float64) for _ in _ATTRS]
        self.vis = np.empty((capacity, k), dtype=bool)   # the nodes' own flags
        self.changes = np.zeros((k, _WIDTH), dtype=bool)  # differs from the first frame

    def add(self):
        """Gather every node's values at the frame just appended to ``idx``.
        An attribute most nodes changed between the block's first two frames
        is converted right away, while the values are fresh in the cache;
        the others are kept as references until the block ends."""
        nodes = self.nodes
        frames, dense, values = self.frames, self.dense, self.values
        rows = ([n.loc for n in nodes], [n.rot for n in nodes],    # (comprehensions
                [n.scale for n in nodes], [n.color for n in nodes])  # read slots fast)
        frames[-1].append([n.visible for n in nodes])
        f = len(self.idx) - 1
        step = 3 * len(nodes) * 8
        for a, row in enumerate(rows):
            if dense[a]:
                self.pack_into(values[a], f * step, *_flat(row))
            else:
                frames[a].append(row)
        m = len(frames[-1])
        if m == 2:
            k = len(nodes)
            for a in range(len(_ATTRS)):
                first, second = frames[a]
                if 4 * (k - sum(map(is_, first, second))) >= k:
                    dense[a] = True
                    self.pack_into(values[a], (f - 1) * step, *_flat(first))
                    self.pack_into(values[a], f * step, *_flat(second))
                    frames[a] = None
        elif m >= BLOCK:
            self.flush()

    def flush(self):
        """Turn the frames gathered since the last block into arrays."""
        m = len(self.frames[-1])
        if not m:
            return
        f0 = len(self.idx) - m
        for a, values in enumerate(self.values):
            out = values[f0:f0 + m]
            if not self.dense[a]:
                _attribute(out, self.frames[a], self.pack_into)
            # which components differ from the first frame, while the block is hot
            self.changes[:, 3 * a:3 * a + 3] |= (out != values[0]).any(axis=0)
        rows = self.frames[-1]
        self.vis[f0:f0 + m] = rows[0] if rows.count(rows[0]) == m else rows
        self.frames = [[] for _ in range(len(_ATTRS) + 1)]
        self.dense = [False] * len(_ATTRS)

    def finish(self):
        """End the segment: the last block becomes arrays, and a large unused
        rest of them is given back (a copy of what was used)."""
        self.flush()
        m = len(self.idx)
        if (self.capacity - m) * len(self.nodes) * _WIDTH * 8 > _SPARE:
            self.values = [v[:m].copy() for v in self.values]
            self.vis = self.vis[:m].copy()
            self.capacity = m

    def arrays(self):
        """([loc, rot, scale, colour: each [frames, nodes, 3]], effective
        visibility[frames, nodes], changes[nodes, 12]: which components
        differ from the first frame)."""
        self.finish()
        m = len(self.idx)
        values, vis = [v[:m] for v in self.values], self.vis[:m]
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
                seg.finish()
            seg = self._seg = _Segment(_walk(world), self.n - i)
            self.segments.append(seg)
            self._structure = world.structure
        seg.idx.append(i)
        seg.add()

    def samples(self):
        """Script name -> :class:`Sample`, in the order first seen."""
        out = {}
        segments = [seg for seg in self.segments if seg.idx]
        whole = len(segments) == 1 and len(segments[0].idx) == self.n
        for seg in segments:
            attrs, vis, changes = seg.arrays()
            idx = np.asarray(seg.idx, dtype=np.intp)
            if whole:              # the objects' columns, as they are
                per_node = list(zip(*(a.transpose(1, 0, 2) for a in attrs)))
            else:                  # pieces of a range: one array per object
                per_node = np.empty((len(seg.nodes), len(idx), _WIDTH), dtype=np.float64)
                for a, values in enumerate(attrs):
                    per_node[:, :, 3 * a:3 * a + 3] = values.transpose(1, 0, 2)
            for j, (node, name) in enumerate(zip(seg.nodes, seg.names)):
                s = out.get(name)
                if s is None:
                    s = out[name] = Sample(node)
                s.chunks.append((idx, per_node[j], vis[:, j], seg.parent_names[j], changes[j]))
        return out


class Sample:
    """What one Script object did over the frames where it existed: chunks
    of (frame indices, values, effective visibility, parent's Script name or
    None, which of the 12 components change in the chunk), in frame order.
    The values are a [frames, 12] array (location, rotation, scale, colour),
    or, when one segment covers the whole range, the four [frames, 3]
    columns of the segment's arrays (no copy)."""

    __slots__ = ("node", "chunks")

    def __init__(self, node):
        self.node = node           # the first Node seen with this name
        self.chunks = []


def _split(values):
    """A chunk's values as (location, rotation, scale, colour)."""
    if isinstance(values, tuple):
        return values
    return values[:, 0:3], values[:, 3:6], values[:, 6:9], values[:, 9:12]


def _joined(values):
    """A chunk's values as one [frames, 12] array."""
    return np.concatenate(values, axis=1) if isinstance(values, tuple) else values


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
        self.loc, self.rot, self.scale, self.color = _split(values)

    def _spread(self, chunks, n):
        """Set present, hidden and the parents from chunks that miss frames
        (or are several); returns the values [n, 12] over every frame."""
        if len(chunks) == 1:
            idx, values, vis_p, pname, _changes = chunks[0]
            values = _joined(values)
            parent = [pname] * len(idx)
        else:
            idx = np.concatenate([c[0] for c in chunks])
            values = np.concatenate([_joined(c[1]) for c in chunks])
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
