"""Blender operators of Script, one module per family.

A family module ``operators/NAME.py`` defines ``classes``, a tuple of
``bpy.types.Operator`` (and helper) classes in registration order, and may
define ``register()`` / ``unregister()`` hooks for menu entries or key maps
(see ``script_addon.bridge`` for the protocol). To add a family, write the
module and add its name to ``MODULES``: nothing else changes.
"""

import importlib

from ..script_addon import bridge

#: Family modules in registration order (e.g. "run", "export").
MODULES: tuple[str, ...] = ("io_export", "preferences", "run", "controls", "io_import", "bake", "tracks", "io_trk",
                            "overlay")

_modules = [importlib.import_module("." + name, __name__) for name in MODULES]


def register() -> None:
    bridge.register_modules(_modules)


def unregister() -> None:
    bridge.unregister_modules(_modules)
