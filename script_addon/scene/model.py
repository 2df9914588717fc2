"""The pure object world: a symbol table of named joints and primitives.

Objects form trees of :class:`Node` objects. A joint holds a transform and
children; a primitive holds a transform, a shared :class:`ShapeData` and a
colour. Transforms are relative to the parent joint; a node's world matrix is
``parent_world @ T @ Rz @ Ry @ Rx @ S`` (Blender's ``'XYZ'`` Euler order).

Every node has a stable integer ``id`` that never changes and is never
reused; names (the canonical ``name`` and any aliases) map to ids. The
Blender bridge mirrors the world from ``id``: it drains structure events
(:meth:`World.drain_events`) and syncs the nodes in :attr:`World.dirty`.

The methods named after the object built-ins (``ldobj``, ``delobj``, ...,
``getobj``) raise :class:`~script_addon.errors.ScriptRuntimeError` for a user
mistake; data-file errors come from :mod:`script_addon.formats` with their
own file position.

Owns the pure world's nodes, names and transforms; it imports no ``bpy``
and knows nothing of Blender objects (``bridge/mirror.py`` mirrors it).
"""

from __future__ import annotations

import math
import os

import numpy as np

from ..errors import AccessDenied, ScriptRuntimeError
from ..formats import CompoundData, PrimData, read_obj, read_prm
from .bounds import clamp, node_bounds
from .node import JOINT, PRIM, Geometry, Node, WorldEvent, WorldSnapshot
from .transforms import transform_points

# parameter -> (attribute, component index or None for all three, value count)
PARAMS = {
    "px": ("loc", 0, 1), "py": ("loc", 1, 1), "pz": ("loc", 2, 1),
    "pxyz": ("loc", None, 3),
    "rx": ("rot", 0, 1), "ry": ("rot", 1, 1), "rz": ("rot", 2, 1),
    "rxyz": ("rot", None, 3),
    "sx": ("scale", 0, 1), "sy": ("scale", 1, 1), "sz": ("scale", 2, 1),
    "sxyz": ("scale", None, 3),
    "visible": ("visible", None, 1),
    "color": ("color", None, 3),
}
PARAM_NAMES = " ".join(PARAMS)
#: the transform parameters, which setobj sets on a fast path
_TRANSFORM = {k: v for k, v in PARAMS.items() if v[0] in ("loc", "rot", "scale")}
#: the same, by count: a vector parameter -> attribute; a component -> (attribute, index)
_TRIPLE = {k: v[0] for k, v in _TRANSFORM.items() if v[2] == 3}
_SINGLE = {k: v[:2] for k, v in _TRANSFORM.items() if v[2] == 1}
EVENT_LIMIT = 10000  # beyond this many undrained events, keep one "reset"


def _local_find(name, ext):
    for cand in (name, name + ext):
        if os.path.isfile(cand):
            return cand
    raise ScriptRuntimeError(f"cannot find the data file '{name}'")


def _finite(values, param):
    out = []
    for v in values:
        v = float(v)
        if not math.isfinite(v):
            raise ScriptRuntimeError(f"setobj '{param}' needs finite numbers, got {v}")
        out.append(v)
    return out


