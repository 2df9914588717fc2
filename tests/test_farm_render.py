"""Farm rendering on a real Dask cluster (issue 20, point 3), and the baked
.blend any farm renders (point 2).

Each run is a fresh ``python -m script_addon`` process; ``--farm local:2``
starts a local cluster of 2 worker processes (one thread each, 127.0.0.1)
that render their chunks in their own bpy module. The reference is one
process rendering the same frames; PNGs are compared pixel for pixel.
"""

from __future__ import annotations

import json
import os
import subprocess
import sys

import numpy as np
import pytest

from conftest import ROOT
from test_bridge_util import DATA


pytestmark = pytest.mark.bpy

SWING = """
ldobj("arm");
ldobj("ball");
real phase;
script swing()
{
    phase = phase + 0.3;
    setobj("part0", "rz", sin(phase));
    setobj("part1", "ry", -1.2 + 0.2 * t);
    setobj("ball", "pxyz", 8 * cos(phase), 8 * sin(phase), 2 + t);
    on (t == 5) setobj("ball", "visible", 0);
    %s
}
play swing();
"""

#: Only a Dask worker (a process started by multiprocessing's spawn) is killed:
#: the client runs the program once too, to find its data files.
IN_WORKER = "grep -q spawn_main /proc/$PPID/cmdline"


def script(*args, timeout=240):
    env = dict(os.environ, SCRIPT_PATH=str(DATA))
    proc = subprocess.run([sys.executable, "-m", "script_addon", *map(str, args)],
                          cwd=str(ROOT), env=env, capture_output=True, text=True,
                          timeout=timeout)
    return proc.returncode, proc.stdout, proc.stderr


def pixels(path):
    from PIL import Image
    return np.asarray(Image.open(path))


def frames(folder):
    return sorted(p.name for p in folder.glob("frame_*.png"))


def assert_same_frames(folder, reference, numbers):
    assert frames(folder) == [f"frame_{f:04d}.png" for f in numbers]
    for f in numbers:
        name = f"frame_{f:04d}.png"
        assert np.array_equal(pixels(folder / name), pixels(reference / name)), name


@pytest.fixture(scope="module")
def reference(tmp_path_factory):
    """Frames 1..8 of the sample in one process."""
    base = tmp_path_factory.mktemp("farm")
    prog = base / "swing.s"
    prog.write_text(SWING % "")
    rc, out, err = script(prog, "--render", base / "one", "--frames", "1:8")
    assert rc == 0, err[-2000:]
    return base, prog


def test_two_local_workers_in_chunks_of_3_equal_one_process(reference):
    base, prog = reference
    rc, out, err = script(prog, "--render", base / "farm", "--frames", "1:8",
                          "--farm", "local:2", "--chunk", "3")
    assert rc == 0, (out[-2000:], err[-2000:])
    assert "in 3 chunks of 3 on 2 workers" in out
    assert_same_frames(base / "farm", base / "one", range(1, 9))
    with open(base / "farm" / "motion.json", encoding="utf-8") as f:
        merged = json.load(f)
    with open(base / "one" / "motion.json", encoding="utf-8") as f:
        whole = json.load(f)
    assert merged == whole          # the program's path is the client's, too
    movie = base / "farm" / "swing.mp4"
    assert movie.is_file() and movie.stat().st_size > 1000
    assert movie.read_bytes()[4:8] == b"ftyp"          # an MP4 container


def test_a_worker_killed_mid_chunk_is_retried(reference, tmp_path):
    base, _ = reference
    mark = tmp_path / "killed"
    # the first worker to run cycle 3 of its chunk dies there, once
    kill = f'on (t == 3) sh("{IN_WORKER} && ! test -e {mark} && touch {mark} && kill -9 $PPID");'
    prog = tmp_path / "swing.s"
    prog.write_text(SWING % kill)
    rc, out, err = script(prog, "--render", tmp_path / "o", "--frames", "1:8",
                          "--farm", "local:2", "--chunk", "4")
    assert mark.exists()                                 # a worker was killed
    assert rc == 0, (out[-2000:], err[-2000:])
    assert_same_frames(tmp_path / "o", base / "one", range(1, 9))


def test_a_chunk_that_keeps_failing_is_reported_with_its_frames(tmp_path):
    # every worker that reaches frame 6 dies: that chunk is retried, then reported
    prog = tmp_path / "die.s"
    prog.write_text('ldobj("ball");\nlookat(20, -20, 10, 0, 0, 0, 0);\n'
                    'script s() { setobj("ball", "px", t);\n'
                    f'  on (t == 5) sh("{IN_WORKER} && kill -9 $PPID"); }}\nplay s();\n')
    rc, out, err = script(prog, "--render", tmp_path / "o", "--frames", "1:8",
                          "--farm", "local:2", "--chunk", "4")
    assert rc == 1
    assert "frames 5..8 failed: KilledWorker" in err and "Traceback" not in err
    assert frames(tmp_path / "o") == [f"frame_{f:04d}.png" for f in range(1, 5)]


