"""Progress of long work (baking, exporting, rendering): one interface, two faces.

A *progress* is any object with ``step(done)`` and ``end()``. Long loops take
one (or None) and call ``step`` with the number of items done so far.
:class:`TerminalBar` draws a bar on a terminal::

    script: rendering [##########..........] 12/24

redrawn in place (``\\r``) on a TTY; on anything else it writes nothing, so
logs and pipes stay clean. Inside Blender's UI, script_addon/bridge/progress.py
gives the same interface over ``wm.progress_begin/update/end``.
"""

from __future__ import annotations

import sys

WIDTH = 24


def bar_text(label, done, total, width=WIDTH) -> str:
    """``"label [####....] done/total"`` (done clamped to 0..total)."""
    total = max(int(total), 1)
    done = min(max(int(done), 0), total)
    filled = round(width * done / total)
    return f"{label} [{'#' * filled}{'.' * (width - filled)}] {done}/{total}"


class TerminalBar:
    """A progress bar on ``stream`` (standard error by default), TTYs only."""

    def __init__(self, label, total, stream=None):
        self.label = label
        self.total = max(int(total), 1)
        self.stream = stream if stream is not None else sys.stderr
        isatty = getattr(self.stream, "isatty", None)
        self.live = bool(isatty and isatty())
        self.done = 0
        self._shown = False

    def step(self, done):
        self.done = done
        if self.live:
            self.stream.write("\r" + bar_text(self.label, done, self.total))
            self.stream.flush()
            self._shown = True

    def end(self):
        if self._shown:
            self.stream.write("\n")
            self.stream.flush()
            self._shown = False


class NoProgress:
    """Progress that shows nothing."""

    def step(self, done):
        pass

    def end(self):
        pass
