"""Blender objects that mirror the pure object world (SPEC §12).

The pure :class:`~script_addon.scene.model.World` is what Script programs
read and write; a :class:`Mirror` keeps Blender objects in step with it:
joints become empties, primitives mesh objects (one mesh per shape file,
shared), parented as the structure says, with their local transforms, in a
collection of the program's own. Each object carries the Script name and node
id as custom properties (``script_name``, ``script_node``) and the program's
key (``script_program``), so the Script name stays its identity when Blender
renames the object, and running a program again (or reopening the file)
reuses its objects instead of making ``.001`` copies.

:class:`BlenderWorld` adds two things to the pure world:

- *Adoption.* A script may name an object of the user's own scene (one that
  no program created); it is adopted as a joint with the object's transform.
  Its original state is recorded on the object (``script_adopted``) the first
  time the Mirror touches it, and :meth:`Mirror.release` (Session.reset) or a
  seek to a frame before the adoption gives it back exactly as it was.
  ``delobj`` of an adopted object hides it (the user's object is never
  deleted). Reading the object to adopt it writes nothing, so evaluating
  frames without syncing (baking) leaves the scene untouched.
- *Deterministic ids.* Restoring a snapshot also restores the next node id,
  so replaying the same cycles after a seek gives every node the id it had
  the first time and the Mirror keeps the same Blender object for it.

The Mirror only ever deletes objects that carry its own program key.
"""

from __future__ import annotations

import bpy
from mathutils import Matrix, Quaternion

from ..scene.model import JOINT, World
from .batch_writes import WriteBatch
from .constraints import apply_node
from .meshdata import (MATERIAL, PROP_ADOPTED, PROP_BAKED, PROP_NAME, PROP_NODE,  # noqa: F401
                       PROP_PROGRAM, PROP_SHAPE, _alive, _remove_orphan_meshes, shape_mesh)


# --------------------------------------------------------------------------
# The user's objects: reading, recording and giving back


def euler_xyz(obj):
    """The rotation of ``obj`` as an XYZ Euler triple, without changing it."""
    mode = obj.rotation_mode
    if mode == "XYZ":
        return tuple(obj.rotation_euler)
    if mode == "QUATERNION":
        q = Quaternion(obj.rotation_quaternion).normalized()
    elif mode == "AXIS_ANGLE":
        a = obj.rotation_axis_angle
        q = Quaternion((a[1], a[2], a[3]), a[0])
    else:  # another Euler order: rotation_euler carries that order
        return tuple(obj.rotation_euler.to_matrix().to_euler("XYZ"))
    return tuple(q.to_euler("XYZ"))


def original_state(obj, key):
    """What :func:`give_back` needs to put ``obj`` back as it was."""
    return {
        "program": key,
        "name": obj.name,
        "location": list(obj.location),
        "rotation_mode": obj.rotation_mode,
        "rotation_euler": list(obj.rotation_euler),
        "rotation_quaternion": list(obj.rotation_quaternion),
        "rotation_axis_angle": list(obj.rotation_axis_angle),
        "euler": list(euler_xyz(obj)),
        "scale": list(obj.scale),
        "hide_viewport": int(obj.hide_viewport),
        "hide_render": int(obj.hide_render),
        "color": list(obj.color),
        "parent": obj.parent.name if obj.parent is not None else "",
        "matrix_parent_inverse": [v for row in obj.matrix_parent_inverse for v in row],
    }


def adopted_by(obj, key=None):
    """True if ``obj`` is a user object adopted (by program ``key``)."""
    rec = obj.get(PROP_ADOPTED)
    if rec is None:
        return False
    return key is None or rec.get("program") == key


