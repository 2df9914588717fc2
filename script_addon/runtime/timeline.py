"""One timeline everywhere (SPEC §6): a program's top level and its plays.

A :class:`TopLevel` is where one program unit's top level stands: the
compiled, resumable ``_S_unit`` (lang/toplevel.py), the number of the block
it resumes at, and the root of the play it is waiting for. It is a small
record that ``copy.deepcopy`` copies with the rest of the state, so a
Blender checkpoint holds the continuation of the top level too.

Both drivers use it the same way:

* the terminal (:meth:`Runtime._exec_unit`) resumes the top level, runs the
  play it returns until its tree has stopped, and resumes again;
* Blender (:func:`cycle`, one call per frame) resumes a top level whose play
  has stopped at the start of the next cycle, before that cycle's
  activations, so statements between plays are part of the next play's
  first frame; when the top level ends instead, the statements after its
  last play have run in a cycle of their own that activates nothing.

So cycle n of the program is frame ``frame_start + n`` in Blender.
"""

from __future__ import annotations

import copy


class TopLevel:
    """The continuation of one unit's top level: a copyable record."""

    __slots__ = ("step", "pc", "root", "finished", "filename", "plays")

    def __init__(self, step, filename=""):
        self.step = step              # the compiled _S_unit (shared, not copied)
        self.pc = 0                   # block to resume at
        self.root = None              # root of the current (or last) play
        self.finished = False
        self.filename = filename
        self.plays = 0                # plays begun so far

    def resume(self):
        """Run the top level on to its next ``play`` (returns the new root
        instance, which has not run yet) or to its end (returns None)."""
        root = self.step(self, self.pc)
        if root is None:
            self.finished = True
        else:
            self.root = root
            self.plays += 1
        return root

    def waiting(self):
        """True while the current play's tree runs (no top-level code is due)."""
        return self.root is not None and not self.root.dead

    def __deepcopy__(self, memo):
        new = TopLevel.__new__(TopLevel)
        memo[id(self)] = new
        new.step = self.step
        new.pc = self.pc
        new.root = copy.deepcopy(self.root, memo)
        new.finished = self.finished
        new.filename = self.filename
        new.plays = self.plays
        return new

    def __repr__(self):
        state = "finished" if self.finished else f"pc={self.pc}"
        return f"<top level of {self.filename or '?'} {state}>"


def cycle(tops, activate, before=None):
    """One cycle of the program inside Blender: for each unfinished top level
    (in order), resume it if its play has stopped, then activate its play's
    tree. ``before(top)`` is called first for each (output muting)."""
    for top in tops:
        if top.finished:
            continue
        if before is not None:
            before(top)
        root = top.root
        if root is None or root.dead:
            root = top.resume()
            if root is None:
                continue
        activate(root)


def finished(tops):
    """Has every top level run to its end?"""
    return all(top.finished for top in tops)
