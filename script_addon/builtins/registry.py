"""The one table of built-in functions.

Each built-in is registered once with :func:`builtin`, giving its Script name,
its signature, the group it belongs to and a one-line doc. The compiler checks
calls against the signature, the runtime binds the functions, and
``docs/builtins.md`` is checked against this table by the test suite.

Signature language (space separated parameter kinds)::

    r  real          s  string        k  track (track or tkptr)
    e  event         v  vector        x  array (any element type, by reference)
    a  any value
    X?  optional     X*  zero or more  X+  one or more (last parameter only)

Where three ``r`` parameters follow one another (a point, a direction, a
colour), a call may give one vector instead: the compiler passes its three
components. Built-ins receive and return vectors as tuples of three floats.

A built-in registered with ``reserved=False`` (the names added by SPEC
§14-§17) can be hidden: a Script variable, parameter or procedure of that
name is used instead of it in its scope.

A built-in whose ``rt`` flag is true receives the running
:class:`~script_addon.runtime.interp.Runtime` as its first argument; the
others are plain functions of their Script arguments: they never see the
program's variables, so a top-level loop that calls only such built-ins
runs on Python locals (lang/promote.py). Every built-in returns a
float, a str or (kind ``v``) a vector, a tuple of three floats.
"""

from __future__ import annotations

import re
from dataclasses import dataclass, field
from functools import cached_property

KINDS = {"r": "real", "s": "string", "k": "track", "e": "event", "v": "vector",
         "x": "array", "a": "any"}
_PARAM = re.compile(r"^([rskevxa])([?*+]?)$")


@dataclass(frozen=True)
class Param:
    kind: str        # one of KINDS
    mode: str = ""   # "", "?", "*" or "+"


@dataclass(frozen=True)
class Builtin:
    name: str
    sig: str
    doc: str
    fn: object
    group: str
    returns: str = "r"
    rt: bool = True
    params: tuple = field(default=(), compare=False)
    reserved: bool = True       # False: Script names may hide it (SPEC §14)

    @cached_property             # (the compiler asks at every call it compiles)
    def min_args(self) -> int:
        return sum(1 for p in self.params if p.mode in ("", "+"))

    @cached_property
    def max_args(self):
        """Largest argument count, or None for a variadic built-in."""
        if any(p.mode in ("*", "+") for p in self.params):
            return None
        return len(self.params)

    def kind_of_arg(self, i: int) -> str:
        """The parameter kind the ``i``-th (0-based) argument must have."""
        if i < len(self.params):
            return self.params[i].kind
        return self.params[-1].kind if self.params else "a"

    def arity_text(self) -> str:
        lo, hi = self.min_args, self.max_args
        if hi is None:
            return f"at least {lo}"
        if lo == hi:
            return str(lo)
        return f"{lo} to {hi}"

    def synopsis(self) -> str:
        """``name(real, string, real...)`` as the manual shows it."""
        parts = []
        for p in self.params:
            word = KINDS[p.kind]
            if p.mode == "?":
                word = f"[{word}]"
            elif p.mode in ("*", "+"):
                word = f"{word}..."
            parts.append(word)
        return f"{self.name}({', '.join(parts)})"


def parse_sig(sig: str) -> tuple:
    params = []
    words = sig.split()
    for i, w in enumerate(words):
        m = _PARAM.match(w)
        if not m:
            raise ValueError(f"bad built-in signature {sig!r}")
        if m.group(2) in ("*", "+") and i != len(words) - 1:
            raise ValueError(f"variadic parameter must be last in {sig!r}")
        params.append(Param(m.group(1), m.group(2)))
    return tuple(params)


class Registry:
    """Name -> :class:`Builtin`, in registration order."""

    def __init__(self):
        self._table: dict[str, Builtin] = {}

    def add(self, b: Builtin) -> Builtin:
        if b.name in self._table:
            raise ValueError(f"built-in {b.name!r} registered twice")
        self._table[b.name] = b
        return b

    def get(self, name):
        return self._table.get(name)

    def __contains__(self, name):
        return name in self._table

    def __iter__(self):
        return iter(self._table.values())

    def __len__(self):
        return len(self._table)

    def names(self):
        return list(self._table)

    def copy(self):
        """A new registry with the same entries (a session adds its own to it)."""
        new = Registry()
        new._table = dict(self._table)
        return new


BUILTINS = Registry()


def builtin(name, sig, doc, group, returns="r", rt=True, registry=None, reserved=True):
    """Decorator: register ``fn`` as the Script built-in ``name``."""

    def deco(fn):
        (registry or BUILTINS).add(Builtin(name, sig, doc, fn, group, returns, rt,
                                           parse_sig(sig), reserved))
        return fn

    return deco


def alias(name, target, doc=None, registry=None):
    """Register ``name`` as another name of the built-in ``target``."""
    reg = registry or BUILTINS
    b = reg.get(target)
    reg.add(Builtin(name, b.sig, doc or f"Alias of `{target}`.", b.fn, b.group,
                    b.returns, b.rt, b.params, b.reserved))
