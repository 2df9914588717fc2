"""Script's types at compile time: the scalar type words, array types, their names.

A scalar type is one of the words ``real string vector track tkptr event``
(``any`` stands for a value whose type is only known when the program runs).
An array type is an :class:`ArrayType`: its element type and its
dimensions, ``None`` for the open first dimension of a parameter
(``real a[]``, ``real m[][4]``). Messages name the types with
:data:`TYPE_WORDS` (``TYPE_WORDS[t]`` also spells array types).

At run time (SPEC §14, docs/language.md §14) a ``vector`` is a Python tuple
of three floats and an array is a dict from the float indices ``0.0 ..
n-1`` to the elements (nested for more dimensions), so that an element read
is one dict lookup and a bad index (out of range, not a whole number) is a
missing key. Owns these decisions; imports nothing of the package.
"""

from __future__ import annotations

from dataclasses import dataclass

MAX_ELEMENTS = 1_000_000       # per array, all dimensions together
VECTOR_ZERO = (0.0, 0.0, 0.0)


@dataclass(frozen=True)
class ArrayType:
    elem: str                  # scalar type of the elements
    dims: tuple                # sizes; None for a parameter's open first dimension

    def row(self):
        """The type of ``a[i]``: the element type, or the array of one dimension less."""
        if len(self.dims) == 1:
            return self.elem
        return ArrayType(self.elem, self.dims[1:])

    def accepts(self, other) -> bool:
        """Can an array of type ``other`` be passed to a parameter of this type?"""
        if not isinstance(other, ArrayType) or other.elem != self.elem or \
                len(other.dims) != len(self.dims):
            return False
        return all(a is None or b is None or a == b for a, b in zip(self.dims, other.dims))

    def spelled(self) -> str:
        return self.elem + "".join(f"[{'' if d is None else d}]" for d in self.dims)


_WORDS = {"real": "a number", "string": "a string", "track": "a track", "tkptr": "a track",
          "event": "an event", "vector": "a vector", "any": "a value"}
_PLURAL = {"real": "reals", "string": "strings", "track": "tracks", "tkptr": "tracks",
           "event": "events", "vector": "vectors"}


class _TypeWords(dict):
    """``TYPE_WORDS[t]``: the words naming type ``t`` in a message."""

    def __missing__(self, t):
        if isinstance(t, ArrayType):
            return f"an array {t.spelled()} ({len(t.dims)}-dimensional, of " \
                   f"{_PLURAL.get(t.elem, t.elem)})"
        return str(t)


TYPE_WORDS = _TypeWords(_WORDS)


def is_array(t) -> bool:
    return isinstance(t, ArrayType)


def spelled(t) -> str:
    """``real``, ``real[3][4]``: a type as a declaration writes it."""
    return t.spelled() if isinstance(t, ArrayType) else t


_KEYS = []


def index_keys(n: int) -> list:
    """The float indices ``0.0 .. n-1`` (one shared list, grown on demand)."""
    if len(_KEYS) < n:
        _KEYS.extend(float(i) for i in range(len(_KEYS), n))
    return _KEYS[:n] if n < len(_KEYS) else _KEYS


def new_array(dims, make, _path=()):
    """A fresh array of ``dims`` whose elements are ``make(index_path)`` (or
    ``make`` itself when it is not callable: an immutable default)."""
    keys = index_keys(int(dims[0]))
    if len(dims) > 1:
        rest = dims[1:]
        return {k: new_array(rest, make, _path + (int(k),)) for k in keys}
    if callable(make):
        return {k: make(_path + (int(k),)) for k in keys}
    return dict.fromkeys(keys, make)
