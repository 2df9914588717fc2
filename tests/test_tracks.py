"""Track storage and the track built-ins (called directly with a runtime)."""

import os

import pytest

from script_addon.builtins import tracks as bt
from script_addon.builtins.registry import BUILTINS
from script_addon.errors import DataFileError, ScriptRuntimeError
from script_addon.runtime.interp import Runtime
from script_addon.tracks import Track


@pytest.fixture
def rt(tmp_path):
    """A real runtime whose program lives in tmp_path."""
    r = Runtime(out=lambda text: None)
    r.current_dir = str(tmp_path)
    return r


def make(name="px", marks=((0, (1.0,)), (10, (3.0,)), (4, (2.0,)))):
    t = Track(name)
    for k, v in marks:
        t.insert(k, v)
    return t


# ---------------------------------------------------------------- Track class

def test_marks_are_kept_sorted_and_unique():
    t = make()
    assert t.keys() == [0.0, 4.0, 10.0]
    t.insert(4, (9.0,))
    assert t.marks() == [(0.0, (1.0,)), (4.0, (9.0,)), (10.0, (3.0,))]
    assert len(t) == 3 and t.nvalues == 1


def test_version_changes_on_every_change_only():
    t = Track("px")
    seen = [t.version]
    t.insert(1, (1.0,))
    seen.append(t.version)
    t.insert(1, (2.0,))
    seen.append(t.version)
    t.delete(1)
    seen.append(t.version)
    t.replace_all([(0, (1.0,))])
    seen.append(t.version)
    assert len(set(seen)) == len(seen)
    v = t.version
    t.keys(), t.marks(), t.values_at(0), t.first_key(), t.prev_key(3)
    assert t.version == v


def test_copy_is_independent_and_identity_comparison():
    t = make()
    c = t.copy()
    assert c is not t and c != t and t == t
    assert c.marks() == t.marks() and c.name == t.name
    c.insert(20, (0.0,))
    assert len(t) == 3 and len(c) == 4
    t.assign(c)
    assert t.marks() == c.marks()


def test_deepcopy_keeps_sharing_and_drops_caches():
    import copy

    from script_addon.tracks import spline_value
    t = make()
    spline_value(t, 1.0)
    a, b = copy.deepcopy((t, [t]))
    assert type(a) is Track and a is b[0] and a is not t
    assert a.marks() == t.marks() and a._cache == {}


def test_negative_zero_key_is_zero():
    t = Track("px")
    t.insert(-0.0, (1.0,))
    t.insert(0.0, (2.0,))
    assert len(t) == 1
    assert repr(t.keys()[0]) == "0.0"


def test_repr_is_readable():
    assert repr(Track("px")) == "<Track 'px': empty>"
    assert repr(make()) == "<Track 'px': 3 marks x 1 value, keys 0..10>"


def test_empty_track_takes_any_count_and_remembers_the_last():
    t = make()
    for k in (0, 4, 10):
        t.delete(k)
    assert len(t) == 0 and t.nvalues == 1
    t.insert(1, (1.0, 2.0))
    assert t.nvalues == 2


# ---------------------------------------------------------------- built-ins

def test_builtins_are_registered_in_group_tracks():
    names = ["tkload", "tksave", "tkkey", "tkinsert", "tkdelete", "tkprev", "tknext",
             "tklast", "tkget", "linear", "mkspline", "spline", "accmotion"]
    for name in names:
        b = BUILTINS.get(name)
        assert b is not None and b.group == "tracks" and b.rt
    assert BUILTINS.get("tkinsert").min_args == 2
    assert BUILTINS.get("tkinsert").max_args is None
    assert BUILTINS.get("linear").max_args == 3


