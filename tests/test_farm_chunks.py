"""Farm rendering, the pure half (issue 20): chunk ranges, merging the chunks'
motion.json, one report per Script error, the command lines of other farms,
the payload a worker gets, and the --farm / --bake / --chunk usage. No bpy,
no cluster: milliseconds."""

from __future__ import annotations

import io
import sys
from pathlib import Path

import pytest

from conftest import ROOT
from script_addon import cli
from script_addon.farm import chunks as C
from script_addon.farm import payload as P

DATA = ROOT / "samples" / "data"


def test_split_covers_the_range_once_in_order():
    assert C.split(1, 8, 3) == [(1, 3), (4, 6), (7, 8)]
    assert C.split(5, 5, 10) == [(5, 5)]
    assert C.split(1, 100, 25) == [(1, 25), (26, 50), (51, 75), (76, 100)]
    for first, last, size in [(1, 100, 7), (3, 41, 1), (10, 11, 5)]:
        frames = [f for a, b in C.split(first, last, size) for f in range(a, b + 1)]
        assert frames == list(range(first, last + 1))
    with pytest.raises(ValueError):
        C.split(1, 8, 0)
    with pytest.raises(ValueError):
        C.split(8, 1, 3)


def test_default_size_gives_a_few_chunks_per_worker():
    assert C.default_size(1, 100, 2) == 13            # 8 chunks of at most 13
    assert len(C.split(1, 100, C.default_size(1, 100, 2))) == 8
    assert C.default_size(1, 3, 4) == 1
    assert C.default_size(1, 100, 0) == 25


def _motion(a, b, program="/w/r0/p.s"):
    return {"format": "script-motion", "version": 1, "program": program, "fps": 24,
            "frame_start": a, "frame_end": b,
            "frames": [{"frame": f, "objects": {}, "hidden": [], "camera": None}
                       for f in range(a, b + 1)]}


def test_merge_motion_orders_chunks_and_names_the_clients_program():
    merged = C.merge_motion([_motion(7, 8), _motion(1, 3), _motion(4, 6)], "/home/u/p.s")
    assert merged == dict(_motion(1, 8), program="/home/u/p.s")
    with pytest.raises(ValueError, match="overlap"):
        C.merge_motion([_motion(1, 4), _motion(4, 6)], "p.s")


def test_a_script_error_is_reported_once_with_its_frame():
    msg = "/u/p.s:3:5: error: division by zero\n    x = 1 / (t - 4);\n        ^"
    lines = C.report([C.Failure((7, 8), msg, 5), C.Failure((4, 6), msg, 5),
                      C.Failure((9, 9), "KilledWorker: gone", script=False)])
    text = "\n".join(lines)
    assert text.count("division by zero") == 1
    assert "at frame 5; frames 4..6, 7..8 not rendered" in text
    assert "frames 9..9 failed: KilledWorker: gone" in text
    top = "\n".join(C.report([C.Failure((1, 3), "p.s:1:1: error: x", None)]))
    assert "at the program's top level; frames 1..3" in top


def test_blender_command_lines_for_a_generic_queue():
    assert C.blender_commands("/f/dm.blend", [(1, 3), (4, 5)]) == [
        "blender -b /f/dm.blend -s 1 -e 3 -a", "blender -b /f/dm.blend -s 4 -e 5 -a"]
    assert C.blender_commands("my dm.blend", [(2, 2)], output="/out/f_####") == [
        "blender -b 'my dm.blend' -o '/out/f_####' -s 2 -e 2 -a"]


PROGRAM = """
ldobj("arm");
real phase;
track h;
tkload(h, "height");
script swing() { phase = phase + 0.3; setobj("part0", "rz", sin(phase)); }
play swing();
"""


def test_payload_ships_what_the_program_reads(tmp_path, monkeypatch):
    """arm.obj (found in SCRIPT_PATH) names base.prm next to itself, which names
    its .shp: all of them travel; so do the program's own .trk and
    script_builtins.py, and nothing the program does not read."""
    prog_dir = tmp_path / "prog"
    prog_dir.mkdir()
    (prog_dir / "p.s").write_text(PROGRAM)
    (prog_dir / "height.trk").write_text((ROOT / "samples" / "ex1_height.trk").read_text())
    (prog_dir / "script_builtins.py").write_text("")
    (prog_dir / "unused.shp").write_text("not read")
    monkeypatch.setenv("SCRIPT_PATH", str(DATA))
    monkeypatch.chdir(tmp_path)
    args = cli.build_parser().parse_args([str(prog_dir / "p.s"), "--render", "out",
                                          "--engine", "CYCLES", "--set", "k=2"])
    pay, warnings = P.collect(prog_dir / "p.s", args, 8)
    assert warnings == []
    roots = dict((root, files) for root, files in pay["roots"])
    assert set(roots[str(prog_dir)]) == {"p.s", "height.trk", "script_builtins.py"}
    shipped = set(roots[str(DATA)])
    assert {"arm.obj", "base.prm"} <= shipped and any(n.endswith(".shp") for n in shipped)
    assert roots[str(DATA)]["arm.obj"] == (DATA / "arm.obj").read_bytes()
    assert "unused.shp" not in str(pay)

    program, worker_roots, builtins, rename = P.unpack(pay, tmp_path / "w")
    assert program.read_text() == PROGRAM
    assert (worker_roots[1] / "base.prm").read_bytes() == (DATA / "base.prm").read_bytes()
    assert rename[str(worker_roots[1])] == str(DATA)
    ns = P.chunk_args(pay, program, worker_roots, builtins, "/o", 4, 6)
    expect = cli.build_parser().parse_args(
        [str(program), "--render", "/o", "--frames", "4:6", "--engine", "CYCLES",
         "--set", "k=2", *[a for r in worker_roots[1:] for a in ("--path", str(r))]])
    assert vars(ns) == vars(expect)

    # the worker's copy runs in the terminal interpreter with only those files
    monkeypatch.setenv("SCRIPT_PATH", "")
    out = io.StringIO()
    path_args = [a for r in worker_roots[1:] for a in ("--path", str(r))]
    assert cli.main([str(program), "--frames", "3", *path_args], stdout=out,
                    stderr=out) == 0, out.getvalue()


