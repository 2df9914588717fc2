"""A checkpoint of a running program: the :class:`Snapshot` type and what it weighs.

Owns the shape of a snapshot (``Runtime.snapshot()`` makes one,
``Runtime.restore(snap)`` goes back to it) and the methods through which a
host patches one (``track``, ``edit_track``: a Graph Editor edit applied to
every checkpoint's copy of the track), and :func:`deep_size`, the estimate
of the bytes it holds. It copies nothing itself and must not know the
generated names' prefixes (``lang/names.py`` and ``runtime/data.py`` do).

What a snapshot holds: deep copies of the Script variables (by their
generated names, as the runtime's namespace keeps them), of the top levels
bound to the timeline (each with its play's whole event tree: every
``Instance`` and whatever state it carries, its rate and its messages, copied
by ``Instance.__deepcopy__``), of the viewing state and of the program's
clock (``frame()`` and the program rate, ``runtime/clock.py``), and the
world's own snapshot. A new piece of per-instance state is copied with the tree when
``Instance.__deepcopy__`` copies it; a new piece of runtime state gets a
field here, filled in ``Runtime.snapshot`` and put back in
``Runtime.restore``.
"""

from __future__ import annotations

import sys
import types

from ..formats import CompoundData, PrimData
from ..formats.shp import ShapeData
from . import data
from . import events
from .events import ScriptDef

#: What a snapshot shares with the live program and other snapshots (code,
#: definitions, the shapes of loaded objects): not counted in its size.
_SHARED = (types.FunctionType, types.MethodType, types.BuiltinFunctionType, types.CodeType,
           types.ModuleType, type, ScriptDef, ShapeData, PrimData, CompoundData)
_CONTAINERS = (dict, list, tuple, set, frozenset)


class Snapshot:
    """One checkpoint of a :class:`.interp.Runtime` (see the module docstring)."""

    __slots__ = ("variables", "tops", "view", "world", "clock", "_nbytes")

    def __init__(self, variables, tops, view, world, clock=None):
        self.variables = variables   # generated name -> copied value
        self.tops = tops             # [TopLevel]: where each top level stands, its tree
        self.view = view             # the viewing state
        self.world = world           # the world's own snapshot (or None)
        self.clock = clock           # the program's Clock (frame(), program rate)
        self._nbytes = None

    def track(self, name):
        """The snapshot's copy of track ``name`` (``px``, or ``tr[1]`` of a
        track array), or None."""
        try:
            value = data.track_named(self.variables, name)
        except (TypeError, AttributeError, KeyError):
            return None
        return value if hasattr(value, "assign") else None

    def edit_track(self, name, apply, live=None):
        """Call ``apply(copy)`` on the snapshot's copy of track ``name`` (unless
        that copy is the ``live`` track itself); True if there was one."""
        copy = self.track(name)
        if copy is None or copy is live:
            return False
        before = deep_size(copy) if self._nbytes is not None else 0
        apply(copy)
        if self._nbytes is not None:      # weigh the track again, not the whole
            self._nbytes += deep_size(copy) - before
        return True

    @property
    def nbytes(self):
        """An estimate of the bytes the snapshot holds (:func:`deep_size`;
        immutable values it shares with the live program are counted too, so
        it errs on the high side)."""
        if self._nbytes is None:
            self._nbytes = deep_size((self.variables, self.tops, self.view, self.clock, self.world))
        return self._nbytes


def keep_live_tracks(variables, namespace):
    """Before a restore: tracks keep their identity (a Blender track is its
    F-curves), so each live track of ``namespace`` takes its copy's marks in
    ``variables``, and the copy maps to the live track in the returned memo
    (references to it stay references)."""
    memo = {}
    for key, value in variables.items():
        live = namespace.get(key)
        pairs = zip(data.tracks_in(value), data.tracks_in(live)) \
            if value.__class__ is dict else [(value, live)]
        for value, live in pairs:      # a track, or the tracks of a track array
            if value is not live and hasattr(value, "assign") and hasattr(live, "assign"):
                if live.marks() != value.marks() or live.nvalues != value.nvalues:
                    live.assign(value)
                memo[id(value)] = live
    return memo


def prime_copies(variables, roots, memo):
    """Fast copies of the plain arrays of globals and script memories."""
    values = list(variables.values())
    for root in roots:
        for inst, _ in events.walk(root):
            values.extend(inst.m)
    data.prime_copies(values, memo)


#: Containers longer than this are weighed by an even sample of their items.
SAMPLE = 32


def deep_size(root):
    """An estimate of the bytes of ``root`` and of everything it reaches,
    each object once (``sys.getsizeof``; numpy arrays by their buffers),
    without recursion; code, functions, script definitions and shapes are
    shared, not counted. A container of more than :data:`SAMPLE` items is
    weighed by an even sample of them, scaled up (a world of 1,000 objects
    costs as much to weigh as one of 32), so weighing a checkpoint costs
    about what taking it does."""
    seen = set()
    stack = [(root, 1.0)]
    total = 0.0
    getsizeof = sys.getsizeof
    while stack:
        obj, weight = stack.pop()
        i = id(obj)
        if i in seen or isinstance(obj, _SHARED):
            continue
        seen.add(i)
        cls = obj.__class__
        if cls is float or cls is str or cls is int or cls is bool or obj is None:
            total += weight * getsizeof(obj)
            continue
        nbytes = getattr(obj, "nbytes", None)
        if cls.__module__ == "numpy" and isinstance(nbytes, int):
            total += weight * (getsizeof(obj) if getattr(obj, "base", None) is None else nbytes)
            continue
        total += weight * getsizeof(obj)
        if isinstance(obj, dict):
            items = list(obj.keys()) + list(obj.values())
        elif isinstance(obj, _CONTAINERS):
            items = obj if cls is list or cls is tuple else list(obj)
        else:
            items = []
            d = getattr(obj, "__dict__", None)
            if d is not None:
                items.append(d)
            for c in cls.__mro__:
                for k in c.__dict__.get("__slots__", ()):
                    v = getattr(obj, k, None)
                    if v is not None:
                        items.append(v)
        n = len(items)
        if n > SAMPLE:
            step = n / SAMPLE
            w = weight * n / SAMPLE
            stack.extend((items[int(j * step)], w) for j in range(SAMPLE))
        else:
            stack.extend((item, weight) for item in items)
    return int(total)