def give_back(obj, forget=True):
    """Put an adopted object back as it was and (with ``forget``) forget the
    adoption."""
    rec = obj.get(PROP_ADOPTED)
    if rec is None:
        return
    parent = bpy.data.objects.get(rec.get("parent", "")) if rec.get("parent") else None
    if obj.parent != parent:
        obj.parent = parent
    m = list(rec["matrix_parent_inverse"])
    obj.matrix_parent_inverse = Matrix([m[0:4], m[4:8], m[8:12], m[12:16]])
    obj.rotation_mode = rec["rotation_mode"]
    obj.rotation_euler = tuple(rec["rotation_euler"])
    obj.rotation_quaternion = tuple(rec["rotation_quaternion"])
    obj.rotation_axis_angle = tuple(rec["rotation_axis_angle"])
    obj.location = tuple(rec["location"])
    obj.scale = tuple(rec["scale"])
    obj.hide_viewport = bool(rec["hide_viewport"])
    obj.hide_render = bool(rec["hide_render"])
    obj.color = tuple(rec["color"])
    if forget:
        del obj[PROP_ADOPTED]


# --------------------------------------------------------------------------
# The world of a program running inside Blender


class BlenderWorld(World):
    """The pure world plus adoption of the user's objects by name and
    deterministic node ids across snapshots (see the module docstring)."""

    def __init__(self, find_data=None, scene=None, key=""):
        super().__init__(find_data)
        self.scene_name = scene.name if scene is not None else None
        self.key = key
        self.external = {}      # node id -> Script name of an adopted user object
        self.removed = set()    # Script names of adopted objects deleted by delobj

    @property
    def scene(self):
        return bpy.data.scenes.get(self.scene_name) if self.scene_name else None

    # ------------------------------------------------------------ adoption
    def lookup(self, name):
        node = self.get(name)
        if node is None and name.__class__ is str:
            node = self._adopt(name)
        if node is None:
            return super().lookup(name)       # raises the Script error
        return node

    def _adopt(self, name):
        scene = self.scene
        if scene is None or not name or name in self.removed:
            return None
        obj = scene.objects.get(name)
        if obj is None or PROP_PROGRAM in obj:
            return None
        rec = obj.get(PROP_ADOPTED)
        if rec is not None:   # adopted before: start from the recorded original
            loc, rot, scale = tuple(rec["location"]), tuple(rec["euler"]), tuple(rec["scale"])
            hidden, color = bool(rec["hide_viewport"]), tuple(rec["color"])[:3]
        else:
            loc, rot, scale = tuple(obj.location), euler_xyz(obj), tuple(obj.scale)
            hidden, color = obj.hide_viewport, tuple(obj.color)[:3]
        node = self._new_node(name, JOINT, loc=loc, rot=rot, scale=scale,
                              visible=not hidden, color=color)
        self.external[node.id] = name
        return node

    def delobj(self, name):
        node = self.lookup(name)
        for n in node.walk():
            ext = self.external.get(n.id)
            if ext is not None:
                self.removed.add(ext)
        super().delobj(name)

    # ------------------------------------------------------------ snapshots
    def snapshot(self):
        return (super().snapshot(), self._next_id, tuple(self.external.items()),
                frozenset(self.removed))

    def restore(self, snap):
        base, next_id, external, removed = snap
        super().restore(base)
        self._next_id = next_id
        self.external = dict(external)
        self.removed = set(removed)


# --------------------------------------------------------------------------
# The mirror


