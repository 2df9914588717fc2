"""The Script interpreter session: compile, run, play, report errors.

A :class:`Runtime` holds everything one session needs: the Python globals
that compiled code runs in (``G``), the compile-time symbols, the built-in
table bound to this session, the event trees being played, the object world,
the viewing state and the display device. The terminal interpreter, the
interactive prompt and the Blender bridge each drive one.

Owns a session's namespace, its compile/run/play and its errors' positions;
it imports no ``bpy``. The spellings of generated names come from
``lang/names.py``.
"""

from __future__ import annotations

import copy
import gc
import math
import os
import sys
import types
from pathlib import Path

import numpy as _np

from .. import builtins as _builtins_pkg  # noqa: F401  (registers the built-ins)
from ..builtins.registry import BUILTINS
from ..errors import (ScriptError, ScriptRuntimeError, ScriptTimeout,
                      line_of)
from ..lang import names
from ..lang.compiler import Compiler, stack_depth
from ..lang.parser import parse
from ..lang.symbols import CONSTANTS, Symbols
from ..devices import output_root
from ..scene.model import World
from ..tracks import Track
from . import data, events
from .fileaccess import FileAccess
from ..memory import DEFAULT_MEMORY, DEFAULT_OUTPUT, NODE_BYTES, Budget, OutputBudget, \
    array_bytes, arrays_kept, strings_kept, track_bytes
from .signals import Signals
from .clock import Clock
from .snapshot import Snapshot, keep_live_tracks, prime_copies
from .timeline import TopLevel
from .userlib import USER_BUILTINS, load_user_builtins
from . import watchdog as _watchdog
from .watchdog import Watchdog

DEFAULT_BUDGET = 10.0        # seconds per top-level statement or activation cycle
DEFAULT_RECURSION = 2000     # nested Script calls


def _num(x):
    if x.__class__ is float:
        return x
    raise ScriptRuntimeError(f"expected a number, got {_describe(x)}")


def _str(x):
    if x.__class__ is str:
        return x
    raise ScriptRuntimeError(f"expected a string, got {_describe(x)}")


def _event(x):
    if x is None or x.__class__ is events.Instance:
        return x
    raise ScriptRuntimeError(f"expected an event, got {_describe(x)}")


def _track(x):
    if x is not None and not isinstance(x, (float, str, events.Instance)):
        return x
    raise ScriptRuntimeError(f"expected a track, got {_describe(x)}")


def _describe(x):
    if x is None:
        return "an unset reference"
    if isinstance(x, float):
        return "a number"
    if isinstance(x, str):
        return "a string"
    if isinstance(x, events.Instance):
        return "an event"
    return "a track"


def _fmod(a, b):
    if b == 0.0:
        raise ScriptRuntimeError("division by zero in '%'")
    return math.fmod(a, b)


def _stop(ev, running):
    return events.stop(_event(ev), running)


