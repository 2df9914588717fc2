"""Script for Blender: Luiz Velho's animation language Script as an extension.

This file only registers. The language runtime is ``script_addon`` (no bpy);
``script_addon.bridge`` connects it to Blender; ``operators`` and ``panels``
are the user interface. See docs/architecture.md.
"""

from . import operators, panels
from .script_addon import bridge

# Registered in this order (bridge.register(), operators.register(),
# panels.register()) and unregistered in reverse. All or nothing: if one part
# fails to register, the parts already registered are unregistered again.
_PARTS = (bridge, operators, panels)


def register():
    bridge.register_modules(_PARTS)


def unregister():
    bridge.unregister_modules(_PARTS)