def test_insert_and_queries(rt):
    t = Track("px")
    assert bt.tkinsert(rt, t, 5.0, 1.0, 2.0) == 5.0
    bt.tkinsert(rt, t, 1.0, 3.0, 4.0)
    bt.tkinsert(rt, t, 9.0, 5.0, 6.0)
    assert bt.tkkey(rt, t) == 1.0
    assert bt.tklast(rt, t) == 9.0
    assert bt.tkprev(rt, t, 5.0) == 1.0
    assert bt.tkprev(rt, t, 5.5) == 5.0
    assert bt.tkprev(rt, t, 1.0) == 1.0      # nothing before: the first key
    assert bt.tkprev(rt, t, -7.0) == 1.0
    assert bt.tknext(rt, t, 5.0) == 9.0
    assert bt.tknext(rt, t, 0.0) == 1.0
    assert bt.tknext(rt, t, 9.0) == 9.0      # nothing after: the last key
    assert bt.tkget(rt, t, 5.0, 1.0) == 2.0
    assert bt.tkget(rt, t, 9.0, 0.0) == 5.0
    for value in (bt.tkkey(rt, t), bt.tkget(rt, t, 1.0, 0.0)):
        assert type(value) is float


def test_insert_replaces_existing_mark(rt):
    t = Track("px")
    bt.tkinsert(rt, t, 2.0, 1.0)
    bt.tkinsert(rt, t, 2.0, 7.0)
    assert t.marks() == [(2.0, (7.0,))]


def test_wrong_value_count(rt):
    t = make()
    with pytest.raises(ScriptRuntimeError, match="wrong value count") as e:
        bt.tkinsert(rt, t, 3.0, 1.0, 2.0)
    assert "'px'" in e.value.message and "1 value" in e.value.message
    assert len(t) == 3


def test_non_finite_key_is_refused(rt):
    t = Track("px")
    with pytest.raises(ScriptRuntimeError, match="not a finite number"):
        bt.tkinsert(rt, t, float("inf"), 1.0)
    with pytest.raises(ScriptRuntimeError, match="not a finite number"):
        bt.tkinsert(rt, t, float("nan"), 1.0)
    assert len(t) == 0


def test_delete(rt):
    t = make()
    assert bt.tkdelete(rt, t, 4.0) == 4.0
    assert t.keys() == [0.0, 10.0]
    with pytest.raises(ScriptRuntimeError, match=r"track 'px' has no mark at key 4$"):
        bt.tkdelete(rt, t, 4.0)
    with pytest.raises(ScriptRuntimeError, match="track 'e' is empty"):
        bt.tkdelete(rt, Track("e"), 1.0)


def test_tkget_errors(rt):
    t = make()
    with pytest.raises(ScriptRuntimeError, match="has no mark at key 2.5"):
        bt.tkget(rt, t, 2.5, 0.0)
    with pytest.raises(ScriptRuntimeError, match="value index 1 out of range"):
        bt.tkget(rt, t, 4.0, 1.0)
    with pytest.raises(ScriptRuntimeError, match="value index -1 out of range"):
        bt.tkget(rt, t, 4.0, -1.0)
    with pytest.raises(ScriptRuntimeError, match="not a whole number"):
        bt.tkget(rt, t, 4.0, 0.5)


@pytest.mark.parametrize("call", [
    lambda rt, t: bt.tkkey(rt, t),
    lambda rt, t: bt.tklast(rt, t),
    lambda rt, t: bt.tkprev(rt, t, 1.0),
    lambda rt, t: bt.tknext(rt, t, 1.0),
    lambda rt, t: bt.tkget(rt, t, 1.0, 0.0),
    lambda rt, t: bt.linear(rt, t, 1.0),
    lambda rt, t: bt.spline(rt, t, 1.0),
    lambda rt, t: bt.mkspline(rt, t),
    lambda rt, t: bt.accmotion(rt, t, 1.0),
])
def test_every_query_on_an_empty_track_names_it(rt, call):
    with pytest.raises(ScriptRuntimeError) as e:
        call(rt, Track("lx"))
    assert e.value.message == "track 'lx' is empty"


