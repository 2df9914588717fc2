"""Issue 15, data files: deep, huge or out-of-range files load or fail at the
file's own line, never as the program's "out of memory" or "recursion too deep"."""

import os
import shutil
import subprocess
import sys
import textwrap
from pathlib import Path

import pytest

from script_addon.errors import DataFileError, ScriptError
from script_addon.formats.objfile import parse_obj
from script_addon.formats.shp import parse_shp
from script_addon.runtime.interp import Runtime
from script_addon.tracks.trkfile import parse_trk

REPO = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
DATA = os.path.join(REPO, "tests", "data")


def deep_obj(depth):
    """A valid compound object: joints j0 > j1 > ... nested ``depth`` levels deep."""
    decls = [f"j{i}: # 0 0 1" for i in range(depth)] + ["tip (tet.prm)"]
    struct = "".join(f"[j{i} " for i in range(depth)) + "tip" + "]" * depth
    return "\n".join(decls + [struct]) + "\n"


def run_in(folder, src, **kw):
    out = []
    rt = Runtime(out=out.append, **kw)
    rt.current_dir = str(folder)
    rt.run_source(textwrap.dedent(src), str(folder / "p.s"))
    return rt, "".join(out)


@pytest.fixture
def folder(tmp_path):
    for f in ("tet.prm", "tet.shp"):
        shutil.copy(os.path.join(DATA, f), tmp_path / f)
    return tmp_path


def test_an_object_nested_3000_levels_loads_and_moves(folder):
    (folder / "deep.obj").write_text(deep_obj(3000))
    rt, out = run_in(folder, '''
        ldobj("deep");
        setobj("j0", "px", 2);
        print("%g %g", getobj("tip", "px"), getobj("j2999", "pz"));
    ''', recursion_limit=50)
    assert out == "0 1"
    tip = rt.world.get("tip")
    assert len(list(tip.ancestors())) == 3000
    assert rt.world.world_matrix("tip")[0][3] == pytest.approx(2.0)
    assert rt.world.world_matrix("tip")[2][3] == pytest.approx(3000.0)


def test_a_deep_object_can_be_copied(folder):
    (folder / "deep.obj").write_text(deep_obj(2500))
    rt, out = run_in(folder, 'ldobj("deep");\ncpyobj("j0", "c");\nprint("ok");',
                     recursion_limit=50)
    assert out == "ok" and len(rt.world) == 2 * 2501


def test_an_unclosed_deep_structure_is_the_files_error(folder):
    text = deep_obj(3000)
    text = text[:text.rindex("]")]          # one ']' missing
    with pytest.raises(DataFileError) as info:
        parse_obj(text, str(folder / "bad.obj"), None)
    assert "not closed" in info.value.message and info.value.file.endswith("bad.obj")


@pytest.mark.parametrize("count", ["10000000000", "100000000000000000000"])
def test_a_shape_claiming_huge_counts_fails_at_its_line(count):
    text = f"shp\n{count} 1\n0 0 0\n1 0 0\n"
    with pytest.raises(DataFileError) as info:
        parse_shp(text, "big.shp")
    err = info.value
    assert err.file == "big.shp" and "file ends after 2 of" in err.message
    text = f"shp\n4 {count}\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 1 2\n"
    with pytest.raises(DataFileError) as info:
        parse_shp(text, "big.shp")
    assert "file ends after 1 of" in info.value.message


def test_a_shape_with_a_huge_count_through_ldobj_names_the_file(folder):
    (folder / "big.shp").write_text("shp\n100000000000000000000 1\n0 0 0\n")
    (folder / "big.prm").write_text("shape big.shp\n")
    with pytest.raises(ScriptError) as info:
        run_in(folder, 'ldobj("big");')
    err = info.value
    assert err.file.endswith("big.shp") and "out of memory" not in err.message
    assert "domain" not in err.message


@pytest.mark.parametrize("text,where", [
    ("shp\n3 1\n0 0 0\n1e309 0 0\n0 1 0\n3 0 1 2\n", (4, 1)),
    ("shp\n3 1\n0 0 0\n1 -1e400 0\n0 1 0\n3 0 1 2\n", (4, 3)),
])
def test_an_infinite_number_in_a_shape_is_an_error_at_it(text, where):
    with pytest.raises(DataFileError) as info:
        parse_shp(text, "inf.shp")
    assert (info.value.line, info.value.col) == where and "too large" in info.value.message


