"""Headless rendering: ``python -m script_addon FILE.s --render DIR`` (issue 4, point 7).

Each run is a fresh process with the bpy module: the program runs in the
factory empty scene, its plays bind to the timeline, the frames render to
DIR/frame_NNNN.png and DIR/motion.json holds every Script object's
matrix_world per frame. Chunks rendered in separate processes give the
transforms of one run over the whole range (render-farm ready).
"""

from __future__ import annotations

import json
import os
import subprocess
import sys

import numpy as np
import pytest

from conftest import ROOT
from test_bridge_util import DATA, PREAMBLE, run_blender


def _preamble(code):
    """``code`` after test_bridge_util's preamble (bpy, the add-on registered)."""
    import textwrap
    return PREAMBLE.format(tests=str(ROOT / "tests"), root=str(ROOT), addon=True) + \
        textwrap.dedent(code)


pytestmark = pytest.mark.bpy   # every test renders in a bpy subprocess

PROGRAM = """
ldobj("arm");
ldobj("ball");
real phase;
script swing()
{
    phase = phase + 0.3;
    setobj("part0", "rz", sin(phase));
    setobj("part1", "ry", -1.2 + 0.2 * t);
    setobj("ball", "pxyz", 8 * cos(phase), 8 * sin(phase), 2 + t);
    on (t == 2) setobj("ball", "visible", 0);
}
play swing();
"""


def start(args, env_extra=None):
    env = dict(os.environ)
    env["SCRIPT_PATH"] = str(DATA)
    env.update(env_extra or {})
    return subprocess.Popen([sys.executable, "-m", "script_addon", *args], cwd=str(ROOT),
                            env=env, stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                            text=True)


def finish(proc, timeout=180):
    out, err = proc.communicate(timeout=timeout)
    return proc.returncode, out, err


def motion(folder):
    with open(folder / "motion.json", encoding="utf-8") as f:
        return json.load(f)


@pytest.fixture(scope="module")
def renders(tmp_path_factory):
    """1-4 in one process, 1-2 and 3-4 in two others (all at once)."""
    base = tmp_path_factory.mktemp("headless")
    prog = base / "swing.s"
    prog.write_text(PROGRAM)
    runs = {"all": ["--frames", "1:4", "--blend", str(base / "all.blend")],
            "a": ["--frames", "1:2"], "b": ["--frames", "3:4"]}
    procs = {k: start([str(prog), "--render", str(base / k), *v]) for k, v in runs.items()}
    results = {k: finish(p) for k, p in procs.items()}
    for k, (rc, out, err) in results.items():
        assert rc == 0, (k, out[-2000:], err[-2000:])
    return base, results


def test_frames_and_motion_file(renders):
    base, results = renders
    all_dir = base / "all"
    for f in range(1, 5):
        assert (all_dir / f"frame_{f:04d}.png").is_file()
    assert not (all_dir / "frame_0005.png").exists()
    m = motion(all_dir)
    assert m["format"] == "script-motion" and m["version"] == 1
    assert m["frame_start"] == 1 and m["frame_end"] == 4
    assert [fr["frame"] for fr in m["frames"]] == [1, 2, 3, 4]
    names = set(m["frames"][0]["objects"])
    assert names == {"arm", "part0", "part1", "part2", "base", "link1", "link2", "ball",
                     "ball_body"}
    ball = [np.array(fr["objects"]["ball"]) for fr in m["frames"]]
    # frame 1 is cycle 0: phase 0.3, the ball at (8 cos .3, 8 sin .3, 2)
    assert ball[0][:3, 3] == pytest.approx([8 * np.cos(0.3), 8 * np.sin(0.3), 2.0])
    assert ball[3][:3, 3] == pytest.approx([8 * np.cos(1.2), 8 * np.sin(1.2), 5.0])
    assert m["frames"][1]["hidden"] == [] and m["frames"][2]["hidden"] == ["ball", "ball_body"]
    # no camera in the program: one was made, the same for every frame
    cams = [fr["camera"] for fr in m["frames"]]
    assert cams[0] is not None and all(c == cams[0] for c in cams)
    from PIL import Image
    imgs = [np.asarray(Image.open(all_dir / f"frame_{f:04d}.png")) for f in (1, 2)]
    assert imgs[0].shape == (480, 640, 4)
    assert np.abs(imgs[0].astype(int) - imgs[1].astype(int)).sum() > 0


