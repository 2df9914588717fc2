"""The runaway guard: a time budget for top-level statements and cycles.

Nothing is added to loops; arming is one system call. Two mechanisms, by
the thread that runs Script code:

* the main thread (the terminal, Blender's handlers and operators, headless
  rendering): an interval timer (``setitimer``) delivers ``SIGALRM`` at the
  deadline; Python runs the handler at the next bytecode of the main thread,
  which raises :class:`ScriptTimeout` there, so the traceback names the Script
  line that was running. No second Python thread exists: inside Blender a
  Python thread that runs while Blender executes C code (operators, undo)
  corrupts memory, so the guard must not use one there.
* any other thread (a Blender render job calling frame handlers, or a
  platform without ``setitimer``): a daemon thread polls while armed and
  raises the timeout asynchronously in the armed thread
  (``PyThreadState_SetAsyncExc``).
"""

from __future__ import annotations

import ctypes
import gc
import signal
import sys
import threading
import time

from ..errors import ScriptTimeout
from ..uninterrupted import busy

_set_async_exc = ctypes.PYFUNCTYPE(ctypes.c_int, ctypes.c_ulong, ctypes.py_object)(
    ("PyThreadState_SetAsyncExc", ctypes.pythonapi))
_clear_async_exc = ctypes.PYFUNCTYPE(ctypes.c_int, ctypes.c_ulong, ctypes.c_void_p)(
    ("PyThreadState_SetAsyncExc", ctypes.pythonapi))
POLL = 0.02
REFIRE = 0.1     # a timeout swallowed on its way (a gc callback) is raised again
GC_REFIRE = 0.001  # an alarm that lands inside a gc callback tries again this soon
HAS_TIMER = hasattr(signal, "setitimer") and hasattr(signal, "SIGALRM")


class _Timeout(ScriptTimeout):
    def __init__(self, *args):
        super().__init__("time budget exceeded")


class _Alarm:
    """The one SIGALRM handler; it serves whichever watchdog is armed."""

    armed = None           # the Watchdog whose timer is running
    previous = None        # the handler that was installed before ours
    installed = False
    hook = None            # sys.unraisablehook before ours

    @classmethod
    def install(cls):
        if not cls.installed:
            cls.previous = signal.signal(signal.SIGALRM, cls.handler)
            cls.installed = True
            if cls.hook is None and sys.unraisablehook is not _quiet_unraisable:
                cls.hook = sys.unraisablehook
            sys.unraisablehook = _quiet_unraisable

    @classmethod
    def uninstall(cls):
        """Give SIGALRM back to the handler that was there before ours."""
        if not cls.installed:
            return
        cls.armed = None
        try:
            signal.setitimer(signal.ITIMER_REAL, 0)
            if signal.getsignal(signal.SIGALRM) == cls.handler:
                prev = cls.previous
                signal.signal(signal.SIGALRM, prev if prev is not None else signal.SIG_DFL)
        except (ValueError, OSError):   # not the main thread: nothing to restore
            return
        cls.installed = False
        cls.previous = None
        if cls.hook is not None and sys.unraisablehook is _quiet_unraisable:
            sys.unraisablehook = cls.hook
        cls.hook = None

    @classmethod
    def handler(cls, signum, frame):
        wd = cls.armed
        if wd is not None and wd.active and time.monotonic() >= wd.deadline - 0.001:
            if _in_guard(frame):
                # the guard itself is running (disarming, or reporting an error
                # that already stops the program): not here, a moment later
                signal.setitimer(signal.ITIMER_REAL, REFIRE)
                return
            if busy():
                # a file is being opened or closed (uninterrupted.py): right after
                signal.setitimer(signal.ITIMER_REAL, GC_REFIRE)
                return
            if _in_gc_callback(frame):
                # Python would drop it here: try again very soon, until the
                # alarm lands outside the callback (a program whose gc
                # callbacks take most of its time is still stopped at once)
                signal.setitimer(signal.ITIMER_REAL, GC_REFIRE)
                return
            # stay armed: if the exception is lost on its way (raised inside a
            # __del__ or a callback we cannot see, where Python drops it), it
            # comes again until the guard's caller has caught it and disarmed
            signal.setitimer(signal.ITIMER_REAL, REFIRE)
            raise _Timeout()
        prev = cls.previous
        if callable(prev):
            prev(signum, frame)