def test_payload_keeps_names_that_climb_out_of_the_program_folder(tmp_path, monkeypatch):
    shared = tmp_path / "shared"
    shared.mkdir()
    (shared / "h.trk").write_text((ROOT / "samples" / "ex1_height.trk").read_text())
    (tmp_path / "prog").mkdir()
    prog = tmp_path / "prog" / "p.s"
    prog.write_text('track h;\ntkload(h, "../shared/h");\n')
    monkeypatch.setenv("SCRIPT_PATH", "")
    monkeypatch.chdir(tmp_path / "prog")
    args = cli.build_parser().parse_args([str(prog), "--render", "out"])
    pay, _ = P.collect(prog, args, 1)
    program, roots, _, _ = P.unpack(pay, tmp_path / "w")
    assert (roots[0] / ".." / "shared" / "h.trk").is_file()
    assert (tmp_path / "w") in program.resolve().parents


def test_a_syntax_error_stops_the_client_before_any_farm(tmp_path):

    bad = tmp_path / "bad.s"
    bad.write_text("real x\nx = 1;\n")
    err = io.StringIO()
    rc = cli.main([str(bad), "--render", str(tmp_path / "o"), "--frames", "1:4",
                   "--farm", "tcp://127.0.0.1:9"], stdout=io.StringIO(), stderr=err)
    assert rc == 1 and f"{bad}:2:1: error:" in err.getvalue()
    assert not (tmp_path / "o").exists()


def test_an_unreachable_scheduler_is_reported(tmp_path, monkeypatch):

    from script_addon.farm import client
    monkeypatch.setattr(client, "CONNECT_TIMEOUT", "1s")
    prog = tmp_path / "p.s"
    prog.write_text("script s() { }\nplay s();\n")
    rc, out, err = run([str(prog), "--render", str(tmp_path / "o"), "--frames", "1:4",
                        "--farm", "tcp://127.0.0.1:9"])
    assert rc == 1 and "cannot reach the scheduler at tcp://127.0.0.1:9" in err
    assert "Traceback" not in err


def run(argv):
    out, err = io.StringIO(), io.StringIO()
    return cli.main(argv, stdout=out, stderr=err), out.getvalue(), err.getvalue()


def test_farm_without_dask_says_how_to_install_it(tmp_path, monkeypatch):
    prog = tmp_path / "p.s"
    prog.write_text("script s() { }\nplay s();\n")
    for name in [m for m in sys.modules if m == "distributed" or m.startswith("distributed.")]:
        monkeypatch.delitem(sys.modules, name)
    monkeypatch.setitem(sys.modules, "distributed", None)     # import distributed fails
    rc, out, err = run([str(prog), "--render", str(tmp_path / "o"), "--frames", "1:4",
                        "--farm", "local:2"])
    assert rc == 2 and "pip install '.[farm]'" in err and "Traceback" not in err
    assert not (tmp_path / "o").exists()


@pytest.mark.parametrize("argv, message", [
    (["--farm", "local:2", "--frames", "1:4"], "--farm needs --render DIR"),
    (["--render", "o", "--farm", "local:2", "--frames", "1:4", "--blend", "x.blend"],
     "--blend does not go with --farm"),
    (["--render", "o", "--farm", "local:2", "--frames", "1:4", "--output", "x.rgs"],
     "--output does not go with --farm"),
    (["--render", "o", "--farm", "local:2", "--frames", "1:4", "--chunk", "0"],
     "--chunk takes a number of frames >= 1"),
    (["--render", "o", "--farm", "localhost:2", "--frames", "1:4"],
     "--farm takes local:K or a scheduler address"),
    (["--chunk", "3"], "--chunk goes with --farm or --bake"),
    (["--bake"], "--bake needs --blend"),
    (["--bake", "--blend", "x.blend", "--render", "o"], "drop --render"),
])
def test_farm_bake_and_chunk_usage(tmp_path, monkeypatch, argv, message):

    monkeypatch.chdir(tmp_path)
    prog = tmp_path / "p.s"
    prog.write_text("script s() { }\nplay s();\n")
    rc, out, err = run([str(prog), *argv])
    assert rc == 2, (out, err)
    assert message in err and err.startswith("script: usage error:")


def test_without_frames_the_farm_finds_the_programs_own_frames(tmp_path, monkeypatch):
    """No --frames: as --render, the farm shares out the program's own frames
    (its cycles over all plays), or the scene range when a play goes on."""
    from script_addon import options
    from script_addon.farm import client

    prog = tmp_path / "two.s"
    prog.write_text("script s() { if (t == 6) stop; }\nplay s();\nplay s();\n")
    args = cli.build_parser().parse_args([str(prog), "--render", "out", "--farm", "local:1"])
    assert client.check_args(args) == (str(prog), None, None)
    pay, _ = P.collect(prog, args, None)
    assert pay["length"] == 14
    forever = tmp_path / "forever.s"
    forever.write_text("script s() { }\nplay s();\n")
    monkeypatch.setattr(P, "RENDER_LOOKAHEAD", 30)
    pay, _ = P.collect(forever, args, None)
    assert pay["length"] is None and options.SCENE_RANGE == (1, 250)