def test_an_infinite_number_in_a_primitive_or_object_is_an_error_at_it(folder):
    (folder / "c.prm").write_text("shape tet.shp\ncolor 1e309 0 0\n")
    with pytest.raises(ScriptError) as info:
        run_in(folder, 'ldobj("c");')
    assert info.value.file.endswith("c.prm") and info.value.line == 2
    with pytest.raises(DataFileError) as info:
        parse_obj("a: # 0 1e999 0\nt (tet.prm)\n[a t]\n", "o.obj", None)
    assert (info.value.line, info.value.col) == (1, 8)


def test_an_infinite_number_in_a_track_is_an_error_at_it():
    with pytest.raises(DataFileError) as info:
        parse_trk("trk\n1\n0 1\n1 1e309\n", "k.trk")
    assert (info.value.line, info.value.col) == (4, 3)
    with pytest.raises(DataFileError) as info:
        parse_trk("trk\n100000000000000000000\n", "k.trk")
    assert info.value.line == 2 and "too many" in info.value.message


@pytest.mark.parametrize("display,output", [("vs100", "out"), ("regis", "o.rgs")])
def test_no_numpy_warning_reaches_the_user(folder, display, output):
    prog = folder / "w.s"
    prog.write_text(textwrap.dedent('''
        lookat(1e308, 1e308, 1e308, 0, 0, 0, 0);
        ldobj("tet");
        setobj("tet", "sx", 1e308);
        initdisplay();
        displayobj("tet");
        flushdisplay();
        print("drawn\\n");
    '''))
    r = subprocess.run([sys.executable, "-m", "script_addon", "--display", display,
                        "--output", str(folder / output), str(prog)], cwd=REPO,
                       capture_output=True, text=True, timeout=120)
    assert "Warning" not in r.stderr and "script_addon/" not in r.stderr, r.stderr
    assert r.stdout == "drawn\n", r.stderr


@pytest.mark.parametrize("deep", [0, 3])
def test_event_trees_of_any_depth_run_as_shallow_ones_do(monkeypatch, deep):
    """The same program, its tree activated by recursion or (DEEP small) by the
    explicit stack, prints the same; and a tree 5000 levels deep runs."""
    from script_addon.runtime import events
    src = '''
        real deepest, total;
        script s(real d) {
            if (t == 0 && d < 12) { start s(d + 1); if (d == 5) start s(20); }
            if (d == 20 && t == 1) stop;
            if (d == 8 && t == 2) stop;
            total = total + d;
            if (d > deepest) deepest = d;
            print("%g:%g ", d, t);
            if (d == 0 && t == 4) stop;
        }
        play s(0);
    '''
    monkeypatch.setattr(events, "DEEP", 100)
    shallow = run_in(Path(DATA), src)[1]
    monkeypatch.setattr(events, "DEEP", deep)
    assert run_in(Path(DATA), src)[1] == shallow
    rt, out = run_in(Path(DATA), '''
        real deepest;
        script s(real d) { if (t == 0 && d < 5000) start s(d + 1); if (d > deepest) deepest = d;
                           if (d == 0 && t == 2) stop; }
        play s(0);
        print("%g", deepest);
    ''', recursion_limit=100)
    assert out == "5000"


def test_snapshots_keep_stopped_instances_that_variables_still_refer_to():
    import copy
    rt, out = run_in(Path(DATA), '''
        event kept;
        script kid() { if (t == 1) stop; }
        script s() { if (t == 0) kept = start kid(); if (t == 3) stop; }
        play s();
        print("%g", stopped(kept));
    ''')
    kept = rt.G["v_kept"]
    assert out == "1" and kept.dead and kept not in kept.parent.children   # pruned
    twin = copy.deepcopy(kept)
    assert twin is not kept and twin.dead and twin.parent.script is kept.parent.script
    assert twin.parent is not kept.parent and twin not in twin.parent.children
