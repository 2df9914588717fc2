"""Object built-ins (SPEC section 8): load, delete, alias, copy, group,
attach, detach, set and get; the free attributes of primitives (SPEC §17).
Each one calls ``rt.world`` (a
:class:`~script_addon.scene.model.World`); ``displayobj`` lives with the
display built-ins."""

from __future__ import annotations

from ..errors import ScriptRuntimeError
from ..scene import attributes
from ..memory import NODE_BYTES
from ..scene.ik import ikchain as solve_chain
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
         "rz rxyz sx sy sz sxyz visible color (clamped into the object's bounds).",
         GROUP)
def setobj(rt, name, param, *values):
    return rt.world.setobj(name, param, *values)


@builtin("getobj", "s s", "The value of a single-valued object parameter: px py "
         "pz rx ry rz sx sy sz visible.", GROUP)
def getobj(rt, name, param):
    return float(rt.world.getobj(name, param))


_TRIPLES = {"pxyz": "loc", "rxyz": "rot", "sxyz": "scale", "color": "color"}


@builtin("getobjv", "s s", "A three-valued object parameter as a vector: pxyz rxyz "
         "sxyz color, or wpxyz (the world position of the object's origin).", GROUP,
         returns="v", reserved=False)
def getobjv(rt, name, param):
    world = rt.world
    if param == "wpxyz":
        m = world.world_matrix(name)
        return (float(m[0][3]), float(m[1][3]), float(m[2][3]))
    attr = _TRIPLES.get(param)
    if attr is None:
        raise ScriptRuntimeError(f"getobjv returns a vector: use pxyz, rxyz, sxyz, color "
                                 f"or wpxyz, not '{param}'")
    node = world.lookup(name)
    a, b, c = getattr(node, attr)
    return (float(a), float(b), float(c))


@builtin("objattr", "s s r?", "Value I (default 0) of the free attribute ATTR of a "
         "primitive's .prm file, as a real.", GROUP, reserved=False)
def objattr(rt, name, attr, i=0.0):
    return attributes.number(rt.world.lookup(name), attr, i)


@builtin("objattrs", "s s", "The text of the free attribute ATTR of a primitive's "
         ".prm file (its values separated by blanks).", GROUP, returns="s", reserved=False)
def objattrs(rt, name, attr):
    return attributes.text(rt.world.lookup(name), attr)


@builtin("ikchain", "s s a a? a? a?", "ikchain(root, effector, goal [, iterations]) "
         "(goal a vector or three reals): turn the free rotation axes of the joints "
         "from ROOT down to EFFECTOR, within their bounds, so that the effector's "
         "origin approaches the goal (damped least squares, at most ITERATIONS "
         "steps, default 100); the remaining distance.", GROUP, reserved=False)
def ikchain(rt, root, effector, *args):
    if args and isinstance(args[0], tuple):
        goal, rest = args[0], args[1:]
    else:
        goal, rest = args[:3], args[3:]
    if len(goal) != 3 or len(rest) > 1 or not all(
            isinstance(v, float) for v in (*goal, *rest)):
        raise ScriptRuntimeError("ikchain takes (root, effector, goal [, iterations]) "
                                 "with the goal a vector or three reals")
    return solve_chain(rt.world, root, effector, goal, *rest)
