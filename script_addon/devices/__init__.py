"""Display devices and how one is chosen.

- ``regis``: DEC VT125 ReGIS text frames (:mod:`.regis`), live on standard output
  or into a ``.rgs`` file; replay with ``python -m script_addon.devices.replay``.
- ``vs100``: DEC VS100 1088 x 864 bitmap, one XBM file per frame (:mod:`.vs100`).
- ``none``: no output (:mod:`.null`).

The device is chosen by ``options["display"]`` (the command line's
``--display``, the Blender panel), else the ``SCRIPT_DISPLAY`` environment
variable, else ``none``. ``options["output"]`` says where it writes (a ``.rgs``
file or ``-`` for regis, a folder or a file pattern for vs100);
``options["mono"]`` (the command line's ``--mono``) draws every regis line in
one colour (white).

The runtime holds the open device as ``rt.display`` (``None`` when closed);
:func:`open_display` opens one for ``rt``, :func:`close_display` closes it (call
it when a program ends so the last frame is written and files are closed).
"""

from __future__ import annotations

import os
import sys

from ..errors import ScriptRuntimeError
from ..uninterrupted import uninterrupted
from .base import Device
from .null import NullDevice
from .regis import RegisDevice
from .vs100 import VS100Device, frame_path

KINDS = ("regis", "vs100", "none")
ENV = "SCRIPT_DISPLAY"

__all__ = ["KINDS", "ENV", "Device", "NullDevice", "RegisDevice", "VS100Device",
           "device_kind", "output_root", "open_device", "open_display", "close_display"]


def device_kind(options=None, environ=None) -> str:
    """``options["display"]``, else ``$SCRIPT_DISPLAY``, else ``"none"`` (checked)."""
    environ = os.environ if environ is None else environ
    kind = (options or {}).get("display")
    source = "display option"
    if not kind:
        kind = environ.get(ENV)
        source = ENV
    if not kind:
        return "none"
    k = str(kind).strip().lower()
    if k not in KINDS:
        raise ScriptRuntimeError(
            f"unknown display {kind!r} ({source}); use regis, vs100 or none")
    return k


def output_root(options):
    """What the display that ``options`` choose writes: the ``.rgs`` file for
    regis, the folder of the frame files for vs100, else None. (A user who
    names it with ``--output`` lets an untrusted program write there.)"""
    out = (options or {}).get("output")
    if not out or out == "-":
        return None
    try:
        kind = device_kind(options)
    except ScriptRuntimeError:
        return None
    if kind == "regis":
        return str(out)
    if kind == "vs100":
        return os.path.dirname(frame_path(out, 1)) or "."
    return None


def open_device(kind, output=None, write=None, check_write=None, mono=False) -> Device:
    """Open a device. For regis, ``output`` None or ``"-"`` writes live through
    ``write`` (default ``sys.stdout``); any other output is a file path; ``mono``
    draws every line white.
    ``check_write(path)`` (the runtime's file rules) is asked before any file
    is created or written, and raises when the program may not write there."""
    if kind == "none":
        return NullDevice()
    if kind == "vs100":
        return VS100Device(output, check_write=check_write)
    if kind == "regis":
        if output in (None, "", "-"):
            if write is None:
                def write(text):
                    sys.stdout.write(text)
                    sys.stdout.flush()
            return RegisDevice(write, mono=mono)
        if check_write is not None:
            check_write(output)
        try:
            folder = os.path.dirname(str(output))
            if folder:                       # missing folders are made, as for VS100
                os.makedirs(folder, exist_ok=True)
            fh = open(output, "w", encoding="ascii", newline="\n")
        except OSError as exc:
            raise ScriptRuntimeError(
                f"regis: cannot open {str(output)!r} for writing: {exc.strerror}") \
                from None
        try:                     # the device writes the stream's setup at once
            return RegisDevice(fh.write, finish=fh.close, flush=fh.flush, mono=mono)
        except BaseException:
            try:
                fh.close()
            except OSError:
                pass             # the error being raised says it already
            raise
    raise ScriptRuntimeError(f"unknown display {kind!r}; use regis, vs100 or none")


def open_display(rt) -> Device:
    """Open the device ``rt``'s options (or the environment) choose, as ``rt.display``."""
    options = getattr(rt, "options", None) or {}
    kind = device_kind(options)
    write = getattr(rt, "write", None)
    files = getattr(rt, "files", None)
    with uninterrupted():        # the stream's file is rt's before the alarm can land
        dev = open_device(kind, options.get("output"), write,
                          check_write=files.check_write if files is not None else None,
                          mono=bool(options.get("mono")))
        rt.display = dev
    return dev


def close_display(rt):
    """Close ``rt.display`` if one is open (writes a pending frame) and forget it."""
    dev = getattr(rt, "display", None)
    rt.display = None
    if dev is not None:
        dev.close()
