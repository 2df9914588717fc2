"""How an operator reports a failure: the one ``try``/``except`` of ``operators/``.

Owns the rule every operator follows (SPEC's "bad input" standard): the
user's mistake, a :class:`~script_addon.errors.ScriptError` or an
operator's own error type (a track command that cannot be done, a bake that
cannot run), is reported with its own message (the ``FILE:LINE:COL: error:``
form for a ScriptError); anything else is a bug of ours, reported as
``<label>: internal error: <type>: <message>`` (the format through
Blender's translation of reports, ``bridge/i18n.py``); nothing is raised into
Blender. Not a family (no classes, not in ``MODULES``); it must not touch
``bpy`` data itself.
"""

from __future__ import annotations

from ..script_addon.bridge.i18n import rpt
from ..script_addon.errors import ScriptError


def internal_error(op, exc) -> str:
    """The report of an unexpected exception in operator ``op``."""
    return rpt("%s: internal error: %s: %s") % (op.bl_label, type(exc).__name__, exc)


def attempt(op, work, *args, user_errors=(), **kwargs):
    """Call ``work(*args, **kwargs)`` for the operator ``op``.

    Returns ``(True, result)``; on a failure reports it as an ERROR on ``op``
    (see the module docstring) and returns ``(False, None)``, after which the
    operator returns ``{"CANCELLED"}``."""
    try:
        return True, work(*args, **kwargs)
    except (ScriptError, *user_errors) as exc:
        op.report({"ERROR"}, str(exc))
    except Exception as exc:  # noqa: BLE001 - never raise into Blender
        op.report({"ERROR"}, internal_error(op, exc))
    return False, None
