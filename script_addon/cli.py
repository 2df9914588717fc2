"""The terminal interpreter: ``script [options] [file ...]`` (Appendix B).

Files are read and run in order in one session; no file, or ``-``, reads the
program from standard input; on a terminal with no file it is an interactive
prompt. Exit status: 0 success, 1 Script error, 2 usage error (SPEC §7).

Owns the command line (``build_parser``), the terminal session and the
prompt. ``--render`` is dispatched to ``bridge.headless`` (imported only
then: it needs ``bpy``); the option values both parse live in
:mod:`script_addon.options`, which headless uses, so headless never imports
this module.
"""

from __future__ import annotations

import argparse
import os
import sys
from pathlib import Path

from .errors import ScriptError, UsageError
from .farm.entry import farm_entry
from .lang.parser import Incomplete
from .options import check_limits, parse_frames, run_options
from .runtime.interp import DEFAULT_BUDGET, DEFAULT_RECURSION, Runtime
from .runtime.userlib import USER_BUILTINS  # noqa: F401  (the auto-loaded module's name)


class _Parser(argparse.ArgumentParser):
    def error(self, message):
        raise UsageError(message)


def build_parser():
    p = _Parser(prog="script", description="Script animation language interpreter "
                "(Velho, MIT 1985).", add_help=True)
    p.add_argument("files", nargs="*", help="Script programs (.s) to run in order; "
                   "'-' is standard input")
    p.add_argument("--frames", metavar="N|A:B",
                   help="bound every play to N cycles (with --render: frame range A:B)")
    p.add_argument("--budget", type=float, metavar="SECONDS",
                   help="time budget per top-level statement and per activation cycle "
                        "(default 10; 0 disables the runaway guard)")
    p.add_argument("--recursion", type=int, metavar="N",
                   help="maximum depth of nested Script calls (default 2000)")
    p.add_argument("--memory", metavar="SIZE",
                   help="memory budget of the program: bytes, or with K, M, G "
                        "(default 1G; 0 is no limit)")
    p.add_argument("--output-limit", metavar="SIZE",
                   help="what the display may write to disk: bytes, or with K, M, G "
                        "(default 1G; 0 is no limit)")
    p.add_argument("--untrusted", action="store_true",
                   help="sh() does nothing and Python built-ins are not loaded")
    p.add_argument("--builtins", action="append", default=[], metavar="FILE.py",
                   help="load extra built-ins from a Python module (trusted only)")
    p.add_argument("--display", choices=["regis", "vs100", "none"],
                   help="display device (default: $SCRIPT_DISPLAY or none)")
    p.add_argument("--output", metavar="PATH",
                   help="display output: a .rgs file for regis, a folder for vs100")
    p.add_argument("--mono", action="store_true",
                   help="regis: draw every line in one colour (white)")
    p.add_argument("--set", action="append", default=[], metavar="NAME=VALUE",
                   help="value of an interface control (slider, button, menu, prompt)")
    p.add_argument("--path", action="append", default=[], metavar="DIR",
                   help="extra folder to search for data files")
    p.add_argument("--render", metavar="DIR",
                   help="run in Blender's bpy module and render the frames into DIR")
    p.add_argument("--engine", metavar="ENGINE",
                   help="render engine for --render (default BLENDER_WORKBENCH)")
    p.add_argument("--blend", metavar="FILE.blend",
                   help="with --render: also save the scene to this .blend file")
    p.add_argument("--bake", action="store_true",
                   help="with --blend and no --render: bake the frames to keyframes and "
                        "save a .blend any render farm renders (docs/farm.md)")
    p.add_argument("--farm", metavar="ADDRESS",
                   help="with --render: render in chunks on a Dask scheduler "
                        "(tcp://HOST:PORT, or local:K for K local workers; docs/farm.md)")
    p.add_argument("--chunk", type=int, metavar="N",
                   help="frames per chunk with --farm or --bake")
    return p


