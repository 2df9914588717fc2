"""Blender objects that mirror the pure object world (SPEC §12).

The pure :class:`~script_addon.scene.model.World` is what Script programs
read and write; a :class:`Mirror` keeps Blender objects in step with it:
joints become empties, primitives mesh objects (one mesh per shape file,
shared), parented as the structure says, with their local transforms, in a
collection of the program's own. Each object carries the Script name and node
id as custom properties, so the Script name stays its identity when Blender
renames the object, and running a program again reuses its objects instead of
making ``.001`` copies.

:class:`BlenderWorld` adds one thing to the pure world: a script may name an
object of the user's own scene; it is adopted (its transform recorded) and
given back untouched by :meth:`Mirror.release`.
"""

from __future__ import annotations

import bpy

from ..scene.model import JOINT, World

PROP_PROGRAM = "script_program"
PROP_NAME = "script_name"
PROP_NODE = "script_node"
PROP_SHAPE = "script_shape"
MATERIAL = "Script Object Color"


class BlenderWorld(World):
    """The pure world plus adoption of the user's own objects by name."""

    def __init__(self, find_data=None, scene=None):
        super().__init__(find_data)
        self.scene = scene
        self.external = {}      # node id -> name of the user's Blender object
        self.original = {}      # Blender object name -> (loc, rot, scale, hide_v, hide_r)

    def get(self, name):
        node = super().get(name)
        if node is not None or self.scene is None or not isinstance(name, str):
            return node
        obj = self.scene.objects.get(name)
        if obj is None or PROP_PROGRAM in obj:
            return None
        # a script names an object of the user's scene: adopt it as a joint
        self.original.setdefault(obj.name, (tuple(obj.location), tuple(obj.rotation_euler),
                                            tuple(obj.scale), obj.hide_viewport,
                                            obj.hide_render))
        node = self._new_node(name, JOINT, loc=tuple(obj.location),
                              rot=tuple(obj.rotation_euler), scale=tuple(obj.scale))
        self.external[node.id] = obj.name
        return node


def object_color_material():
    """One shared material whose base colour is the object's colour."""
    mat = bpy.data.materials.get(MATERIAL)
    if mat is not None:
        return mat
    mat = bpy.data.materials.new(MATERIAL)
    mat.use_nodes = True
    tree = mat.node_tree
    bsdf = next((n for n in tree.nodes if n.type == "BSDF_PRINCIPLED"), None)
    if bsdf is not None:
        info = tree.nodes.new("ShaderNodeObjectInfo")
        tree.links.new(info.outputs["Color"], bsdf.inputs["Base Color"])
    return mat


