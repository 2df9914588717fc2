"""Run-time side of vectors and arrays (SPEC §14): the helpers compiled code calls.

A vector is a tuple of three floats, an array a dict from the float indices
``0.0 .. n-1`` to its elements (see :mod:`script_addon.lang.types`). A read
with a bad index is a missing key (a ``KeyError`` that the interpreter turns
into :func:`index_error`'s message with the array's name from the compiler);
a store checks its index first. Owns these helpers and the initial values of
declared variables; imports no ``bpy``.
"""

from __future__ import annotations

from ..errors import ScriptRuntimeError
from ..lang import names
from ..lang.symbols import DEFAULTS
from ..lang.types import VECTOR_ZERO, ArrayType, is_array, new_array


def index_error(label, key, size):
    """The error for index ``key`` of the array ``label`` (``size`` elements or None)."""
    where = f" (indices 0..{size - 1})" if size else ""
    if not isinstance(key, float):
        return ScriptRuntimeError(f"an index of {label} must be a number{where}")
    if key.is_integer():
        return ScriptRuntimeError(f"index {key:g} is outside {label}{where}")
    return ScriptRuntimeError(f"index {key:.17g} of {label} is not a whole number{where}")


def vec_check(x):
    """``x`` if it is a vector (a value whose type only the run time knows)."""
    if x.__class__ is tuple:
        return x
    what = "a number" if isinstance(x, float) else "a string" if isinstance(x, str) \
        else "another kind of value"
    raise ScriptRuntimeError(f"expected a vector, got {what}")


def make_array(dims, default):
    return new_array(dims, default)


def set_index(container, key, value, label):
    """``container[key] = value`` after the index check; gives ``value``."""
    if key in container:
        container[key] = value
        return value
    raise index_error(label, key, len(container))


def bad_index(container, key, label):
    raise index_error(label, key, len(container))


def with_component(v, i, x):
    """The vector ``v`` with component ``i`` replaced by ``x``."""
    if i == 0:
        return (x, v[1], v[2])
    if i == 1:
        return (v[0], x, v[2])
    return (v[0], v[1], x)


HELPERS = {names.helper("vec"): vec_check, names.helper("array"): make_array, names.helper("setix"): set_index,
           names.helper("badix"): bad_index, names.helper("with"): with_component}


def initial_value(t, name, new_track):
    """The value a new global of type ``t`` starts with."""
    if is_array(t):
        if t.elem == "track":
            return new_array(t.dims, lambda path: new_track(
                name + "".join(f"[{i}]" for i in path)))
        return new_array(t.dims, VECTOR_ZERO if t.elem == "vector" else DEFAULTS[t.elem])
    if t == "track":
        return new_track(name)
    return DEFAULTS[t]


def tracks_in(value):
    """Every track in an array value (nested), in index order; [] for others."""
    if value.__class__ is not dict:
        return []
    leaf = value
    while leaf.__class__ is dict:           # arrays are of one type: look at one
        leaf = next(iter(leaf.values()))
    if not hasattr(leaf, "assign"):
        return []
    out = []
    for v in value.values():
        if v.__class__ is dict:
            out.extend(tracks_in(v))
        elif hasattr(v, "assign"):
            out.append(v)
    return out


_PLAIN = (float, str, tuple, type(None))


def prime_copies(values, memo):
    """Put into a ``copy.deepcopy`` memo a copy of each array among ``values``
    whose elements are numbers, strings or vectors (immutable: ``dict()`` of
    it is a deep copy, many times faster than deepcopy's walk); the rows of a
    many-dimensional array are entered too, so references to a row stay
    references. Arrays of events or tracks are left to deepcopy."""
    for v in values:
        if v.__class__ is dict and id(v) not in memo:
            _copy_array(v, memo)


def _copy_array(d, memo):
    first = next(iter(d.values()))
    if first.__class__ is dict:
        rows = {}
        for k, row in d.items():
            c = memo.get(id(row)) or _copy_array(row, memo)
            if c is None:
                return None
            rows[k] = c
        memo[id(d)] = rows
        return rows
    plain = _PLAIN
    for x in d.values():
        if x.__class__ not in plain:
            return None
    c = memo[id(d)] = dict(d)
    return c


def track_named(user_vars, name):
    """The track called ``name`` (``px``, or ``tr[1]`` of a track array) among a
    snapshot's variables (Python names to values); None when there is none."""
    base, _, rest = name.partition("[")
    value = user_vars.get(names.var(base))
    if rest:
        for part in rest.rstrip("]").split("]["):
            if value.__class__ is not dict or not part.isdigit():
                return None
            value = value.get(float(part))
    return value


__all__ = ["HELPERS", "ArrayType", "index_error", "initial_value", "tracks_in"]