def test_a_script_error_in_one_chunk_is_reported_once_with_its_frame(tmp_path):
    prog = tmp_path / "bad.s"
    prog.write_text('ldobj("ball");\nlookat(20, -20, 10, 0, 0, 0, 0);\n'
                    'script s() {\n  setobj("ball", "px", 1 / (t - 4));\n}\nplay s();\n')
    rc, out, err = script(prog, "--render", tmp_path / "o", "--frames", "1:8",
                          "--farm", "local:2", "--chunk", "3")
    assert rc == 1, (out, err)
    assert err.count("error: division by zero") == 1, err
    assert f"{prog}:4:" in err                        # the client's path, not a worker's
    assert "at frame 5; frames 4..6, 7..8 not rendered" in err
    assert "Traceback" not in err
    assert frames(tmp_path / "o") == [f"frame_{f:04d}.png" for f in (1, 2, 3)]


def test_baked_blend_renders_a_chunk_as_the_script_render(reference, tmp_path):
    """--blend --bake writes a .blend that plain Blender renders (no add-on):
    the bpy module in a fresh process does what ``blender -b FILE -s 4 -e 6
    -a`` does, and gives the script render's frames 4..6."""
    base, prog = reference
    blend = tmp_path / "swing.blend"
    rc, out, err = script(prog, "--blend", blend, "--bake", "--frames", "1:8",
                          "--chunk", "3")
    assert rc == 0, err[-2000:]
    assert f"blender -b {blend} -s 4 -e 6 -a" in out.splitlines()
    assert f"blender -b {blend} -s 7 -e 8 -a" in out.splitlines()
    code = ("import bpy, sys\n"
            "assert 'script_animation' not in sys.modules\n"
            f"bpy.ops.wm.open_mainfile(filepath={str(blend)!r})\n"
            "s = bpy.context.scene\n"
            "print('RANGE', s.frame_start, s.frame_end, flush=True)\n"
            f"s.render.filepath = {str(tmp_path / 'farm' / 'frame_####')!r}\n"
            "s.frame_start, s.frame_end = 4, 6\n"
            "bpy.ops.render.render(animation=True)\n")
    proc = subprocess.run([sys.executable, "-c", code], cwd=str(tmp_path),
                          env=dict(os.environ, SCRIPT_PATH=""), capture_output=True,
                          text=True, timeout=180)
    assert proc.returncode == 0, proc.stderr[-2000:]
    assert "RANGE 1 8" in proc.stdout
    assert_same_frames(tmp_path / "farm", base / "one", range(4, 7))


def test_the_local_cluster_listens_on_loopback_only():
    import distributed

    from script_addon.farm import client as farm_client
    cl, cluster, workers = farm_client.connect(distributed, "local:2")
    try:
        info = cl.scheduler_info()
        assert workers == 2 and len(info["workers"]) == 2
        assert cluster.scheduler_address.startswith("tcp://127.0.0.1:")
        for address, w in info["workers"].items():
            assert address.startswith("tcp://127.0.0.1:") and w["nthreads"] == 1
        pids = cl.run(os.getpid)                 # worker processes, not threads
        assert len(set(pids.values())) == 2 and os.getpid() not in pids.values()
        # every socket the cluster listens on (scheduler, its HTTP routes,
        # nannies, workers), in this process and its children, is on 127.0.0.1
        import psutil
        me = psutil.Process()
        procs = [me, *me.children(recursive=True)]
        assert set(pids.values()) <= {p.pid for p in procs}
        listening = [c.laddr for p in procs for c in p.net_connections(kind="inet")
                     if c.status == psutil.CONN_LISTEN]
        assert len(listening) >= 3                        # scheduler + 2 workers at least
        assert {a.ip for a in listening} == {"127.0.0.1"}, listening
    finally:
        cl.close()
        cluster.close()


def test_a_script_error_while_baking_writes_no_blend(tmp_path):
    prog = tmp_path / "bad.s"
    prog.write_text('ldobj("ball");\nscript s() {\n  setobj("ball", "px", 1 / (t - 4));\n}\n'
                    'play s();\n')
    blend = tmp_path / "bad.blend"
    rc, out, err = script(prog, "--blend", blend, "--bake", "--frames", "1:8")
    assert rc == 1 and f"{prog}:3:" in err and "division by zero" in err
    assert "Traceback" not in err and not blend.exists()
