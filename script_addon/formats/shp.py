"""Polygonal shape files (``.shp``) and the :class:`ShapeData` they hold.

Format (SPEC section 9)::

    shp                      # the word shp
    8 6                      # nvertices npolygons
    -0.5 -0.5 -0.5           # nvertices lines: x y z
    ...
    4 0 3 2 1                # npolygons lines: k i1 ... ik (0-based,
    ...                      #   counter-clockwise seen from outside)

Shapes are cached by (path, mtime, size): every primitive that names the same
file shares one :class:`ShapeData`, whose vertex array is read-only.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from .files import file_key, read_text
from .lexer import Reader, token_lines, tokenize


@dataclass(eq=False)
class ShapeData:
    """A polygonal shape: ``vertices`` (n, 3) float array, ``polygons`` a list
    of tuples of 0-based vertex indices, ``path`` the file it came from."""

    vertices: np.ndarray
    polygons: list
    path: str = ""
    _edges: object = field(default=None, repr=False)

    @property
    def edges(self) -> np.ndarray:
        """Unique undirected edges as an (m, 2) int array (for wireframes)."""
        if self._edges is None:
            pairs = [(p[i], p[(i + 1) % len(p)]) for p in self.polygons
                     for i in range(len(p))]
            if pairs:
                arr = np.sort(np.array(pairs, dtype=np.int64), axis=1)
                arr = np.unique(arr, axis=0)
            else:
                arr = np.zeros((0, 2), dtype=np.int64)
            arr.flags.writeable = False
            self._edges = arr
        return self._edges


def parse_shp(text: str, path="<shape>") -> ShapeData:
    """Parse the text of a ``.shp`` file; errors carry file, line and column."""
    rd = Reader(path, text)
    lines = token_lines(tokenize(text))
    it = iter(lines)

    head = next(it, None)
    if head is None:
        raise rd.error((1, 1), "empty shape file: expected the word 'shp'")
    if head[0].text != "shp":
        raise rd.error(head[0], f"a shape file starts with the word 'shp', "
                                f"found '{head[0].text}'")
    if len(head) > 1:
        raise rd.error(head[1], "unexpected data after 'shp' (the counts go on "
                                "the next line)")

    counts = next(it, None)
    if counts is None:
        raise rd.error(None, "file ends before the line 'nvertices npolygons'")
    if len(counts) != 2:
        where = counts[2] if len(counts) > 2 else counts[-1]
        raise rd.error(where, f"expected 2 numbers 'nvertices npolygons', "
                              f"found {len(counts)}")
    nverts = rd.integer(counts[0], "the number of vertices", minimum=0)
    npolys = rd.integer(counts[1], "the number of polygons", minimum=0)

    # a count is only a claim: room for the lines the file can hold, no more
    verts = np.empty((min(nverts, len(lines)), 3), dtype=np.float64)
    for i in range(nverts):
        toks = next(it, None)
        if toks is None:
            raise rd.error(None, f"file ends after {i} of {nverts} vertices")
        if len(toks) != 3:
            where = toks[3] if len(toks) > 3 else toks[-1]
            raise rd.error(where, f"vertex {i} needs 3 numbers 'x y z', "
                                  f"found {len(toks)}")
        for j, axis in enumerate("xyz"):
            verts[i, j] = rd.number(toks[j], f"{axis} of vertex {i}")

    polygons = []
    for p in range(npolys):
        toks = next(it, None)
        if toks is None:
            raise rd.error(None, f"file ends after {p} of {npolys} polygons")
        k = rd.integer(toks[0], f"the vertex count of polygon {p}", minimum=3)
        if len(toks) - 1 != k:
            where = toks[k + 1] if len(toks) - 1 > k else toks[-1]
            raise rd.error(where, f"polygon {p} says {k} vertices but has "
                                  f"{len(toks) - 1} indices")
        idx = []
        for tok in toks[1:]:
            v = rd.integer(tok, f"a vertex index of polygon {p}")
            if not 0 <= v < nverts:
                raise rd.error(tok, f"vertex index {v} out of range 0..{nverts - 1}")
            if v in idx:
                raise rd.error(tok, f"vertex index {v} repeated in polygon {p}")
            idx.append(v)
        polygons.append(tuple(idx))

    extra = next(it, None)
    if extra is not None:
        raise rd.error(extra[0], f"extra data after the last polygon (the file "
                                 f"declares {npolys} polygons)")

    verts.flags.writeable = False
    return ShapeData(verts, polygons, str(path))


_CACHE: dict = {}


def read_shp(path) -> ShapeData:
    """Read a ``.shp`` file, sharing one :class:`ShapeData` per unchanged file."""
    try:
        key = file_key(path)
    except OSError:
        key = None
    if key is not None and key[0] in _CACHE:
        cached_key, shape = _CACHE[key[0]]
        if cached_key == key:
            return shape
    shape = parse_shp(read_text(path), path)
    if key is not None:
        _CACHE[key[0]] = (key, shape)
    return shape


def clear_cache():
    _CACHE.clear()
