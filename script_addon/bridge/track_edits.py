"""An edit of a track's marks, as the session needs to know it, and whether one is under way.

Owns :class:`Edit` (the difference between two mark lists: which keys
changed, from which track time the curve changed, how to apply the same
edit to a checkpoint's copy of the track), :func:`first_cycle` (how many
cycles' checkpoints an edit leaves valid) and :func:`transforming` (a modal
Graph Editor edit is running: edits are taken in when it ends). It touches
no F-curve and no session: the Session applies edits
(``Session.take_edits``).
"""

from __future__ import annotations

import math

import bpy


class TrackEditError(Exception):
    """A track command that cannot be done (the message says why)."""

# --------------------------------------------------------------------------
# An edit, as the session needs it


class Edit:
    """The difference between two mark lists (and manual-handle sets)."""

    def __init__(self, old, new, old_manual=None, new_manual=None, nvalues=None):
        om, nm = dict(old), dict(new)
        old_manual, new_manual = old_manual or {}, new_manual or {}
        self.new = list(new)
        self.nvalues = nvalues
        self.removed = [k for k in om if k not in nm]
        self.changed = {k: v for k, v in nm.items() if om.get(k) != v}
        self.handles = {k for k in set(old_manual) | set(new_manual)
                        if old_manual.get(k) != new_manual.get(k)}
        touched = set(self.removed) | set(self.changed) | self.handles
        if not touched:
            self.affected_from = math.inf
        else:
            keys = sorted(set(om) | set(nm))
            i = keys.index(min(touched))
            # a key's tangent depends on its neighbours: the spline changes from
            # two marks before the first changed one (holds before the first key)
            self.affected_from = keys[i - 2] if i >= 2 else -math.inf

    def __bool__(self):
        return self.affected_from != math.inf

    def apply_to(self, track):
        """Apply the edit to another copy of the track (a checkpoint's)."""
        marks = dict(track.marks())
        for k in self.removed:
            marks.pop(k, None)
        marks.update(self.changed)
        counts = {len(v) for v in marks.values()}
        if len(counts) > 1:
            track.replace_all(self.new, self.nvalues)
            return
        n = counts.pop() if counts else self.nvalues
        track.replace_all(marks.items(), n)



def first_cycle(track, edit):
    """The number of cycles whose checkpoints stay valid after ``edit``.

    Key ``k`` of a track that is read at a cycle's own ``t`` (or up to
    ``track.reach`` frames ahead of it) is first read in cycle ``k - reach +
    1``; a track a tk* query read while playing may be read anywhere (0)."""
    if track.queried:
        return 0
    x = edit.affected_from - max(0.0, track.reach)
    if not math.isfinite(x):
        return 0
    return max(0, math.floor(x))



# --------------------------------------------------------------------------
# Modal edits (bridge/handlers.py takes edits in when none is running)


_MODAL = ("TRANSFORM_OT", "GRAPH_OT", "ACTION_OT", "ANIM_OT", "transform.", "graph.")


def transforming():
    """Whether a modal edit (a Graph Editor transform, a slider) is running:
    edits are taken in when it ends."""
    wm = getattr(bpy.context, "window_manager", None)
    for win in getattr(wm, "windows", ()):
        for op in getattr(win, "modal_operators", ()):
            if op.bl_idname.startswith(_MODAL):
                return True
    return False
