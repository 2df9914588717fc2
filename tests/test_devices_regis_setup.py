"""The regis stream's setup (screen addressing, colour map), colours, --mono, and
a stream that never scrolls the terminal, read by the terminal model."""

import io
import re
from pathlib import Path

import numpy as np
import pytest

import regis_reader as rr
from script_addon import cli
from script_addon.devices.regis import SETUP, RegisDevice
from script_addon.devices.regis_encode import plain_commands
from script_addon.devices.regis_palette import writing_colors

ROOT = Path(__file__).resolve().parent.parent
ESC = "\x1b"


def test_setup_addresses_the_whole_screen_and_sets_the_colour_map():
    assert SETUP == (ESC + "P0pS(A[0,0][767,479])S(I0)S(M0(D)1(R)2(Y)3(W))"
                     "W(V)W(P1)W(M1)W(I3)\n" + ESC + "\\")
    out = []
    RegisDevice(out.append)
    assert out == [SETUP]                      # written when the display opens
    term = rr.Terminal()
    assert term.feed(SETUP) == []              # no frame: nothing drawn or erased
    assert (term.width, term.height) == (768, 480) and term.setups == ["A", "M"]
    assert term.colormap == {0: (0, 0, 0), 1: (1, 0, 0), 2: (1, 1, 0), 3: (1, 1, 1)}
    assert term.background == 0 and term.foreground == 3


def corner_frame(setup):
    # the bottom address row, the right column, the diagonal between the corners
    body = plain_commands([0, 767, 0], [479, 0, 479], [767, 767, 767], [479, 479, 0])[0]
    return rr.read_frames(setup + ESC + "P0pS(E)" + body + ESC + "\\")[0]


def test_without_the_addressing_the_bottom_rows_are_lost():
    """A stock xterm -ti vt125 maps addresses 0..459 on its 460 rows: a line
    along the bottom address row 479 does not show; with the setup it does,
    on the 480th row, and so does the right column 767."""
    old = corner_frame("")
    assert old.screen.shape == (460, 768)
    assert not old.lit()[459, 100:767].any() and old.lit()[:, 767].all()
    new = corner_frame(SETUP)
    assert new.screen.shape == (480, 768)
    assert new.lit()[479, :].all() and new.lit()[:, 767].all()
    assert new.lit()[479, 0] and new.lit()[0, 767]           # the diagonal's ends
    assert old.lit().sum() < new.lit().sum() - 700


def device_stream(n, **kw):
    out = []
    dev = RegisDevice(out.append, **kw)
    for i in range(n):
        dev.clear()
        dev.line(0, 0, 640, 480 - i)
        dev.line(10 * i, 0, 10 * i, 480, (0.9, 0.1, 0.1))
        dev.flush()
    return "".join(out)


def test_nothing_between_frames_moves_the_text_cursor():
    """The only control characters are ESC (enter and leave ReGIS) and the line
    feed just before each ``ESC \\``, inside ReGIS, where it is ignored; after a
    unit ends the next one starts at once."""
    text = device_stream(50)
    assert text.count(ESC + "P") == 51 == text.count("\n" + ESC + "\\")
    outside = re.sub(r"\x1bP0p[^\x1b]*\x1b\\", "", text)
    assert outside == ""
    assert set(c for c in text if ord(c) < 32) == {ESC, "\n"}
    frames = rr.read_frames(text)
    assert len(frames) == 50 and all(f.erased for f in frames)
    # the last frame is the same picture whether or not 49 came before it
    units = re.findall(r"\x1bP0p[^\x1b]*\x1b\\", text)
    alone = rr.read_frames(SETUP + units[-1])[0]
    assert np.array_equal(frames[-1].screen, alone.screen)


@pytest.mark.parametrize("rgb, register", [
    ((0.9, 0.15, 0.1), 1),        # the demo's red ball
    ((0.95, 0.55, 0.1), 2),       # the orange arm links: yellow
    ((1.0, 1.0, 1.0), 3),
    ((0.3, 0.3, 0.3), 3),         # dark grey: white at full brightness
    ((0.2, 0.4, 0.85), 3),        # blue: white
    ((0.1, 0.0, 0.0), 1),         # dark red is red
    ((0.0, 1.0, 0.0), 2),         # green: yellow is nearest
    ((1.0, 0.0, 1.0), 3),         # magenta: red or white, white on a tie
    ((0.0, 0.0, 0.0), 3),         # black lines would not show: white
    ((float("nan"), 0.0, 0.0), 3),
])
def test_nearest_writing_colour(rgb, register):
    assert writing_colors([rgb]).tolist() == [register]
    assert writing_colors([rgb], mono=True).tolist() == [3]


def test_colours_become_writing_registers_and_mono_keeps_one():
    frames = rr.read_frames(device_stream(3))
    for f in frames:
        assert set(f.colors) == {1, 3}
        assert set(np.unique(f.screen)) == {0, 1, 3}          # red and white pixels
    mono = rr.read_frames(device_stream(3, mono=True))
    for f, m in zip(frames, mono):
        assert set(m.colors) == {3} and set(np.unique(m.screen)) == {0, 3}
        assert np.array_equal(f.lit(), m.lit())               # the same pixels


def run_demo(tmp_path, *extra):
    out = tmp_path / "dm.rgs"
    err = io.StringIO()
    code = cli.main(["samples/dm.s", "--display", "regis", "--output", str(out),
                     "--frames", "3", *extra], stdout=io.StringIO(), stderr=err)
    assert code == 0, err.getvalue()
    return out.read_text(encoding="ascii")


def test_the_demo_in_colour_and_with_mono(tmp_path, monkeypatch):
    """dm.s: the room and the arm's base are white, the orange links yellow, the
    red ball red; ``--mono`` draws the same pixels all white."""
    monkeypatch.chdir(ROOT)
    colour, mono = run_demo(tmp_path), run_demo(tmp_path, "--mono")
    assert colour.startswith(SETUP) and mono.startswith(SETUP)
    fc, fm = rr.read_frames(colour), rr.read_frames(mono)
    assert len(fc) == len(fm) == 3
    for c, m in zip(fc, fm):
        assert set(c.colors) == {1, 2, 3} and set(m.colors) == {3}
        assert np.array_equal(c.lit(), m.lit())
        counts = {k: c.colors.count(k) for k in (1, 2, 3)}
        assert counts[1] > 50 and counts[2] >= 12 and counts[3] > 20


@pytest.mark.skipif(not Path("/dev/full").exists(), reason="needs /dev/full")
def test_a_full_disk_is_a_script_error_not_a_traceback():
    from script_addon.devices import open_device
    from script_addon.errors import ScriptRuntimeError
    with pytest.raises(ScriptRuntimeError, match="regis: cannot write the stream"):
        open_device("regis", "/dev/full")