#: code objects in which a timeout must never be raised (the guard's own code)
GUARD_CODE = set()
#: code objects that, anywhere on the stack, mean an error is being reported
REPORTING_CODE = set()


def protect(*functions, reporting=False):
    """Register the guard's own functions (see :data:`GUARD_CODE`)."""
    target = REPORTING_CODE if reporting else GUARD_CODE
    for fn in functions:
        target.add(getattr(fn, "__func__", fn).__code__)


def _in_gc_callback(frame):
    """Is a gc callback (where a raised exception is dropped) on the stack?"""
    codes = {getattr(cb, "__code__", None) for cb in gc.callbacks}
    codes.discard(None)
    f = frame
    while codes and f is not None:
        if f.f_code in codes:
            return True
        f = f.f_back
    return False


def _in_guard(frame):
    if frame is None:
        return False
    if frame.f_code in GUARD_CODE:
        return True
    if REPORTING_CODE:
        f = frame
        while f is not None:
            if f.f_code in REPORTING_CODE:
                return True
            f = f.f_back
    return False


def _quiet_unraisable(unraisable):
    """A timeout dropped by Python (in a gc callback) is raised again: say nothing."""
    if isinstance(unraisable.exc_value, _Timeout):
        return
    hook = _Alarm.hook
    if hook is None or hook is _quiet_unraisable:
        hook = sys.__unraisablehook__
    hook(unraisable)


def restore_signal():
    """Unregister: SIGALRM's disposition is the one found before the guard."""
    _Alarm.uninstall()


def _main_thread():
    return threading.current_thread() is threading.main_thread()


class Watchdog:
    """Raises a timeout in the armed thread once its deadline has passed."""

    def __init__(self):
        self.deadline = 0.0
        self.budget = 0.0
        self.active = False
        self.fired = False
        self._timer = False        # armed through SIGALRM (main thread)
        self._tid = None
        self._lock = threading.Lock()
        self._wake = threading.Event()
        self._thread = None

    def arm(self, budget):
        """(Re)start the budget for the calling thread; ``budget <= 0`` disables."""
        if budget is None or budget <= 0:
            self.disarm()
            return
        if self.fired:
            self.disarm()
        self.budget = budget
        self.deadline = time.monotonic() + budget
        if HAS_TIMER and _main_thread():
            try:
                _Alarm.install()
            except (ValueError, OSError):   # no signals here: use the thread
                pass
            else:
                self.active = True
                self._timer = True
                _Alarm.armed = self
                signal.setitimer(signal.ITIMER_REAL, budget)
                return
        self._timer = False
        if not self.active:
            self._tid = threading.get_ident()
            self.active = True
            if self._thread is None or not self._thread.is_alive():
                self._thread = threading.Thread(target=self._run, name="script-watchdog",
                                                daemon=True)
                self._thread.start()
            self._wake.set()

    def pause(self):
        """Stop the clock (time spent waiting, not running Script code);
        returns what :meth:`resume` needs: the time left, or None if unarmed."""
        if not self.active:
            return None
        left = self.deadline - time.monotonic()
        self.disarm()
        return left

    def resume(self, left):
        """Restart the clock paused by :meth:`pause` with the time that was left."""
        if left is not None:
            self.arm(max(left, 0.001))

    def disarm(self):
        if self._timer:
            self.active = False
            self._timer = False
            if _Alarm.armed is self:
                _Alarm.armed = None
                signal.setitimer(signal.ITIMER_REAL, 0)
            return
        with self._lock:
            self.active = False
            if self.fired:
                # a timeout raised too late to matter must not leak into other code
                _clear_async_exc(self._tid, None)
                self.fired = False

    def _run(self):
        while True:
            self._wake.wait()
            self._wake.clear()
            while self.active and not self._timer:
                time.sleep(POLL)
                with self._lock:
                    now = time.monotonic()
                    if (self.active and not self._timer and now > self.deadline
                            and not busy()):
                        # sent again every REFIRE seconds until disarmed: one
                        # raised where Python drops exceptions is not the end
                        self.fired = True
                        self.deadline = now + REFIRE
                        _set_async_exc(self._tid, _Timeout)

    def consume(self):
        """Called after a timeout was caught: the pending flag is spent."""
        with self._lock:
            self.fired = False


protect(Watchdog.arm, Watchdog.disarm, Watchdog.pause, Watchdog.resume, Watchdog.consume)
