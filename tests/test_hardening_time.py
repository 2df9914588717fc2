"""Issue 15, time: the runaway guard cannot be defeated and counts only time
spent running Script code; signals end a program that ignores them."""

import os
import signal
import subprocess
import sys
import textwrap
import threading
import time

import pytest

from script_addon.errors import ScriptError, ScriptTimeout
from script_addon.formats import files
from script_addon.runtime import watchdog as W
from script_addon.runtime.interp import Runtime
from script_addon.scene.model import World

REPO = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def run_sub(src, tmp_path, *args, timeout=60):
    prog = tmp_path / "p.s"
    prog.write_text(textwrap.dedent(src))
    return subprocess.run([sys.executable, "-m", "script_addon", *args, str(prog)],
                          cwd=REPO, capture_output=True, text=True, timeout=timeout)


def test_a_top_level_loop_of_plays_hits_the_statement_budget(tmp_path):
    # each play's cycles used to re-arm the guard and reset the statement's deadline
    r = run_sub('''
        script s() { stop; }
        for (;;) play s();
    ''', tmp_path, "--budget", "0.3")
    assert r.returncode == 1, r.stderr
    # at the loop, or inside the play it runs (starting s: its line)
    assert ("p.s:3:" in r.stderr or "p.s:2:" in r.stderr) and \
        "time budget of 0.3 s exceeded" in r.stderr
    assert "Traceback" not in r.stderr


def test_statements_after_a_play_keep_their_own_budget():
    rt = Runtime(out=lambda s: None, budget=0.3)
    with pytest.raises(ScriptError) as info:
        rt.run_source("script s() { if (t == 2) stop; }\n"
                      "x = 0;\n{ play s(); while (1) x = x + 1; }\n", "after.s")
    assert "time budget" in info.value.message and info.value.line == 3


def test_no_data_file_lookup_swallows_the_timeout():
    def finder(name, ext):
        raise W._Timeout()
    with pytest.raises(ScriptTimeout):
        World(find_data=finder).ldobj("anything")
    with pytest.raises(ScriptTimeout):
        files.resolve("nothere", ".prm", "/nonexistent-dir", finder)


def test_a_loop_calling_ldobj_ends_with_the_budget_error():
    rt = Runtime(out=lambda s: None, budget=0.3)
    rt.current_dir = os.path.join(REPO, "tests", "data")
    with pytest.raises(ScriptError) as info:
        rt.run_source('for (;;) { ldobj("tet"); delobj("tet"); }', "ld.s")
    assert "time budget" in info.value.message, info.value.message
    assert info.value.line == 1


class SlowInput:
    """Standard input of a user who takes a while to type each line."""

    def __init__(self, lines, delay):
        self.lines = list(lines)
        self.delay = delay

    def readline(self):
        time.sleep(self.delay)
        return self.lines.pop(0) if self.lines else ""


def test_waiting_in_read_is_not_script_time():
    out = []
    rt = Runtime(out=out.append, budget=0.25, stdin=SlowInput(["4\n", "5\n"], 0.4))
    rt.run_source('x = read() + read();\nprint("%g\\n", x);', "read.s")
    assert out == ["9\n"]


def test_the_budget_still_holds_after_a_read():
    rt = Runtime(out=lambda s: None, budget=0.3, stdin=SlowInput(["1\n"], 0.4))
    with pytest.raises(ScriptError) as info:
        rt.run_source("{ x = read(); while (1) x = x + 1; }", "r2.s")
    assert "time budget" in info.value.message


def _start(src, tmp_path):
    prog = tmp_path / "sig.s"
    prog.write_text(textwrap.dedent(src))
    env = dict(os.environ, PYTHONUNBUFFERED="1")
    proc = subprocess.Popen([sys.executable, "-m", "script_addon", "--budget", "0", str(prog)],
                            cwd=REPO,
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, env=env)
    assert proc.stdout.readline() == "ready\n"
    return proc


@pytest.mark.parametrize("sig,status", [(signal.SIGTERM, 143), (signal.SIGINT, 130)])
def test_a_second_signal_ends_an_endless_series_of_plays(tmp_path, sig, status):
    proc = _start('''
        n = 0;
        script s() { if (!n) print("ready\\n"); n = 1; stop; }
        for (;;) play s();
    ''', tmp_path)
    try:
        os.kill(proc.pid, sig)
        time.sleep(0.2)
        os.kill(proc.pid, sig)
        out, err = proc.communicate(timeout=30)
    finally:
        if proc.poll() is None:
            proc.kill()
    assert proc.returncode == status, err
    assert "script: interrupted" in err and "Traceback" not in err


