"""The Track: a named, sorted list of marks ``(key, values)``.

A mark is a key (a finite float, the time in frames) and a tuple of float
values. Keys are unique and kept in increasing order. All marks of a track have
the same number of values.

Storage sits behind four primitives and a ``version``:

    ``_read()``                    -> (keys, values): sorted keys and the value
                                      tuples in the same order (read only)
    ``_write(key, values)``        insert the mark, or replace the one with that key
    ``_erase(key)``                remove the mark with that key (it exists)
    ``_write_all(keys, values, n)`` replace every mark (keys sorted, unique)
    ``version``                    a value that changes whenever the marks change
                                   (compared with ``==`` only; read on every
                                   ``spline()`` call, so it must be cheap)

Everything else (insert with checks, delete, prev/next/first/last, the
interpolators' caches) is written on top of them, so a Blender subclass can keep
the marks in F-curves (the single source of truth) by overriding just these.

Tracks compare by identity. ``copy()`` (and ``copy.deepcopy``) returns an
independent plain :class:`Track` with the same name and marks (a snapshot);
``assign(other)`` makes a track's marks equal to another's (restoring a
snapshot into the same track object).
"""

from __future__ import annotations

import math
from bisect import bisect_left, bisect_right

from ..errors import ScriptRuntimeError


def fmt_num(x: float) -> str:
    """A float as the messages and ``.trk`` files write it (shortest exact form)."""
    text = repr(float(x))
    return text[:-2] if text.endswith(".0") else text


def norm_key(key) -> float:
    """``key`` as a track key: a finite float, with -0.0 made 0.0."""
    key = float(key)
    if not math.isfinite(key):
        raise ScriptRuntimeError(f"key {fmt_num(key)} is not a finite number")
    return key + 0.0


