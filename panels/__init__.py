"""Blender panels (and menus) of Script, one module per family.

A family module ``panels/NAME.py`` defines ``classes``, a tuple of
``bpy.types.Panel`` / ``Menu`` / ``UIList`` classes in registration order
(parents before sub-panels), and may define ``register()`` /
``unregister()`` hooks (see ``script_addon.bridge`` for the protocol). To add
a family, write the module and add its name to ``MODULES``.
"""

import importlib

from ..script_addon import bridge

#: Family modules in registration order (e.g. "text_editor").
MODULES: tuple[str, ...] = ("text", "controls", "graph")

_modules = [importlib.import_module("." + name, __name__) for name in MODULES]


def register() -> None:
    bridge.register_modules(_modules)


def unregister() -> None:
    bridge.unregister_modules(_modules)
