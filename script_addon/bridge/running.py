"""The programs running now, by program key, and the F-curve tracks they own.

Owns the one registry of sessions (``SESSIONS``: program key -> Session;
``bridge/session.py`` adds and removes them) and the lookup of the live
tracks of a scene's running programs (a Session's runtime carries its
``track_factory``, whose ``tracks`` are its F-curve tracks). It imports
nothing of the package and touches no bpy data: the modules that make
tracks and sessions sit above it, so every one of them can ask it.
"""

from __future__ import annotations

SESSIONS: dict = {}            # program key -> Session


def sessions_of(scene):
    """The sessions bound to ``scene``."""
    name = scene.name
    return [s for s in SESSIONS.values() if s.scene_name == name]


def factory_of(session):
    """The track factory of a session's current run, or None."""
    f = getattr(getattr(session, "rt", None), "track_factory", None)
    return f if hasattr(f, "tracks") and hasattr(f, "session") else None


def live_tracks(scene):
    """The tracks of the programs running on ``scene``."""
    out = []
    for sess in sessions_of(scene):
        f = factory_of(sess)
        if f is not None:
            out.extend(f.tracks.values())
    return out


def live_track(scene, prog, name):
    """The running program ``prog``'s track ``name`` on ``scene``, or None."""
    if scene is None:
        return None
    for track in live_tracks(scene):
        if track.prog == prog and track.name == name:
            return track
    return None
