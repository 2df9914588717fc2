"""Built-in functions of Script, one module per group; importing registers them.

The table itself is :data:`registry.BUILTINS`. Group modules that are not
present yet (being developed) are skipped so the core stays importable.
"""

from __future__ import annotations

import importlib

from .registry import BUILTINS, Builtin, builtin  # noqa: F401

GROUPS = ("io", "mathlib", "vectors", "strings", "events", "messages", "tracks", "collision",
          "objects", "viewing", "display", "ui", "areas")

for _g in GROUPS:
    try:
        importlib.import_module(f"{__name__}.{_g}")
    except ModuleNotFoundError as _e:  # a group not written yet
        if _e.name != f"{__name__}.{_g}":
            raise
