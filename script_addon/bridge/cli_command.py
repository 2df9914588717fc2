"""``blender -c script FILE.s [options]``: the terminal interpreter inside Blender.

Registered with ``bpy.utils.register_cli_command`` while the extension is
enabled. Blender passes the arguments after ``-c script``; they are those of
the terminal interpreter (``script --help``), including ``--render DIR`` to
render the frames with Blender, and the exit code is the interpreter's:
0 success, 1 Script error, 2 usage error. Run it with ``-b`` so that no
window opens: ``blender -b -c script samples/hello.s``.
"""

from __future__ import annotations

import sys

import bpy

from .. import cli

COMMAND = "script"
_handle = None


def execute(argv) -> int:
    """The command: ``argv`` are the arguments after ``-c script``."""
    try:
        return int(cli.main(list(argv)) or 0)
    except SystemExit as e:          # --help / --version end argparse this way
        code = e.code
        return code if isinstance(code, int) else (0 if code is None else 2)
    except KeyboardInterrupt:
        sys.stderr.write("script: interrupted\n")
        return 1
    except Exception as e:  # noqa: BLE001 - a command must return a code, not raise
        sys.stderr.write(f"script: internal error: {type(e).__name__}: {e}\n")
        return 1


def registered() -> bool:
    return _handle is not None


def register():
    global _handle
    if _handle is None:
        _handle = bpy.utils.register_cli_command(COMMAND, execute)


def unregister():
    global _handle
    if _handle is not None:
        handle, _handle = _handle, None
        bpy.utils.unregister_cli_command(handle)
