"""The ``none`` display: accepts every display call and draws nothing.

It still counts frames and keeps the protocol (clipping, close flushing), so a
program behaves the same with or without a display.
"""

from __future__ import annotations

from .base import Device


class NullDevice(Device):
    """A device without output."""

    kind = "none"

    def _draw(self, segs, colors=None):
        self.lines_drawn = getattr(self, "lines_drawn", 0) + len(segs)
