"""SIGINT and SIGTERM for a session: intr(), and ending a program that ignores them.

Owns the signal handlers a :class:`~script_addon.runtime.interp.Runtime`
installs while a play runs (and, in the terminal, for the whole program):
the first signal during a play makes ``intr()`` 1 and stays pending; a second
one, or one outside a play, ends the program at once
(:class:`~script_addon.errors.ProgramInterrupted`, exit status 130/143).
A mixin of ``Runtime``: it uses the session's ``options``, ``interrupted``,
``_interrupts`` and ``_in_play``.
"""

from __future__ import annotations

import signal

from ..errors import ProgramInterrupted


class Signals:
    """The signal half of a Runtime (see the module docstring)."""

    def install_signals(self):
        """The terminal program: SIGINT and SIGTERM are the session's for its
        whole run (not only during plays); returns the function that undoes it."""
        return self._install_signals()

    def _install_signals(self):
        import threading
        if threading.current_thread() is not threading.main_thread() or \
                self.options.get("no_signals"):
            return lambda: None

        def handler(signum, frame):
            self._note_signal(signum)

        old = {}
        for sig in (signal.SIGINT, signal.SIGTERM):
            try:
                old[sig] = signal.signal(sig, handler)
            except (ValueError, OSError):
                pass

        def restore():
            for sig, h in old.items():
                signal.signal(sig, h)
        return restore

    def _note_signal(self, signum):
        """SIGINT/SIGTERM: the first during a play makes intr() 1 and stays
        pending (no play resets it); a second one while it is pending, or one
        outside a play (no script can see it), ends the program at once."""
        self._interrupts += 1
        self.interrupted = True
        if self._interrupts >= 2 or not self._in_play:
            raise ProgramInterrupted(signum)

    def clear_interrupts(self):
        """Forget pending signals (the interactive prompt, after a statement)."""
        self._interrupts = 0
        self.interrupted = False

    def interrupt(self):
        """Blender's Stop button / an external request: intr() becomes true."""
        self._interrupts += 1
        self.interrupted = True