class Runtime(Signals):
    """One Script session (its SIGINT/SIGTERM handling: :class:`.signals.Signals`)."""

    def __init__(self, out=None, options=None, trusted=True, budget=DEFAULT_BUDGET,
                 recursion_limit=DEFAULT_RECURSION, stdin=None, err=None):
        self.options = dict(options or {})
        self.trusted = trusted
        self.budget = budget
        self.recursion_limit = recursion_limit
        self._out = out if out is not None else sys.stdout.write
        self._err = err if err is not None else sys.stderr.write
        self._stdin = stdin
        self.capture_sh = out is not None
        self.interrupted = False
        self._interrupts = 0
        self._in_play = False
        self._warned = set()
        self._builtin_files = set()   # real paths of loaded user built-in modules
        self.skipped_builtins = []    # user built-in modules not loaded: untrusted
        self.symbols = Symbols()
        self.builtins = BUILTINS.copy()
        self.compiler = Compiler(self.symbols, self.builtins)
        self.sources = {}            # filename -> source text (for carets)
        self.descriptions = {}       # (filename, line, col) -> "sqrt()"
        self.subscripts = {}         # (filename, line, col) -> an array index's names
        self.watchdog = Watchdog()
        opt = self.options.get
        self.memory = Budget(opt("memory", DEFAULT_MEMORY), opt("memory_hint"))
        self.output_budget = OutputBudget(opt("output_limit", DEFAULT_OUTPUT))
        self.tops = []               # Blender: top levels bound to the timeline
        self.suspend_plays = False   # Blender: a play suspends the top level
        self._statement_left = None  # the terminal: a statement's time left at its play
        self._play_at = None         # (code, lasti) of the last play (see _translate)
        self.frames_played = 0
        self.clock = Clock()         # frame(), the program rate (SPEC §15)
        self.current_dir = None
        self._world = None
        self.view = None
        self.display = None
        self.track_factory = None
        self._pending_input = []
        self.files = FileAccess(self)
        # the data finder: ``rt.find_data(name, ext)`` is the path of data file
        # ``name``, under the file rules of .fileaccess (a host may wrap it,
        # keeping its ``check_read``)
        self.find_data = self.files
        if self.options.get("output_granted"):
            self.files.grant_write(output_root(self.options))
        self.G = {"__builtins__": {}}
        self._bind_helpers()
        for b in self.builtins:
            self._bind(b)

    # ------------------------------------------------------------- binding
    def _bind_helpers(self):
        G = self.G
        G.update(_S_num=_num, _S_str=_str, _S_event=_event, _S_track=_track,
                 _S_fmod=_fmod, _S_pow=math.pow, _S_arm=self._arm,
                 _S_start=events.start, _S_stop=_stop, _S_play=self._play,
                 _S_kill=events.Instance.kill)
        G.update(data.HELPERS, **{names.helper("array"): arrays_kept(data.make_array, self.memory)})

    def _bind(self, b):
        fn = types.MethodType(b.fn, self) if b.rt else b.fn
        self.G[names.builtin(b.name)] = strings_kept(fn, self.memory, b.name) \
            if b.returns in ("s", "a") else fn

    def add_builtin(self, b):
        """Add a session-only built-in (user Python built-ins, the UI layer)."""
        if b.name in self.builtins:
            raise ScriptRuntimeError(f"built-in '{b.name}' is already defined")
        self.builtins.add(b)
        self._bind(b)

    def wrap_builtin(self, name, wrap):
        """Replace the built-in ``name`` for this session by ``wrap(fn)``, where
        ``fn`` is what the program calls now (bound to the session): a host's
        way to watch or speed up a built-in. Returns False when there is no
        built-in ``name``. Compiled code calls the new function from then on."""
        key = names.builtin(name)
        fn = self.G.get(key)
        if fn is None:
            return False
        self.G[key] = wrap(fn)
        return True

    def load_builtins_file(self, path):
        """Load a user Python module of extra built-ins (trusted sessions only)."""
        if not self.trusted:
            if str(path) not in self.skipped_builtins:
                self.skipped_builtins.append(str(path))
            self.warn_once(("builtins", str(path)),
                           f"not loading Python built-ins from {path}: program is untrusted")
            return []
        key = os.path.realpath(str(path))
        if key in self._builtin_files:   # one module, named twice (several
            return []                    # programs of one folder, SCRIPT_PATH)
        added = load_user_builtins(path)
        for b in added:
            self.add_builtin(b)
        self._builtin_files.add(key)
        return [b.name for b in added]

    def load_user_builtins_from(self, folders):
        """Load the ``script_builtins.py`` of each folder that has one."""
        for d in folders:
            p = os.path.join(str(d), USER_BUILTINS)
            if d and os.path.isfile(p):
                self.load_builtins_file(p)

    # ------------------------------------------------------------ services
    def write(self, text):
        self._out(text)

    def flush(self):
        f = getattr(sys.stdout, "flush", None)
        if self._out == sys.stdout.write and f:
            f()

    def warn(self, text):
        self._err(f"script: warning: {text}\n")

    def warn_once(self, key, text):
        if key not in self._warned:
            self._warned.add(key)
            self.warn(text)

    def read_number(self):
        """Next number from standard input, scanf style; 0 at end of input.
        Time spent waiting for input does not count against the time budget."""
        left = self.watchdog.pause()
        try:
            return self._read_number()
        finally:
            self.watchdog.resume(left)

    def _read_number(self):
        stream = self._stdin if self._stdin is not None else sys.stdin
        while True:
            while self._pending_input:
                word = self._pending_input.pop(0)
                try:
                    return float(word)
                except ValueError:
                    continue  # scanf skips what is not a number here
            line = stream.readline() if stream is not None else ""
            if not line:
                return 0.0
            self._pending_input = line.split()

    @property
    def world(self):
        if self._world is None:
            self._world = World()
        return self._world

    @world.setter
    def world(self, value):
        self._world = value

    def new_track(self, name):
        if self.track_factory is not None:
            return self.track_factory(name)
        return Track(name)

    def search_dirs(self):
        dirs = [Path(self.current_dir)] if self.current_dir else []
        dirs += [Path(p) for p in self.options.get("path", []) or []]
        return dirs + [Path(p) for p in os.environ.get("SCRIPT_PATH", "").split(os.pathsep)
                       if p]

    @property
    def globals(self):
        """Script globals by Script name."""
        G = self.G
        return {n: G.get(names.var(n)) for n in self.symbols.globals}

    # ------------------------------------------------------------- running
    def compile(self, text, filename="<input>", line_offset=0):
        if line_offset:
            # the interactive prompt numbers lines across the session: keep the
            # earlier statements' lines so errors in their code still show them
            lines = self.sources.get(filename, "").split("\n")[:line_offset]
            lines += [""] * (line_offset - len(lines))
            self.sources[filename] = "\n".join(lines + text.split("\n"))
        else:
            self.sources[filename] = text
        # parsing and compiling create many objects and no garbage cycles: the
        # cyclic collector would only slow them down (by a quarter on big units)
        collect = gc.isenabled()
        gc.disable()
        try:
            items = parse(text, filename, line_offset)
            lines = self.sources[filename].split("\n")
            return self.compiler.compile_unit(items, filename, lines)
        finally:
            if collect:
                gc.enable()

    def run_source(self, text, filename="<input>", line_offset=0):
        """Compile and run one program unit; raises :class:`ScriptError`."""
        unit = self.compile(text, filename, line_offset)
        self._install(unit)
        self._exec_unit()

    def run_file(self, path):
        path = Path(path)
        try:
            text = path.read_text(encoding="utf-8")
        except OSError as e:
            raise ScriptError(f"cannot read {path}: {e.strerror}", str(path)) from None
        except UnicodeDecodeError:
            raise ScriptError(f"{path} is not a UTF-8 text file", str(path)) from None
        saved = self.current_dir
        self.current_dir = str(path.resolve().parent)
        try:
            self.run_source(text, str(path))
        finally:
            self.current_dir = saved

    def _install(self, unit):
        G = self.G
        for name, t in unit.new_globals.items():
            key = names.var(name)
            if key not in G:
                if data.is_array(t):     # counted before it is made
                    self._hold_array(unit, key, name, t)
                G[key] = data.initial_value(t, name, self.new_track)
        for (line, col), desc in unit.descriptions.items():
            self.descriptions[(unit.filename, line, col)] = desc
        for (line, col), info in unit.subscripts.items():
            self.subscripts[(unit.filename, line, col)] = info
        exec(unit.code, G)               # defines f_*, _S_act_*, _S_new_*, _S_unit
        for layout in unit.scripts:
            G[names.script(layout.name)] = events.ScriptDef(
                layout.name, G.pop(names.activation(layout.name)),
                G.pop(names.creation(layout.name)), layout, self.memory)
        self._unit = G.pop(names.UNIT)

    def _hold_array(self, unit, key, name, t):
        try:
            self.memory.hold(key, array_bytes(t.dims), f"array '{name}'")
        except ScriptError as e:
            for n in unit.new_globals:   # the unit did not run: its globals are not declared
                if names.var(n) not in self.G:
                    self.symbols.globals.pop(n, None)
            line, col = unit.declared.get(name, (1, 1))
            src = line_of(self.sources.get(unit.filename, ""), line)
            raise e.located(unit.filename, line, col, src) from None

    def _exec_unit(self):
        """Run the installed unit's top level (SPEC §6): in the terminal each
        play runs until its tree has stopped, then the top level goes on; with
        ``suspend_plays`` (Blender) it runs up to its first play and is kept in
        :attr:`tops`, for the timeline to drive (runtime/timeline.py)."""
        top = TopLevel(self._unit, self._unit.__code__.co_filename)
        self._unit = None
        if self.suspend_plays:
            if self.call_guarded(top.resume) is not None:
                self.tops.append(top)
            return top
        try:
            while self.call_guarded(top.resume) is not None:
                self.call_guarded(self.run_play, top.root)
        finally:
            self._statement_left = None
        return top

    @property
    def roots(self):
        """The root instance of the current (or last) play of each top level
        bound to the timeline (Blender)."""
        return [top.root for top in self.tops if top.root is not None]

    def call_guarded(self, fn, *args):
        """Run compiled code under the runaway guard; errors become ScriptErrors."""
        old_limit = sys.getrecursionlimit()
        depth = stack_depth()
        # the limit is relative to where Script code starts, so it holds as set
        sys.setrecursionlimit(depth + self.recursion_limit + 200)
        # huge but finite values (a viewpoint at 1e308) overflow in numpy's
        # geometry: the drawing degenerates, no warning text reaches the user.
        # Set here and reset after the guard is disarmed: no code of ours runs
        # armed outside Script code, so a timeout always has a Script position
        numpy_errors = _np.seterr(all="ignore")
        try:
            return fn(*args)
        except ScriptTimeout as e:
            self.watchdog.disarm()       # first: the guard raises again until disarmed
            raise self._translate(e) from None
        except ScriptError as e:
            raise self._locate(e, e) from None
        except BaseException as e:  # noqa: BLE001 - every failure becomes a Script error
            if isinstance(e, (KeyboardInterrupt, SystemExit)) and not isinstance(e, ScriptTimeout):
                raise
            raise self._translate(e) from None
        finally:
            self.watchdog.disarm()
            sys.setrecursionlimit(old_limit)
            _np.seterr(**numpy_errors)

    def _arm(self):
        left = self._statement_left
        if left is not None:             # the terminal, resuming after a play:
            self._statement_left = None  # the statement's clock goes on
            if left <= 0.001:            # its deadline passed (outside the windows
                raise ScriptTimeout("time budget exceeded")   # the alarm can hit)
            self.watchdog.resume(left)
            return
        self.watchdog.arm(self.budget)

    # --------------------------------------------------------------- play
    def _play(self, top, pc, script, *args):
        """``play`` (compiled top level): the new root; the top level resumes
        at block ``pc`` once its tree has stopped."""
        root = events.start(None, script, *args)
        root.eff = self.clock.rate       # the program rate multiplies every root's
        self._play_at = ((f := sys._getframe(1)).f_code, f.f_lasti)   # the play statement
        top.pc = pc
        if not self.suspend_plays:
            # the terminal: the statement's clock stops while its play runs
            # (the cycles have budgets of their own) and goes on with the time
            # it had left when the top level resumes (see _arm)
            self._statement_left = self.watchdog.pause()   # None: no guard (--budget 0)
        return root

    def run_play(self, root, frames=None):
        """Run cycles of ``root`` until it stops, is interrupted or hits the limit."""
        limit = frames if frames is not None else self.options.get("frames")
        self.interrupted = False         # intr() is 0 again; a pending signal stays
        restore = self._install_signals()
        count = 0
        self._in_play = True
        try:
            while not root.dead:
                if limit is not None and count >= limit:
                    break
                if self._interrupts >= 2:
                    break
                self.watchdog.arm(self.budget)
                events.activate(root)
                count += 1
                self.frames_played += 1
                self.clock.frame += 1
                hook = self.options.get("after_cycle")
                if hook:
                    hook(self, root, count)
        finally:
            self._in_play = False
            restore()
            if not root.dead:           # a tree cut short by --frames holds nothing now
                self.memory.stopped(events.held_bytes(root))
        return count

    # ------------------------------------------------------------ errors
    def _script_frames(self, tb):
        frames = []
        while tb is not None:
            code = tb.tb_frame.f_code
            if code.co_filename in self.sources:
                frames.append((tb.tb_frame, code, tb.tb_lasti))
            tb = tb.tb_next
        return frames

    def _position(self, code, lasti):
        try:
            pos = list(code.co_positions())[lasti // 2]
            return pos[0], (pos[2] or 0) + 1
        except (IndexError, TypeError):
            return code.co_firstlineno, 1

    def _context(self, frames):
        for frame, code, _ in reversed(frames):
            script = names.script_of_activation(code.co_name)
            if script is not None:
                t = frame.f_locals.get(names.var("t"))
                tt = f", t={t:g}" if isinstance(t, float) else ""
                return f"in script {script}{tt}"
        return None

    def _locate(self, err, exc):
        frames = self._script_frames(exc.__traceback__)
        # stopped between activations (the scheduler's loop): at the play it runs
        at = frames[-1][1:] if frames else self._play_at
        if at is not None and err.line is None:
            code, lasti = at
            line, col = self._position(code, lasti)
            src = line_of(self.sources.get(code.co_filename, ""), line)
            err.located(code.co_filename, line, col, src)
        if frames and err.context is None:
            err.context = self._context(frames)
        return err

    def _translate(self, e):
        try:
            return self._translate_located(e)
        except MemoryError:             # no memory left even for the message
            return ScriptRuntimeError("out of memory")

    def _translate_located(self, e):
        frames = self._script_frames(e.__traceback__)
        desc = ""
        index = None
        if frames:
            frame, code, lasti = frames[-1]
            line, col = self._position(code, lasti)
            desc = self.descriptions.get((code.co_filename, line, col), "")
            index = self.subscripts.get((code.co_filename, line, col))
        where = f" in {desc}" if desc else ""
        if isinstance(e, ScriptTimeout):
            self.watchdog.consume()
            hint = self.options.get("budget_hint") or "raise it with --budget"
            msg = f"time budget of {self.budget:g} s exceeded: endless loop? ({hint})"
        elif isinstance(e, KeyError) and index is not None:
            label, size, pyname = index
            if size is None and pyname:
                arr = frame.f_locals.get(pyname, self.G.get(pyname))
                size = len(arr) if isinstance(arr, dict) else None
            err = data.index_error(label, e.args[0] if e.args else None, size)
            err.__cause__ = e
            return self._locate(err, e)
        elif isinstance(e, ZeroDivisionError):
            msg = "division by zero"
        elif isinstance(e, ValueError):
            msg = f"math domain error{where}"
        elif isinstance(e, OverflowError):
            msg = f"number too large{where}"
        elif isinstance(e, RecursionError):
            msg = f"recursion too deep (more than {self.recursion_limit} nested calls)"
        elif isinstance(e, TypeError):
            msg = f"wrong type of argument{where}"
        elif isinstance(e, MemoryError):
            msg = "out of memory (lower what the program keeps, or set --memory lower " \
                  "so that it stops first)"
        else:
            msg = f"internal error{where}: {type(e).__name__}: {e}"
        err = ScriptRuntimeError(msg)
        err.__cause__ = e
        if not frames and self.sources and not self._play_at:   # a host's loop: the
            err.file = next(reversed(self.sources))              # program's file
        return self._locate(err, e)

    # ------------------------------------------------------------ state
    def snapshot(self):
        """A :class:`.snapshot.Snapshot`: deep copies of the program state
        (globals, the top levels bound to the timeline: where each stands, its
        play's event tree with the instances' rates and messages; the viewing
        state; the clock) and the world's snapshot."""
        user = names.variables_of(self.G)
        memo = {}
        prime_copies(user, self.roots, memo)
        user, tops, view, clock = copy.deepcopy((user, self.tops, self.view, self.clock), memo)
        world = self._world.snapshot() if self._world is not None and \
            hasattr(self._world, "snapshot") else None
        return Snapshot(user, tops, view, world, clock)

    def restore(self, snap):
        """Go back to the state of ``snap`` (a :class:`.snapshot.Snapshot`)."""
        user, tops, view, world = snap.variables, snap.tops, snap.view, snap.world
        memo = keep_live_tracks(user, self.G)
        prime_copies(user, [top.root for top in tops if top.root is not None], memo)
        user, tops, view, clock = copy.deepcopy((user, tops, view, snap.clock), memo)
        self.clock = clock if clock is not None else Clock()
        self.G.update(user)
        self.tops = tops
        self.view = view
        self._recount_memory(self.roots)
        if world is not None:
            self._world.restore(world)

    def _recount_memory(self, roots):
        """After a restore: what the tracks, objects and events hold now."""
        memory = self.memory
        memory.set_events(sum(events.held_bytes(r, memory) for r in roots))
        for value in names.variables(self.G).values():
            if hasattr(value, "marks") and hasattr(value, "nvalues"):
                memory.set(id(value), track_bytes(value))
            elif value.__class__ is dict:          # a track array
                for t in data.tracks_in(value):
                    memory.set(id(t), track_bytes(t))
        if self._world is not None:
            memory.set("objects", len(self._world) * NODE_BYTES)

    def close(self):
        """End of session: close the display device."""
        d = self.display
        if d is not None and hasattr(d, "close"):
            d.close()
        self.display = None


_watchdog.protect(Runtime.call_guarded)
_watchdog.protect(Runtime._translate, Runtime._locate, reporting=True)

__all__ = ["Runtime", "CONSTANTS"]
