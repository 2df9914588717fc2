"""Compiler: Script syntax trees to Python code objects, in two stages.

:meth:`Compiler.compile_unit` drives one program unit through

1. the checking pass (:mod:`.checker`): the unit's functions and scripts are
   declared on a copy of the session's symbols, and every name and type
   (a function's return type too, without compiling its body) is resolved
   there;
2. the code generator (:mod:`.codegen`, :mod:`.exprgen`, :mod:`.data`):
   Python AST, dispatched by node type, one function per procedure, the top
   level arranged by :mod:`.toplevel` into ``_S_unit(_S_K, _S_pc)``;

and then CPython's ``compile()``. Script names are mangled (:mod:`.names`)
so no Python name is ever reachable from Script source, and every generated
node carries the Script line and column, so that a runtime error can be
traced back to the ``.s`` source through the code object's position table.
Only when the whole unit compiled are its declarations copied into the
session's symbols. This module owns the order of the stages and the unit's
result (:class:`Unit`); it emits no code itself.
"""

from __future__ import annotations

import ast
import sys
from dataclasses import dataclass, field
from types import CodeType

from . import nodes as N
from .checker import MAX_LOOPS, Checker, Scope
from .codegen import CodeGen, ScriptLayout
from .exprgen import MAX_DEPTH
from .pyast import fix_locations, function, place
from .toplevel import Lowering

__all__ = ["Compiler", "Unit", "ScriptLayout", "MAX_DEPTH", "MAX_LOOPS", "stack_depth"]

COMPILE_STACK = 20000    # Python frames allowed for compiling one unit
BATCH_STATEMENTS = 400  # Python statements (of functions' bodies) per compiled batch


@dataclass
class Unit:
    """A compiled program unit."""
    code: object
    filename: str
    new_globals: dict = field(default_factory=dict)   # name -> type, declared here
    declared: dict = field(default_factory=dict)      # name -> (line, col) of that
    functions: list = field(default_factory=list)     # names defined here
    scripts: list = field(default_factory=list)       # ScriptLayout
    descriptions: dict = field(default_factory=dict)  # (line, col) -> "call to sqrt"
    subscripts: dict = field(default_factory=dict)    # (line, col) -> (label, size, name)


class Compiler:
    """Compiles units against a session's :class:`Symbols` and built-in table."""

    def __init__(self, symbols, builtins):
        self.symbols = symbols
        self.builtins = builtins

    def compile_unit(self, items, filename, source_lines) -> Unit:
        unit = Unit(None, filename)
        sym = self.symbols
        # the checker works on a copy, so that a unit with an error declares nothing
        work = sym.copy()
        check = Checker(work, self.builtins, unit, filename, source_lines)
        # MAX_DEPTH bounds the nesting; this lets both the generator and
        # Python's compile() reach it whatever the caller's stack depth
        old_limit = sys.getrecursionlimit()
        sys.setrecursionlimit(max(old_limit, stack_depth() + COMPILE_STACK))
        batches = _Batches(filename)
        try:
            unit.code = self._unit(items, check, CodeGen(check, unit), batches)
        except RecursionError:
            raise check.error(items[0] if items else N.Empty(1, 1),
                              "program nested too deeply") from None
        except SyntaxError as e:   # a CPython limit the checks above did not catch
            raise check.error(N.Empty(e.lineno or 1, e.offset or 1),
                              f"program too complex ({e.msg})") from None
        finally:
            sys.setrecursionlimit(old_limit)
        sym.globals.update(work.globals)
        sym.procs.update(work.procs)
        return unit

    @staticmethod
    def _unit(items, check, gen, batches):
        check.declare_procs(items)
        top = Scope("top")
        # the top level (lang/toplevel.py), compiled in parts
        lowering = Lowering(gen, top, batches.add_part)
        for item in items:
            t = type(item)
            if t is N.ProcDef:
                batches.add(gen.procedure(item))
                continue
            if t is N.Decl:
                lowering.emit(gen.top_decl(item, top))
            else:
                lowering.item(item)
            lowering.end_item()
        fn = lowering.function(sorted(top.assigned_globals),
                               items[0] if items and items[0].line else N.Empty(1, 1))
        return batches.finish(fn)


class _Batches:
    """The unit's functions, compiled a batch at a time as they are generated.

    A batch (about BATCH_STATEMENTS Python statements) is compiled as soon
    as it is full and its Python AST dropped, so compiling a unit holds the
    AST of one batch, not of the whole unit. :meth:`finish` compiles the
    final module: a stub ``def NAME(): pass`` for each function compiled
    so far, then ``_S_unit``; the stubs' code objects are then replaced by
    the real ones (a code object's constants are just a tuple), so the unit
    is still one code object that defines every function, as if compiled
    at once. A CPython limit hit in a batch is raised only when the whole
    unit has been generated, so that a Script error anywhere comes first,
    as it does in one compile.
    """

    def __init__(self, filename):
        self.filename = filename
        self.pending = []          # FunctionDefs not compiled yet
        self.size = 0
        self.order = []            # names of the compiled module-level functions, in order
        self.codes = {}            # name -> its real code object
        self.parts = False         # has a part of the top level (nested in _S_unit) come?
        self.failed = None         # the first SyntaxError of a batch

    def add(self, fns):
        """Module-level functions (f_NAME, _S_act_NAME, _S_new_NAME)."""
        self._add(fns)
        self.order.extend(f.name for f in fns)

    def add_part(self, fns):
        """A part of the top level: nested in _S_unit, not in the namespace."""
        self.parts = True
        self._add(fns)

    def _add(self, fns):
        self.pending.extend(fns)
        self.size += sum(len(f.body) for f in fns)
        if self.size >= BATCH_STATEMENTS:
            self._flush()

    def _compile(self, body):
        module = ast.Module(body=body, type_ignores=[])
        try:
            return compile(module, self.filename, "exec", dont_inherit=True, optimize=0)
        except TypeError:
            # the generator positions almost every node as it builds it; a
            # batch with a node it left without a position ("required field
            # lineno missing") is compiled again with every such node at its
            # parent's position
            fix_locations(module)
            return compile(module, self.filename, "exec", dont_inherit=True, optimize=0)

    def _flush(self):
        fns, self.pending, self.size = self.pending, [], 0
        if self.failed is not None or not fns:
            return
        try:
            code = self._compile(fns)
        except SyntaxError as e:
            self.failed = e
            return
        for c in code.co_consts:
            if isinstance(c, CodeType):
                self.codes[c.co_name] = c

    def finish(self, unit_fn):
        """The unit's one code object, ``_S_unit`` being ``unit_fn``."""
        if not self.codes and not self.parts and self.failed is None:
            return self._compile(self.pending + [unit_fn])     # a small unit: at once
        self._flush()
        if self.failed is not None:
            raise self.failed
        line, col = unit_fn.lineno, unit_fn.col_offset
        stubs = [place(function(name, [], [place(ast.Pass(), line, col)]), line, col)
                 for name in self.order]
        return _graft(self._compile(stubs + [unit_fn]), self.codes)


def _graft(code, real):
    """``code`` with each stub function's code replaced by ``real[name]``."""
    consts = []
    for c in code.co_consts:
        if isinstance(c, CodeType):
            c = real.get(c.co_name) or _graft(c, real)
        consts.append(c)
    return code.replace(co_consts=tuple(consts))


def stack_depth():
    """How many Python frames are below the caller (for recursion limits)."""
    f = sys._getframe(1)
    n = 0
    while f is not None:
        n += 1
        f = f.f_back
    return n