def test_unregister_gives_sigalrm_back():
    def mine(signum, frame):
        pass
    old = signal.signal(signal.SIGALRM, mine)
    W._Alarm.uninstall()
    try:
        rt = Runtime(out=lambda s: None, budget=5)
        rt.run_source("x = 1;", "a.s")             # installs the guard's handler
        assert signal.getsignal(signal.SIGALRM) == W._Alarm.handler
        W.restore_signal()
        assert signal.getsignal(signal.SIGALRM) is mine
        rt.run_source("x = 2;", "b.s")             # a later run installs it again
        assert rt.globals["x"] == 2.0
        W.restore_signal()
        assert signal.getsignal(signal.SIGALRM) is mine
    finally:
        signal.signal(signal.SIGALRM, old)


def _swallow_once(wd, box):
    """Spin until a timeout comes; drop the first one (as Python drops an
    exception raised in a gc callback), then wait for it to come again."""
    end = time.monotonic() + 10
    try:
        while time.monotonic() < end:
            try:
                while not box["swallowed"] and time.monotonic() < end:
                    pass
            except W._Timeout:
                box["swallowed"] += 1
        box["again"] = False
    except W._Timeout:
        box["again"] = True
    finally:
        wd.disarm()


def test_a_timeout_lost_on_its_way_comes_again():
    wd, box = W.Watchdog(), {"swallowed": 0}
    wd.arm(0.05)
    _swallow_once(wd, box)
    assert box == {"swallowed": 1, "again": True}
    assert signal.getitimer(signal.ITIMER_REAL) == (0.0, 0.0)


def test_a_timeout_lost_on_its_way_comes_again_in_other_threads():
    wd, box = W.Watchdog(), {"swallowed": 0}

    def body():
        wd.arm(0.05)
        _swallow_once(wd, box)
    th = threading.Thread(target=body)
    th.start()
    th.join(20)
    assert box == {"swallowed": 1, "again": True}


def test_a_dropped_timeout_prints_nothing(capsys):
    W._Alarm.install()
    unraisable = type("U", (), {"exc_type": W._Timeout, "exc_value": W._Timeout(),
                                "exc_traceback": None, "err_msg": None, "object": None})
    sys.unraisablehook(unraisable)
    assert capsys.readouterr().err == ""


def test_a_program_under_gc_pressure_still_meets_its_budget(tmp_path):
    # gc callbacks that take time: many alarms land inside them, where Python
    # drops the exception; the guard raises it again until it is caught
    lib = tmp_path / "gclib.py"
    lib.write_text(textwrap.dedent('''
        import gc, time
        def _slow(phase, info):
            end = time.perf_counter() + 0.002
            while time.perf_counter() < end:
                pass
        gc.callbacks.append(_slow)
        def churn(n):
            junk = [[i] for i in range(int(n))]
            return len(junk)
    '''))
    r = run_sub('''
        for (;;) churn(3000);
    ''', tmp_path, "--budget", "0.3", "--builtins", str(lib))
    assert r.returncode == 1 and "time budget of 0.3 s exceeded" in r.stderr, r.stderr
    assert "Exception ignored" not in r.stderr and "Traceback" not in r.stderr


def test_no_timeout_is_raised_inside_the_guard_itself():
    # a timeout raised while the guard disarms (or reports an error) would
    # escape it; the handler waits for a moment later instead
    wd = W.Watchdog()
    wd.arm(5)
    wd.deadline = 0.0                       # overdue
    seen = {}

    def reporting():
        W._Alarm.handler(signal.SIGALRM, sys._getframe())
        seen["refire"] = signal.getitimer(signal.ITIMER_REAL)[0]
    W.protect(reporting, reporting=True)
    try:
        reporting()                         # inside: nothing raised, retried soon
        assert 0 < seen["refire"] <= W.REFIRE
        with pytest.raises(W._Timeout):     # outside: raised
            W._Alarm.handler(signal.SIGALRM, sys._getframe())
    finally:
        wd.disarm()
        W.REPORTING_CODE.discard(reporting.__code__)
    assert signal.getitimer(signal.ITIMER_REAL) == (0.0, 0.0)


