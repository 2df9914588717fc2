"""The event tree: script instances and their activation cycles (SPEC §6).

An :class:`Instance` is a running copy of a script with its private memory
``m`` (parameters, locals, ``t`` and one flag per ``on`` statement, in the
order of the script's :class:`~script_addon.lang.compiler.ScriptLayout`).
One cycle of an instance runs its body, then activates its children in the
order they were started, depth first. A stopped instance and all its
descendants are marked dead and never run again.

Each instance also carries its place in time (SPEC §15, runtime/clock.py):
its own ``rate`` and its cached effective rate ``eff`` (its rate times its
parent's effective rate; the compiled activation advances ``t`` by it), and
its messages (SPEC §16): ``inbox``, the messages sent to it that it has not
received yet, ordered by delivery cycle then by sending, and ``msg``, its
current message. All of them are copied with the tree, so every snapshot
holds them.
"""

from __future__ import annotations

import itertools

from ..memory import INSTANCE_BYTES, dict_bytes

_serial = itertools.count(1)
#: the values a memory slot holds that a copy shares (nothing to copy in them)
_PLAIN = frozenset((float, str, bool, int, type(None)))


class ScriptDef:
    """A compiled script: its activation function, constructor and memory layout."""

    __slots__ = ("name", "act", "new", "layout", "memory", "size")

    def __init__(self, name, act, new, layout, memory=None):
        self.name = name
        self.act = act
        self.new = new
        self.layout = layout
        self.memory = memory        # the session's memory Budget (or None)
        self.size = INSTANCE_BYTES + 16 * len(layout.names)   # an instance, for it

    def __repr__(self):
        return f"<script {self.name}>"


class Instance:
    """One event: an instance of a script in the event tree."""

    __slots__ = ("script", "act", "m", "children", "parent", "dead", "serial",
                 "rate", "eff", "inbox", "msg", "stale")

    def __init__(self, script, memory, parent=None):
        self.script = script
        self.act = script.act
        self.m = memory
        self.children = []
        self.parent = parent
        self.dead = False
        self.serial = next(_serial)
        self.rate = 1.0
        self.eff = 1.0 if parent is None else parent.eff
        self.inbox = None           # messages waiting (a list once one is sent)
        self.msg = None             # the current message (clock.Message)
        self.stale = False          # a child stopped since the children were pruned

    @property
    def t(self):
        return self.m[self.script.layout.t_index]

    def variables(self):
        """Script-visible private variables as (name, value) pairs."""
        return [(n, v) for n, v in zip(self.script.layout.names, self.m) if n is not None]

    def kill(self):
        """Stop this instance and all its descendants (its parent then drops
        it from its children at its next activation)."""
        if self.parent is not None:
            self.parent.stale = True
        if not self.children and not self.inbox and not self.dead:
            self.dead = True          # a leaf without messages: the common stop
            memory = self.script.memory
            if memory is not None:
                memory.stopped(self.script.size)
            return
        stack = [self]
        freed = 0
        while stack:
            inst = stack.pop()
            if not inst.dead:
                inst.dead = True
                freed += inst.script.size
                if inst.inbox:       # its messages die with it (SPEC §16)
                    freed += sum(msg.size for msg in inst.inbox)
                    inst.inbox = None
                stack.extend(inst.children)
        memory = self.script.memory
        if memory is not None:
            memory.stopped(freed)

    def is_within(self, other):
        """True if this instance is ``other`` or one of its descendants."""
        inst = self
        while inst is not None:
            if inst is other:
                return True
            inst = inst.parent
        return False

    def __repr__(self):
        state = "stopped" if self.dead else f"t={self.t:g}"
        return f"<event {self.script.name}#{self.serial} {state}>"

    def __deepcopy__(self, memo):
        """Copy the whole tree this instance is in, without recursion (a tree
        of any depth): every instance first, then their memories, whose event
        variables then find the copies in ``memo``."""
        import copy
        # the way up to the root (or to an instance already copied): a stopped
        # instance pruned from its parent's children is reached only this way
        stack = [self]
        while stack[-1].parent is not None and id(stack[-1].parent) not in memo:
            stack.append(stack[-1].parent)
        todo = []
        while stack:
            inst = stack.pop()
            if id(inst) in memo:
                continue
            new = Instance.__new__(Instance)
            memo[id(inst)] = new
            new.script, new.act = inst.script, inst.act
            new.dead, new.serial = inst.dead, inst.serial
            new.rate, new.eff, new.stale = inst.rate, inst.eff, inst.stale
            todo.append((inst, new))
            stack.extend(inst.children)
        for inst, new in todo:
            new.parent = None if inst.parent is None else memo[id(inst.parent)]
            new.children = [memo[id(c)] for c in inst.children]
        for inst, new in todo:
            m = inst.m
            for v in m:
                if v.__class__ not in _PLAIN:
                    new.m = copy.deepcopy(m, memo)
                    break
            else:                    # numbers, strings, on flags: a plain copy
                new.m = m[:]
            new.inbox = copy.deepcopy(inst.inbox, memo) if inst.inbox else None
            new.msg = copy.deepcopy(inst.msg, memo) if inst.msg is not None else None
        return memo[id(self)]