def test_chunks_in_separate_processes_give_the_same_transforms(renders):
    base, _ = renders
    whole = {fr["frame"]: fr for fr in motion(base / "all")["frames"]}
    chunks = motion(base / "a")["frames"] + motion(base / "b")["frames"]
    assert [fr["frame"] for fr in chunks] == [1, 2, 3, 4]
    for fr in chunks:
        assert fr == whole[fr["frame"]]        # transforms, hidden and camera exactly


def test_blend_saved_with_the_program_and_its_binding(renders):
    base, _ = renders
    (got,) = run_blender(f"""
        from script_addon.bridge import session as S
        bpy.ops.wm.open_mainfile(filepath={str(base / "all.blend")!r})
        scene = bpy.context.scene
        scene.frame_set(4)
        print("RESULT " + json.dumps({{
            "texts": [t.name for t in bpy.data.texts],
            "bound": [s.key for s in S.SESSIONS.values() if s.bound],
            "range": [scene.frame_start, scene.frame_end],
            "ball": list(bpy.data.objects["ball"].location),   # hidden: not evaluated
            "camera": scene.camera.name if scene.camera else None}}))
    """, env=dict(os.environ, SCRIPT_PATH=str(DATA)))
    assert got["texts"] == ["swing.s"] and got["bound"] == ["swing.s"]
    assert got["range"] == [1, 250]            # the scene's range, not the rendered one
    assert got["ball"] == pytest.approx([8 * np.cos(1.2), 8 * np.sin(1.2), 5.0])
    assert got["camera"] == "Script Render Camera"


def test_a_program_camera_is_kept(tmp_path):
    prog = tmp_path / "view.s"
    prog.write_text('ldobj("ball");\nlookat(20, -20, 10, 0, 0, 0, 0);\n'
                    'script s() { setobj("ball", "px", t); }\nplay s();\n')
    rc, out, err = finish(start([str(prog), "--render", str(tmp_path / "o"), "--frames", "1"]))
    assert rc == 0, err
    m = motion(tmp_path / "o")
    cam = np.array(m["frames"][0]["camera"])
    assert cam[:3, 3] == pytest.approx([20, -20, 10])   # the Script camera, not a made one
    assert (tmp_path / "o" / "frame_0001.png").is_file()


def test_errors_and_usage(tmp_path):
    bad = tmp_path / "bad.s"
    bad.write_text('ldobj("ball");\nscript s() { setobj("ball", "px", 1 / (t - 1)); }\nplay s();\n')
    syntax = tmp_path / "syntax.s"
    syntax.write_text("real x\nx = 1;\n")
    good = tmp_path / "good.s"
    good.write_text("script s() { }\nplay s();\n")
    procs = {
        "runtime": start([str(bad), "--render", str(tmp_path / "r"), "--frames", "3"]),
        "syntax": start([str(syntax), "--render", str(tmp_path / "s")]),
        "engine": start([str(good), "--render", str(tmp_path / "e"), "--engine", "NOPE"]),
        "two": start([str(good), str(good), "--render", str(tmp_path / "t")]),
        "frames": start([str(good), "--render", str(tmp_path / "f"), "--frames", "x"]),
    }
    res = {k: finish(p) for k, p in procs.items()}
    rc, out, err = res["runtime"]
    assert rc == 1 and f"{bad}:2:" in err and "division by zero" in err
    assert "Traceback" not in err
    assert not (tmp_path / "r" / "frame_0001.png").exists()
    rc, out, err = res["syntax"]
    assert rc == 1 and f"{syntax}:2:1: error:" in err and "Traceback" not in err
    rc, out, err = res["engine"]
    assert rc == 2 and "unknown render engine 'NOPE'" in err and "BLENDER_WORKBENCH" in err
    assert res["two"][0] == 2 and "exactly one program" in res["two"][2]
    assert res["frames"][0] == 2 and "--frames" in res["frames"][2]


#: Two plays one after the other, output between and after them, and the
#: ReGIS display opened before and closed after the last play (issue 11).
TWO_PLAYS = """
ldobj("arm");
real n;
initdisplay();
script draw(real k, last) {
    n = n + 1;
    setobj("arm", "rz", n * 0.2 * k);
    cleardisplay(); displayobj("arm"); flushdisplay();
    print("draw %g t=%g\\n", k, t);
    if (t == last) stop;
}
print("begin\\n");
play draw(1, 2);
print("between n=%g\\n", n);
play draw(2, 1);
print("done n=%g\\n", n);
closedisplay();
"""


