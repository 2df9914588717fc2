"""The runaway guard in both of its modes: SIGALRM in the main thread (no
second Python thread, which Blender cannot live with) and the polling thread
elsewhere."""

import signal
import threading
import time

import pytest

from script_addon.errors import ScriptError
from script_addon.runtime import watchdog as W
from script_addon.runtime.interp import Runtime

LOOP = "x = 0;\nwhile (1) {\n    x = x + 1;\n}\n"


def run_loop(budget):
    rt = Runtime(out=lambda s: None, budget=budget)
    t0 = time.monotonic()
    with pytest.raises(ScriptError) as info:
        rt.run_source(LOOP, "loop.s")
    return info.value, time.monotonic() - t0, rt


def test_main_thread_uses_the_interval_timer_and_no_thread():
    err, elapsed, rt = run_loop(0.3)
    assert "time budget of 0.3 s exceeded" in err.message and err.line in (2, 3)
    assert elapsed < 1.3
    assert rt.watchdog._thread is None            # no Python thread was started
    assert signal.getitimer(signal.ITIMER_REAL) == (0.0, 0.0)   # disarmed


def test_other_threads_use_the_polling_thread():
    out = {}

    def body():
        out["result"] = run_loop(0.3)

    th = threading.Thread(target=body)
    th.start()
    th.join(10)
    err, elapsed, rt = out["result"]
    assert "time budget" in err.message and err.line in (2, 3)
    assert elapsed < 1.3 and rt.watchdog._thread is not None


def test_a_disarmed_guard_never_fires_later():
    rt = Runtime(out=lambda s: None, budget=0.2)
    rt.run_source("x = 1;", "quick.s")          # arms, runs, disarms
    time.sleep(0.4)                             # past the old deadline: nothing raised
    rt.run_source("x = x + 1;", "quick2.s")
    assert rt.globals["x"] == 2.0


def test_an_earlier_sigalrm_handler_still_runs_when_we_are_idle():
    seen = []
    W._Alarm.install()
    old_prev = W._Alarm.previous
    W._Alarm.previous = lambda signum, frame: seen.append(signum)
    try:
        signal.setitimer(signal.ITIMER_REAL, 0.05)
        time.sleep(0.2)
    finally:
        W._Alarm.previous = old_prev
    assert seen == [signal.SIGALRM]


def test_the_unraisable_hook_never_calls_itself(monkeypatch):
    """Another hook keeper (pytest does this per test) may put our hook back
    after the guard was uninstalled; installing again must not keep our own
    hook as 'the one before ours' (that recursed without end)."""
    import sys
    seen = []
    monkeypatch.setattr(sys, "__unraisablehook__", lambda u: seen.append(u))
    W.restore_signal()
    monkeypatch.setattr(W._Alarm, "hook", None)
    monkeypatch.setattr(sys, "unraisablehook", W._quiet_unraisable)
    W._Alarm.install()
    try:
        assert W._Alarm.hook is not W._quiet_unraisable
        unraisable = type("U", (), {"exc_value": ValueError("x")})()
        sys.unraisablehook(unraisable)
        assert seen == [unraisable]
    finally:
        W.restore_signal()