@pytest.mark.parametrize("call", [
    lambda rt, t: bt.tkkey(rt, t),
    lambda rt, t: bt.tkinsert(rt, t, 1.0, 2.0),
    lambda rt, t: bt.tkload(rt, t, "px"),
    lambda rt, t: bt.tksave(rt, t, "px"),
    lambda rt, t: bt.spline(rt, t, 1.0),
    lambda rt, t: bt.linear(rt, t, 1.0, 0.0),
    lambda rt, t: bt.accmotion(rt, t, 1.0),
])
def test_unset_tkptr(rt, call):
    with pytest.raises(ScriptRuntimeError) as e:
        call(rt, None)
    assert e.value.message == "tkptr is not set"


def test_not_a_track(rt):
    with pytest.raises(ScriptRuntimeError, match="expected a track, got a number"):
        bt.spline(rt, 1.0, 0.0)
    with pytest.raises(ScriptRuntimeError, match="expected a track, got a string"):
        bt.tkkey(rt, "px")


def test_tksave_then_tkload(rt, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    t = make(marks=((0, (0.1, 1 / 3)), (2.5, (1e-300, -2.0)), (7, (float("inf"), 5.0))))
    assert bt.tksave(rt, t, "px") == 3.0
    assert (tmp_path / "px.trk").is_file()           # .trk added, cwd-relative
    u = Track("other")
    assert bt.tkload(rt, u, "px") == 3.0
    assert u.marks() == t.marks() and u.name == "other"
    bt.tksave(rt, t, "copy.dat")                       # a suffix is kept as given
    assert (tmp_path / "copy.dat").is_file()


def test_tksave_goes_to_the_programs_folder(rt, tmp_path, monkeypatch):
    prog = tmp_path / "prog"
    prog.mkdir()
    (prog / "px.trk").write_text("trk 1\n0 99\n")       # stale file tkload finds first
    monkeypatch.chdir(tmp_path)
    rt.current_dir = str(prog)
    rt.current_dir = str(prog)
    t = make()
    bt.tksave(rt, t, "px")
    assert not (tmp_path / "px.trk").exists()
    u = Track("u")
    bt.tkload(rt, u, "px")
    assert u.marks() == t.marks()
    bt.tksave(rt, t, str(tmp_path / "abs"))                # absolute: as given
    assert (tmp_path / "abs.trk").is_file()


def test_tkload_bad_file_leaves_track_unchanged(rt, tmp_path):
    (tmp_path / "bad.trk").write_text("trk\n1\n0 1\n1 2\n2 x\n")
    t = make()
    before = t.marks()
    with pytest.raises(DataFileError) as e:
        bt.tkload(rt, t, "bad")
    assert (e.value.line, e.value.col) == (5, 3)
    assert t.marks() == before


def test_tkload_missing_file(rt):
    with pytest.raises(ScriptRuntimeError, match="not found"):
        bt.tkload(rt, Track("px"), "nowhere")


def test_tksave_unwritable(rt, tmp_path):
    with pytest.raises(ScriptRuntimeError, match="cannot write track file"):
        bt.tksave(rt, make(), str(tmp_path / "no" / "such" / "dir" / "px"))


def test_interpolation_builtins_return_floats(rt):
    t = Track("px")
    bt.tkinsert(rt, t, 0.0, 1.0, 2.0, 3.0)
    bt.tkinsert(rt, t, 4.0, 5.0, 6.0, 7.0)
    assert bt.linear(rt, t, 2.0) == 3.0
    assert bt.linear(rt, t, 2.0, 2.0) == 5.0
    assert bt.mkspline(rt, t) == 2.0
    assert bt.accmotion(rt, t, 2.0) == 1.0 + 2.0 * 2 + 3.0 * 4 / 2
    for v in (bt.linear(rt, t, 1.0), bt.spline(rt, t, 1.0), bt.accmotion(rt, t, 1.0)):
        assert type(v) is float
