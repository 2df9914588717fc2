"""I/O built-ins: read, print, sh, interrupt/intr (SPEC §8, §11)."""

from __future__ import annotations

import subprocess

from .printf import format_c
from .registry import alias, builtin


@builtin("read", "", "Next number from standard input (0 at end of input).", "io")
def read(rt):
    return rt.read_number()


@builtin("print", "s a*", "Print with a C printf format: %d %i %f %e %g %s %c %x %o %%, "
         "flags, width and precision; %v for a vector.", "io")
def print_(rt, fmt, *args):
    rt.write(format_c(fmt, args))
    return 0.0


@builtin("sh", "s", "Run a command with /bin/sh, wait, return its exit status "
         "(-1 and a warning when untrusted).", "io")
def sh(rt, cmd):
    if not rt.trusted:
        rt.warn_once("sh", "sh() is disabled for an untrusted program; returning -1")
        return -1.0
    rt.flush()
    guard = getattr(rt, "watchdog", None)
    left = guard.pause() if guard is not None else None   # waiting is not Script time
    try:
        proc = subprocess.run(["/bin/sh", "-c", cmd], stdin=subprocess.DEVNULL,
                              capture_output=rt.capture_sh, text=True)
    finally:
        if guard is not None:
            guard.resume(left)
    if rt.capture_sh:
        if proc.stdout:
            rt.write(proc.stdout)
        if proc.stderr:
            rt.write(proc.stderr)
    return float(proc.returncode)


@builtin("interrupt", "", "1 once SIGINT/SIGTERM (or Stop in Blender) arrived during the "
         "current play, else 0.", "io")
def interrupt(rt):
    return 1.0 if rt.interrupted else 0.0


alias("intr", "interrupt")
