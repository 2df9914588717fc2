"""A program's own display inside Blender: a Session honours the display and
output options, writes each frame once, when the timeline first reaches it,
and re-simulated cycles (seeking backward) draw nothing."""

from pathlib import Path

import pytest

import bpy

from script_addon.runtime.interp import Runtime  # noqa: E402

pytestmark = pytest.mark.bpy

DATA = Path(__file__).resolve().parent / "data"

PROGRAM = """
ldobj("tet");
lookat(3, -2.5, 2, 0.3, 0.3, 0.3, 0);
initdisplay();
script show()
{
    setobj("tet", "rz", t * 0.3);
    cleardisplay(); displayobj("tet"); flushdisplay();
    if (t == 7) { closedisplay(); stop; }
}
play show();
"""


@pytest.fixture
def run(addon, tmp_path):
    from script_addon.bridge import session as S

    scene = bpy.context.scene
    scene.frame_start, scene.frame_end = 1, 12
    prog = tmp_path / "show.s"
    prog.write_text(PROGRAM)

    def go(**options):
        options.setdefault("path", [str(DATA)])
        return S.run_file(str(prog), scene, options=options)

    yield go
    S.clear()


def terminal_frames(tmp_path, display, output, frames):
    """What the terminal interpreter writes for the same program."""
    rt = Runtime(out=lambda s: None, options={"display": display, "output": str(output),
                                               "path": [str(DATA)], "frames": frames})
    rt.run_source(PROGRAM, "show.s")
    rt.close()


def regis_frames(path):
    from script_addon.devices.replay import split_frames
    return split_frames(path.read_text(encoding="ascii"))


def test_regis_frames_written_once_in_timeline_order(run, tmp_path):
    scene = bpy.context.scene
    out = tmp_path / "session.rgs"
    s = run(display="regis", output=str(out))
    assert s.error is None, list(s.log)
    assert len(regis_frames(out)) == 1                 # frame 1 shown
    for f in (2, 3, 4, 5):
        scene.frame_set(f)
    assert len(regis_frames(out)) == 5
    scene.frame_set(2)                                 # backward: re-run, muted
    scene.frame_set(4)
    assert len(regis_frames(out)) == 5                 # no duplicates
    scene.frame_set(6)                                 # 5 again muted, 6 is new
    assert len(regis_frames(out)) == 6
    ref = tmp_path / "terminal.rgs"
    terminal_frames(tmp_path, "regis", ref, 6)
    assert regis_frames(out) == regis_frames(ref)      # the same frames, in order


def test_backward_seek_past_closedisplay_does_not_fail(run, tmp_path):
    scene = bpy.context.scene
    out = tmp_path / "closed.rgs"
    s = run(display="regis", output=str(out))
    scene.frame_set(10)                                # t == 7 closed the display
    assert s.error is None, list(s.log)
    assert len(regis_frames(out)) == 8
    scene.frame_set(3)                                 # re-run cycles 1..3 muted
    scene.frame_set(9)
    assert s.error is None and not s.paused, list(s.log)
    assert len(regis_frames(out)) == 8
    ref = tmp_path / "terminal.rgs"
    terminal_frames(tmp_path, "regis", ref, 20)
    assert regis_frames(out) == regis_frames(ref)


def test_vs100_session_writes_one_file_per_new_frame(run, tmp_path):
    scene = bpy.context.scene
    folder = tmp_path / "frames"
    s = run(display="vs100", output=str(folder))
    for f in (2, 3, 1, 2, 3, 4):
        scene.frame_set(f)
    assert s.error is None, list(s.log)
    assert sorted(p.name for p in folder.iterdir()) == [
        f"frame_{n:04d}.xbm" for n in range(1, 5)]


def test_default_display_is_none(run, tmp_path, monkeypatch):
    monkeypatch.setenv("SCRIPT_DISPLAY", "regis")     # the terminal's setting
    monkeypatch.chdir(tmp_path)
    s = run()
    bpy.context.scene.frame_set(3)
    assert s.error is None, list(s.log)
    assert s.rt.display is not None and s.rt.display.kind == "none"
    assert not any("\x1b" in line for line in s.log)
