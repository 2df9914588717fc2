"""A chunk task's luggage: the program, its data files and its options.

Workers need no shared disk: the client packs the bytes of every file the
program reads and the worker unpacks them into a scratch folder laid out as
the client's search folders are (``r0`` the program's folder, then the
``--path`` folders, ``SCRIPT_PATH`` and the current folder, in the order
``find_data`` searches them), so the program finds the same file under the
same name.

Which files? :func:`collect` runs the program once in the terminal
interpreter (no display, every play bounded to the range's last frame, as
``script FILE.s --frames B`` would) and records each data file the runtime
resolves, with the name it was asked for, and every file read while it runs
(a Python audit hook on ``open``: a ``.prm`` that an ``.obj`` names is read
from next to the ``.obj``), under each search folder that holds it; the
``script_builtins.py`` of each search folder and the ``--builtins`` files go
along (trusted programs only). A syntax error stops the client there; any
other Script error is left to the chunks, which report it with its frame. A
file named by an absolute path, or read from outside every search folder, is
not shipped (a warning says so): the workers must have it at that path.
"""

from __future__ import annotations

import io
import os
import sys
from pathlib import Path

from ..errors import ScriptError, ScriptSyntaxError
from ..formats.shp import clear_cache as clear_shape_cache
from ..options import parse_sets
from ..runtime.interp import DEFAULT_BUDGET, Runtime
from ..runtime.userlib import USER_BUILTINS


class Payload(dict):
    """``program`` (its name in root 0), ``client_program`` (the client's
    absolute path), ``roots`` (per search folder: the client's path and
    ``{relative name: bytes}``), ``builtins`` (``[(name, bytes)]`` of the
    ``--builtins`` files) and ``options`` (the client's parsed options that
    every chunk takes as they are)."""


DATA_SUFFIXES = (".shp", ".prm", ".obj", ".trk")
_READS = []           # the recorder of the probe running now (one at a time)


def _audit(event, args):
    if event != "open" or not _READS or not isinstance(args[0], (str, bytes, os.PathLike)):
        return
    mode = args[1]
    if isinstance(mode, str) and any(c in mode for c in "wax+"):
        return
    _READS[-1].add(os.path.abspath(os.fsdecode(args[0])))


_HOOKED = []


def _record_reads(reads):
    """Record the paths opened for reading into ``reads`` until
    :func:`_stop_reads` (audit hooks cannot be removed: one, idle after)."""
    if not _HOOKED:
        sys.addaudithook(_audit)
        _HOOKED.append(True)
    _READS.append(reads)


def _stop_reads():
    _READS.pop()


def _shippable(path):
    """A file the program read (not Python's own, not a module)."""
    p = Path(path)
    if p.suffix in (".py", ".pyc") or "__pycache__" in p.parts or not p.is_file():
        return False
    return not any(path.startswith(os.path.join(pre, "")) for pre in
                   {sys.prefix, sys.base_prefix, sys.exec_prefix})


def _place(reads, roots, found, warnings):
    """Each file read, under every search folder that holds it."""
    for path in sorted(reads):
        if not _shippable(path):
            continue
        placed = False
        for i, root in enumerate(roots):
            try:
                rel = Path(path).relative_to(root.resolve())
            except ValueError:
                continue
            found.add((i, str(rel)))
            placed = True
        if not placed and Path(path).suffix in DATA_SUFFIXES:
            warnings.append(f"data file {path} is outside the search folders: it is "
                            f"not shipped; the workers must have it there")


def _search_roots(rt):
    return [Path(d) for d in rt.search_dirs()] + [Path.cwd()]


def _recording_finder(rt, found, warnings):
    """Wrap ``rt.find_data`` to record (root index, name) of each hit,
    resolving as find_data does: candidates first, then folders in order."""
    original = rt.find_data

    def find_data(name, ext=""):
        path = original(name, ext)
        candidates = [name]
        if ext and not Path(name).suffix:
            candidates = [name + ext, name]
        for cand in candidates:
            p = Path(cand)
            if p.is_absolute():
                if p == Path(path):
                    warnings.append(f"data file {cand} is named by an absolute path: "
                                    f"it is not shipped; the workers must have it there")
                    return path
                continue
            for i, root in enumerate(_search_roots(rt)):
                if root / p == Path(path):
                    found.add((i, str(p)))
                    return path
        return path

    find_data.check_read = original.check_read   # the file rules still apply
    rt.find_data = find_data
    return original


