"""Blender data shared by the mirrored objects: the custom-property names
every Script object carries, one mesh per shape file and the one colour
material. Touches bpy; knows nothing of the World's structure.
"""

from __future__ import annotations

import os

import bpy

PROP_PROGRAM = "script_program"
PROP_NAME = "script_name"
PROP_NODE = "script_node"
PROP_SHAPE = "script_shape"
PROP_ADOPTED = "script_adopted"
PROP_BAKED = "script_baked"
MATERIAL = "Script Object Color"


def _alive(ref):
    """``ref`` if it still refers to a Blender data-block, else None."""
    if ref is None:
        return None
    try:
        ref.name
    except ReferenceError:
        return None
    return ref


def object_color_material():
    """One shared material whose base colour is the object's colour."""
    mat = bpy.data.materials.get(MATERIAL)
    if mat is not None:
        return mat
    mat = bpy.data.materials.new(MATERIAL)
    if mat.node_tree is None:       # Blender 4.x: node trees are opt-in
        mat.use_nodes = True
    tree = mat.node_tree
    bsdf = next((n for n in tree.nodes if n.type == "BSDF_PRINCIPLED"), None)
    if bsdf is not None:
        info = tree.nodes.new("ShaderNodeObjectInfo")
        tree.links.new(info.outputs["Color"], bsdf.inputs["Base Color"])
    return mat


def _remove_orphan_meshes():
    for me in list(bpy.data.meshes):
        if PROP_SHAPE in me and me.users == 0:
            bpy.data.meshes.remove(me)


def shape_key(shape):
    """The identity of a shape's mesh: its file, or the shape object."""
    return shape.path or f"shape-{id(shape)}"



def shape_mesh(shape, cache):
    """The mesh of ``shape`` (one per shape file), made the first time;
    ``cache`` maps shape keys to meshes."""
    key = shape_key(shape)
    me = _alive(cache.get(key))
    if me is not None:
        return me
    for me in bpy.data.meshes:
        if me.get(PROP_SHAPE) == key:
            cache[key] = me
            return me
    me = bpy.data.meshes.new(os.path.splitext(os.path.basename(key))[0] or "shape")
    me.from_pydata([tuple(v) for v in shape.vertices], [],
                   [tuple(p) for p in shape.polygons])
    me.update()
    me[PROP_SHAPE] = key
    me.materials.append(object_color_material())
    cache[key] = me
    return me