def activate(inst):
    """One activation cycle of ``inst`` and, depth first, of its live children."""
    inst.act(inst)
    if inst.children and not inst.dead:
        _children(inst)


DEEP = 100      # tree levels activated by recursion; deeper ones by _children_deep


def _children(inst, depth=0):
    """The children of ``inst``, in order; the hot loop of a big tree.

    A list iterator sees what is appended while it runs, so the children
    started in this cycle run in it too. Stopping an event stops its whole
    subtree, so once ``inst`` or a child is stopped, every instance under it
    is stopped too and is skipped: a live child costs one look at ``dead``
    and one at ``children`` around its activation, nothing more. The stopped
    children are dropped once at the end (``stale``: :meth:`Instance.kill`
    marks the parent of what it stops)."""
    ch = inst.children
    for c in ch:
        if not c.dead:
            c.act(c)
            if c.children:
                if depth < DEEP:
                    _children(c, depth + 1)
                else:
                    _children_deep(c)
    if inst.stale:
        inst.stale = False
        inst.children = [c for c in ch if not c.dead]


def _children_deep(top):
    """:func:`_children` with an explicit stack: trees of any depth. A frame is
    ``[instance, its children list, index]``."""
    stack = [[top, top.children, 0]]
    while stack:
        fr = stack[-1]
        inst, ch, i = fr
        if i >= len(ch):
            stack.pop()
            if inst.stale:
                inst.stale = False
                inst.children = [c for c in ch if not c.dead]
            continue
        fr[2] = i + 1
        c = ch[i]
        if not c.dead:
            c.act(c)
            if c.children:
                stack.append([c, c.children, 0])


def held_bytes(root, memory=None):
    """The memory budget's estimate of the live instances under ``root`` and
    of the messages waiting for them; with ``memory``, their arrays (restored
    copies) are kept by it too."""
    total = 0
    for inst, _ in walk(root):
        total += inst.script.size
        if inst.inbox:
            total += sum(m.size for m in inst.inbox)
        if memory is not None:
            for v in inst.m:
                if v.__class__ is dict:
                    memory.keep(v, dict_bytes(v))
    return total


def start(parent, script, *args):
    """``start script(args)`` executed by ``parent``: a new child instance."""
    memory = script.memory
    if memory is not None:
        memory.start(script.size, script.name)
    inst = Instance(script, script.new(*args), parent)
    if parent is not None:
        parent.children.append(inst)
    return inst


def stop(ev, running):
    """``stop ev`` executed by ``running``; True if ``running``'s activation must end."""
    if ev is None:
        return False
    ev.kill()
    return running.is_within(ev)


def walk(root):
    """Live instances of the tree under ``root``, depth first, with their depth."""
    stack = [(root, 0)]
    while stack:
        inst, depth = stack.pop()
        if inst.dead:
            continue
        yield inst, depth
        stack.extend((c, depth + 1) for c in reversed(inst.children))
