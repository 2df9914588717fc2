"""Where the terminal interpreter hands ``--farm`` and ``--bake`` over.

``--farm ADDRESS`` (with ``--render DIR``) goes to :mod:`.client`;
``--blend FILE --bake`` (without ``--render``) to the bridge's baker
(:mod:`..bridge.farm_bake`), which writes a .blend for any render farm and,
with ``--chunk N``, prints each chunk's ``blender -b`` command line.
"""

from __future__ import annotations

from ..errors import UsageError
from .client import farm_main


def farm_entry(args, stdout, stderr):
    """Dispatch ``--farm`` / ``--bake``; returns the exit status."""
    if args.farm:
        return farm_main(args, stdout, stderr)
    if args.bake:
        if args.render:
            raise UsageError("--bake writes a .blend for a farm instead of rendering: "
                             "drop --render (or --bake)")
        if not args.blend:
            raise UsageError("--bake needs --blend FILE.blend (the file to write)")
        try:
            from ..bridge.farm_bake import bake_main   # bpy: an optional heavy dependency
        except ModuleNotFoundError as e:
            if e.name not in ("bpy", "mathutils"):
                raise
            raise UsageError("--bake needs Blender's bpy module, which this Python does "
                             "not have (pip install bpy)") from None
        return bake_main(args, stdout, stderr)
    raise UsageError("--chunk goes with --farm or --bake")
