"""The F-curve tracks of one run of a program, and the built-ins that learn how each is used.

Owns :class:`TrackFactory` (``rt.track_factory``: makes the
:class:`.fcurve_track.FCurveTrack` of every ``track`` global of a session,
empty unless the user pinned it, and keeps them in ``tracks``) and the
wrappers of the interpolating, derivative and query built-ins that fix a
track's kind and record how far ahead of a cycle it is read (what an edit
invalidates: ``track_edits.first_cycle``). It wraps built-ins only through
``Runtime.wrap_builtin`` (never by writing the runtime's namespace), and
does not restore checkpoints.
"""

from __future__ import annotations

from ..tracks.interp import spline_value
from ..tracks.track import Track
from .fcurve_track import FCurveTrack
from .track_paths import ACCMOTION, LINEAR, SPLINE


class TrackFactory:
    """Creates the :class:`FCurveTrack` of every ``track`` global of a session."""

    def __init__(self, session, rt):
        self.session = session
        self.rt = rt
        self.tracks = {}
        self.top_level = True        # until the first seek

    def __call__(self, name):
        scene = self.session.scene
        if scene is None:
            return Track(name)
        track = FCurveTrack(name, scene, self.session.key, factory=self)
        if not track.edited and (len(track) or track._declared):
            # a track starts empty (SPEC §2): what an earlier run left goes,
            # unless the user edited it (pinned)
            track._write_all([], [], None)
        self.tracks[name] = track
        return track

    def begin_play(self):
        self.top_level = False
        for track in self.tracks.values():
            track._hold = False
            track.flush()


_INTERPOLATING = {"linear": LINEAR, "accmotion": ACCMOTION}
_QUERIES = ("tkkey", "tklast", "tkprev", "tknext", "tkget")
#: read the track at a time, like the interpolating ones, without fixing its kind
_DERIVATIVES = ("dspline", "ddspline", "dlinear", "daccmotion")


def _read_at(trk, kind, t, factory):
    """An F-curve track is read at time ``t`` as ``kind``: how far ahead of
    the session it is read once its kind is fixed, else what it is read as."""
    if trk._kind_fixed and not factory.top_level:
        ahead = t - factory.session.done
        if ahead > trk.reach:
            trk.reach = ahead
    else:
        trk._observe(kind, t, factory)


def _interpolating(fn, kind, factory):
    def call(trk, t, *rest):
        if trk.__class__ is FCurveTrack:
            _read_at(trk, kind, t, factory)
        return fn(trk, t, *rest)
    return call


def _spline(fn, factory):
    def spline(trk, t):
        if trk.__class__ is FCurveTrack:
            _read_at(trk, SPLINE, t, factory)
            if trk._manual:
                return trk.manual_spline(t)
            return spline_value(trk, t)
        return fn(trk, t)
    return spline


def _mkspline(fn, factory):
    def call(trk):
        if trk.__class__ is FCurveTrack:
            trk._observe(SPLINE, None, factory)
        return fn(trk)
    return call


def _reading(fn, factory):
    def call(trk, t, *rest):
        if trk.__class__ is FCurveTrack:
            trk._observe(None, t, factory)
        return fn(trk, t, *rest)
    return call


def _query(fn, factory):
    def call(trk, *args):
        if trk.__class__ is FCurveTrack:
            trk._observe(None, None, factory)
        return fn(trk, *args)
    return call


def attach(session, rt):
    """Give ``rt`` F-curve tracks (``rt.track_factory``) and the built-ins that
    learn how each track is used (through ``rt.wrap_builtin``). Called by
    :class:`Session` for each run."""
    factory = TrackFactory(session, rt)
    rt.track_factory = factory
    for name, kind in _INTERPOLATING.items():
        rt.wrap_builtin(name, lambda fn, kind=kind: _interpolating(fn, kind, factory))
    for name, wrap in (("spline", _spline), ("mkspline", _mkspline)):
        rt.wrap_builtin(name, lambda fn, wrap=wrap: wrap(fn, factory))
    for name in _QUERIES:
        rt.wrap_builtin(name, lambda fn: _query(fn, factory))
    for name in _DERIVATIVES:
        rt.wrap_builtin(name, lambda fn: _reading(fn, factory))
    return factory
