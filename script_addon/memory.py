"""Memory and disk budgets: accounting where a program allocates.

A Script program can only grow memory through a few things: the marks of its
tracks, the instances of its event trees, the nodes of its object world, the
lines on its display's screen, the output it keeps (Blender's log), its
arrays and its strings. Each of those places tells the session's
:class:`Budget` how many bytes it holds (``hold(key, nbytes, what)``, an
estimate per item, not a measurement), and the budget refuses, with a Script
error at the call that asked for more, once the total would pass its limit.

What has no owner to say when it is given back (a function's or a script's
local array, a string a built-in made, a message) is ``keep(obj, nbytes,
what)``: it counts while anything still refers to ``obj``. The budget holds
it in a table and sweeps the table (CPython's reference count: an object only
the table refers to is dead) when what it counts would pass the limit and
whenever what was kept since the last sweep reaches what survived it, so the
sweeps cost a constant per kept object. Strings shorter than
:data:`STRING_MIN` characters are not kept: the element or slot that holds
one is counted already. No process limit is set, so exceeding the
budget never kills Blender: the program stops with an error, and Blender goes
on.

The display's output to disk has a budget of its own (``--output-limit``):
the bytes every frame writes are counted before it is written.

Sizes on the command line and in the preferences: a whole number of bytes,
or with a suffix ``K``, ``M``, ``G`` (powers of 1024); ``0`` means no limit.
"""

from __future__ import annotations

import re
import sys

from .errors import ScriptRuntimeError

GiB = 1 << 30
DEFAULT_MEMORY = GiB        # what a program's tracks, events, objects, screen hold
DEFAULT_OUTPUT = GiB        # what its display writes to disk

MARK_BYTES = 96             # one track mark, plus 8 per value
INSTANCE_BYTES = 256        # one script instance, plus 16 per memory slot
NODE_BYTES = 1024           # one object node (matrices, names, events)
SEGMENT_BYTES = 64          # one line on the display's screen
ELEMENT_BYTES = 80          # one element of an array (a dict entry and its value)
STRING_MIN = 256            # characters: a shorter string counts as part of its holder
SWEEP_MIN = 4 << 20         # kept bytes between sweeps of the kept objects, at least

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

    def __init__(self, limit=DEFAULT_MEMORY, hint="raise it with --memory"):
        self.limit = int(limit or 0)
        self.hint = hint or "raise it with --memory"
        self.used = 0
        self.events = 0
        self._held = {}
        self.kept = 0               # bytes of the kept objects (keep)
        self._kept = {}             # id -> (object, bytes)
        self._since = 0             # bytes kept since the last sweep
        self._next_sweep = SWEEP_MIN

    def error(self, what):
        if not isinstance(what, str):
            what = f"track '{what.name}'"
        return ScriptRuntimeError(f"memory budget of {format_size(self.limit)} exceeded "
                                  f"by {what} ({self.hint})")

    def hold(self, key, nbytes, what):
        """``key`` now holds ``nbytes`` (more or fewer than before)."""
        old = self._held.get(key, 0)
        if nbytes > old and self.limit and self.used - old + nbytes > self.limit:
            self.sweep()
            if self.used - old + nbytes > self.limit:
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
            self.sweep()
            if self.used + nbytes > self.limit:
                raise self.error(f"starting script {name}")
        self.used += nbytes
        self.events += nbytes

    def stopped(self, nbytes):
        """Instances of ``nbytes`` in all were stopped."""
        self.used -= nbytes
        self.events -= nbytes

    def set_events(self, nbytes):
        """The live instances hold ``nbytes`` (after a checkpoint is restored)."""
        self.used += nbytes - self.events
        self.events = nbytes

    def held(self, key) -> int:
        return self._held.get(key, 0)

    def keep(self, obj, nbytes, what=None):
        """``obj`` (``nbytes``) is new: it counts while anything refers to it
        (``what`` None: whatever the limit, as ``set``)."""
        kept = self._kept
        if id(obj) in kept:
            return obj
        if what is not None and self.limit and self.used + nbytes > self.limit:
            self.need(nbytes, what)
        kept[id(obj)] = (obj, nbytes)
        self.used += nbytes
        self.kept += nbytes
        self._since += nbytes
        if self._since >= self._next_sweep:
            self.sweep()
        return obj

    def need(self, nbytes, what):
        """Refuse, before it is made, what would pass the limit (after a sweep)."""
        if self.limit and self.used + nbytes > self.limit:
            self.sweep()
            if self.used + nbytes > self.limit:
                raise self.error(what)

    def keep_string(self, s, what):
        """``keep`` for a string a built-in made (a short one is not counted)."""
        if s.__class__ is str and len(s) >= STRING_MIN:
            self.keep(s, sys.getsizeof(s), what)
        return s

    def sweep(self):
        """Forget the kept objects nothing else refers to any more."""
        kept = self._kept
        dead = [k for k, (obj, _n) in kept.items() if sys.getrefcount(obj) <= _DEAD]
        freed = 0
        for k in dead:
            freed += kept.pop(k)[1]
        self.used -= freed
        self.kept -= freed
        self._since = 0
        self._next_sweep = max(SWEEP_MIN, self.kept)


def _dead_refcount():
    """The reference count :meth:`Budget.sweep` sees of an object only its table holds."""
    kept = {0: (object(), 0)}
    return [sys.getrefcount(obj) for _k, (obj, _n) in kept.items()][0]


_DEAD = _dead_refcount()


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


def dict_bytes(d) -> int:
    """An array value (nested dicts of one shape): what ``array_bytes`` counted."""
    n = 1
    while d.__class__ is dict and d:
        n *= len(d)
        d = next(iter(d.values()))
    return n * ELEMENT_BYTES


def track_bytes(track) -> int:
    n = len(track)
    return n * (MARK_BYTES + 8 * max(1, track.nvalues)) if n else 0


def strings_kept(fn, budget, name):
    """The built-in ``fn`` (it returns strings) with its long results kept by ``budget``."""
    keep, size = budget.keep, sys.getsizeof
    what = f"the string {name}() made"

    def call(*args):
        s = fn(*args)
        if s.__class__ is str and len(s) >= STRING_MIN:
            keep(s, size(s), what)
        return s
    call.__name__ = name
    return call


def arrays_kept(make, budget):
    """``make(dims, default)`` (a local array) counted by ``budget`` while it lives."""
    need, keep = budget.need, budget.keep

    def array(dims, default):
        nbytes = array_bytes(dims)
        what = f"a local array of {nbytes // ELEMENT_BYTES} elements"
        need(nbytes, what)
        return keep(make(dims, default), nbytes, what)
    return array
