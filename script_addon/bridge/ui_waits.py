"""The screen areas inside Blender: board cycles, 2-D locators, picks and waits.

:class:`AreaInputs` is mixed into ``ui_state.BlenderUI`` (the UI host of a
session). It gives the pure built-ins of builtins/areas.py what the terminal
gets from ``--set`` and standard input:

- the board's cycle: ``-1`` in the top level, else the cycle being run, with
  a token naming this execution of it (cycles are computed again after a
  seek, see interface/board.py);
- 2-D locator points, kept as histories like the other controls;
- waits. A wait with no answer raises
  :class:`~script_addon.interface.waiting.WaitForInput`; the session holds
  at the end of the cycle before (``session.waiting``). :meth:`AreaInputs.answer`
  (a click in the viewport overlay, a press or edit in the Controls panel)
  records the answer for that cycle and resumes: the cycle runs again and the
  wait returns the answer; the output before the wait is not printed twice.
  While a session waits, the timeline holds: playback stops at the waiting
  frame and starts again when the user answers (:func:`hold_timeline`).
"""

from __future__ import annotations

import time
import weakref

import bpy

from ..builtins.ui import apply_pick
from ..errors import ScriptRuntimeError
from ..interface.layout import blinking as _lit
from ..interface.waiting import WaitForInput


def _value_at(history, cycle, default=None):
    value = default
    for c, v in history:
        if c > cycle:
            break
        value = v
    return value


class AreaInputs:
    """Mixin of ``BlenderUI`` (see the module docstring)."""

    applies_picks = True      # a pick in the overlay selects (builtins/areas.py)
    keeps_history = True      # the board's changes are kept with their cycles

    def _areas_init(self):
        self.points2 = {}         # 2-D locator name -> [(cycle, (u, v))]
        self.answered = {}        # (cycle, name) -> answer of a wait
        self.picked_at = {}       # (menu, index) -> time.monotonic() of the pick
        self._epoch = 0
        self._unmute_at = None

    # -------------------------------------------------------------- board
    def in_top_level(self):
        return not self.session.checkpoints

    def board_cycle(self):
        s = self.session
        if self.in_top_level():
            return -1, ("top", self._epoch)
        return s.done, (s.done, s.cycles_run, self._epoch)

    def board_view(self):
        """The screen as the cycle being run sees it (the display devices)."""
        return self.board.view(-1 if self.in_top_level() else self.cycle)

    def shown_view(self):
        """The screen of the frame on show: after the last cycle run."""
        return self.board.view(self.cycle - 1)

    # ------------------------------------------------------------ locator2
    def point2(self, control):
        hist = self.points2.get(control.name)
        if not hist:
            return (0.5, 0.5)
        return _value_at(hist, self.cycle, (0.5, 0.5))

    def set_point(self, name, point):
        d = self._changed_at()
        hist = self.points2.setdefault(name, [])
        hist[:] = [(c, v) for c, v in hist if c < d] + [(d, tuple(point))]
        self.answer(name, point)

    # -------------------------------------------------------------- waits
    def wait(self, control, how):
        if self.in_top_level():
            raise ScriptRuntimeError(
                f"a wait for '{control.name}' cannot be in the top level inside Blender "
                "(the timeline is not running yet): wait in a script")
        key = (self.cycle, control.name)
        if key in self.answered:
            if self._unmute_at == self.cycle:     # the rest of the cycle is new output
                self.session._muted = False
                self._unmute_at = None
            return self.answered[key]
        self._epoch += 1                          # this execution of the cycle ends here
        raise WaitForInput(control.name, how, self.cycle)

    def waiting_for(self):
        """``(name, how)`` the session waits for, or None."""
        w = self.session.waiting
        return (w.name, w.how) if w is not None else None

    def answer(self, name, value):
        """Input ``value`` for ``name`` came in: answer the wait for it, if any."""
        s = self.session
        w = s.waiting
        if w is None or w.name != name:
            return False
        self.answered[(w.cycle, name)] = value
        self._unmute_at = w.cycle
        s.waiting = None
        s.invalidate(w.cycle)
        scene = s.scene
        if scene is not None:
            s.seek(scene.frame_current)
        resume_timeline(s)
        return True

    def pick(self, menu, index):
        """The user picked item ``index`` of the selection menu ``menu``."""
        control = (getattr(self.rt, "controls", None) or {}).get(menu)
        if control is None or control.kind != "selection":
            return False
        self.picked_at[(menu, index)] = time.monotonic()
        hist = self._history(control)
        old = max(float(_value_at(hist, self.cycle, control.default)), 0.0)
        new = apply_pick(control, old, index)
        item = self._find_item(menu)
        w = self.session.waiting
        if w is not None and w.name == menu:
            # the answer of wait_selection: the pick selects from the waiting cycle on
            self._store_quiet(item, new)
            hist[:] = [(c, v) for c, v in hist if c < w.cycle] + [(w.cycle, new)]
            self.answer(menu, float(index))
        elif item is not None:
            item.value = new               # the property update records the change
        else:
            self.changed(menu, new)
        return True

    def blinking(self, now=None):
        """``{(menu, index)}`` lit now by a recent pick (the overlay's feedback)."""
        now = time.monotonic() if now is None else now
        return {k for k, t in self.picked_at.items() if _lit(t, now)}


# ------------------------------------------------------------ the timeline
#: session -> True if a wait stopped playback (weak: a session run again is new)
_HELD = weakref.WeakKeyDictionary()


def _screen_playing():
    screen = getattr(bpy.context, "screen", None)
    return bool(screen is not None and screen.is_animation_playing)


def waiting_frame(sess):
    """The frame whose cycle waits (the timeline holds there)."""
    return sess.frame0 + sess.waiting.cycle


def hold_now(sess):
    """Hold the timeline at the waiting frame: stop playback (remembering it
    played) and go back to that frame if the timeline went past it."""
    if sess.waiting is None:
        return
    _HELD.setdefault(sess, _screen_playing())
    if _HELD[sess] and _screen_playing():
        bpy.ops.screen.animation_cancel(restore_frame=False)
    scene = sess.scene
    frame = waiting_frame(sess)
    if scene is not None and scene.frame_current > frame:
        scene.frame_set(frame)


def hold_timeline(sess):
    """A session waits (seen by the frame handler): hold the timeline, from a
    timer (a frame handler must not change the frame)."""
    if sess.waiting is None or sess in _HELD:
        return

    def later():
        try:
            hold_now(sess)
        except Exception as e:  # noqa: BLE001 - never raise into Blender
            print(f"Script: cannot hold the timeline: {type(e).__name__}: {e}")
        return None

    if bpy.app.background:        # nobody to answer, nothing plays: just remember it
        _HELD.setdefault(sess, False)
    else:
        bpy.app.timers.register(later, first_interval=0.0)


def resume_timeline(sess):
    """The wait was answered: play again if the wait stopped playback."""
    was_playing = _HELD.pop(sess, False)
    if not was_playing:
        return

    def play():
        try:
            if not _screen_playing():
                bpy.ops.screen.animation_play()
        except Exception as e:  # noqa: BLE001
            print(f"Script: cannot resume playback: {type(e).__name__}: {e}")
        return None

    bpy.app.timers.register(play, first_interval=0.0)
