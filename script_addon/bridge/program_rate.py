"""The program rate inside Blender: the Script panel's forward / stop /
reverse / slow-motion control (SPEC §15, docs/ui.md).

A program may have several roots (one per ``play``), so the control does not
set one root's rate: it sets the *program rate*, which multiplies the rate of
every root (``runtime/clock.py``: ``Clock.rate``; a root's effective rate is
its own rate times it). It is part of the program's state, not of Blender's
playback speed: the timeline still advances one cycle per frame, and what
changes is how far each instance's ``t`` moves in a cycle.

Like the panel's other controls the rate is kept as a *history* of
``(cycle, rate)`` changes: a change made while the scene shows the state
after ``d`` cycles is recorded at cycle ``d`` (it takes effect in the next
frame), later entries are dropped and the checkpoints after ``d`` are
forgotten. Before every cycle the session applies the history's rate
(:func:`apply`), and every checkpoint holds the clock, so seeking to any
frame gives the state that playing from the start, with the same changes at
the same cycles, gives. The history is saved in the session's binding (the
scene's ``script_sessions`` property): it is in the .blend, a resumed
binding takes it back, and undo and redo give it back
(:func:`reconcile`, from ``handlers.reconcile_bindings``). Running the
program again starts at rate 1.

Owns the history and its binding entry; imports nothing of the bridge.
"""

from __future__ import annotations

import math

#: The panel's buttons: (label, rate, icon).
PRESETS = (("Reverse", -1.0, "PLAY_REVERSE"), ("Stop", 0.0, "PAUSE"),
           ("Slow", 0.5, "TRACKING_FORWARDS_SINGLE"), ("Forward", 1.0, "PLAY"))
KEY = "rates"                 # the binding's entry: "cycle:rate,cycle:rate"
START = ((0, 1.0),)


def rate_at(history, cycle):
    """The program rate of ``history`` in cycle ``cycle``."""
    value = 1.0
    for c, v in history:
        if c > cycle:
            break
        value = v
    return value


def history(sess):
    return getattr(sess, "rate_history", None) or list(START)


def current(sess):
    """The rate of the next cycle (the one the control changes)."""
    return rate_at(history(sess), sess.done)


def apply(sess):
    """Before a cycle: the program rate of that cycle (cheap when unchanged)."""
    rt = sess.rt
    r = rate_at(sess.rate_history, sess.done) if len(sess.rate_history) > 1 else \
        sess.rate_history[0][1]
    if r != rt.clock.rate:
        rt.clock.set_program_rate(r, rt.roots)


def encode(hist):
    return ",".join(f"{c}:{v!r}" for c, v in hist)


def decode(text):
    """The history in a binding entry; [] if there is none or it is unreadable."""
    out = []
    for item in str(text or "").split(","):
        c, _, v = item.partition(":")
        try:
            c, v = int(c), float(v)
        except ValueError:
            return []
        if c < 0 or not math.isfinite(v) or (out and c <= out[-1][0]):
            return []
        out.append((c, v))
    return out


def start(sess, info=None):
    """A run begins: a resumed binding (``info``) takes its saved history."""
    saved = decode(dict(info).get(KEY, "")) if info else []
    sess.rate_history = saved or list(START)


def set_rate(sess, r):
    """The control: program rate ``r`` from the next cycle on; returns the
    cycle it takes effect at. Stores the history in the binding."""
    r = float(r)
    if not math.isfinite(r):
        raise ValueError(f"a rate must be a finite number, got {r}")
    d = sess.done
    hist = [(c, v) for c, v in history(sess) if c < d]
    if rate_at(hist, d) != r or not hist:
        hist.append((d, r))
    sess.rate_history = hist or list(START)
    sess.invalidate(d)
    sess._save_binding()
    return d


def save(sess, entry):
    """Write the history into the binding ``entry`` (a dict) if it is not 1 throughout."""
    hist = history(sess)
    if list(hist) != list(START):
        entry[KEY] = encode(hist)


def reconcile(sess, info):
    """After undo/redo: the history the binding says; True if it changed
    (the frames after the first difference are computed again)."""
    stored = decode(dict(info).get(KEY, "")) or list(START)
    hist = history(sess)
    if stored == hist:
        return False
    first = 0
    for (c1, v1), (c2, v2) in zip(stored, hist):
        if (c1, v1) != (c2, v2):
            first = min(c1, c2)
            break
    else:
        n = min(len(stored), len(hist))
        first = (stored if len(stored) > n else hist)[n][0]
    sess.rate_history = stored
    sess.invalidate(first)
    scene = sess.scene
    if sess.done > first and scene is not None:   # computed with the old rates
        frame = scene.frame_current                # (the objects are synced after)
        sess.seek(sess.frame0 + first - 1, sync=False)
        sess.seek(frame, sync=False)
    return True
