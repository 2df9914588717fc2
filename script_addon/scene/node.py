"""The nodes of the object world and the small records the world hands out.

:class:`Node` is one joint or primitive; :class:`WorldEvent` a structure
change for the Blender mirror; :class:`Geometry` a visible primitive in world
coordinates; :class:`WorldSnapshot` an opaque copy of the world's state.
Owns no names and no hierarchy rules (``model.World`` does); imports no bpy.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from ..formats import DEFAULT_COLOR
from .transforms import local_matrix

JOINT, PRIM = "joint", "prim"


class Node:
    """One joint or primitive. ``parent`` is a Node or None, ``children`` a
    list of Nodes; ``loc``, ``rot`` (radians) and ``scale`` are 3-tuples of
    floats; ``shape`` is a ShapeData for primitives, None for joints;
    ``source`` is the file the node was loaded from (None for groups);
    ``attrs`` the free attributes of its ``.prm`` (name -> tuple of value
    strings; empty for joints) and ``bounds`` its motion constraints
    (:func:`~script_addon.scene.bounds.node_bounds`, None when unbounded).
    Neither is ever mutated: copies share them."""

    __slots__ = ("id", "name", "kind", "parent", "children", "loc", "rot", "scale",
                 "visible", "color", "shape", "source", "attrs", "bounds")

    def __init__(self, id, name, kind, loc=(0.0, 0.0, 0.0), rot=(0.0, 0.0, 0.0),
                 scale=(1.0, 1.0, 1.0), visible=True, color=DEFAULT_COLOR,
                 shape=None, source=None, attrs=None, bounds=None):
        self.id = id
        self.name = name
        self.kind = kind
        self.parent = None
        self.children = []
        self.loc = tuple(float(v) for v in loc)
        self.rot = tuple(float(v) for v in rot)
        self.scale = tuple(float(v) for v in scale)
        self.visible = bool(visible)
        self.color = tuple(float(v) for v in color)
        self.shape = shape
        self.source = source
        self.attrs = attrs if attrs is not None else {}
        self.bounds = bounds

    def walk(self):
        """This node and all its descendants, parents before children."""
        stack = [self]
        while stack:
            node = stack.pop()
            yield node
            stack.extend(reversed(node.children))

    def ancestors(self):
        node = self.parent
        while node is not None:
            yield node
            node = node.parent

    def local_matrix(self) -> np.ndarray:
        return local_matrix(self.loc, self.rot, self.scale)

    def _state(self):
        return (self.name, self.kind, self.parent.id if self.parent else None,
                self.loc, self.rot, self.scale, self.visible, self.color,
                self.shape, self.source, self.attrs, self.bounds)

    def __repr__(self):
        return f"Node({self.id}, {self.name!r}, {self.kind})"


class WorldEvent(NamedTuple):
    """A structure change: ``kind`` is ``"created"``, ``"deleted"``,
    ``"reparented"``, ``"aliased"`` / ``"unaliased"`` (``name`` is the alias
    added or removed; only ``restore`` removes aliases) or ``"reset"``
    (too many changes: resync everything; ``id`` is 0). ``parent`` is the
    parent's id (None for a root) for created/reparented."""

    kind: str
    id: int
    name: str = ""
    parent: int | None = None


class Geometry(NamedTuple):
    """One visible primitive in world coordinates."""

    verts: np.ndarray       # (n, 3)
    polygons: list          # tuples of indices into verts
    color: tuple            # (r, g, b)


class WorldSnapshot(NamedTuple):
    """Opaque copy of the world state (see :meth:`World.snapshot`)."""

    records: tuple
    names: dict
    contact: object = None      # World.contact
