"""Track and collision built-ins called from Script programs (end to end)."""

import sys

import pytest

from script_addon.runtime import interp

from script_addon.errors import DataFileError, ScriptError  # noqa: E402
from script_addon.tracks import Track, spline_value  # noqa: E402


def run(src, rt=None, filename="t.s"):
    rt = rt or interp.Runtime(out=lambda s: None)
    rt.run_source(src, filename)
    return rt


def error_of(src, rt=None):
    with pytest.raises(ScriptError) as e:
        run(src, rt)
    return e.value


def test_track_global_and_interpolation():
    rt = run("""
        track px;
        tkinsert(px, 0, 1, 0, 0, 0);
        tkinsert(px, 10, 3, 0.5, 0, 0);
        tkinsert(px, 4, -2, 0, 0.2, -0.3);
        a = linear(px, 2);
        b = spline(px, 7);
        c = tkprev(px, 4) + tknext(px, 4) * 100;
        d = tkget(px, 10, 1);
        n = mkspline(px);
    """)
    g = rt.globals
    assert isinstance(g["px"], Track) and g["px"].name == "px"
    assert g["a"] == pytest.approx(-0.5)
    assert g["b"] == spline_value(g["px"], 7.0)
    assert g["c"] == 0 + 1000 and g["d"] == 0.5 and g["n"] == 3


def test_tkptr_parameter_and_accmotion():
    rt = run("""
        track pz;
        function inittraj(tkptr tz; real z, vz;) { tkinsert(tz, 0, z, vz, -0.98); }
        inittraj(pz, 10, 2);
        z3 = accmotion(pz, 3);
    """)
    assert rt.globals["z3"] == pytest.approx(10 + 6 - 0.98 * 4.5)


def test_empty_track_error_names_track_and_position():
    e = error_of("track lx;\nx = tkkey(lx);\n")
    assert e.message == "track 'lx' is empty"
    assert (e.line, e.col) == (2, 5)


def test_unset_tkptr():
    e = error_of("function f() tkptr p; { return tklast(p); }\nx = f();\n")
    assert "tkptr is not set" in e.message


def test_wrong_value_count_from_script():
    e = error_of("track px;\ntkinsert(px, 0, 1, 2);\ntkinsert(px, 1, 1);\n")
    assert "wrong value count" in e.message and e.line == 3


def test_tkload_and_tksave(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    (tmp_path / "lx.trk").write_text("# path\ntrk\n1\n0 0\n10 5\n20 0\n")
    rt = run('track lx, ly;\nn = tkload(lx, "lx");\ntksave(lx, "copy");\n'
             'tkload(ly, "copy.trk");\nm = tklast(ly);\n')
    assert rt.globals["n"] == 3 and rt.globals["m"] == 20
    assert rt.globals["ly"].marks() == rt.globals["lx"].marks()


def test_bad_track_file_from_script(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    (tmp_path / "bad.trk").write_text("trk\n2\n0 1 2\n1 2\n")
    e = error_of('track px;\ntkload(px, "bad");\n')
    assert isinstance(e, DataFileError)
    assert (e.line, e.col) == (4, 4) and e.file.endswith("bad.trk")


def test_pscollision_from_script():
    rt = run("a = pscollision(0,0,1,0, 0,0,5, 0,0,-5, 1);\n"
             "b = pscollision(0,0,1,0, 0,0,5, 0,0,9, 1);\n"
             "c = (b == HUGE);\n")
    assert rt.globals["a"] == pytest.approx(0.4)
    assert rt.globals["b"] == sys.float_info.max and rt.globals["c"] == 1.0


def test_snapshot_copies_tracks():
    rt = run("track px;\ntkinsert(px, 0, 1);\n")
    copy = rt.globals["px"].copy()
    run("tkinsert(px, 5, 2);\n", rt)
    assert len(copy) == 1 and len(rt.globals["px"]) == 2
