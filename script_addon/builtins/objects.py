"""Object built-ins (SPEC section 8): load, delete, alias, copy, group,
attach, detach, set and get. Each one calls ``rt.world`` (a
:class:`~script_addon.scene.model.World`); ``displayobj`` lives with the
display built-ins."""

from __future__ import annotations

from ..runtime.memory import NODE_BYTES
from .registry import builtin

GROUP = "objects"


def _hold(rt, what):
    """Tell the memory budget how many object nodes the world holds now."""
    memory = getattr(rt, "memory", None)
    if memory is not None:
        memory.hold("objects", len(rt.world) * NODE_BYTES, what)


@builtin("ldobj", "s", "Load a compound object NAME.obj (or a primitive NAME.prm); "
         "loading it again from the same file does nothing.", GROUP)
def ldobj(rt, name):
    rt.world.ldobj(name, rt.find_data)
    _hold(rt, f"loading '{name}'")
    return 0.0


@builtin("delobj", "s", "Delete an object and everything attached below it.", GROUP)
def delobj(rt, name):
    rt.world.delobj(name)
    _hold(rt, "")
    return 0.0


@builtin("aliasobj", "s s", "Give the object OLD the additional name NEW.", GROUP)
def aliasobj(rt, old, new):
    rt.world.aliasobj(old, new)
    return 0.0


@builtin("cpyobj", "s s", "Copy an object and its parts as a new object NEW "
         "(parts are named NEW.PART).", GROUP)
def cpyobj(rt, name, new):
    rt.world.cpyobj(name, new)
    _hold(rt, f"copying '{name}'")
    return 0.0


@builtin("groupobj", "s s+", "Create the joint JOINT at the origin with the "
         "given objects as its children.", GROUP)
def groupobj(rt, joint, *objs):
    rt.world.groupobj(joint, *objs)
    _hold(rt, f"the joint '{joint}'")
    return 0.0


@builtin("attachobj", "s s", "Attach OBJ to the joint JOINT, keeping its local "
         "transform.", GROUP)
def attachobj(rt, joint, obj):
    rt.world.attachobj(joint, obj)
    return 0.0


@builtin("detachobj", "s s", "Detach OBJ from the joint JOINT; it becomes a "
         "separate object.", GROUP)
def detachobj(rt, joint, obj):
    rt.world.detachobj(joint, obj)
    return 0.0


@builtin("setobj", "s s r*", "Set a parameter of an object: px py pz pxyz rx ry "
         "rz rxyz sx sy sz sxyz visible color.", GROUP)
def setobj(rt, name, param, *values):
    rt.world.setobj(name, param, *values)
    return 0.0


@builtin("getobj", "s s", "The value of a single-valued object parameter: px py "
         "pz rx ry rz sx sy sz visible.", GROUP)
def getobj(rt, name, param):
    return float(rt.world.getobj(name, param))
