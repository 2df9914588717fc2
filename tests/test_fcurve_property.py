"""The F-curve of a spline track *is* the Kochanek-Bartels curve (issue 5,
point 2): ``fcurve.evaluate(f)`` equals the pure evaluator for random tracks
with uneven spacing and T, C, B in [-1, 1]; linear tracks evaluate as LINEAR
keyframes. The Action API in use is the slotted one (Blender 5.x); 4.2's
``action.fcurves`` cannot run under this bpy.

Tolerance. F-curves store float32 and Blender evaluates them in float32
arithmetic, so the check is 1e-6 of the curve's value range (max - min of
its Bezier control points, or their magnitude if larger), plus what the
float32 frame axis allows: a handle's frame is rounded to float32, which
shifts the curve by up to its slope times one float32 step of the frame
number; and 2 * FLT_EPSILON absolute: Blender draws a segment whose values
all lie within FLT_EPSILON of each other as flat. Frames within 1e-4 of a key
are left out: there Blender returns the key's value (its binary search snaps
to a key within 0.0001 frames);
:func:`test_at_the_keys_the_fcurve_is_the_marks_value` checks the keys.
"""

from __future__ import annotations

import bpy
import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from script_addon.bridge import compat
from script_addon.bridge import fcurve_tracks as FT
from script_addon.tracks import linear_array, spline_array, spline_curve
from script_addon.tracks.vectorized import bezier_handles

pytestmark = pytest.mark.bpy

F32 = np.float32
FLT_EPSILON = float(np.finfo(F32).eps)
PROPERTY = settings(max_examples=120, deadline=None, derandomize=True, database=None,
                    suppress_health_check=[HealthCheck.function_scoped_fixture])


@pytest.fixture(scope="module")
def scene():
    bpy.ops.wm.read_factory_settings(use_empty=True)
    # a detached track's key k sits at frame frame_start + k: start at 0, so
    # that the F-curves are compared with the evaluators at the same numbers
    bpy.context.scene.frame_start = 0
    return bpy.context.scene


@st.composite
def tracks(draw, values=4):
    n = draw(st.integers(2, 9))
    start = draw(st.integers(-100, 100))
    gaps = draw(st.lists(st.integers(1, 40), min_size=n - 1, max_size=n - 1))
    keys = np.cumsum([start] + gaps).astype(float).tolist()
    p = draw(st.lists(st.floats(-1000, 1000), min_size=n, max_size=n))
    rest = draw(st.lists(st.tuples(*[st.floats(-1, 1)] * (values - 1)), min_size=n,
                         max_size=n))
    frames = draw(st.lists(st.floats(keys[0] - 5, keys[-1] + 5), min_size=40,
                           max_size=40))
    return [(k, (v, *r)) for k, v, r in zip(keys, p, rest)], frames


def off_keys(frames, keys):
    t = np.asarray(frames, float).astype(F32).astype(float)   # Blender's frames are float32
    d = np.min(np.abs(t[:, None] - np.asarray(keys)[None, :]), axis=1)
    return t[d > 1e-4]


def track_on(scene, marks, kind=FT.SPLINE):
    track = FT.FCurveTrack("pz", scene, "property.s")       # a detached track
    track.set_kind(kind)
    track.replace_all(marks)
    return track


@PROPERTY
@given(tracks())
def test_spline_fcurve_is_the_kb_curve(scene, case):
    marks, frames = case
    track = track_on(scene, marks)
    fc = track.curve(0)
    assert {k.interpolation for k in fc.keyframe_points} == {"BEZIER"}
    keys = track.keys()
    t = off_keys(frames, keys)
    want = spline_array(track, t)
    got = np.array([fc.evaluate(x) for x in t.tolist()])
    left, right = bezier_handles(track)
    ys = np.concatenate([[v[0] for _, v in marks], left[:, 1], right[:, 1]])
    scale = max(np.ptp(ys), np.max(np.abs(ys)), 1e-30)
    curve = spline_curve(track)
    dense = np.linspace(keys[0], keys[-1], 400)
    slope = max(abs(curve.derivative(x, s)) for x in dense.tolist() for s in (-1, 1))
    step = float(np.spacing(F32(max(abs(keys[0]), abs(keys[-1]), 1.0))))
    tol = 1e-6 * scale + slope * step + 2 * FLT_EPSILON
    assert np.max(np.abs(got - want), initial=0.0) <= tol


