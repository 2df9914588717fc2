"""Reading data files and finding the files they refer to.

A ``.obj`` names ``.prm`` files and a ``.prm`` names a ``.shp`` file. A
reference is looked for in the referencing file's folder first, then through
the resolver the caller passes in (the runtime's ``find_data(name, ext)``,
which searches the program's folder and ``SCRIPT_PATH``). A resolver that has
a ``check_read(path)`` method (the runtime's, see
:mod:`script_addon.runtime.fileaccess`) is asked about every file found, also
those next to the referencing file, and its refusal
(:class:`~script_addon.errors.AccessDenied`) is passed on, never read as "not
found".
"""

from __future__ import annotations

import os

from .. import errors
from ..uninterrupted import uninterrupted


def read_text(path) -> str:
    """The text of a data file; unreadable or non-text files are errors."""
    try:
        with uninterrupted(), open(path, "rb") as f:
            raw = f.read()
    except OSError as e:
        raise errors.data_error(path, "", None, None,
                                f"cannot read the data file '{path}': "
                                f"{e.strerror or e}") from None
    try:
        text = raw.decode("utf-8")
    except UnicodeDecodeError:
        text = None
    if text is None or "\x00" in text:
        raise errors.data_error(path, "", None, None,
                                f"'{path}' is not a text data file")
    return text.lstrip("\ufeff")


def file_key(path):
    """Cache key of a file: (absolute path, mtime, size)."""
    st = os.stat(path)
    return os.path.abspath(path), st.st_mtime_ns, st.st_size


def resolve(ref: str, ext: str, base_dir, resolver=None):
    """Path of the file ``ref`` (``ref`` or ``ref + ext``), or None.

    Looks in ``base_dir`` first, then asks ``resolver(ref, ext)``, which may
    raise :class:`~script_addon.errors.ScriptError` when it finds nothing.
    """
    names = [ref] if ref.endswith(ext) else [ref, ref + ext]
    check = getattr(resolver, "check_read", None) or (lambda p: p)
    if os.path.isabs(ref):
        for name in names:
            if os.path.isfile(name):
                return check(name)
        return None
    for name in names:
        cand = os.path.join(base_dir or ".", name)
        if os.path.isfile(cand):
            return check(cand)
    if resolver is not None:
        try:
            found = resolver(ref, ext)
        except errors.AccessDenied:
            raise
        except (errors.ScriptError, OSError):
            return None
        if found and os.path.isfile(found):
            return str(found)
    return None
