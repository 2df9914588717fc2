"""Event built-ins: stopped (SPEC §6, §8)."""

from __future__ import annotations

from .registry import builtin


@builtin("stopped", "e", "1 if the event was never started or has been stopped "
         "(itself or an ancestor), else 0.", "events", rt=False)
def stopped(ev):
    return 1.0 if ev is None or ev.dead else 0.0
