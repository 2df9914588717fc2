"""File > Import > Script Object (.obj/.prm/.shp).

Reads a Script compound object (``.obj``), primitive (``.prm``) or bare
shape (``.shp``) with the same pure readers ``ldobj`` uses, builds it in a
pure :class:`~script_addon.scene.model.World` and lets a
:class:`~script_addon.bridge.mirror.Mirror` make the Blender hierarchy:
joints as empties, primitives as meshes (one mesh per shape file, shared),
parented, with their local transforms, in a collection of their own named
after the file. A ``.shp`` alone becomes one mesh object.

The file is read completely before anything is made in Blender, so a
malformed file (or a Wavefront OBJ, which is refused with a message saying
so) is reported as ``FILE:LINE:COL: error: ...`` and leaves nothing behind.
The imported objects then belong to the user: they carry their Script name
(``script_name``) but no program key, so a script may name (adopt) them like
any other object of the scene.

Failures are reported through ``operators/reporting.py``.
"""

from __future__ import annotations

import os
import uuid

import bpy
from bpy.props import StringProperty
from bpy_extras.io_utils import ImportHelper

from ..script_addon.bridge.mirror import PROP_NODE, PROP_PROGRAM, PROP_SHAPE, Mirror
from ..script_addon.bridge.i18n import rpt
from ..script_addon.errors import ScriptError
from ..script_addon.formats import DEFAULT_COLOR, PrimData, read_shp
from ..script_addon.scene.model import World
from .reporting import attempt

EXTENSIONS = (".obj", ".prm", ".shp")


def read_world(path):
    """A pure World holding the object of ``path``; raises ScriptError."""
    ext = os.path.splitext(path)[1].lower()
    world = World()
    if ext == ".shp":
        name = os.path.splitext(os.path.basename(path))[0] or "shape"
        world.add_primitive(name, PrimData(read_shp(path), DEFAULT_COLOR, path=path),
                            source=path)
    elif ext in (".obj", ".prm"):
        world.load_file(path, None, ext)
    else:
        raise ScriptError(f"'{os.path.basename(path)}' is not a Script object file "
                          f"(expected .obj, .prm or .shp)", path)
    return world


def import_file(path, scene, view_layer=None):
    """Import ``path`` into ``scene``; returns the top Blender object."""
    path = os.path.abspath(path)
    world = read_world(path)               # every error is raised here
    top = world.roots()[0]
    name = os.path.splitext(os.path.basename(path))[0]
    mirror = Mirror(f"import:{uuid.uuid4().hex}", scene, collection_name=name)
    try:
        mirror.sync(world, full=True)
    except BaseException:
        mirror.release(world, remove=True)   # nothing half-made stays behind
        raise
    # the objects are the user's now: no program owns them
    coll = mirror.collection
    del coll[PROP_PROGRAM]
    meshes = set()
    for obj in mirror.objects.values():
        for prop in (PROP_PROGRAM, PROP_NODE):
            if prop in obj:
                del obj[prop]
        if obj.data is not None:
            meshes.add(obj.data)
    for me in meshes:
        if PROP_SHAPE in me:
            del me[PROP_SHAPE]
    top_obj = mirror.objects[top.id]
    if view_layer is not None:
        view_layer.update()                # the new collection's objects join the layer
        for obj in view_layer.objects:
            if obj.select_get(view_layer=view_layer):
                obj.select_set(False, view_layer=view_layer)
        for obj in mirror.objects.values():
            if view_layer.objects.get(obj.name) is not None:
                obj.select_set(True, view_layer=view_layer)
        if view_layer.objects.get(top_obj.name) is not None:
            view_layer.objects.active = top_obj
    return top_obj


class SCRIPT_ANIM_OT_import_object(bpy.types.Operator, ImportHelper):
    """Import a Script compound object (.obj), primitive (.prm) or shape (.shp)"""

    bl_idname = "script_anim.import_object"
    bl_label = "Import Script Object"
    bl_options = {"REGISTER", "UNDO"}

    filename_ext = ".obj"
    filter_glob: StringProperty(default="*.obj;*.prm;*.shp", options={"HIDDEN"})

    def execute(self, context):
        path = bpy.path.abspath(self.filepath)
        ok, top = attempt(self, import_file, path, context.scene, context.view_layer)
        if not ok:
            return {"CANCELLED"}
        self.report({"INFO"}, rpt("Imported '%s' from %s") % (top.name, os.path.basename(path)))
        return {"FINISHED"}


def menu_func_import(self, context):
    self.layout.operator(SCRIPT_ANIM_OT_import_object.bl_idname,
                         text="Script Object (.obj/.prm/.shp)")


classes = (SCRIPT_ANIM_OT_import_object,)


def register():
    bpy.types.TOPBAR_MT_file_import.append(menu_func_import)


def unregister():
    bpy.types.TOPBAR_MT_file_import.remove(menu_func_import)
