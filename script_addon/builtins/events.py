"""Event built-ins: stopped (SPEC §6, §8); time instant and rate (SPEC §15).

``rate setrate self parent dt frame`` work on the session's clock
(``rt.clock``, runtime/clock.py: the running instance, the cycle count and
the effective rates); they are not reserved (SPEC §14).
"""

from __future__ import annotations

from ..errors import ScriptRuntimeError
from .registry import builtin


@builtin("stopped", "e", "1 if the event was never started or has been stopped "
         "(itself or an ancestor), else 0.", "events", rt=False)
def stopped(ev):
    return 1.0 if ev is None or ev.dead else 0.0


@builtin("rate", "e", "The event's own rate (1 when it is started).", "events",
         reserved=False)
def rate(rt, ev):
    if ev is None:
        raise ScriptRuntimeError("rate() of an unset event")
    return ev.rate


@builtin("setrate", "e r", "Set the event's own rate (any finite real): its whole "
         "subtree's time runs that much faster; 1 if set, 0 for an unset or stopped "
         "event.", "events", reserved=False)
def setrate(rt, ev, r):
    if r != r or r in (float("inf"), float("-inf")):
        raise ScriptRuntimeError(f"setrate: a rate must be a finite number, got {r:g}")
    if ev is None or ev.dead:
        return 0.0
    rt.clock.set_rate(ev, r)
    return 1.0


@builtin("self", "", "The running instance (unset outside a script).", "events",
         returns="e", reserved=False)
def self_(rt):
    return rt.clock.running()


@builtin("parent", "", "The running instance's parent (unset for a root and outside "
         "a script).", "events", returns="e", reserved=False)
def parent(rt):
    inst = rt.clock.running()
    return inst.parent if inst is not None else None


@builtin("dt", "", "The running instance's effective rate, what its t advances by "
         "after this activation (1 outside a script).", "events", reserved=False)
def dt(rt):
    inst = rt.clock.running()
    return inst.eff if inst is not None else 1.0


@builtin("frame", "", "The number of cycles the program has run before the current "
         "one (0 in its first; rates do not change it).", "events", reserved=False)
def frame(rt):
    return float(rt.clock.frame)