def test_render_without_frames_renders_the_programs_frames(tmp_path):
    prog = tmp_path / "two.s"
    prog.write_text(TWO_PLAYS)
    ref = tmp_path / "terminal.rgs"
    term = start([str(prog), "--display", "regis", "--output", str(ref)])
    rgs = tmp_path / "blender.rgs"
    proc = start([str(prog), "--render", str(tmp_path / "r"), "--display", "regis",
                  "--output", str(rgs)])
    rc_t, out_t, err_t = finish(term)
    assert (rc_t, err_t) == (0, ""), err_t
    assert out_t.splitlines() == ["begin", "draw 1 t=0", "draw 1 t=1", "draw 1 t=2",
                                  "between n=3", "draw 2 t=0", "draw 2 t=1", "done n=5"]
    rc, out, err = finish(proc)
    assert rc == 0, (out[-2000:], err[-2000:])
    # the program's five cycles are frames 1..5, and nothing more
    assert sorted(p.name for p in (tmp_path / "r").glob("*.png")) == [
        f"frame_{f:04d}.png" for f in range(1, 6)]
    assert [fr["frame"] for fr in motion(tmp_path / "r")["frames"]] == [1, 2, 3, 4, 5]
    # its output once, in order, as in the terminal (then Blender's render
    # log and our closing line)
    lines = out.splitlines()
    ours = out_t.splitlines()
    assert lines[:len(ours)] == ours, out
    assert all(lines.count(line) == 1 for line in ours), out
    assert lines[-1].startswith("script: rendered frames 1..5"), out
    assert "script:" not in err and " error: " not in err, err   # (Blender's EGL noise aside)
    # closedisplay() after the last play ran: the terminal's file, byte for byte
    assert rgs.read_bytes() == ref.read_bytes() and ref.stat().st_size > 0


def test_a_script_error_while_rendering_is_printed_once(tmp_path):
    prog = tmp_path / "late.s"
    prog.write_text('ldobj("ball");\nscript a() { if (t == 1) stop; }\n'
                    'script b() { setobj("ball", "px", 1 / (t - 2)); }\n'
                    'print("hi\\n");\nplay a();\nplay b();\n')
    rc, out, err = finish(start([str(prog), "--render", str(tmp_path / "r")]))
    assert rc == 1 and out == "hi\n"
    assert err.count("error:") == 1 and f"{prog}:3:" in err and "division by zero" in err
    assert "Traceback" not in err


def test_blender_c_script_render_plays_the_same_timeline(tmp_path):
    """``blender -b -c script FILE.s --render DIR``: the command of the enabled
    extension (its bridge already registered) renders the program's frames
    and prints its output once, in order."""
    prog = tmp_path / "two.s"
    prog.write_text('script a(real n) { print("a t=%g\\n", t); if (t == n) stop; }\n'
                    'print("begin\\n");\nplay a(1);\nprint("between\\n");\n'
                    'play a(0);\nprint("done\\n");\n')
    out_dir = tmp_path / "out"
    code = f"""
    import importlib, os
    command = importlib.import_module(ADDON.__name__ + ".script_addon.bridge.cli_command")
    rc = command.execute([{str(prog)!r}, "--render", {str(out_dir)!r}])
    print("RESULT", json.dumps([rc, sorted(os.listdir({str(out_dir)!r}))]))
    """
    proc = subprocess.run([sys.executable, "-c", _preamble(code)], cwd=str(ROOT),
                          capture_output=True, text=True, timeout=300)
    assert proc.returncode == 0, proc.stderr[-3000:]
    lines = proc.stdout.splitlines()
    result = json.loads([x for x in lines if x.startswith("RESULT ")][0][7:])
    assert result == [0, ["frame_0001.png", "frame_0002.png", "frame_0003.png",
                          "motion.json"]]
    ours = [x for x in lines if not x.startswith(("RESULT", "script:")) and
            ("t=" in x or x in ("begin", "between", "done"))]
    assert ours == ["begin", "a t=0", "a t=1", "between", "a t=0", "done"], proc.stdout
