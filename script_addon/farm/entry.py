"""Where the terminal interpreter hands ``--farm`` and ``--bake`` over.

``--farm ADDRESS`` (with ``--render DIR``) goes to :mod:`.client`;
``--blend FILE --bake`` (without ``--render``) to the bridge's baker
(:mod:`..bridge.farm_bake`), which writes a .blend for any render farm and,
with ``--chunk N``, prints each chunk's ``blender -b`` command line.
"""

from __future__ import annotations

from ..errors import UsageError


def farm_entry(args, stdout, stderr):
    """Dispatch ``--farm`` / ``--bake``; returns the exit status."""
    if args.farm:
        from .client import farm_main
        return farm_main(args, stdout, stderr)
    if args.bake:
        if args.render:
            raise UsageError("--bake writes a .blend for a farm instead of rendering: "
                             "drop --render (or --bake)")
        if not args.blend:
            raise UsageError("--bake needs --blend FILE.blend (the file to write)")
        from ..bridge.farm_bake import bake_main
        return bake_main(args, stdout, stderr)
    raise UsageError("--chunk goes with --farm or --bake")
