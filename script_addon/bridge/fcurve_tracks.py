"""Script tracks as F-curves: inside Blender the F-curve is the truth (SPEC §12).

Where a track lives
    Every global track of a program run in Blender is a set of F-curves of
    the **scene** the program is bound to: one F-curve per mark value, in an
    F-curve group named after the track. The F-curves animate a float array
    custom property of the scene, ``scene["script_tracks"][PROGRAM][TRACK]``,
    so their data path is ``["script_tracks"]["hello.s"]["px"]`` with array
    index *i* for mark value *i* (they resolve, so the Graph Editor shows them
    as valid channels). Each mark is a keyframe: x = the frame where a
    program started at the timeline's first frame reads the key, y = value.
    That is ``frame0 + key`` (SPEC §6: cycle n is frame ``frame0 + n``, and a
    script reads ``tkget(trk, t)`` with ``t == n``), so scrubbing to a key's
    frame shows the object at that key's value; marks themselves, the
    built-ins and ``.trk`` files keep track times. ``frame0`` is the program's
    binding's (the scene's ``frame_start`` when it ran), saved with the track
    as ``frame0``; F-curves saved without it (older files) have key k at
    frame k and are moved when their program runs.

    Why the scene: the Graph Editor lists a scene's own animation whatever is
    selected ("Only Show Selected", on by default, filters objects only) and
    nothing has to be added to the view layer, the viewport or the render.
    An object (an Empty) would show only while it is visible and selected.

What is saved with the .blend (``scene["script_track_data"][PROGRAM][TRACK]``)
    ``kind`` (SPLINE, LINEAR or ACCMOTION: how the F-curves interpolate),
    ``edited`` (1 once the user edited the track: it is *pinned*, see below),
    ``nvalues``, the exact double ``keys`` and ``values`` (F-curves store
    float32; a double is used only while its float32 rounding is what the
    F-curve holds, so ``tkget(px, 0.1, 0)`` stays exactly 0.1 while an edited
    value is the F-curve's), ``manual`` (keys whose handles the user set),
    ``frame0`` (the frame of key 0) and ``group``.

Interpolation kinds
    The first interpolating built-in called on a track in a run sets its kind
    (``spline``/``mkspline``: SPLINE, ``linear``: LINEAR, ``accmotion``:
    ACCMOTION); a new track is SPLINE. SPLINE: value 0 is a BEZIER F-curve
    with FREE handles at one third of each interval computed from the marks'
    tension, continuity and bias (values 1..3, CONSTANT F-curves, hidden at
    first), so it evaluates to the Kochanek-Bartels curve. LINEAR: every
    value is a LINEAR F-curve. ACCMOTION: ``x0`` of each group is a Bezier
    F-curve whose segments are exactly the marks' parabolas (between marks;
    past the last mark the F-curve holds), ``v0`` and ``a`` are CONSTANT. The
    built-ins always compute from the marks, in double.

Edits flow back
    :meth:`FCurveTrack.refresh` compares the F-curves with what they held
    after our last write (a read-back of keys, handles, handle types and
    interpolation). A difference is the user's edit: the marks are taken from
    the value F-curve (its keyframes are the marks; the other F-curves give
    the mark's other values at the same frame), the track is normalised (the
    handles of TCB keys re-derived) and pinned, and the session is told (its
    checkpoints from the first affected cycle are dropped: ``Session.take_edits``).
    Refreshes happen at the start of every :meth:`Session.seek`,
    after every depsgraph update that touched an Action or a Scene (a
    Graph Editor edit) unless a modal transform is running, and after undo
    (those two from the handlers of :mod:`script_addon.bridge.handlers`).
    Between refreshes ``version`` is a plain counter: ``spline()`` stays O(1).

Manual handles
    A SPLINE key whose handle types are not FREE/FREE, whose interpolation is
    not BEZIER, or whose handles the user moved (the key itself unmoved) leaves
    TCB mode: its handles are the user's and are kept; ``spline()`` evaluates
    the F-curve on the two segments beside it. :func:`track_tools.use_tcb`
    brings it back.

Pinning
    When a program runs again its tracks start empty (SPEC §2). A track the
    user edited instead keeps its marks when the program runs again or the
    .blend is reopened: while the program's top level runs, its writes to a
    pinned track are dropped (logged once). Writes while playing still apply.
    :func:`track_tools.revert` unpins and runs the program again.

Writes of the top level wait until the first seek (:meth:`FCurveTrack.flush`),
so a loop of ``tkinsert`` writes the F-curves once. No bpy object is kept
between calls (undo and file loading free them): F-curves are found again by
data path each time. See docs/tracks_blender.md.

The modules of the family, bottom up (each imports only those before it):
``track_paths`` (data paths, saved ID properties), ``fcurve_io`` (one F-curve
as numpy arrays), ``track_edits`` (an :class:`Edit`, what it invalidates),
``running`` (the running sessions and their live tracks),
``track_displays`` (values, derived curves, paths), ``fcurve_track``
(:class:`FCurveTrack`), ``track_factory`` (a run's tracks and the built-in
wrappers), ``track_lookup`` (the track of a name or an F-curve); the Session
(``session.py``) owns what edits do to checkpoints. This module is the
family's public face: it re-exports their names and defines nothing else of
its own, so it must not be imported by any of them.
"""


from __future__ import annotations

from .fcurve_io import (F32, FREE, IP_BEZIER, IP_CONSTANT, IP_LINEAR, Curve,  # noqa: F401
                        accmotion_handles, flat_handles, read_curve, write_curve)
from .fcurve_track import FCurveTrack  # noqa: F401
from .running import factory_of, live_track, live_tracks  # noqa: F401
from .track_edits import Edit, first_cycle, transforming  # noqa: F401
from .track_factory import TrackFactory, attach  # noqa: F401
from .track_lookup import get_track, track_of_fcurve  # noqa: F401
from .track_paths import (ACCMOTION, DERIVED, KINDS, LINEAR, PROP_DATA,  # noqa: F401
                          PROP_VALUES, SPLINE, derived_path, ensure_property, meta,
                          parse_path, track_names, value_path)


def refresh_session(session, reseek=True):
    """:meth:`Session.refresh_tracks` of ``session``: take in F-curve edits."""
    return session.refresh_tracks(reseek)


def apply_edit(track, edit):
    """:meth:`FCurveTrack.tell_session`: the running program takes ``edit`` in."""
    track.tell_session(edit)
