"""The runaway guard: a time budget for top-level statements and cycles.

Arming costs one clock read and an event set; nothing is added to loops.
A daemon thread wakes every few hundredths of a second while armed and, when
the deadline has passed, raises :class:`ScriptTimeout` asynchronously in the
thread that runs Script code (``PyThreadState_SetAsyncExc``). The exception
surfaces at the next bytecode of the runaway loop, so its traceback names the
Script line that was running.
"""

from __future__ import annotations

import ctypes
import threading
import time

from ..errors import ScriptTimeout

_set_async_exc = ctypes.PYFUNCTYPE(ctypes.c_int, ctypes.c_ulong, ctypes.py_object)(
    ("PyThreadState_SetAsyncExc", ctypes.pythonapi))
_clear_async_exc = ctypes.PYFUNCTYPE(ctypes.c_int, ctypes.c_ulong, ctypes.c_void_p)(
    ("PyThreadState_SetAsyncExc", ctypes.pythonapi))
POLL = 0.02


class _Timeout(ScriptTimeout):
    def __init__(self, *args):
        super().__init__("time budget exceeded")


class Watchdog:
    """Raises a timeout in the armed thread once its deadline has passed."""

    def __init__(self):
        self.deadline = 0.0
        self.budget = 0.0
        self.active = False
        self.fired = False
        self._tid = None
        self._lock = threading.Lock()
        self._wake = threading.Event()
        self._thread = None

    def arm(self, budget):
        """(Re)start the budget for the calling thread; ``budget <= 0`` disables."""
        if budget is None or budget <= 0:
            self.active = False
            return
        if self.fired:
            self.disarm()
        self.budget = budget
        self.deadline = time.monotonic() + budget
        if not self.active:
            self._tid = threading.get_ident()
            self.active = True
            if self._thread is None or not self._thread.is_alive():
                self._thread = threading.Thread(target=self._run, name="script-watchdog",
                                                daemon=True)
                self._thread.start()
            self._wake.set()

    def disarm(self):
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
            while self.active:
                time.sleep(POLL)
                with self._lock:
                    if self.active and not self.fired and time.monotonic() > self.deadline:
                        self.fired = True
                        self.active = False
                        _set_async_exc(self._tid, _Timeout)

    def consume(self):
        """Called after a timeout was caught: the pending flag is spent."""
        with self._lock:
            self.fired = False
