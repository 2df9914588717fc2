"""Device selection and the viewing and display built-ins, on a fake runtime."""

import math
import os

import numpy as np
import pytest

import regis_reader as rr
from script_addon.builtins import display as D
from script_addon.builtins import viewing as V
from script_addon.builtins.registry import BUILTINS
from script_addon.devices import (NullDevice, RegisDevice, VS100Device, close_display,
                                  device_kind, open_device)
from script_addon.errors import ScriptRuntimeError
from script_addon.devices.regis import SETUP
from script_addon.view.pipeline import Viewing
from test_view_support import FakeRuntime, FakeWorld, cube

VIEWING = {"initview": "", "lookat": "r r r r r r r", "polarview": "r r r r r r",
           "camera": "r r r r r r r r r r", "perspective": "r r r r",
           "window": "r r r r", "viewport": "r r r r", "setbackface": "r"}
DISPLAY = {"initdisplay": "", "cleardisplay": "", "flushdisplay": "",
           "closedisplay": "", "displayline": "r r r r", "displayobj": "s"}


def test_registered_with_groups_and_signatures():
    for names, group in ((VIEWING, "viewing"), (DISPLAY, "display")):
        for name, sig in names.items():
            b = BUILTINS.get(name)
            assert b is not None, name
            assert (b.group, b.sig, b.rt, b.returns) == (group, sig, True, "r")
            assert b.doc


# ------------------------------------------------------------- selection

@pytest.mark.parametrize("options, env, want", [
    ({}, {}, "none"),
    ({}, {"SCRIPT_DISPLAY": "regis"}, "regis"),
    ({}, {"SCRIPT_DISPLAY": "VS100"}, "vs100"),
    ({"display": "vs100"}, {"SCRIPT_DISPLAY": "regis"}, "vs100"),   # option wins
    ({"display": None}, {"SCRIPT_DISPLAY": "regis"}, "regis"),
    ({"display": "none"}, {"SCRIPT_DISPLAY": "regis"}, "none"),
    ({}, {"DISPLAY": ":0"}, "none"),                                 # X11's variable
])
def test_device_kind(options, env, want):
    assert device_kind(options, env) == want


def test_unknown_device_names_its_source():
    with pytest.raises(ScriptRuntimeError, match="SCRIPT_DISPLAY"):
        device_kind({}, {"SCRIPT_DISPLAY": "tek4014"})
    with pytest.raises(ScriptRuntimeError, match="use regis, vs100 or none"):
        device_kind({"display": "x11"}, {})


def test_open_device_kinds(tmp_path):
    assert isinstance(open_device("none"), NullDevice)
    assert isinstance(open_device("vs100", str(tmp_path)), VS100Device)
    out = []
    dev = open_device("regis", "-", out.append)
    assert isinstance(dev, RegisDevice)
    dev.line(0, 0, 1, 1)
    dev.flush()
    assert out and out[0].startswith("\x1bP0p")


def test_open_regis_makes_missing_folders_as_vs100_does(tmp_path):
    dev = open_device("regis", str(tmp_path / "no" / "such" / "f.rgs"))
    dev.line(0, 0, 1, 1)
    dev.close()
    assert (tmp_path / "no" / "such" / "f.rgs").read_text().startswith("\x1bP0p")
    (tmp_path / "file").write_text("x")
    with pytest.raises(ScriptRuntimeError, match="cannot open"):   # a file in the way
        open_device("regis", str(tmp_path / "file" / "f.rgs"))


# ------------------------------------------------------------- built-ins

def test_viewing_builtins_set_the_runtime_view():
    rt = FakeRuntime()
    assert V.lookat(rt, 50, 30, 10, 0, 0, 0, 0) == 0.0
    assert isinstance(rt.view, Viewing)
    want = Viewing()
    want.lookat(50, 30, 10, 0, 0, 0, 0)
    assert rt.view == want
    V.perspective(rt, 0.785398, 1.33333333, 1, 1e5)
    V.window(rt, -1, 1, -0.5, 0.5)
    V.viewport(rt, 0, 320, 0, 160)
    V.setbackface(rt, 1.0)
    assert rt.view.backface and rt.view.viewport == (0, 320, 0, 160)
    assert rt.view.window_tangents == pytest.approx((-1, 1, -0.5, 0.5))
    V.polarview(rt, 1, 2, 3, 0, 0, 0)
    assert np.allclose(rt.view.forward, (1, 0, 0))
    V.camera(rt, 0, 0, 0, 0, 0, 1, 0, 1, 0, 5)
    assert np.allclose(rt.view.eye, (0, 0, 5))
    V.setbackface(rt, 0.0)
    assert not rt.view.backface
    r = V.initview(rt)
    assert rt.view == Viewing()
    assert type(r) is float and r == 0.0


