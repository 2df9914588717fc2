"""Progress inside Blender: the window manager's progress cursor, or a terminal bar.

:func:`progress` returns an object with ``step(done)`` / ``end()`` (see
script_addon/runtime/progress.py): in Blender's UI it drives
``wm.progress_begin/update/end`` (the cursor shows the percentage); in
background mode (``blender -b``, the ``bpy`` module) it is a
:class:`~script_addon.runtime.progress.TerminalBar` on standard error.
"""

from __future__ import annotations

import bpy

from ..runtime.progress import TerminalBar


class WindowProgress:
    """``wm.progress_*`` over ``total`` steps."""

    def __init__(self, wm, total):
        self.wm = wm
        self.total = max(int(total), 1)
        self.done = 0
        wm.progress_begin(0, self.total)

    def step(self, done):
        self.done = done
        self.wm.progress_update(min(max(int(done), 0), self.total))

    def end(self):
        self.wm.progress_end()


def progress(label, total, stream=None):
    """A progress for ``total`` steps of the work ``label`` (see module doc)."""
    wm = getattr(bpy.context, "window_manager", None)
    if not bpy.app.background and wm is not None:
        return WindowProgress(wm, total)
    return TerminalBar(f"script: {label}", total, stream)
