"""Blocks the runaway guard's alarm cannot cut in two: opening and closing files.

The guard (runtime/watchdog.py) stops a program by raising its timeout at
whatever bytecode the program's thread is running. If that is the instant
between ``open()`` returning and ``with`` taking the file, the file is never
closed (Python warns "unclosed file" when it is collected). While a block
of :func:`uninterrupted` runs, :func:`busy` is true and the guard waits: it
tries again a millisecond later, so the program stops right after the block.
(Blocking the signal would not do: ``SIGALRM`` is sent to the process, and
any other thread, numpy's or Blender's, would take it.) Only the standard
library is imported: the devices, formats and tracks use it.
"""

from __future__ import annotations

import contextlib

_DEPTH = [0]


def busy() -> bool:
    """Is an uninterrupted block running?"""
    return _DEPTH[0] > 0


@contextlib.contextmanager
def uninterrupted():
    """The runaway guard's timeout waits until the block is over."""
    _DEPTH[0] += 1
    try:
        yield
    finally:
        _DEPTH[0] -= 1
