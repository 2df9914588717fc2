"""Free-format attributes of primitives (SPEC §17): the ``NAME value...``
lines of a ``.prm`` file, read by the ``objattr`` / ``objattrs`` built-ins.

A node's ``attrs`` maps an attribute to the tuple of its value strings as
written (quoted strings without their quotes). Pure: no bpy.
"""

from __future__ import annotations

import math

from ..errors import ScriptRuntimeError
from ..formats.lexer import is_number


def values_of(node, attr) -> tuple:
    """The value strings of ``attr`` of ``node``; a missing one is an error."""
    vals = node.attrs.get(attr)
    if vals is None:
        if node.kind != "prim":
            raise ScriptRuntimeError(f"'{node.name}' is a joint: attributes belong "
                                     f"to primitives (their .prm files)")
        have = ", ".join(sorted(node.attrs)) or "none"
        raise ScriptRuntimeError(f"'{node.name}' has no attribute '{attr}' "
                                 f"(it has: {have})")
    return vals


def number(node, attr, i=0.0) -> float:
    """Value ``i`` (default 0) of ``attr`` as a real."""
    vals = values_of(node, attr)
    if not vals:
        raise ScriptRuntimeError(f"attribute '{attr}' of '{node.name}' has no values")
    if not float(i).is_integer() or not 0 <= i < len(vals):
        raise ScriptRuntimeError(f"attribute '{attr}' of '{node.name}' has "
                                 f"{len(vals)} value{'s' if len(vals) != 1 else ''}: "
                                 f"index {i:g} is not in 0..{len(vals) - 1}")
    text = vals[int(i)]
    if not is_number(text):
        raise ScriptRuntimeError(f"value {int(i)} of attribute '{attr}' of "
                                 f"'{node.name}' is '{text}', not a number "
                                 f"(objattrs reads it as text)")
    v = float(text)
    if not math.isfinite(v):
        raise ScriptRuntimeError(f"attribute '{attr}' of '{node.name}' is not finite")
    return v


def text(node, attr) -> str:
    """The attribute's values as one string, separated by single blanks."""
    return " ".join(values_of(node, attr))