@PROPERTY
@given(tracks(values=3))
def test_linear_fcurves_are_the_linear_track(scene, case):
    marks, frames = case
    track = track_on(scene, marks, FT.LINEAR)
    t = off_keys(frames, track.keys())
    for i, fc in enumerate(track.curves()):
        assert {k.interpolation for k in fc.keyframe_points} == {"LINEAR"}
        want = linear_array(track, t, i)
        got = np.array([fc.evaluate(x) for x in t.tolist()])
        vals = [v[i] for _, v in marks]
        scale = max(np.ptp(vals), np.max(np.abs(vals)), 1e-30)
        assert np.max(np.abs(got - want), initial=0.0) <= 1e-6 * scale + 2 * FLT_EPSILON


def test_at_the_keys_the_fcurve_is_the_marks_value(scene):
    marks = [(0.0, (1.5, 0.2, -0.3, 0.9)), (3.0, (-7.25, -1.0, 1.0, 0.0)),
             (40.0, (0.1, 0.5, 0.0, -1.0))]
    track = track_on(scene, marks)
    for key, values in marks:
        assert track.curve(0).evaluate(key) == float(F32(values[0]))


def test_the_worked_example_to_1e6_of_its_range(scene):
    # docs/tracks.md: keys 0 2 6, values 0 4 2, tension 0.5 at key 2
    track = track_on(scene, [(0, (0, 0)), (2, (4, 0.5)), (6, (2, 0))])
    t = np.linspace(-1, 7, 801)
    got = np.array([track.curve(0).evaluate(x) for x in t.tolist()])
    assert np.max(np.abs(got - spline_array(track, t))) <= 1e-6 * 4


def test_the_fcurves_go_through_the_one_action_api_layer(scene):
    # compat is the only code that touches Action internals: 5.x slots, or
    # 4.2 LTS's action.fcurves (tools/test.sh runs this file under both)
    track = track_on(scene, [(0, (1, 0)), (5, (2, 0))])
    action = scene.animation_data.action
    if compat.SLOTTED:
        assert scene.animation_data.action_slot is not None
    else:
        assert {fc.data_path for fc in action.fcurves} >= {track.path}
    paths = {(fc.data_path, fc.array_index) for fc in compat.all_fcurves(action)}
    assert {(track.path, 0), (track.path, 1)} <= paths
    assert compat.find_fcurve(scene, track.path, 1) == track.curve(1)
    assert track.curve(0).group.name == "pz"


def test_only_compat_touches_the_action_api():
    # the F-curve track code reaches F-curves through compat alone, so it runs
    # on 4.2's action.fcurves as on slotted actions (4.4+, 5.x)
    from conftest import ROOT
    family = ("fcurve_tracks", "fcurve_track", "fcurve_io", "track_paths", "track_edits",
              "track_factory", "track_lookup", "track_displays", "running", "track_tools")
    for rel in [f"script_addon/bridge/{m}.py" for m in family] + [
            "operators/tracks.py", "operators/io_trk.py", "panels/graph.py"]:
        text = (ROOT / rel).read_text()
        for api in (".fcurves", ".layers", "channelbag", "action_slot", ".slots"):
            assert api not in text, (rel, api)


def test_data_paths_round_trip_any_program_name():
    for prog, name in (("hello.s", "px"), ('we "quote".s', "t1"), ("back\\slash", "a_b")):
        path = FT.value_path(prog, name)
        assert FT.parse_path(path) == (prog, name, None)
        assert FT.parse_path(FT.derived_path(prog, name, "velocity")) == (prog, name,
                                                                          "velocity")
    assert FT.parse_path('["script_tracks"]["p"]') is None
    assert FT.parse_path("location") is None
