"""The event tree: script instances and their activation cycles (SPEC §6).

An :class:`Instance` is a running copy of a script with its private memory
``m`` (parameters, locals, ``t`` and one flag per ``on`` statement, in the
order of the script's :class:`~script_addon.lang.compiler.ScriptLayout`).
One cycle of an instance runs its body, then activates its children in the
order they were started, depth first. A stopped instance and all its
descendants are marked dead and never run again.
"""

from __future__ import annotations

import itertools

from ..memory import INSTANCE_BYTES, dict_bytes

_serial = itertools.count(1)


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

    __slots__ = ("script", "act", "m", "children", "parent", "dead", "serial")

    def __init__(self, script, memory, parent=None):
        self.script = script
        self.act = script.act
        self.m = memory
        self.children = []
        self.parent = parent
        self.dead = False
        self.serial = next(_serial)

    @property
    def t(self):
        return self.m[self.script.layout.t_index]

    def variables(self):
        """Script-visible private variables as (name, value) pairs."""
        return [(n, v) for n, v in zip(self.script.layout.names, self.m) if n is not None]

    def kill(self):
        """Stop this instance and all its descendants."""
        stack = [self]
        freed = 0
        while stack:
            inst = stack.pop()
            if not inst.dead:
                inst.dead = True
                freed += inst.script.size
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
            todo.append((inst, new))
            stack.extend(inst.children)
        for inst, new in todo:
            new.parent = None if inst.parent is None else memo[id(inst.parent)]
            new.children = [memo[id(c)] for c in inst.children]
        for inst, new in todo:
            new.m = copy.deepcopy(inst.m, memo)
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
    started in this cycle run in it too. ``inst`` can only be stopped while
    child ``c`` runs if ``c`` is stopped with it (stopping an event stops its
    descendants), so ``inst.dead`` is looked at only when ``c`` is dead."""
    ch = inst.children
    dead = 0
    for c in ch:
        if not c.dead:
            c.act(c)
            if c.children and not c.dead:
                if depth < DEEP:
                    _children(c, depth + 1)
                else:
                    _children_deep(c)
            if not c.dead:
                continue
            if inst.dead:
                return
        dead += 1
    if dead:
        inst.children = [c for c in ch if not c.dead]


def _children_deep(top):
    """:func:`_children` with an explicit stack: trees of any depth. A frame is
    ``[instance, its children list, index, dead count]``."""
    stack = [[top, top.children, 0, 0]]
    while stack:
        fr = stack[-1]
        inst, ch = fr[0], fr[1]
        if fr[2] >= len(ch):
            stack.pop()
            if fr[3]:
                inst.children = [c for c in ch if not c.dead]
            _child_done(stack)
            continue
        c = ch[fr[2]]
        if not c.dead:
            c.act(c)
            if c.children and not c.dead:
                stack.append([c, c.children, 0, 0])
                continue
        _child_done(stack)


def _child_done(stack):
    """The child at the top frame's index has run: count it, go on or return."""
    while stack:
        fr = stack[-1]
        if fr[1][fr[2]].dead:
            fr[3] += 1
        if fr[0].dead:           # the parent was stopped: it returns at once
            stack.pop()
            continue
        fr[2] += 1
        return


def held_bytes(root, memory=None):
    """The memory budget's estimate of the live instances under ``root``; with
    ``memory``, their arrays (restored copies) are kept by it too."""
    total = 0
    for inst, _ in walk(root):
        total += inst.script.size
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
