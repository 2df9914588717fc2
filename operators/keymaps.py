"""The add-on's key map items: added on register, removed on unregister.

Each operator family that binds a key keeps a :class:`Keymaps` and calls
``add`` from its ``register()`` and ``remove_all`` from its ``unregister()``.
In background mode (the bpy module, ``blender -b``) there is no add-on key
configuration, so nothing is added.
"""

from __future__ import annotations

import bpy


class Keymaps:
    """The key map items one operator family added."""

    def __init__(self):
        self.items = []

    def add(self, keymap, space_type, idname, key, value="PRESS", **modifiers):
        """Bind ``key`` in the key map ``keymap`` to the operator ``idname``."""
        kc = bpy.context.window_manager.keyconfigs.addon
        if kc is None:            # background mode: no key configurations
            return None
        km = kc.keymaps.new(name=keymap, space_type=space_type)
        kmi = km.keymap_items.new(idname, key, value, **modifiers)
        self.items.append((km, kmi))
        return kmi

    def remove_all(self):
        for km, kmi in self.items:
            try:
                km.keymap_items.remove(kmi)
            except (ReferenceError, RuntimeError):
                pass
        self.items.clear()
