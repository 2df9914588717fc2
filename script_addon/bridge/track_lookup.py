"""Finding the track behind a name or an F-curve: the running program's, else a detached one.

Owns :func:`get_track` (the running program's track, else an
:class:`.fcurve_track.FCurveTrack` on the saved F-curves) and
:func:`track_of_fcurve` (the track and derived curve of one of our
F-curves). The live tracks themselves are found in ``running.py``. It only
finds tracks: it edits none and tells no session.
"""

from __future__ import annotations

from .fcurve_track import FCurveTrack
from .running import factory_of, live_track, live_tracks  # noqa: F401  (the lookup's face)
from .track_paths import meta, parse_path


def get_track(scene, prog, name, readonly=False):
    """The running program's track, else a detached one on the F-curves."""
    live = live_track(scene, prog, name)
    if live is not None:
        return live
    return FCurveTrack(name, scene, prog, readonly=readonly)


def track_of_fcurve(fc, scene, readonly=False):
    """``(track, what)`` of one of our F-curves (``what``: None or a derived
    curve's name), or ``(None, None)``."""
    if fc is None:
        return None, None
    parsed = parse_path(fc.data_path)
    if parsed is None:
        return None, None
    prog, name, what = parsed
    if readonly:
        live = live_track(scene, prog, name)
        if live is None and meta(scene, prog, name) is None:
            return None, None
    return get_track(scene, prog, name, readonly=readonly), what