class Mirror:
    """Keeps the Blender objects of one program in step with its World."""

    def __init__(self, key, scene, collection_name=None):
        self.key = key
        self.scene_name = scene.name
        self.collection_name = collection_name or f"Script: {key}"
        self.objects = {}            # node id -> bpy object
        self._applied = {}           # node id -> last state written to Blender
        self._meshes = {}            # shape key -> mesh
        self._coll = None
        self._claim = {}             # Script name -> existing object to reuse
        self._hidden = {}            # Script name -> user object hidden by delobj
        self._batch = WriteBatch()   # batched writes (bridge/batch_writes.py); begin() renews it
        self.begin()

    @property
    def scene(self):
        return bpy.data.scenes.get(self.scene_name)

    @property
    def collection(self):
        """The program's collection (created and linked on first use)."""
        coll = _alive(self._coll)
        if coll is None:
            coll = next((c for c in bpy.data.collections
                         if c.get(PROP_PROGRAM) == self.key), None)
        if coll is None:
            coll = bpy.data.collections.new(self.collection_name)
            coll[PROP_PROGRAM] = self.key
        scene = self.scene
        if scene is not None and scene.collection.children.get(coll.name) is None:
            scene.collection.children.link(coll)
        self._coll = coll
        return coll

    def owned(self):
        """Every Blender object this program's world made (not its camera)."""
        return [o for o in bpy.data.objects
                if o.get(PROP_PROGRAM) == self.key and PROP_NAME in o]

    # ------------------------------------------------------------ runs
    def begin(self, give_back_adopted=True):
        """Start a fresh run: forget node ids, claim this program's objects
        by Script name (one each; duplicates are removed), give back adopted
        user objects and take baked objects back from their bake."""
        self.objects.clear()
        self._applied.clear()
        # where the objects stand in bpy.data.objects: found again (after an
        # undo an object may live where another one lived)
        self._batch = WriteBatch()
        self._claim = {}
        self._hidden = {}
        for obj in list(bpy.data.objects):
            if obj.get(PROP_PROGRAM) == self.key and PROP_NAME in obj:
                name = obj[PROP_NAME]
                if name in self._claim:
                    bpy.data.objects.remove(obj)
                    continue
                self._claim[name] = obj
                self._unbake(obj)
            elif give_back_adopted and adopted_by(obj, self.key):
                self._unbake(obj)
                give_back(obj)

    def _unbake(self, obj):
        ad = obj.animation_data
        if ad is not None and ad.action is not None and ad.action.get(PROP_BAKED) == self.key:
            action = ad.action
            ad.action = None
            if action.users == 0:
                bpy.data.actions.remove(action)

    def refresh(self):
        """Forget every cached Blender reference (after undo / redo); the next
        full sync finds the objects again by Script name."""
        self.begin(give_back_adopted=False)
        self._meshes.clear()
        self._coll = None

    def prune(self):
        """Remove this program's objects that no node of the run claimed
        (and the shape meshes nothing uses any more)."""
        removed = False
        for obj in self._claim.values():
            obj = _alive(obj)
            if obj is not None and obj.get(PROP_PROGRAM) == self.key:
                bpy.data.objects.remove(obj)
                removed = True
        self._claim = {}
        if removed:
            _remove_orphan_meshes()

    # ------------------------------------------------------------ objects
    def _mesh(self, shape):
        return shape_mesh(shape, self._meshes)

    def _find_adopted(self, name):
        obj = bpy.data.objects.get(name)
        if obj is not None and PROP_PROGRAM not in obj:
            return obj
        for obj in bpy.data.objects:   # renamed since it was adopted
            rec = obj.get(PROP_ADOPTED)
            if rec is not None and rec.get("program") == self.key and rec.get("name") == name:
                return obj
        return None

    def _object_for(self, world, node, validate=False):
        obj = _alive(self.objects.get(node.id))
        if obj is not None:
            if not validate or PROP_PROGRAM not in obj or (
                    obj.get(PROP_NAME) == node.name
                    and (obj.type == "EMPTY") == (node.kind == JOINT)):
                return obj
            self._claim.setdefault(obj.get(PROP_NAME, ""), obj)
        self.objects.pop(node.id, None)
        ext = getattr(world, "external", {}).get(node.id)
        if ext is not None:
            return self._adopt(node, ext)
        data = self._mesh(node.shape) if node.kind != JOINT and node.shape is not None else None
        obj = _alive(self._claim.pop(node.name, None))
        if obj is not None:
            if (obj.data is None) != (data is None):
                bpy.data.objects.remove(obj)
                obj = None
            elif data is not None and obj.data != data:
                obj.data = data
        if obj is None:
            obj = bpy.data.objects.new(node.name, data)
            if data is None:
                obj.empty_display_type = "PLAIN_AXES"
                obj.empty_display_size = 0.5
            self.collection.objects.link(obj)
        obj[PROP_PROGRAM] = self.key
        obj[PROP_NAME] = node.name
        obj[PROP_NODE] = node.id
        if obj.rotation_mode != "XYZ":
            obj.rotation_mode = "XYZ"
        apply_node(obj, node)          # free attributes and bounds (SPEC §17)
        self.objects[node.id] = obj
        return obj

    def _adopted(self, name):
        """The user's object adopted as ``name``, its original recorded."""
        obj = self._find_adopted(name)
        if obj is not None and PROP_ADOPTED not in obj:
            obj[PROP_ADOPTED] = original_state(obj, self.key)
        return obj

    def _adopt(self, node, name):
        obj = self._adopted(name)
        if obj is None:
            return None
        self._hidden.pop(name, None)
        if node.id not in self._applied:
            # start from the object as the user had it: then only what the
            # script changes is written
            give_back(obj, forget=False)
            rec = obj[PROP_ADOPTED]
            self._applied[node.id] = [tuple(rec["location"]), tuple(rec["euler"]),
                                      tuple(rec["scale"]), not rec["hide_viewport"],
                                      tuple(rec["color"])[:3]]
        if obj.rotation_mode != "XYZ":
            obj.rotation_mode = "XYZ"
        self.objects[node.id] = obj
        return obj

    def _remove(self, node_id, world):
        self._applied.pop(node_id, None)
        obj = _alive(self.objects.pop(node_id, None))
        if obj is None:
            # adopted and deleted before the Mirror saw it: still hide it
            ext = getattr(world, "external", {}).get(node_id)
            if ext is None or ext not in getattr(world, "removed", ()):
                return
            obj = self._adopted(ext)
            if obj is None:
                return
        if obj.get(PROP_PROGRAM) == self.key:
            bpy.data.objects.remove(obj)
        elif PROP_ADOPTED in obj:
            name = obj[PROP_ADOPTED].get("name")
            if name in getattr(world, "removed", ()):
                self._hide_removed(name, obj)
            else:
                give_back(obj)                  # not adopted (yet) at this frame

    def _hide_removed(self, name, obj):
        """delobj of a user's object: hide it, never delete it."""
        self._hidden[name] = obj
        if not obj.hide_viewport:
            obj.hide_viewport = True
        if not obj.hide_render:
            obj.hide_render = True

    # -------------------------------------------------------------- sync
    def sync(self, world, full=False):
        """Apply the world's structure events and dirty transforms."""
        events = world.drain_events()
        if any(e.kind == "reset" for e in events):
            full = True
        if full:
            self._applied.clear()
            alive = {n.id for n in world.nodes()}
            for nid in list(self.objects):
                if nid not in alive:
                    self._remove(nid, world)
            for node in world.nodes():
                self._object_for(world, node, validate=True)
            for node in world.nodes():
                self._parent(world, node)
            removed = getattr(world, "removed", set())
            for name, obj in list(self._hidden.items()):
                if name not in removed and _alive(obj) is not None \
                        and not any(o == obj for o in self.objects.values()):
                    del self._hidden[name]
                    give_back(obj)              # not deleted (yet) at this frame
            for name in removed:
                obj = self._adopted(name)
                if obj is not None:
                    self._hide_removed(name, obj)
            dirty = alive
            world.clear_dirty()
        else:
            for e in events:
                if e.kind == "created":
                    node = world.node(e.id)
                    if node is not None:
                        self._object_for(world, node)
                        self._parent(world, node)
                elif e.kind == "deleted":
                    self._remove(e.id, world)
                elif e.kind == "reparented":
                    node = world.node(e.id)
                    if node is not None:
                        self._parent(world, node)
            dirty = world.take_dirty()
        if dirty:
            self._write(world, dirty)

    def _write(self, world, dirty, retry=True):
        nodes = world._nodes
        objects = self.objects
        applied = self._applied
        vis_changed = []
        lost = []
        rots, scales = [], []        # (object, values, node): for one foreach_set each
        for nid in dirty:
            node = nodes.get(nid)
            obj = objects.get(nid)
            if node is None or obj is None:
                continue
            last = applied.get(nid)
            if last is None:
                last = applied[nid] = [None, None, None, None, None]
            try:
                # only what changed is written, the first of it through RNA
                # (which tags the object), the rest batched: one foreach_set
                # per property (bridge/batch_writes.py)
                tagged = False
                v = node.loc
                if v != last[0]:
                    obj.location = v
                    last[0] = v
                    tagged = True
                v = node.rot
                if v != last[1]:
                    if tagged:
                        rots.append((obj, v, node))
                    else:
                        obj.rotation_euler = v
                        tagged = True
                    last[1] = v
                v = node.scale
                if v != last[2]:
                    if tagged:
                        scales.append((obj, v, node))
                    else:
                        obj.scale = v
                    last[2] = v
                if node.visible != last[3]:
                    last[3] = node.visible
                    vis_changed.append(node)
                if node.color != last[4]:
                    c = node.color
                    if obj.type == "MESH":
                        obj.color = (c[0], c[1], c[2], obj.color[3])
                    last[4] = c
            except ReferenceError:      # the user deleted the object
                lost.append(node)
        if rots or scales:
            lost.extend(self._batch.flush({"rotation_euler": rots, "scale": scales}))
        for node in vis_changed:
            for sub in node.walk():
                o = objects.get(sub.id)
                if o is not None:
                    try:
                        self._hide(o, not world.effective_visible(sub))
                    except ReferenceError:
                        lost.append(sub)
        if lost and retry:
            self._recreate(world, lost)

    def _recreate(self, world, nodes):
        """Objects deleted behind the Mirror's back: the frame decides what
        exists, so they are made again (and their children parented again)."""
        ids = set()
        for node in nodes:
            self.objects.pop(node.id, None)
            self._applied.pop(node.id, None)
        for node in nodes:
            if node.id in ids:
                continue
            ids.add(node.id)
            self._object_for(world, node)
        for node in nodes:
            self._parent(world, node)
            for child in node.children:
                self._parent(world, child)
        self._write(world, ids | {c.id for n in nodes for c in n.walk()}, retry=False)

    @staticmethod
    def _hide(obj, hide):
        rec = obj.get(PROP_ADOPTED)
        if rec is not None and hide == bool(rec["hide_viewport"]):
            # as the user had it: both flags exactly as they were
            hv, hr = bool(rec["hide_viewport"]), bool(rec["hide_render"])
        else:
            hv = hr = hide
        if obj.hide_viewport != hv:
            obj.hide_viewport = hv
        if obj.hide_render != hr:
            obj.hide_render = hr

    def _parent(self, world, node):
        obj = _alive(self.objects.get(node.id))
        if obj is None:
            return
        if node.parent is None and PROP_ADOPTED in obj:
            rec = obj[PROP_ADOPTED]       # a root adopted object keeps its own parent
            want = bpy.data.objects.get(rec["parent"]) if rec.get("parent") else None
            if obj.parent != want:
                obj.parent = want
                m = list(rec["matrix_parent_inverse"])
                obj.matrix_parent_inverse = Matrix([m[0:4], m[4:8], m[8:12], m[12:16]])
            return
        parent = self.objects.get(node.parent.id) if node.parent is not None else None
        if parent is not None and _alive(parent) is None:
            parent = self._object_for(world, node.parent)
        if obj.parent != parent:
            obj.parent = parent
            obj.matrix_parent_inverse.identity()

    # ------------------------------------------------------------ release
    def release(self, world=None, remove=True):
        """Give the user's adopted objects back; remove ours if ``remove``
        (with the program's collection, and shape meshes and the colour
        material that nothing uses any more)."""
        for obj in list(bpy.data.objects):
            if adopted_by(obj, self.key):
                self._unbake(obj)
                give_back(obj)
        self.objects.clear()
        self._applied.clear()
        if not remove:
            return
        for obj in self.owned():
            bpy.data.objects.remove(obj)
        for obj in self._claim.values():
            if _alive(obj) is not None:
                bpy.data.objects.remove(obj)
        self._claim = {}
        for coll in [c for c in bpy.data.collections if c.get(PROP_PROGRAM) == self.key]:
            if not coll.objects and not coll.children:
                bpy.data.collections.remove(coll)
        self._coll = None
        _remove_orphan_meshes()
        mat = bpy.data.materials.get(MATERIAL)
        if mat is not None and mat.users == 0:
            bpy.data.materials.remove(mat)
        for action in list(bpy.data.actions):
            if action.get(PROP_BAKED) == self.key and action.users == 0:
                bpy.data.actions.remove(action)