def make_runtime(args, out=None, err=None, stdin=None):
    check_limits(args)
    first, frames = parse_frames(args.frames)
    if first is not None and not args.render:
        raise UsageError("--frames A:B needs --render; use --frames N in the terminal")
    options = {"frames": frames, **run_options(args)}
    rt = Runtime(out=out, err=err, stdin=stdin, options=options,
                 trusted=not args.untrusted,
                 budget=DEFAULT_BUDGET if args.budget is None else args.budget,
                 recursion_limit=args.recursion or DEFAULT_RECURSION)
    rt.load_user_builtins_from(os.environ.get("SCRIPT_PATH", "").split(os.pathsep))
    for f in args.builtins:
        rt.load_builtins_file(f)
    return rt


def repl(rt, stdin, stdout, stderr):
    """Interactive prompt: a statement at a time; errors do not end the session."""
    try:
        import readline  # noqa: F401  (line editing where available)
    except ImportError:
        pass
    interactive = stdin.isatty()
    stdout.write("Script interpreter. Ctrl-D to quit.\n")
    buf, start_line, consumed = [], 0, 0
    while True:
        prompt = "script> " if not buf else "...> "
        try:
            if interactive and stdin is sys.stdin:
                line = input(prompt)
            else:
                stdout.write(prompt)
                stdout.flush()
                line = stdin.readline()
                if not line:
                    raise EOFError
                line = line.rstrip("\n")
        except EOFError:
            stdout.write("\n")
            break
        except KeyboardInterrupt:
            stdout.write("\n")
            buf = []
            continue
        if not buf:
            start_line = consumed
        buf.append(line)
        consumed += 1
        text = "\n".join(buf)
        if not text.strip():
            buf = []
            continue
        try:
            rt.run_source(text, "<stdin>", line_offset=start_line)
        except Incomplete:
            continue
        except ScriptError as e:
            stderr.write(e.format() + "\n")
        except KeyboardInterrupt:
            stderr.write("interrupted\n")
            rt.clear_interrupts()        # at the prompt a signal ends the statement
        buf = []
        stdout.flush()
    return 0


def _render_main():
    """``bridge.headless.render_main``, for ``--render``; UsageError without bpy.

    The one import inside a function: --render needs Blender's bpy module, an
    optional heavy dependency the terminal runs without. headless imports
    ``options``, never this module, so there is no cycle."""
    try:
        from .bridge.headless import render_main
    except ModuleNotFoundError as e:
        if e.name not in ("bpy", "mathutils"):
            raise
        raise UsageError("--render needs Blender's bpy module, which this Python does not "
                         "have (pip install bpy, or run blender -b -c script ...)") from None
    return render_main


def main(argv=None, stdin=None, stdout=None, stderr=None):
    stdin = stdin or sys.stdin
    stdout = stdout or sys.stdout
    stderr = stderr or sys.stderr
    try:
        args = build_parser().parse_args(argv)
        if args.farm or args.bake or args.chunk is not None:
            return farm_entry(args, stdout, stderr)
        if args.render:
            return _render_main()(args, stdout, stderr)
        rt = make_runtime(args, out=stdout.write if stdout is not sys.stdout else None,
                          err=stderr.write, stdin=stdin)
    except UsageError as e:
        stderr.write(f"script: usage error: {e}\n")
        return 2
    except ScriptError as e:
        stderr.write(e.format() + "\n")
        return 1
    restore_signals = None
    try:
        files = args.files
        if not files:
            if stdin.isatty():
                return repl(rt, stdin, stdout, stderr)
            files = ["-"]
        restore_signals = rt.install_signals()
        for f in files:
            if f == "-":
                rt.current_dir = os.getcwd()
                rt.run_source(stdin.read(), "<stdin>")
            else:
                path = Path(f)
                if not path.is_file():
                    stderr.write(f"script: usage error: no such file: {f}\n")
                    return 2
                if rt.trusted:
                    rt.load_user_builtins_from([path.resolve().parent])
                rt.run_file(path)
        return 0
    except ScriptError as e:
        stdout.flush()
        stderr.write(e.format() + "\n")
        return 1
    except KeyboardInterrupt as e:
        stdout.flush()
        stderr.write("script: interrupted\n")
        return getattr(e, "status", 130)     # 128 + SIGINT, or + SIGTERM
    finally:
        try:
            rt.close()
        except ScriptError as e:
            stderr.write(e.format() + "\n")
        finally:
            if restore_signals is not None:
                restore_signals()
        stdout.flush()


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