def test_display_before_initdisplay_is_an_error():
    rt = FakeRuntime()
    for fn, args in ((D.cleardisplay, ()), (D.flushdisplay, ()),
                     (D.displayline, (0, 0, 1, 1)), (D.displayobj, ("cube",))):
        with pytest.raises(ScriptRuntimeError, match="initdisplay"):
            fn(rt, *args)
    assert D.closedisplay(rt) == 0.0        # harmless


def test_demo_display_sequence_to_a_regis_file(tmp_path):
    out = tmp_path / "demo.rgs"
    world = FakeWorld({"scene": [cube(), cube((0, 0, 1.3), 0.3)]})
    rt = FakeRuntime({"display": "regis", "output": str(out)}, world)
    assert D.initdisplay(rt) == 0.0
    V.initview(rt)
    V.lookat(rt, 6, 4, 3, 0, 0, 0, 0)
    for i in range(3):
        D.cleardisplay(rt)
        D.displayobj(rt, "scene")
        D.displayline(rt, 0, 0, 640 * i / 2, 480)
        D.flushdisplay(rt)
    D.closedisplay(rt)
    assert rt.display is None
    frames = rr.read_frames(out.read_text())
    assert [len(f.lines) for f in frames] == [25, 25, 25]
    text = out.read_text()
    assert text.count("\n") == 4 and text.startswith(SETUP)    # setup, 3 frames


def test_displayobj_unknown_name_and_no_world():
    rt = FakeRuntime({"display": "none"}, FakeWorld({}))
    D.initdisplay(rt)
    with pytest.raises(ScriptRuntimeError, match="no object named 'ghost'"):
        D.displayobj(rt, "ghost")
    rt.world = None
    with pytest.raises(ScriptRuntimeError, match="ghost"):
        D.displayobj(rt, "ghost")


def test_displayobj_uses_backface_flag():
    world = FakeWorld({"c": [cube()]})
    rt = FakeRuntime({"display": "none"}, world)
    D.initdisplay(rt)
    V.lookat(rt, 6, 4, 3, 0, 0, 0, 0)
    D.displayobj(rt, "c")
    D.flushdisplay(rt)
    assert rt.display.lines_drawn == 12
    V.setbackface(rt, 1)
    D.cleardisplay(rt)
    D.displayobj(rt, "c")
    D.flushdisplay(rt)
    assert rt.display.lines_drawn == 12 + 9


def test_live_regis_goes_through_rt_write():
    rt = FakeRuntime({"display": "regis"})
    D.initdisplay(rt)
    D.displayline(rt, 0, 0, 640, 480)
    D.flushdisplay(rt)
    assert rt.out == [SETUP, "\x1bP0pS(E)W(I3)P[64,479]V[703,0]\n\x1b\\"]


def test_initdisplay_twice_clears_and_keeps_the_device(tmp_path):
    rt = FakeRuntime({"display": "vs100", "output": str(tmp_path)})
    D.initdisplay(rt)
    dev = rt.display
    D.displayline(rt, 0, 0, 640, 480)
    D.initdisplay(rt)
    assert rt.display is dev
    D.flushdisplay(rt)
    D.closedisplay(rt)
    assert len(dev.paths) == 1 and not dev.raster.any()


def test_closedisplay_writes_the_unflushed_frame(tmp_path):
    rt = FakeRuntime({"display": "vs100", "output": str(tmp_path)})
    D.initdisplay(rt)
    D.displayline(rt, 0, 0, 640, 480)
    D.flushdisplay(rt)
    D.displayline(rt, 0, 480, 640, 0)
    D.closedisplay(rt)
    assert sorted(os.listdir(tmp_path)) == ["frame_0001.xbm", "frame_0002.xbm"]
    # reopening after close starts a new device
    D.initdisplay(rt)
    assert rt.display.frames == 0
    close_display(rt)
    assert rt.display is None


def test_displayline_refuses_non_finite():
    rt = FakeRuntime({"display": "none"})
    D.initdisplay(rt)
    with pytest.raises(ScriptRuntimeError, match="finite"):
        D.displayline(rt, 0, 0, math.inf, 1)


def test_viewing_errors_from_builtins_are_script_errors():
    rt = FakeRuntime()
    with pytest.raises(ScriptRuntimeError, match="lookat"):
        V.lookat(rt, 1, 2, 3, 1, 2, 3, 0)
    with pytest.raises(ScriptRuntimeError, match="perspective"):
        V.perspective(rt, 4.0, 1, 1, 10)
