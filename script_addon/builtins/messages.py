"""Message built-ins: send/receive with time stamps (SPEC §16).

``send sendafter receive msgtag msgcount msgval msgtime msgfrom``; the
queues are the instances' (``events.Instance.inbox``), their order and
bounds the session clock's (``rt.clock``, runtime/clock.py). Not reserved
(SPEC §14).
"""

from __future__ import annotations

import math

from ..errors import ScriptRuntimeError
from .registry import builtin


def _post(rt, ev, delay, tag, vals):
    clock = rt.clock
    return clock.post(rt.memory, ev, delay, tag, vals, clock.running())


@builtin("send", "e s r*", "Post a message (a tag and 0 to 16 reals) to the event, "
         "stamped with frame(); it is delivered in the next cycle. 1 if sent, 0 for an "
         "unset or stopped event.", "messages", reserved=False)
def send(rt, ev, tag, *vals):
    return _post(rt, ev, 1, tag, vals)


@builtin("sendafter", "e r s r*", "send, delivered n cycles later (n a whole number "
         ">= 1).", "messages", reserved=False)
def sendafter(rt, ev, n, tag, *vals):
    if not (n >= 1 and math.isfinite(n) and n == int(n)):
        raise ScriptRuntimeError(f"sendafter: the delay must be a whole number of cycles "
                                 f">= 1, got {n:g}")
    return _post(rt, ev, int(n), tag, vals)


@builtin("receive", "s", "If a delivered message with the tag (\"\" for any) waits "
         "for the running instance, the oldest becomes its current message: 1; else 0.",
         "messages", reserved=False)
def receive(rt, tag):
    clock = rt.clock
    inst = clock.running()
    if inst is None:
        raise ScriptRuntimeError("receive() can only be used inside a script")
    return clock.receive(rt.memory, inst, tag)


def _current(rt):
    inst = rt.clock.running()
    return inst.msg if inst is not None else None


@builtin("msgtag", "", "The current message's tag (\"\" if there is none).", "messages",
         returns="s", reserved=False)
def msgtag(rt):
    msg = _current(rt)
    return msg.tag if msg is not None else ""


@builtin("msgcount", "", "The number of values of the current message (0 if none).",
         "messages", reserved=False)
def msgcount(rt):
    msg = _current(rt)
    return float(len(msg.vals)) if msg is not None else 0.0


@builtin("msgval", "r", "Value i (0-based) of the current message; an error past "
         "its count.", "messages", reserved=False)
def msgval(rt, i):
    msg = _current(rt)
    n = len(msg.vals) if msg is not None else 0
    if not (0 <= i < n and i == int(i)):
        what = "there is no current message" if msg is None else \
            f"the current message '{msg.tag}' has {n} value{'s' if n != 1 else ''}"
        raise ScriptRuntimeError(f"msgval({i:g}): {what}")
    return msg.vals[int(i)]


@builtin("msgtime", "", "The sender's frame() when it sent the current message "
         "(-1 if none).", "messages", reserved=False)
def msgtime(rt):
    msg = _current(rt)
    return msg.stamp if msg is not None else -1.0


@builtin("msgfrom", "", "The sender of the current message (unset from the top "
         "level, or if none).", "messages", returns="e", reserved=False)
def msgfrom(rt):
    msg = _current(rt)
    return msg.sender if msg is not None else None
