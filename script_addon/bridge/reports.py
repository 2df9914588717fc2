"""Messages for Blender's status bar and Info editor from code that cannot report.

A property's update or setter (the Graph Editor's T/C/B sliders) has no
operator to report through: :func:`report_info` queues the message and a
timer runs ``script_anim.report`` (operators/controls.py), which reports it.
"""

from __future__ import annotations

import bpy

_REPORTS = []               # (level, message) waiting for the Info area


def report_info(message, level="ERROR"):
    """Report ``message`` soon, from a timer (:func:`flush_reports`)."""
    _REPORTS.append((level, message))
    if len(_REPORTS) == 1 and not bpy.app.background:
        bpy.app.timers.register(flush_reports, first_interval=0.0)


def flush_reports():
    """Report what :func:`report_info` queued (``script_anim.report``)."""
    while _REPORTS:
        level, message = _REPORTS.pop(0)
        try:
            bpy.ops.script_anim.report(level=level, message=message)
        except RuntimeError:
            pass                  # an ERROR report raises in Python: it was reported
        except Exception as e:  # noqa: BLE001 - never raise into Blender
            print(f"Script: {message} ({type(e).__name__}: {e})")
    return None