class Track:
    """A named track of marks; see the module docstring for the storage contract."""

    def __init__(self, name, marks=(), nvalues=None):
        self.name = str(name)
        self._keys: list[float] = []
        self._vals: list[tuple] = []
        self._declared = nvalues      # value count of an empty track (from a file)
        self._version = 0
        self._cache = {}              # interpolators' derived data: what -> (version, data)
        marks = list(marks)
        if marks:
            self.replace_all(marks, nvalues)

    # ------------------------------------------------------------------
    # storage primitives (override these four and ``version`` together)

    @property
    def version(self):
        return self._version

    def _read(self):
        return self._keys, self._vals

    def _write(self, key, values):
        keys = self._keys
        i = bisect_left(keys, key)
        if i < len(keys) and keys[i] == key:
            self._vals[i] = values
        else:
            keys.insert(i, key)
            self._vals.insert(i, values)
        self._version += 1

    def _erase(self, key):
        i = bisect_left(self._keys, key)
        del self._keys[i]
        del self._vals[i]
        self._version += 1

    def _write_all(self, keys, values, nvalues):
        self._keys = list(keys)
        self._vals = list(values)
        self._declared = nvalues
        self._version += 1

    # ------------------------------------------------------------------
    # reading

    def __len__(self):
        return len(self._read()[0])

    def __bool__(self):
        return True     # a track is a thing, even when it holds no marks

    @property
    def nvalues(self) -> int:
        """Values per mark: that of the marks, or, for an empty track, the count
        its file declared or its last marks had (0 if never set)."""
        keys, vals = self._read()
        if vals:
            return len(vals[0])
        return self._declared or 0

    def keys(self) -> list:
        return list(self._read()[0])

    def marks(self) -> list:
        """All marks as ``[(key, values), ...]`` in key order."""
        keys, vals = self._read()
        return list(zip(keys, vals))

    def index_of(self, key):
        """Index of the mark with exactly ``key``, or None."""
        keys = self._read()[0]
        i = bisect_left(keys, key)
        if i < len(keys) and keys[i] == key:
            return i
        return None

    def values_at(self, key):
        """The value tuple of the mark at exactly ``key``, or None."""
        keys, vals = self._read()
        i = bisect_left(keys, key)
        if i < len(keys) and keys[i] == key:
            return vals[i]
        return None

    def require_marks(self):
        """(keys, values), or the error every query on an empty track gives."""
        keys, vals = self._read()
        if not keys:
            raise ScriptRuntimeError(f"track '{self.name}' is empty")
        return keys, vals

    def first_key(self) -> float:
        return self.require_marks()[0][0]

    def last_key(self) -> float:
        return self.require_marks()[0][-1]

    def prev_key(self, key) -> float:
        """Key of the nearest mark strictly before ``key``, else the first key."""
        keys = self.require_marks()[0]
        i = bisect_left(keys, key)
        return keys[i - 1] if i > 0 else keys[0]

    def next_key(self, key) -> float:
        """Key of the nearest mark strictly after ``key``, else the last key."""
        keys = self.require_marks()[0]
        i = bisect_right(keys, key)
        return keys[i] if i < len(keys) else keys[-1]

    def value(self, key, i) -> float:
        """Value ``i`` of the mark at exactly ``key`` (errors name the track)."""
        keys, vals = self.require_marks()
        j = bisect_left(keys, key)
        if j == len(keys) or keys[j] != key:
            raise ScriptRuntimeError(
                f"track '{self.name}' has no mark at key {fmt_num(key)}")
        values = vals[j]
        return values[self.check_index(i, len(values))]

    def check_index(self, i, n=None) -> int:
        """``i`` as a value index of this track's marks, or a clear error."""
        if n is None:
            n = self.nvalues
        if isinstance(i, float) and not i.is_integer():
            raise ScriptRuntimeError(
                f"value index {fmt_num(i)} of track '{self.name}' is not a whole number")
        if not 0 <= i < n:
            if n == 0:
                raise ScriptRuntimeError(
                    f"track '{self.name}' has no values (its marks are keys only)")
            raise ScriptRuntimeError(
                f"value index {fmt_num(i)} out of range for track '{self.name}' "
                f"(its marks have {n} value{'s' if n != 1 else ''}: 0 to {n - 1})")
        return int(i)

    # ------------------------------------------------------------------
    # changing

    def insert(self, key, values) -> float:
        """Create the mark at ``key`` or replace the mark with that key.

        The value count must match the existing marks' ("wrong value count");
        an empty track takes any count. Returns the (normalised) key.
        """
        key = norm_key(key)
        values = tuple(float(v) for v in values)
        keys, vals = self._read()
        if vals and len(values) != len(vals[0]):
            n = len(vals[0])
            raise ScriptRuntimeError(
                f"wrong value count for track '{self.name}': its marks have {n} "
                f"value{'s' if n != 1 else ''}, got {len(values)}")
        self._write(key, values)
        return key

    def delete(self, key) -> float:
        """Remove the mark at exactly ``key`` (an error if there is none)."""
        key = float(key) + 0.0
        if self.index_of(key) is None:
            if not len(self):
                raise ScriptRuntimeError(f"track '{self.name}' is empty")
            raise ScriptRuntimeError(
                f"track '{self.name}' has no mark at key {fmt_num(key)}")
        n = self.nvalues
        self._erase(key)
        if not len(self):
            self._declared = n
        return key

    def replace_all(self, marks, nvalues=None):
        """Make ``marks`` (``(key, values)`` pairs, any order) the whole content.

        ``nvalues`` is the value count to keep for an empty track. Raises
        ``ValueError`` for duplicate keys or uneven value counts (callers such
        as the ``.trk`` reader check those first, with file positions).
        """
        pairs = sorted((norm_key(k), tuple(float(v) for v in vs)) for k, vs in marks)
        keys = [k for k, _ in pairs]
        vals = [v for _, v in pairs]
        for a, b in zip(keys, keys[1:]):
            if a == b:
                raise ValueError(f"duplicate key {fmt_num(a)}")
        if vals:
            n = len(vals[0])
            if any(len(v) != n for v in vals):
                raise ValueError("marks with different value counts")
            if nvalues is not None and nvalues != n:
                raise ValueError(f"marks have {n} values, not {nvalues}")
            nvalues = n
        self._write_all(keys, vals, nvalues)

    def clear(self):
        self.replace_all((), self.nvalues)

    def copy(self) -> "Track":
        """An independent plain Track with the same name and marks."""
        return Track(self.name, self.marks(), self.nvalues)

    def __deepcopy__(self, memo):
        """Deep copies (runtime snapshots) are :meth:`copy` snapshots: plain
        Tracks without the interpolators' caches."""
        return self.copy()

    def assign(self, other: "Track"):
        """Give this track the marks of ``other`` (restoring a snapshot)."""
        self.replace_all(other.marks(), other.nvalues)

    # ------------------------------------------------------------------

    def __repr__(self):
        keys, vals = self._read()
        if not keys:
            return f"<Track {self.name!r}: empty>"
        n = len(vals[0])
        return (f"<Track {self.name!r}: {len(keys)} mark{'s' if len(keys) != 1 else ''}"
                f" x {n} value{'s' if n != 1 else ''}, keys "
                f"{fmt_num(keys[0])}..{fmt_num(keys[-1])}>")
