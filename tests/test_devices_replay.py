"""Replaying a .rgs file: frame splitting, pacing (with a fake clock), the command."""

import io
import subprocess
import sys

import pytest

from script_addon.devices.regis import RegisDevice
from script_addon.devices.replay import main, replay, split_frames


def stream(n):
    out = []
    dev = RegisDevice(out.append)
    for i in range(n):
        dev.clear()
        dev.line(0, 0, 64 * i, 480)
        dev.flush()
    return "".join(out), out


def test_split_frames_round_trips_the_device_output():
    text, frames = stream(4)
    assert split_frames(text) == frames
    assert split_frames("junk" + text) == frames
    assert split_frames("") == []
    assert split_frames("\x1bP0pS(E)P[1,2]") == ["\x1bP0pS(E)P[1,2]"]   # truncated


class FakeClock:
    def __init__(self, cost=0.0):
        self.now = 100.0
        self.cost = cost       # time each write takes
        self.sleeps = []

    def clock(self):
        return self.now

    def sleep(self, s):
        self.sleeps.append(s)
        self.now += s


class SlowOut(io.StringIO):
    def __init__(self, clk):
        super().__init__()
        self.clk = clk

    def write(self, s):
        self.clk.now += self.clk.cost
        return super().write(s)


def test_frames_are_paced_at_the_frame_rate():
    text, frames = stream(5)
    clk = FakeClock(cost=0.01)
    out = SlowOut(clk)
    n = replay(text, fps=10, out=out, clock=clk.clock, sleep=clk.sleep)
    assert n == 5 and out.getvalue() == text
    # frame i is due at i/10 s: each wait is 0.1 s minus the 0.01 s write
    assert clk.sleeps == pytest.approx([0.09] * 4)


def test_a_slow_terminal_never_makes_replay_run_fast():
    text, _ = stream(4)
    clk = FakeClock(cost=0.5)          # writing takes longer than a frame
    replay(text, fps=10, out=SlowOut(clk), clock=clk.clock, sleep=clk.sleep)
    assert clk.sleeps == []


def test_loop_repeats_until_interrupted():
    text, frames = stream(2)
    clk = FakeClock()

    class Stop(Exception):
        pass

    def sleep(s):
        clk.sleep(s)
        if len(clk.sleeps) == 5:
            raise Stop

    out = io.StringIO()
    with pytest.raises(Stop):
        replay(frames, fps=4, out=out, loop=True, clock=clk.clock, sleep=sleep)
    assert out.getvalue() == text * 2 + frames[0]
    assert clk.sleeps == pytest.approx([0.25] * 5)


def test_bad_fps():
    with pytest.raises(ValueError):
        replay([], fps=0)


def test_main_replays_a_file(tmp_path, capsys):
    text, _ = stream(3)
    f = tmp_path / "a.rgs"
    f.write_text(text)
    assert main([str(f), "--fps", "1000"]) == 0
    assert capsys.readouterr().out == text


def test_main_missing_file(tmp_path, capsys):
    assert main([str(tmp_path / "none.rgs")]) == 1
    assert "cannot read" in capsys.readouterr().err


def test_main_bad_fps_is_a_usage_error(tmp_path):
    f = tmp_path / "a.rgs"
    f.write_text("")
    with pytest.raises(SystemExit) as e:
        main([str(f), "--fps", "-2"])
    assert e.value.code == 2


def test_runs_as_a_module(tmp_path):
    text, _ = stream(2)
    f = tmp_path / "a.rgs"
    f.write_text(text)
    r = subprocess.run([sys.executable, "-m", "script_addon.devices.replay", str(f),
                        "--fps", "500"], capture_output=True, text=True,
                       cwd=str(__import__("pathlib").Path(__file__).parents[1]))
    assert r.returncode == 0 and r.stdout == text
