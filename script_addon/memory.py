"""Memory and disk budgets: accounting where a program allocates.

A Script program can only grow memory through a few things: the marks of its
tracks, the instances of its event trees and the messages waiting for them, the nodes of its object world, the
lines on its display's screen and the output it keeps (Blender's log). Each
of those places tells the session's :class:`Budget` how many bytes it holds
(``hold(key, nbytes, what)``, an estimate per item, not a measurement), and
the budget refuses, with a Script error at the call that asked for more, once
the total would pass its limit. No process limit is set, so exceeding the
budget never kills Blender: the program stops with an error, and Blender goes
on.

The display's output to disk has a budget of its own (``--output-limit``):
the bytes every frame writes are counted before it is written.

Sizes on the command line and in the preferences: a whole number of bytes,
or with a suffix ``K``, ``M``, ``G`` (powers of 1024); ``0`` means no limit.
"""

from __future__ import annotations

import re

from .errors import ScriptRuntimeError

GiB = 1 << 30
DEFAULT_MEMORY = GiB        # what a program's tracks, events, objects, screen hold
DEFAULT_OUTPUT = GiB        # what its display writes to disk

MARK_BYTES = 96             # one track mark, plus 8 per value
INSTANCE_BYTES = 256        # one script instance, plus 16 per memory slot
MESSAGE_BYTES = 128         # one waiting message, plus 8 per value and 1 per tag character
NODE_BYTES = 1024           # one object node (matrices, names, events)
SEGMENT_BYTES = 64          # one line on the display's screen
ELEMENT_BYTES = 80          # one element of an array (a dict entry and its value)

_SIZE = re.compile(r"\s*(\d+(?:\.\d*)?)\s*([kKmMgGtT]?)(?:i?[bB])?\s*\Z")
_UNITS = {"": 1, "k": 1 << 10, "m": 1 << 20, "g": 1 << 30, "t": 1 << 40}


def parse_size(text) -> int:
    """``"512M"`` -> 536870912; raises ValueError for what is not a size."""
    m = _SIZE.match(str(text))
    if not m:
        raise ValueError(text)
    value = float(m.group(1)) * _UNITS[m.group(2).lower()]
    if value >= 1 << 62:
        raise ValueError(text)
    return int(value)


def format_size(n) -> str:
    for unit, size in (("GiB", 1 << 30), ("MiB", 1 << 20), ("KiB", 1 << 10)):
        if n >= size:
            return f"{n / size:g} {unit}"
    return f"{n} bytes"


class Budget:
    """Bytes held by the program, by what holds them; ``limit`` 0 is no limit.

    ``hold(key, nbytes, what)`` says what ``key`` holds now (tracks, objects,
    the display); ``start``/``stopped`` count event instances. ``what`` names
    the holder in the error: a string, or a track (its name is used)."""

    def __init__(self, limit=DEFAULT_MEMORY, option="--memory"):
        self.limit = int(limit or 0)
        self.option = option
        self.used = 0
        self.events = 0
        self._held = {}

    def error(self, what):
        if not isinstance(what, str):
            what = f"track '{what.name}'"
        return ScriptRuntimeError(f"memory budget of {format_size(self.limit)} exceeded "
                                  f"by {what} (raise it with {self.option})")

    def hold(self, key, nbytes, what):
        """``key`` now holds ``nbytes`` (more or fewer than before)."""
        old = self._held.get(key, 0)
        if nbytes > old and self.limit and self.used - old + nbytes > self.limit:
            raise self.error(what)
        self.used += nbytes - old
        self._held[key] = nbytes

    def set(self, key, nbytes):
        """``key`` holds ``nbytes``, whatever the limit (a restored checkpoint)."""
        self.used += nbytes - self._held.get(key, 0)
        self._held[key] = nbytes

    def start(self, nbytes, name):
        """A new instance of script ``name``, of ``nbytes``."""
        if self.limit and self.used + nbytes > self.limit:
            raise self.error(f"starting script {name}")
        self.used += nbytes
        self.events += nbytes

    def message(self, nbytes, what):
        """A message of ``nbytes`` waits for its receiver (counted with the
        instances: it dies with its receiver, or is freed when received)."""
        if self.limit and self.used + nbytes > self.limit:
            raise self.error(what)
        self.used += nbytes
        self.events += nbytes

    def stopped(self, nbytes):
        """Instances (or messages) of ``nbytes`` in all were stopped (received)."""
        self.used -= nbytes
        self.events -= nbytes

    def set_events(self, nbytes):
        """The live instances hold ``nbytes`` (after a checkpoint is restored)."""
        self.used += nbytes - self.events
        self.events = nbytes

    def held(self, key) -> int:
        return self._held.get(key, 0)


class OutputBudget:
    """Bytes the display has written to disk; ``limit`` 0 is no limit."""

    def __init__(self, limit=DEFAULT_OUTPUT):
        self.limit = int(limit or 0)
        self.written = 0

    def spend(self, nbytes):
        if self.limit and self.written + nbytes > self.limit:
            raise ScriptRuntimeError(
                f"display output limit of {format_size(self.limit)} reached: this frame "
                f"would write {nbytes} more bytes (raise it with --output-limit)")
        self.written += nbytes


def array_bytes(dims) -> int:
    """An array of sizes ``dims`` (a global's, at its declaration)."""
    n = 1
    for d in dims:
        n *= int(d or 0)
    return n * ELEMENT_BYTES


def track_bytes(track) -> int:
    n = len(track)
    return n * (MARK_BYTES + 8 * max(1, track.nvalues)) if n else 0
