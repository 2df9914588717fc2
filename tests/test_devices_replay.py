"""Replaying a .rgs file: setup and frames, pacing by frame rate and by line speed
(with a fake clock), one frame, Ctrl-C, the command."""

import io
import os
import signal
import subprocess
import sys
from pathlib import Path

import pytest

import regis_reader as rr
from script_addon.devices import replay as replay_mod
from script_addon.devices.regis import SETUP, RegisDevice
from script_addon.devices.replay import main, replay, split_frames, split_stream

ROOT = Path(__file__).resolve().parents[1]


def stream(n):
    """The text of an n-frame stream and its frames (the setup left out)."""
    out = []
    dev = RegisDevice(out.append)
    for i in range(n):
        dev.clear()
        dev.line(0, 0, 64 * i, 480)
        dev.flush()
    assert out[0] == SETUP
    return "".join(out), out[1:]


def test_split_stream_round_trips_the_device_output():
    text, frames = stream(4)
    assert split_stream(text) == (SETUP, frames)
    assert split_frames(text) == frames
    assert split_frames("junk" + text) == frames
    assert split_frames("") == []
    assert split_frames("\x1bP0pS(E)P[1,2]") == ["\x1bP0pS(E)P[1,2]"]   # truncated
    # a stream of the earlier format: no setup, a newline after each frame
    old = "\x1bP0pS(E)P[1,2]V[3,4]\x1b\\\n" * 2
    assert split_stream(old) == ("", ["\x1bP0pS(E)P[1,2]V[3,4]\x1b\\\n"] * 2)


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
    assert n == 5 and out.getvalue() == text           # the setup with frame 1
    # frame i is due at i/10 s: each wait is 0.1 s minus the 0.01 s write
    assert clk.sleeps == pytest.approx([0.09] * 4)


def test_frames_are_paced_at_the_line_speed():
    text, frames = stream(3)
    clk = FakeClock()
    writes = []

    class Out(io.StringIO):
        def write(self, s):
            writes.append((clk.now, s))
            return super().write(s)

    out = Out()
    assert replay(text, out=out, baud=9600, clock=clk.clock, sleep=clk.sleep) == 3
    assert out.getvalue() == text
    # 9600 baud = 960 characters a second, in pieces of 9 (about 1/100 s; the
    # last of a frame may be shorter)
    assert max(len(s) for _, s in writes) == 9 and len(writes) >= len(text) // 9
    sent = 0
    for t, s in writes:
        assert t - 100.0 == pytest.approx(sent / 960)
        sent += len(s)
    assert clk.now - 100.0 == pytest.approx((len(text) - len(writes[-1][1])) / 960)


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
        replay(text, fps=4, out=out, loop=True, clock=clk.clock, sleep=sleep)
    assert out.getvalue() == text + "".join(frames) + frames[0]    # setup once
    assert clk.sleeps == pytest.approx([0.25] * 5)


def test_bad_fps_and_baud():
    with pytest.raises(ValueError):
        replay([], fps=0)
    with pytest.raises(ValueError):
        replay([], baud=-1)


def test_main_replays_a_file(tmp_path, capsys):
    text, _ = stream(3)
    f = tmp_path / "a.rgs"
    f.write_text(text)
    assert main([str(f), "--fps", "1000"]) == 0
    assert capsys.readouterr().out == text
    assert main([str(f), "--baud", "1e7"]) == 0
    assert capsys.readouterr().out == text


def test_main_paces_at_24_fps_by_default(tmp_path, monkeypatch):
    text, frames = stream(2)
    f = tmp_path / "a.rgs"
    f.write_text(text)
    seen = []
    monkeypatch.setattr(replay_mod, "replay", lambda *a, **k: seen.append((a, k)))
    assert main([str(f)]) == 0
    (args, kw), = seen
    assert args == (frames, 24.0) and kw["baud"] is None and kw["setup"] == SETUP


def test_main_shows_one_frame(tmp_path, capsys):
    text, frames = stream(4)
    f = tmp_path / "a.rgs"
    f.write_text(text)
    assert main([str(f), "--frame", "3"]) == 0
    shown = capsys.readouterr().out
    assert shown == SETUP + frames[2]
    fr, = rr.read_frames(shown)
    assert fr.lines == rr.read_frames(text)[2].lines
    for bad in ("0", "5"):
        with pytest.raises(SystemExit) as e:
            main([str(f), "--frame", bad])
        assert e.value.code == 2
    assert "has 4 frame(s)" in capsys.readouterr().err
    with pytest.raises(SystemExit) as e:
        main([str(f), "--fps", "5", "--baud", "9600"])
    assert e.value.code == 2


def test_ctrl_c_leaves_the_terminal_in_text_mode(tmp_path):
    """Interrupted in the middle of a frame (300 baud: 30 characters a second),
    the replay ends the ReGIS unit it was writing and exits 0."""
    text, _ = stream(2)
    f = tmp_path / "a.rgs"
    f.write_text(text)
    proc = subprocess.Popen([sys.executable, "-m", "script_addon.devices.replay", str(f),
                             "--baud", "300"], stdout=subprocess.PIPE, cwd=str(ROOT))
    try:
        head = os.read(proc.stdout.fileno(), 20)      # the replay is under way
        proc.send_signal(signal.SIGINT)
        rest, _ = proc.communicate(timeout=60)
    finally:
        proc.kill()
    got = (head + rest).decode("ascii")
    assert proc.returncode == 0
    assert len(got) < len(text) and got.endswith("\x1b\\")
    assert text.startswith(got[:-2])
    rr.read_frames(got)                                # every unit is ended

def test_main_missing_file(tmp_path, capsys):
    assert main([str(tmp_path / "none.rgs")]) == 1
    assert "cannot read" in capsys.readouterr().err


def test_main_bad_fps_is_a_usage_error(tmp_path):
    f = tmp_path / "a.rgs"
    f.write_text("")
    for bad in (["--fps", "-2"], ["--baud", "0"]):
        with pytest.raises(SystemExit) as e:
            main([str(f), *bad])
        assert e.value.code == 2


def test_runs_as_a_module(tmp_path):
    text, _ = stream(2)
    f = tmp_path / "a.rgs"
    f.write_text(text)
    r = subprocess.run([sys.executable, "-m", "script_addon.devices.replay", str(f),
                        "--fps", "500"], capture_output=True, text=True,
                       cwd=str(__import__("pathlib").Path(__file__).parents[1]))
    assert r.returncode == 0 and r.stdout == text
