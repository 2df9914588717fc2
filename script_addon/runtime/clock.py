"""Time instant and rate, and send/receive with time stamps (SPEC §15, §16).

A session's :class:`Clock` is the part of the program's state that belongs
to time as a whole: ``frame``, the number of cycles the program has run
(``frame()``; both drivers tick it once per cycle: ``Runtime.run_play`` in
the terminal, ``Session._cycles`` in Blender), and ``rate``, the program
rate, which multiplies the rate of every root (the Blender panel's
forward / stop / reverse / slow-motion control; 1 in the terminal unless a
host sets it). It is copied into every snapshot with the event trees.

Rates live on the instances (``events.Instance.rate`` and the cached
effective rate ``eff``): :meth:`Clock.set_rate` changes one and brings the
cached effective rates of its subtree up to date, so the compiled
activation's ``t += eff`` costs the same at rate 1 as ``t += 1`` did.

Messages (:class:`Message`) wait in their receiver's ``inbox``, ordered by
delivery cycle, then by order of sending; :meth:`Clock.receive` takes the
oldest delivered one with a tag. The running instance, which ``self()``,
``dt()``, ``receive()`` ... need, is found on the Python stack: the nearest
activation function's ``_I`` (so the scheduler pays nothing for it).

Owns the clock, rates and queues; imports no ``bpy``.
"""

from __future__ import annotations

import bisect
import sys

from ..errors import ScriptRuntimeError
from ..lang import names
from ..memory import MESSAGE_BYTES

MAX_VALUES = 16          # reals per message
MAX_WAITING = 10_000     # messages waiting per instance


class Message:
    """One message: delivered at cycle ``due``; sent at ``stamp`` by ``sender``."""

    __slots__ = ("due", "tag", "vals", "stamp", "sender", "size")

    def __init__(self, due, tag, vals, stamp, sender):
        self.due = due
        self.tag = tag
        self.vals = vals
        self.stamp = stamp
        self.sender = sender
        self.size = MESSAGE_BYTES + 8 * len(vals) + len(tag)

    def __deepcopy__(self, memo):
        import copy
        sender = self.sender
        if sender is not None:
            sender = copy.deepcopy(sender, memo)
        return Message(self.due, self.tag, self.vals, self.stamp, sender)

    def __repr__(self):
        return f"<message {self.tag!r} {self.vals} due {self.due:g}>"


def _due(msg):
    return msg.due


_ACT = names.ACTIVATE
_INSTANCE = names.INSTANCE


def running():
    """The instance whose activation is running, or None (the top level)."""
    f = sys._getframe(1)
    while f is not None:
        if f.f_code.co_name.startswith(_ACT):
            return f.f_locals.get(_INSTANCE)
        f = f.f_back
    return None


def _live(ev):
    return ev is not None and not ev.dead


class Clock:
    """Where a program stands in time: cycles run, and the program rate."""

    __slots__ = ("frame", "rate")

    def __init__(self):
        self.frame = 0             # cycles the program has run (frame())
        self.rate = 1.0            # program rate: multiplies every root's

    def __deepcopy__(self, memo):
        new = Clock()
        new.frame, new.rate = self.frame, self.rate
        memo[id(self)] = new
        return new

    def __repr__(self):
        return f"<clock frame={self.frame} rate={self.rate:g}>"

    running = staticmethod(running)

    # --------------------------------------------------------------- rates
    def set_rate(self, ev, r):
        """``setrate(ev, r)``: ev's own rate, and its subtree's effective rates."""
        ev.rate = r
        self.update(ev)

    def update(self, ev):
        """Bring the cached effective rates under ``ev`` up to date."""
        parent = ev.parent
        ev.eff = ev.rate * (parent.eff if parent is not None else self.rate)
        stack = [ev]
        while stack:
            inst = stack.pop()
            eff = inst.eff
            for c in inst.children:
                if not c.dead:
                    c.eff = c.rate * eff
                    stack.append(c)

    def set_program_rate(self, r, roots):
        """The program rate (Blender's panel): every root's subtree follows."""
        self.rate = float(r)
        for root in roots:
            if root is not None and not root.dead:
                self.update(root)

    # ------------------------------------------------------------ messages
    def post(self, memory, ev, delay, tag, vals, sender):
        """``send``/``sendafter``: 1.0 if posted, 0.0 for an unset or stopped ev."""
        if len(vals) > MAX_VALUES:
            raise ScriptRuntimeError(f"a message holds at most {MAX_VALUES} values, "
                                     f"got {len(vals)}")
        if not _live(ev):
            return 0.0
        box = ev.inbox
        if box is None:
            box = ev.inbox = []
        elif len(box) >= MAX_WAITING:
            raise ScriptRuntimeError(f"too many messages waiting for script "
                                     f"{ev.script.name} (at most {MAX_WAITING:,})")
        msg = Message(self.frame + delay, tag, tuple(vals), float(self.frame), sender)
        if memory is not None:
            memory.message(msg.size, f"a message to script {ev.script.name}")
        if not box or box[-1].due <= msg.due:
            box.append(msg)
        else:                       # a sendafter overtaken: by due, then by sending
            bisect.insort_right(box, msg, key=_due)
        return 1.0

    def receive(self, memory, inst, tag):
        """``receive(tag)``: the oldest delivered message with ``tag`` (any for
        ``""``) becomes ``inst``'s current message; 1.0, or 0.0 if none."""
        box = inst.inbox
        if not box:
            return 0.0
        now = self.frame
        for i, msg in enumerate(box):
            if msg.due > now:
                break
            if not tag or msg.tag == tag:
                del box[i]
                inst.msg = msg
                if memory is not None:
                    memory.stopped(msg.size)
                return 1.0
        return 0.0


__all__ = ["Clock", "Message", "running"]
