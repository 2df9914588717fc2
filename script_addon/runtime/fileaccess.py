"""Which files a Script program may read and write (SPEC §11; docs/language.md §11).

A trusted program touches what the user can. An untrusted one (the terminal's
``--untrusted``, or a .blend opened while Auto Run Python Scripts is off)
reads data files only from its own folder, the ``--path`` folders and
``SCRIPT_PATH``, and writes only inside its own folder or the output target
the user named (``--output``). Paths are compared after ``..`` and symbolic
links are resolved, so neither leads out. A refusal is an
:class:`~script_addon.errors.AccessDenied` that names the path.

:class:`FileAccess` is the runtime's data finder: calling it finds a data
file (``rt.find_data(name, ext)``), and its ``check_read`` is what the data
file readers (:func:`script_addon.formats.files.resolve`) ask about the files
that other files name. It reads the runtime's folder, options and trust each
time, so it follows them as they change. It opens no file itself.
"""

from __future__ import annotations

import os
from pathlib import Path

from ..errors import AccessDenied, ScriptRuntimeError


def _real(path) -> str:
    return os.path.realpath(os.path.abspath(os.fspath(path)))


def inside(path, root) -> bool:
    """Is ``path`` ``root`` itself or below it, once both are resolved?"""
    p, r = _real(path), _real(root)
    try:
        return os.path.commonpath([p, r]) == r
    except ValueError:          # different drives
        return False


class FileAccess:
    """The file rules of one runtime (``rt.files``)."""

    def __init__(self, rt):
        self.rt = rt
        self._granted = []      # paths the user named for writing (files or folders)

    # ----------------------------------------------------------- folders
    def program_dir(self) -> str:
        """The running program's folder (the working directory when it has none)."""
        return self.rt.current_dir or os.getcwd()

    def read_roots(self):
        """Where an untrusted program may read: its folder, --path, SCRIPT_PATH."""
        return [Path(self.program_dir())] + [d for d in self.rt.search_dirs()
                                             if str(d) != self.rt.current_dir]

    def grant_write(self, path):
        """Let the program write ``path`` (a file, or everything in a folder),
        because the user named it (``--output``)."""
        if path:
            self._granted.append(_real(path))

    # ------------------------------------------------------------ checks
    def check_read(self, path):
        """``path`` if the program may read it, else :class:`AccessDenied`."""
        if self.rt.trusted or any(inside(path, d) for d in self.read_roots()):
            return path
        where = ", ".join(str(d) for d in self.read_roots())
        raise AccessDenied(f"an untrusted program may not read '{path}': it reads data "
                           f"files only from {where}")

    def check_write(self, path):
        """``path`` if the program may write it, else :class:`AccessDenied`."""
        if self.rt.trusted or inside(path, self.program_dir()) \
                or any(inside(path, g) for g in self._granted):
            return path
        raise AccessDenied(f"an untrusted program may not write '{path}': it writes only "
                           f"inside its folder {self.program_dir()}")

    # ----------------------------------------------------------- finding
    def __call__(self, name, ext=""):
        """Path of data file ``name`` (``ext`` added when it has no suffix),
        searched in the program's folder, the --path folders, SCRIPT_PATH and
        (trusted programs only) the working directory."""
        candidates = [name]
        if ext and not Path(name).suffix:
            candidates = [name + ext, name]
        dirs = self.rt.search_dirs()
        if self.rt.trusted or not self.rt.current_dir:
            dirs = dirs + [Path.cwd()]
        for cand in candidates:
            p = Path(cand)
            if p.is_absolute():
                if p.is_file():
                    return self.check_read(p)
                continue
            for d in dirs:
                q = d / p
                if q.is_file():
                    return self.check_read(q)
        where = ", ".join(str(d) for d in dirs) or str(Path.cwd())
        raise ScriptRuntimeError(f"data file '{candidates[0]}' not found (searched {where})")