def test_waiting_for_sh_is_not_script_time():
    out = []
    rt = Runtime(out=out.append, budget=0.25)
    rt.run_source('x = sh("sleep 0.6");\nprint("%g\\n", x);', "sh.s")
    assert out == ["0\n"]


def test_a_timeout_between_activations_names_the_program():
    rt = Runtime(out=lambda s: None, budget=5)
    rt.run_source("x = 1;", "prog.s")

    def host_loop():                 # the host's own code, no Script frame
        raise W._Timeout()
    with pytest.raises(ScriptError) as info:
        rt.call_guarded(host_loop)
    assert info.value.file == "prog.s" and "time budget of 5 s" in info.value.message
    assert info.value.format().startswith("prog.s: error: time budget")


@pytest.fixture
def guard():
    """The real runaway guard, armed by the test; disarmed afterwards."""
    wd = W.Watchdog()
    yield wd
    wd.disarm()


def test_the_guard_waits_for_the_end_of_an_uninterrupted_block(guard):
    from script_addon.uninterrupted import uninterrupted
    done = []
    try:
        with uninterrupted():
            guard.arm(0.01)
            time.sleep(0.2)                   # the alarm comes, and waits
            done.append("block")
        time.sleep(1.0)                       # the timeout comes here, at once
        done.append("after")
    except ScriptTimeout:
        guard.disarm()                        # as the runtime does once it is caught
        done.append("stopped")
    assert done == ["block", "stopped"]


@pytest.mark.parametrize("where", ["vs100", "trk", "data"])
def test_a_timeout_as_a_file_opens_leaves_no_file_unclosed(guard, monkeypatch, tmp_path,
                                                            where):
    """The instant between open() and ``with``: the timeout lands after the file
    is closed (the fuzzing suite found "unclosed file" from a VS100 frame)."""
    import builtins
    import gc
    import warnings
    import numpy as np
    from script_addon.devices import vs100
    from script_addon.tracks import trkfile
    module = {"vs100": vs100, "trk": trkfile, "data": files}[where]
    opened = []

    def late_open(*args, **kw):
        f = builtins.open(*args, **kw)
        opened.append(f)
        guard.arm(0.01)
        time.sleep(0.2)                       # the deadline passes as open() returns
        return f
    monkeypatch.setattr(module, "open", late_open, raising=False)
    path = tmp_path / "f.txt"
    path.write_text("trk\n1\n0 1\n")
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        stopped = False
        try:
            if where == "vs100":
                vs100.write_xbm(str(path), np.zeros((8, 8), bool))
            elif where == "trk":
                trkfile.read_trk(str(path))
            else:
                files.read_text(str(path))
            time.sleep(1.0)
        except ScriptTimeout:
            guard.disarm()                    # as the runtime does once it is caught
            stopped = True
        assert stopped and opened and opened[0].closed
        opened.clear()
        gc.collect()
    assert not [w for w in caught if issubclass(w.category, ResourceWarning)]


def test_a_timeout_between_activations_is_located_at_the_play():
    """The guard's alarm may land in the scheduler, between two activations,
    where no Script code runs: the error names the play whose cycle it was
    (the fuzzing suite found "fuzz.s: error: time budget ..." without a line)."""
    rt = Runtime(out=lambda s: None)
    rt.run_source("script s() { if (t == 2) stop; }\nx = 1;\n  play s();\n", "p.s")
    err = rt._translate(ScriptTimeout("time budget exceeded"))   # no Script frame
    assert (err.file, err.line, err.col) == ("p.s", 3, 3)
    assert err.format().startswith("p.s:3:3: error: time budget of 10 s exceeded")
    src = ("script kid() { }\nscript s() { if (t == 0) for (i = 0; i < 300000; i++) "
           "start kid(); }\nplay s();\n")
    for _ in range(3):              # mostly the scheduler's time: empty activations
        wide = Runtime(out=lambda s: None, budget=0.05)
        with pytest.raises(ScriptError) as info:
            wide.run_source(src, "w.s")
        assert info.value.file == "w.s" and info.value.line in (2, 3), info.value.format()