class Mirror:
    """Keeps the Blender objects of one program in step with its World."""

    def __init__(self, key, scene):
        self.key = key
        self.scene_name = scene.name
        self.objects = {}            # node id -> bpy object
        self._applied = {}           # node id -> last state written to Blender
        self._meshes = {}            # shape file -> mesh
        self.collection = self._collection(scene)
        self._claim = {}             # Script name -> existing object to reuse
        for obj in self.collection.objects:
            if obj.get(PROP_PROGRAM) == key and PROP_NAME in obj:
                self._claim[obj[PROP_NAME]] = obj

    @property
    def scene(self):
        return bpy.data.scenes.get(self.scene_name)

    def _collection(self, scene):
        name = f"Script: {self.key}"
        coll = None
        for c in bpy.data.collections:
            if c.get(PROP_PROGRAM) == self.key:
                coll = c
                break
        if coll is None:
            coll = bpy.data.collections.new(name)
            coll[PROP_PROGRAM] = self.key
        if coll.name not in scene.collection.children:
            scene.collection.children.link(coll)
        return coll

    # ------------------------------------------------------------ objects
    def _mesh(self, shape):
        key = shape.path or f"shape-{id(shape)}"
        me = self._meshes.get(key)
        try:
            if me is not None and me.name:
                return me
        except ReferenceError:
            pass
        for me in bpy.data.meshes:
            if me.get(PROP_SHAPE) == key:
                self._meshes[key] = me
                return me
        import os
        me = bpy.data.meshes.new(os.path.splitext(os.path.basename(key))[0] or "shape")
        me.from_pydata([tuple(v) for v in shape.vertices], [], [tuple(p) for p in shape.polygons])
        me.update()
        me[PROP_SHAPE] = key
        me.materials.append(object_color_material())
        self._meshes[key] = me
        return me

    def _object_for(self, world, node):
        obj = self.objects.get(node.id)
        if obj is not None:
            try:
                obj.name  # still valid?
                return obj
            except ReferenceError:
                self.objects.pop(node.id, None)
        ext = getattr(world, "external", {}).get(node.id)
        if ext is not None:
            obj = bpy.data.objects.get(ext)
            if obj is not None:
                self.objects[node.id] = obj
            return obj
        data = self._mesh(node.shape) if node.kind != JOINT and node.shape is not None else None
        obj = self._claim.pop(node.name, None)
        if obj is not None:
            try:
                if (obj.data is None) != (data is None):
                    bpy.data.objects.remove(obj)
                    obj = None
                elif data is not None and obj.data is not data:
                    obj.data = data
            except ReferenceError:
                obj = None
        if obj is None:
            obj = bpy.data.objects.new(node.name, data)
            if data is None:
                obj.empty_display_type = "PLAIN_AXES"
                obj.empty_display_size = 0.5
            self.collection.objects.link(obj)
        obj[PROP_PROGRAM] = self.key
        obj[PROP_NAME] = node.name
        obj[PROP_NODE] = node.id
        obj.rotation_mode = "XYZ"
        self.objects[node.id] = obj
        return obj

    def _remove(self, node_id, world):
        self._applied.pop(node_id, None)
        obj = self.objects.pop(node_id, None)
        if obj is None:
            return
        ext = getattr(world, "external", {}).pop(node_id, None)
        try:
            if ext is not None:
                self._give_back(world, obj)
            else:
                bpy.data.objects.remove(obj)
        except ReferenceError:
            pass

    def _give_back(self, world, obj):
        orig = world.original.pop(obj.name, None)
        if orig is not None:
            obj.location, obj.rotation_euler, obj.scale = orig[0], orig[1], orig[2]
            obj.hide_viewport, obj.hide_render = orig[3], orig[4]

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
                self._object_for(world, node)
            for node in world.nodes():
                self._parent(world, node)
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
        if not dirty:
            return
        nodes = world._nodes
        objects = self.objects
        applied = self._applied
        vis_changed = []
        for nid in dirty:
            node = nodes.get(nid)
            obj = objects.get(nid)
            if node is None or obj is None:
                continue
            last = applied.get(nid)
            if last is None:
                last = applied[nid] = [None, None, None, None, None]
            # only what changed goes through RNA: property writes are the cost
            if node.loc != last[0]:
                obj.location = last[0] = node.loc
            if node.rot != last[1]:
                obj.rotation_euler = last[1] = node.rot
            if node.scale != last[2]:
                obj.scale = last[2] = node.scale
            if node.visible != last[3]:
                last[3] = node.visible
                vis_changed.append(node)
            if node.color != last[4]:
                last[4] = c = node.color
                if node.kind != JOINT:
                    obj.color = (c[0], c[1], c[2], 1.0)
        for node in vis_changed:
            for sub in node.walk():
                o = objects.get(sub.id)
                if o is None:
                    continue
                hide = not world.effective_visible(sub)
                if o.hide_viewport != hide:
                    o.hide_viewport = hide
                    o.hide_render = hide

    def _parent(self, world, node):
        obj = self.objects.get(node.id)
        if obj is None:
            return
        parent = self.objects.get(node.parent.id) if node.parent is not None else None
        if obj.parent is not parent:
            obj.parent = parent
            obj.matrix_parent_inverse.identity()

    # ------------------------------------------------------------ release
    def release(self, world=None, remove=True):
        """Give the user's adopted objects back; remove ours if ``remove``."""
        for nid, obj in list(self.objects.items()):
            ext = world.external.get(nid) if world is not None and hasattr(world, "external") else None
            try:
                if ext is not None:
                    self._give_back(world, obj)
                elif remove:
                    bpy.data.objects.remove(obj)
            except ReferenceError:
                pass
        self.objects.clear()
        self._applied.clear()
        if remove:
            for obj in list(self.collection.objects):
                if obj.get(PROP_PROGRAM) == self.key:
                    bpy.data.objects.remove(obj)
            try:
                if not self.collection.objects and not self.collection.children:
                    bpy.data.collections.remove(self.collection)
            except ReferenceError:
                pass
            for me in list(bpy.data.meshes):
                if PROP_SHAPE in me and me.users == 0:
                    bpy.data.meshes.remove(me)
