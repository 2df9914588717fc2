"""Compile-time symbol tables: globals, functions and scripts of a session.

A :class:`Symbols` lives as long as the interpreter session, so definitions
made by one program unit (a file, or one statement at the interactive prompt)
are known to the units compiled after it.
"""

from __future__ import annotations

import math
import sys
from dataclasses import dataclass, field

TYPES = ("real", "string", "vector", "track", "tkptr", "event")
DEFAULTS = {"real": 0.0, "string": "", "vector": (0.0, 0.0, 0.0), "event": None,
            "tkptr": None}
CONSTANTS = {"PI": math.pi, "E": math.e, "HUGE": sys.float_info.max}


def value_type(t: str) -> str:
    """The type of the value a variable of type ``t`` holds (track -> track ref)."""
    return "track" if t in ("track", "tkptr") else t


@dataclass
class ProcSym:
    name: str
    kind: str                    # "function" or "script"
    params: list                 # [(type, name)]
    ret: str | None = None       # inferred return type of a function
    file: str = ""
    line: int = 0

    @property
    def arity(self):
        return len(self.params)


@dataclass
class Symbols:
    globals: dict = field(default_factory=dict)   # name -> declared type
    procs: dict = field(default_factory=dict)     # name -> ProcSym

    def copy(self):
        return Symbols(dict(self.globals), dict(self.procs))
