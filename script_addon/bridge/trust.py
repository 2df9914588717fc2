"""Trust of the programs that run inside Blender: decided once, then held (SPEC §11).

A program the user runs from the UI gets the UI's trust preference. A program
that runs because a .blend was opened gets the trust that Blender's *Auto Run
Python Scripts* gives that file, decided once, when the file is opened
(:func:`decide`, from ``load_post``), and held until another file is opened.

Undo and redo bring back bindings whose session is gone (an undone Reset, a
redone Run): such a program runs again with the trust it ran with before in
this file's life. Every run is recorded here (:func:`remember`) under the key it
runs as and a digest of its source, so the record speaks of exactly the
program that ran; a program with no record gets the file's trust
(:func:`of`). The record lives in this module's memory, never in the file, and
is forgotten when another file is opened: nothing stored in the file (a
binding's key, a Text's name, a path) and no undo step can raise a program's
trust. Only the user running a program from the UI raises it.

An untrusted file runs only programs stored in the .blend: a binding whose
program is a ``.s`` file on disk is not run (:func:`may_run_file`), and a Text's
own file path, which the file names, does not become the program's folder.
"""

from __future__ import annotations

import fnmatch
import hashlib
import os

import bpy

MAX_RECORDS = 10_000           # programs remembered per file (oldest forgotten first)

_FILE: dict = {}               # "trusted": the open file's trust, once decided
_RAN: dict = {}                # (key, sha256 of the source) -> trusted


def autoexec_allowed(filepath):
    """Would Blender's Auto Run Python Scripts run scripts of this file?"""
    prefs = bpy.context.preferences.filepaths
    if not prefs.use_scripts_auto_execute:
        return False
    path = os.path.abspath(filepath) if filepath else ""
    for item in getattr(bpy.context.preferences, "autoexec_paths", []):
        pat = bpy.path.abspath(item.path)
        if not pat:
            continue
        if getattr(item, "use_glob", False):
            if fnmatch.fnmatch(path, pat):
                return False
        elif path.startswith(pat):
            return False
    return True


def decide(filepath):
    """A file was opened: decide its trust (held until the next file) and
    forget every record of the previous file's programs."""
    return hold(autoexec_allowed(filepath))


def hold(trusted):
    """The open file's trust is ``trusted`` for its life (False when the
    Auto Run setting could not be read); the previous file's records go."""
    _RAN.clear()
    _FILE["trusted"] = bool(trusted)
    return _FILE["trusted"]


def file_trusted():
    """The open file's trust. Decided when it was opened; if the add-on came
    after the file (enabled with the file open), decided now, once."""
    if "trusted" not in _FILE:
        decide(bpy.data.filepath)
    return _FILE["trusted"]


def _digest(source):
    return hashlib.sha256(str(source).encode("utf-8", "surrogatepass")).hexdigest()


def remember(key, source, trusted):
    """``key`` ran ``source`` with ``trusted``: what it gets if it runs again."""
    record = (str(key), _digest(source))
    _RAN.pop(record, None)
    _RAN[record] = bool(trusted)
    while len(_RAN) > MAX_RECORDS:
        _RAN.pop(next(iter(_RAN)))


def of(key, source):
    """The trust of ``source`` run again as ``key`` (after an undo or redo):
    what it ran with before in this file's life, else the file's."""
    recorded = _RAN.get((str(key), _digest(source)))
    return file_trusted() if recorded is None else recorded


def may_run_file(key):
    """May a binding ``key`` whose program is a file on disk run at all? Only
    in a trusted file, or where the user ran ``key`` trusted in this file's
    life (the source read then decides, through :func:`of`). Nothing about the
    path is looked up before this says yes."""
    if file_trusted():
        return True
    return any(trusted and k == str(key) for (k, _d), trusted in _RAN.items())


def forget():
    """Forget the file's decision and every record (unregister)."""
    _FILE.clear()
    _RAN.clear()