def collect(path, args, last_frame):
    """The :class:`Payload` of program ``path`` rendered up to ``last_frame``
    with ``args`` (the parsed options). Returns (payload, warnings); raises
    ScriptSyntaxError."""
    path = Path(path).resolve()
    trusted = not args.untrusted
    options = {"frames": last_frame, "display": "none", "output": None,
               "set": parse_sets(args.set), "path": list(args.path), "no_signals": True}
    sink = io.StringIO()
    rt = Runtime(out=sink.write, err=sink.write, stdin=io.StringIO(), options=options,
                 trusted=trusted,
                 budget=DEFAULT_BUDGET if args.budget is None else args.budget)
    rt.current_dir = str(path.parent)
    roots = _search_roots(rt)
    found, warnings = set(), []
    _recording_finder(rt, found, warnings)
    builtins = []
    if trusted:
        rt.load_user_builtins_from([str(r) for r in roots[:-1]])
        for i, root in enumerate(roots):
            if (root / USER_BUILTINS).is_file():
                found.add((i, USER_BUILTINS))
        for f in args.builtins:
            rt.load_builtins_file(f)
            builtins.append((os.path.basename(f), Path(f).read_bytes()))
    reads = set()
    clear_shape_cache()       # a shape read earlier in this process is read again, and seen
    _record_reads(reads)
    try:
        rt.run_file(path)
    except ScriptSyntaxError:
        raise
    except ScriptError:
        pass                 # the chunks hit it too and report it with its frame
    finally:
        _stop_reads()
        try:
            rt.close()
        except ScriptError:
            pass
    reads.discard(str(path))
    _place(reads, roots, found, warnings)
    files = [{} for _ in roots]
    files[0][path.name] = path.read_bytes()
    for i, name in sorted(found):
        files[i][name] = (roots[i] / name).read_bytes()
    payload = Payload(program=path.name, client_program=str(path),
                      roots=[(str(r), f) for r, f in zip(roots, files)],
                      builtins=builtins,
                      options={k: v for k, v in vars(args).items() if k not in _PER_CHUNK})
    return payload, warnings


def _depth(names):
    """How many folders a name climbs out of its root with ``..``, at most."""
    deepest = 0
    for n in names:
        level = low = 0
        for part in Path(n).parts:
            level += -1 if part == ".." else (0 if part == "." else 1)
            low = min(low, level)
        deepest = max(deepest, -low)
    return deepest


def unpack(payload, folder):
    """Write ``payload``'s files under ``folder``; returns (program path,
    [root folders], [builtins files], {worker path: client path})."""
    folder = Path(folder)
    names = [n for _, files in payload["roots"] for n in files]
    base = folder.joinpath(*(["in"] * _depth(names)))
    roots, rename = [], {}
    for i, (client_root, files) in enumerate(payload["roots"]):
        root = base / f"r{i}"
        root.mkdir(parents=True, exist_ok=True)
        for name, data in files.items():
            target = Path(os.path.normpath(root / name))
            if folder.resolve() not in target.resolve().parents:
                raise ValueError(f"refusing to write {name} outside the scratch folder")
            target.parent.mkdir(parents=True, exist_ok=True)
            target.write_bytes(data)
        roots.append(root)
        rename[str(root)] = client_root
    builtins = []
    for i, (name, data) in enumerate(payload["builtins"]):
        d = base / f"b{i}"
        d.mkdir(parents=True, exist_ok=True)
        (d / name).write_bytes(data)
        builtins.append(d / name)
    return roots[0] / payload["program"], roots, builtins, rename


#: The client's options a chunk does not take as they are: its own program,
#: output, frames, folders and files, and the farm's own options.
_PER_CHUNK = ("files", "render", "frames", "path", "builtins", "output", "blend",
              "bake", "farm", "chunk")


def chunk_args(payload, program, roots, builtins, out_dir, a, b):
    """The options of one chunk, as ``script PROGRAM --render OUT --frames
    A:B --path ROOT1 ... --builtins FILE ...`` plus the client's others
    (engine, --set, budget, display, ...) would parse them."""
    import argparse
    ns = argparse.Namespace(**payload["options"])
    ns.files, ns.render, ns.frames = [str(program)], str(out_dir), f"{a}:{b}"
    ns.path = [str(r) for r in roots[1:]]
    ns.builtins = [str(f) for f in builtins]
    ns.output = ns.blend = ns.farm = ns.chunk = None
    ns.bake = False
    return ns
