"""Where a Script track lives in a scene: its data paths and its saved ID properties.

Owns the names of the scene's custom properties (``script_tracks``: the
animated float arrays the F-curves drive, ``script_track_data``: what is
saved per track), the interpolation kinds' names, the data paths of a
track's F-curves and of its derived curves, and the F-curve group a track
shows in. It reads and writes ID properties only: no F-curve, no track
object, no session (those sit above it: fcurve_io.py, fcurve_track.py).
"""

from __future__ import annotations

import re

import bpy

PROP_VALUES = "script_tracks"
PROP_DATA = "script_track_data"

SPLINE, LINEAR, ACCMOTION = "SPLINE", "LINEAR", "ACCMOTION"
KINDS = (SPLINE, LINEAR, ACCMOTION)
#: Derived (read-only) curves a track can show, see :mod:`.track_tools`.
DERIVED = ("velocity", "acceleration", "motion")


# --------------------------------------------------------------------------
# Data paths


def value_path(prog, name):
    """Data path of the F-curves of track ``name`` of program ``prog``."""
    esc = bpy.utils.escape_identifier
    return f'["{PROP_VALUES}"]["{esc(str(prog))}"]["{esc(str(name))}"]'


def derived_path(prog, name, what):
    """Data path of a derived curve (``what`` in :data:`DERIVED`)."""
    return value_path(prog, f"{name}:{what}")


_PATH = re.compile(r'\["' + PROP_VALUES + r'"\]\["((?:[^"\\]|\\.)*)"\]\["((?:[^"\\]|\\.)*)"\]\Z')


def parse_path(path):
    """``(prog, track, what)`` of one of our data paths (``what`` is None for a
    track's own F-curves, else the derived curve), or None."""
    m = _PATH.match(path or "")
    if m is None:
        return None
    unesc = bpy.utils.unescape_identifier
    prog, name = unesc(m.group(1)), unesc(m.group(2))
    what = None
    base, sep, tail = name.rpartition(":")
    if sep and tail in DERIVED:
        name, what = base, tail
    return prog, name, what


# --------------------------------------------------------------------------
# Scene storage: the animated property and the saved track data


def _child(group, key, create):
    value = group.get(key)
    if value is None and create:
        group[key] = {}
        value = group[key]
    return value


def meta(scene, prog, name, create=False):
    """The saved data of a track (an ID property group), or None."""
    root = scene.get(PROP_DATA)
    if root is None:
        if not create:
            return None
        scene[PROP_DATA] = {}
        root = scene[PROP_DATA]
    progs = _child(root, str(prog), create)
    if progs is None:
        return None
    data = progs.get(str(name))
    if data is None and create:
        progs[str(name)] = {"kind": SPLINE, "edited": 0, "nvalues": 0}
        data = progs[str(name)]
    return data


def track_names(scene):
    """``(prog, name)`` of every track saved in ``scene``, in order."""
    root = scene.get(PROP_DATA)
    if root is None:
        return []
    return [(prog, name) for prog in root.keys() for name in root[prog].keys()]


def ensure_property(scene, prog, name, length):
    """Make the animated property an array of ``length`` floats (0 for a scalar
    property, which derived curves use)."""
    root = scene.get(PROP_VALUES)
    if root is None:
        scene[PROP_VALUES] = {}
        root = scene[PROP_VALUES]
    group = _child(root, str(prog), True)
    current = group.get(str(name))
    if length == 0:
        if not isinstance(current, float):
            group[str(name)] = 0.0
        return
    if current is None or isinstance(current, (float, int)) or len(current) != length:
        group[str(name)] = [0.0] * length


def group_name(scene, prog, name, data):
    """The F-curve group of a track: its name, or ``name (prog)`` when another
    program of the scene already shows a track with that name."""
    group = data.get("group")
    if group:
        return group
    taken = set()
    for other, other_name in track_names(scene):
        if other != prog and other_name == name:
            got = meta(scene, other, other_name)
            if got is not None and got.get("group"):
                taken.add(got["group"])
    group = name if name not in taken else f"{name} ({prog})"
    data["group"] = group
    return group

