"""Viewing and display built-ins called from Script programs (end to end)."""

import pytest

from script_addon.runtime import interp

import regis_reader as rr  # noqa: E402
from script_addon.devices import close_display  # noqa: E402
from script_addon.errors import ScriptError  # noqa: E402

PROGRAM = """
initdisplay();
initview();
lookat(50, 30, 10, 0, 0, 0, 0);
perspective(0.785398, 1.33333333, 1, 1e5);
for (i = 0; i < 3; i = i + 1) {
    cleardisplay();
    displayline(0, 0, 640, 480);
    displayline(0, 480, 640 * i / 2, 0);
    flushdisplay();
}
closedisplay();
"""


def run(text, options):
    rt = interp.Runtime(out=None, options=options)
    try:
        rt.run_source(text, "test.s")
    finally:
        close_display(rt)
    return rt


def test_program_writes_regis_frames(tmp_path):
    out = tmp_path / "out.rgs"
    run(PROGRAM, {"display": "regis", "output": str(out)})
    frames = rr.read_frames(out.read_text())
    assert len(frames) == 3

    def undirected(fr):
        return {tuple(sorted([(a, b), (c, d)])) for a, b, c, d in fr.lines}
    # the two lines share their end (64, 479): one polyline, in either order
    assert undirected(frames[0]) == {((64, 479), (703, 0)), ((64, 0), (64, 479))}
    assert frames[0].positions == 1
    assert undirected(frames[2]) == {((64, 479), (703, 0)), ((64, 0), (703, 479))}


def test_program_writes_xbm_frames(tmp_path):
    run(PROGRAM, {"display": "vs100", "output": str(tmp_path)})
    assert sorted(p.name for p in tmp_path.iterdir()) == [
        "frame_0001.xbm", "frame_0002.xbm", "frame_0003.xbm"]


def test_display_before_initdisplay_is_a_located_error():
    with pytest.raises(ScriptError) as e:
        run("x = 1;\ndisplayline(0, 0, 1, 1);\n", {"display": "none"})
    text = str(e.value)
    assert "test.s:2:" in text and "initdisplay" in text and "Traceback" not in text


def test_bad_view_is_a_located_error():
    with pytest.raises(ScriptError) as e:
        run("lookat(1, 2, 3, 1, 2, 3, 0);\n", {"display": "none"})
    assert "test.s:1:" in str(e.value) and "same point" in str(e.value)


def test_displayobj_of_a_loaded_cube_matches_the_golden_frame(tmp_path):
    """samples/data/cube.prm is the cube of side 1; seen from (3,2,1.5) it looks
    exactly like the side-2 cube of the golden frame seen from (6,4,3)."""
    from pathlib import Path

    from script_addon.devices.regis import SETUP
    from test_devices_regis import GOLDEN_CUBE
    samples = Path(__file__).parent.parent / "samples" / "data"
    out = tmp_path / "cube.rgs"
    rt = interp.Runtime(out=None, options={"display": "regis", "output": str(out)})
    rt.current_dir = str(samples)
    try:
        rt.run_source('ldobj("cube");\ninitdisplay();\nlookat(3, 2, 1.5, 0, 0, 0, 0);\n'
                      'cleardisplay(); displayobj("cube"); flushdisplay();\n',
                      str(samples / "cube_view.s"))
    finally:
        close_display(rt)
    assert out.read_text() == SETUP + GOLDEN_CUBE