class World:
    """The object symbol table and hierarchy (see the module docstring)."""

    def __init__(self, find_data=None):
        self.find_data = find_data    # default resolver for ldobj: (name, ext)
        self._nodes: dict = {}        # id -> Node, in creation order
        self._names: dict = {}        # every name (canonical and aliases) -> id
        self._next_id = 1
        self.dirty: set = set()       # ids whose transform/visibility/colour changed
        self._events: list = []
        self.contact = None           # the last objcollision hit (meshcollision.Contact)
        self.touched = None           # (name, attribute) pairs setobj set, while recording
        self.structure = 0            # counts structure events and restores (bake's recorder)

    # ----------------------------------------------------------- lookup
    def __contains__(self, name) -> bool:
        return name in self._names

    def __len__(self) -> int:
        return len(self._nodes)

    def get(self, name):
        """The node called ``name`` (canonical name or alias), or None."""
        i = self._names.get(name)
        return None if i is None else self._nodes[i]

    def lookup(self, name) -> Node:
        """The node called ``name``; an unknown name is a Script error."""
        node = self.get(name)
        if node is None:
            raise ScriptRuntimeError(f"no object named '{name}' (load it with ldobj "
                                     f"or create it with groupobj)")
        return node

    def node(self, id) -> Node | None:
        """The node with this id, or None if it no longer exists."""
        return self._nodes.get(id)

    def nodes(self):
        """All nodes, in creation order."""
        return list(self._nodes.values())

    def roots(self):
        """The nodes without a parent, in creation order."""
        return [n for n in self._nodes.values() if n.parent is None]

    def names_of(self, node) -> list:
        """All names of ``node``: the canonical one first, then aliases."""
        return [node.name] + [k for k, v in self._names.items()
                              if v == node.id and k != node.name]

    def _resolve(self, node_or_name) -> Node:
        return node_or_name if isinstance(node_or_name, Node) else self.lookup(node_or_name)

    # ------------------------------------------------------- transforms
    def world_matrix(self, node_or_name) -> np.ndarray:
        """The 4x4 world matrix of a node (parent_world @ T @ R @ S)."""
        node = self._resolve(node_or_name)
        m = node.local_matrix()
        for anc in node.ancestors():
            m = anc.local_matrix() @ m
        return m

    def effective_visible(self, node_or_name) -> bool:
        """True when the node and all its ancestors are visible."""
        node = self._resolve(node_or_name)
        return node.visible and all(a.visible for a in node.ancestors())

    def primitives(self, name):
        """(node, world_matrix) of every visible primitive under ``name``."""
        top = self._resolve(name)
        if top.parent is not None:
            if not self.effective_visible(top.parent):
                return
            base = self.world_matrix(top.parent)
        else:
            base = np.eye(4)
        stack = [(top, base)]
        while stack:
            node, parent_m = stack.pop()
            if not node.visible:
                continue
            m = parent_m @ node.local_matrix()
            if node.kind == PRIM:
                if node.shape is not None:
                    yield node, m
            else:
                stack.extend((c, m) for c in reversed(node.children))

    def geometry(self, name):
        """:class:`Geometry` (verts_world, polygons, color) of every visible
        primitive in the subtree of ``name``, in world coordinates."""
        for node, m in self.primitives(name):
            yield Geometry(transform_points(m, node.shape.vertices),
                           node.shape.polygons, node.color)

    # ------------------------------------------------ change tracking
    def clear_dirty(self):
        self.dirty.clear()

    def take_dirty(self) -> set:
        """The dirty ids, clearing the set."""
        out, self.dirty = self.dirty, set()
        return out

    def drain_events(self) -> list:
        """The structure events since the last drain, oldest first."""
        out, self._events = self._events, []
        return out

    def _event(self, kind, node, name="", parent=None):
        self.structure += 1
        if self._events and self._events[0].kind == "reset":
            return
        if len(self._events) >= EVENT_LIMIT:
            self._events = [WorldEvent("reset", 0)]
            return
        self._events.append(WorldEvent(kind, node.id, name or node.name, parent))

    # ------------------------------------------------- building nodes
    def _new_node(self, name, kind, parent=None, **state) -> Node:
        node = Node(self._next_id, name, kind, **state)
        self._next_id += 1
        self._nodes[node.id] = node
        self._names[name] = node.id
        if parent is not None:
            node.parent = parent
            parent.children.append(node)
        self.dirty.add(node.id)
        self._event("created", node, parent=parent.id if parent else None)
        return node

    def _check_new_name(self, name, what="an object"):
        if not isinstance(name, str) or not name:
            raise ScriptRuntimeError(f"{what} name cannot be empty")
        if name in self._names:
            raise ScriptRuntimeError(f"an object named '{name}' already exists")

    def add_primitive(self, name, prim: PrimData, source=None) -> Node:
        """A new root primitive ``name`` made from ``prim``."""
        self._check_new_name(name)
        return self._new_node(name, PRIM, shape=prim.shape, color=prim.color,
                              source=source or prim.path, attrs=prim.attrs)

    def add_compound(self, data: CompoundData, source=None) -> Node:
        """A new root object built from a compound object's structure."""
        clash = [n for n in data.decls if n in self._names]
        if clash:
            raise ScriptRuntimeError(
                f"cannot load '{os.path.basename(data.path)}': the name "
                f"'{clash[0]}' is already used by another object")
        source = source or data.path

        top, stack = None, [(data.structure, None)]     # any depth: no recursion
        while stack:
            item, parent = stack.pop()
            name = item if isinstance(item, str) else item.joint
            d = data.decls[name]
            state = dict(loc=d.loc, rot=d.rot, scale=d.scale, source=source,
                         bounds=node_bounds(d.bounds))
            if d.kind == PRIM:
                state.update(shape=d.prim.shape, color=d.prim.color, attrs=d.prim.attrs)
            node = self._new_node(name, d.kind, parent, **state)
            top = top or node
            if not isinstance(item, str):
                stack.extend((sub, node) for sub in reversed(item.items))
        return top

    # ------------------------------------------------------ built-ins
    def ldobj(self, name, find_data=None) -> Node:
        """Load the object ``name``: ``name.obj`` (a compound object) or, if
        there is none, ``name.prm`` (a primitive). Loading an object that is
        already loaded from the same file does nothing and returns it."""
        finder = find_data or self.find_data or _local_find
        if not isinstance(name, str) or not name:
            raise ScriptRuntimeError("ldobj needs a file name")
        ext = os.path.splitext(name)[1].lower()
        if ext == ".shp":
            raise ScriptRuntimeError(f"'{name}' is a shape: ldobj loads a primitive "
                                     f"(.prm) that names it, or a compound object "
                                     f"(.obj)")
        exts = [ext] if ext in (".obj", ".prm") else [".obj", ".prm"]
        for e in exts:
            try:
                path = finder(name, e)
            except AccessDenied:
                raise
            except ScriptRuntimeError:
                continue
            if path and os.path.isfile(path):
                kind = os.path.splitext(str(path))[1].lower()
                return self.load_file(path, finder, ".prm" if kind == ".prm"
                                      else e)
        wanted = " or ".join(f"'{name}{e}'" if e != ext else f"'{name}'"
                             for e in exts)
        raise ScriptRuntimeError(f"ldobj cannot find the object file {wanted}")

    def load_file(self, path, resolver=None, kind=None) -> Node:
        """Load a ``.obj`` or ``.prm`` file by path (``kind`` overrides the
        extension). Returns the loaded object's top node."""
        path = os.path.abspath(str(path))
        kind = kind or os.path.splitext(path)[1].lower()
        if kind == ".prm":
            top, data = os.path.splitext(os.path.basename(path))[0], None
            want = PRIM
        else:
            data = read_obj(path, resolver)
            top, want = data.name, JOINT
        existing = self.get(top)
        if existing is not None:
            if (existing.name == top and existing.source == path
                    and existing.kind == want):
                return existing
            raise ScriptRuntimeError(
                f"cannot load '{os.path.basename(path)}': an object named '{top}' "
                f"already exists" + (f" (loaded from {existing.source})"
                                     if existing.source else ""))
        if data is None:
            return self.add_primitive(top, read_prm(path, resolver), source=path)
        return self.add_compound(data, source=path)

    def delobj(self, name):
        """Delete the object ``name`` (any of its names) and its subtree."""
        node = self.lookup(name)
        doomed = list(node.walk())
        if node.parent is not None:
            node.parent.children.remove(node)
            node.parent = None
        ids = {n.id for n in doomed}
        for n in reversed(doomed):  # children before parents
            self._event("deleted", n)
            del self._nodes[n.id]
        self._names = {k: v for k, v in self._names.items() if v not in ids}
        self.dirty -= ids

    def aliasobj(self, old, new):
        """Make ``new`` another name of the object ``old``."""
        node = self.lookup(old)
        if not isinstance(new, str) or not new:
            raise ScriptRuntimeError("an alias cannot be empty")
        if new in self._names:
            if self._names[new] == node.id:
                return node
            raise ScriptRuntimeError(f"an object named '{new}' already exists")
        self._names[new] = node.id
        self._event("aliased", node, name=new)
        return node

    def cpyobj(self, name, new) -> Node:
        """Copy the object ``name`` and its subtree as a new root object
        ``new``; inner copies are named ``new.PART`` (PART being the original
        name, without the original's ``name.`` prefix when it has one)."""
        src = self.lookup(name)
        self._check_new_name(new)
        prefix = src.name + "."
        plan = {}
        for n in src.walk():
            if n is src:
                plan[n.id] = new
            else:
                part = n.name[len(prefix):] if n.name.startswith(prefix) else n.name
                plan[n.id] = f"{new}.{part}"
        seen = {}
        for nid, nm in plan.items():
            if nm in self._names:
                raise ScriptRuntimeError(f"cannot copy '{name}' as '{new}': the "
                                         f"name '{nm}' is already used")
            if nm in seen:
                raise ScriptRuntimeError(f"cannot copy '{name}' as '{new}': two "
                                         f"parts would both be named '{nm}'")
            seen[nm] = nid

        top, stack = None, [(src, None)]                # any depth: no recursion
        while stack:
            n, parent = stack.pop()
            c = self._new_node(plan[n.id], n.kind, parent, loc=n.loc, rot=n.rot,
                               scale=n.scale, visible=n.visible, color=n.color,
                               shape=n.shape, source=n.source, attrs=n.attrs,
                               bounds=n.bounds)
            top = top or c
            stack.extend((ch, c) for ch in reversed(n.children))
        return top

    def groupobj(self, joint, *objs) -> Node:
        """Create the joint ``joint`` at the origin, as a root, with ``objs``
        as its children (each keeps its local transform)."""
        if not objs:
            raise ScriptRuntimeError("groupobj needs at least one object to group")
        self._check_new_name(joint, "a joint")
        members, seen = [], set()
        for name in objs:
            n = self.lookup(name)
            if n.id in seen:
                raise ScriptRuntimeError(f"groupobj: '{name}' is listed twice")
            seen.add(n.id)
            members.append(n)
        group = self._new_node(joint, JOINT)
        for n in members:
            self._reparent(n, group)
        return group

    def attachobj(self, joint, obj):
        """Make ``obj`` a child of the joint ``joint``, keeping its local
        transform."""
        j, o = self.lookup(joint), self.lookup(obj)
        if j.kind != JOINT:
            raise ScriptRuntimeError(f"cannot attach to '{joint}': it is a "
                                     f"primitive, objects attach to joints")
        if o is j or o in j.ancestors():
            raise ScriptRuntimeError(f"cannot attach '{obj}' to '{joint}': "
                                     f"'{joint}' is part of '{obj}'")
        if o.parent is not j:
            self._reparent(o, j)

    def detachobj(self, joint, obj):
        """Detach ``obj`` from the joint ``joint``; it becomes a root object
        with the same local transform."""
        j, o = self.lookup(joint), self.lookup(obj)
        if o.parent is not j:
            where = (f"it is attached to '{o.parent.name}'" if o.parent
                     else "it is not attached to anything")
            raise ScriptRuntimeError(f"'{obj}' is not attached to '{joint}' ({where})")
        self._reparent(o, None)

    def _reparent(self, node, parent):
        if node.parent is not None:
            node.parent.children.remove(node)
        node.parent = parent
        if parent is not None:
            parent.children.append(node)
        self.dirty.add(node.id)
        self._event("reparented", node, parent=parent.id if parent else None)

    def setobj(self, name, param, *values):
        """Set a parameter of an object (see :data:`PARAMS`): the one path of
        the ``setobj`` built-in, in the terminal and in Blender. While
        :meth:`record` is on, the (Script name, attribute) pair is kept.
        Returns 0.0, the built-in's value, so that a host may bind this method
        as the built-in itself (a Blender session does: its hot path)."""
        i = self._names.get(name)
        if i is not None:
            node = self._nodes[i]
        else:
            node = self.lookup(name)
            i = node.id
        if node.bounds is None and self.touched is None:
            # the hot path of set_node, inline (a Blender session calls this
            # method for every setobj): finite floats (x - x is 0.0 for every
            # finite float, NaN for infinities and NaN) of an unbounded node
            attr = _TRIPLE.get(param)
            if attr is not None:
                if len(values) == 3:
                    x, y, z = values
                    if (x.__class__ is float and y.__class__ is float and z.__class__ is float
                            and (x - x) + (y - y) + (z - z) == 0.0):
                        setattr(node, attr, values)
                        self.dirty.add(i)
                        return 0.0
            else:
                spec = _SINGLE.get(param)
                if spec is not None and len(values) == 1:
                    v = values[0]
                    if v.__class__ is float and v - v == 0.0:
                        attr, index = spec
                        a, b, c = getattr(node, attr)
                        setattr(node, attr, (v, b, c) if index == 0 else (a, v, c) if index == 1
                                else (a, b, v))
                        self.dirty.add(i)
                        return 0.0
        self.set_node(node, param, values)
        touched = self.touched
        if touched is not None:
            touched.add((node.name, PARAMS[param][0]))
        return 0.0

    def record(self, on=True):
        """Start (a fresh :attr:`touched` set) or stop recording which
        (Script name, attribute) pairs ``setobj`` sets (a bake keys those);
        returns the set."""
        touched = self.touched
        self.touched = set() if on else None
        return self.touched if on else touched

    def set_node(self, node, param, values):
        """:meth:`setobj` of ``node`` itself; ``values`` is a tuple."""
        spec = _TRANSFORM.get(param)
        if spec is not None and len(values) == spec[2]:
            # the hot path: a transform given finite floats (x - x is 0.0 for
            # every finite float, NaN for infinities and NaN)
            attr, index, count = spec
            if count == 3:
                x, y, z = values
                if (x.__class__ is float and y.__class__ is float and z.__class__ is float
                        and (x - x) + (y - y) + (z - z) == 0.0):
                    setattr(node, attr, values if node.bounds is None
                            else clamp(node.bounds, attr, values))
                    self.dirty.add(node.id)
                    return
            else:
                v = values[0]
                if v.__class__ is float and v - v == 0.0:
                    a, b, c = getattr(node, attr)
                    new = (v, b, c) if index == 0 else (a, v, c) if index == 1 else (a, b, v)
                    setattr(node, attr, new if node.bounds is None
                            else clamp(node.bounds, attr, new))
                    self.dirty.add(node.id)
                    return
        spec = PARAMS.get(param)
        if spec is None:
            raise ScriptRuntimeError(f"unknown object parameter '{param}' "
                                     f"(known: {PARAM_NAMES})")
        attr, index, count = spec
        if len(values) != count:
            need = "1 value" if count == 1 else f"{count} values"
            raise ScriptRuntimeError(f"setobj '{param}' needs {need}, got "
                                     f"{len(values)}")
        vals = _finite(values, param)
        if attr == "visible":
            node.visible = vals[0] != 0.0
            self.dirty.update(n.id for n in node.walk())
        elif attr == "color":
            if any(not 0.0 <= v <= 1.0 for v in vals):
                raise ScriptRuntimeError(f"colour components are between 0 and 1, "
                                         f"got {' '.join(f'{v:g}' for v in vals)}")
            rgb = tuple(vals)
            for n in node.walk():  # a joint's colour paints its whole subtree
                n.color = rgb
                self.dirty.add(n.id)
        else:
            if index is None:
                new = tuple(vals)
            else:
                cur = list(getattr(node, attr))
                cur[index] = vals[0]
                new = tuple(cur)
            setattr(node, attr, clamp(node.bounds, attr, new))
            self.dirty.add(node.id)

    def getobj(self, name, param) -> float:
        """The value of a single-valued parameter of an object."""
        node = self.lookup(name)
        spec = PARAMS.get(param)
        if spec is None:
            raise ScriptRuntimeError(f"unknown object parameter '{param}' "
                                     f"(known: {PARAM_NAMES})")
        attr, index, count = spec
        if attr == "color":
            raise ScriptRuntimeError("getobj returns one value and 'color' has "
                                     "three")
        if count != 1:
            singles = ", ".join(f"'{param[0]}{a}'" for a in "xyz")
            raise ScriptRuntimeError(f"getobj returns one value: use {singles} "
                                     f"instead of '{param}'")
        if attr == "visible":
            return 1.0 if node.visible else 0.0
        return float(getattr(node, attr)[index])

    # -------------------------------------------------- snapshots
    def snapshot(self) -> WorldSnapshot:
        """The whole world state; cheap (shapes are shared, not copied)."""
        recs = tuple((n.id, n._state(), tuple(c.id for c in n.children))
                     for n in self._nodes.values())
        return WorldSnapshot(recs, dict(self._names), self.contact)

    def restore(self, snap: WorldSnapshot):
        """Return to a snapshot. Emits the structure events that turn the
        current world into the snapshot's and marks every changed node dirty."""
        self.structure += 1
        wanted = {rec[0] for rec in snap.records}
        old_state = {i: n._state() for i, n in self._nodes.items()}
        gone = [n for n in self._nodes.values() if n.id not in wanted]
        depth = {n.id: sum(1 for _ in n.ancestors()) for n in gone}
        for n in sorted(gone, key=lambda n: -depth[n.id]):
            self._event("deleted", n)
            self.dirty.discard(n.id)

        nodes, created = {}, []
        for nid, state, _children in snap.records:
            node = self._nodes.get(nid)
            if node is None:
                node = Node(nid, state[0], state[1])
                created.append(nid)
            (node.name, node.kind, _p, node.loc, node.rot, node.scale, node.visible,
             node.color, node.shape, node.source, node.attrs, node.bounds) = state
            nodes[nid] = node
        for nid, state, children in snap.records:
            node = nodes[nid]
            node.parent = nodes[state[2]] if state[2] is not None else None
            node.children = [nodes[c] for c in children]
        old_names = self._names
        self._nodes = nodes
        self._names = dict(snap.names)
        self.contact = snap.contact
        self._next_id = max([self._next_id] + [i + 1 for i in nodes])

        new_ids = set(created)
        for root in [n for n in nodes.values() if n.parent is None]:
            for n in root.walk():  # parents before children
                if n.id in new_ids:
                    self._event("created", n, parent=n.parent.id if n.parent else None)
        for nid, node in nodes.items():
            if nid in new_ids:
                self.dirty.add(nid)
                continue
            old = old_state[nid]
            new = node._state()
            if old != new:
                self.dirty.add(nid)
                if old[2] != new[2]:
                    self._event("reparented", node, parent=new[2])
        for name, nid in old_names.items():
            if nid in nodes and self._names.get(name) != nid:
                self._event("unaliased", nodes[nid], name=name)
        for name, nid in self._names.items():
            if old_names.get(name) != nid and name != nodes[nid].name:
                self._event("aliased", nodes[nid], name=name)
