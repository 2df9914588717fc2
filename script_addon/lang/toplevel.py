"""The top level of a program unit, lowered to a resumable state machine.

SPEC §6 ("one timeline everywhere"): a ``play`` suspends the top level until
its tree has stopped; then the program reads on. A live Python generator
could suspend it, but cannot be copied, and Blender seeks by restoring
copies of the whole state. So the top level is compiled the way C# and
Python-to-C compilers lower ``await``/``yield``: into basic blocks numbered
0, 1, 2 ... and a function ``_S_unit(_S_K, _S_pc)`` that runs from block
``_S_pc`` until the next ``play`` (``_S_play`` stores the number of the block
after it in the record ``_S_K`` and returns the new root instance) or the end
(it returns None). The generated code touches no attribute of the record.

Top-level variables are globals (they live in the Runtime's ``G``, which is
snapshotted), so the whole continuation is that one number: ``_S_K`` is a
small copyable record (:class:`script_addon.runtime.timeline.TopLevel`).

Top-level statements that contain no play are handed on, every TOP_CHUNK
of them in a row, as a part ``_S_topN()`` (a function of its own, compiled
and its Python AST freed at once: the memory a unit costs to compile stays
bounded, with plays or without), and the block they stood in defines and
calls the part there; the parts are nested in ``_S_unit`` (lang/compiler.py
grafts their code in), so no global name is left behind.

Only what contains a ``play`` is lowered: ``if``, ``while``, ``for`` and
blocks around plays become jumps between blocks; every other statement
(a numeric loop over globals too) compiles exactly as before, to real
Python code inside one block. A unit without a play compiles to one
straight function, as before. The runaway guard is armed before every
top-level statement and again when the top level resumes after a play.
"""

from __future__ import annotations

import ast

from . import names
from . import nodes as N
from . import promote
from .pyast import function as _function, place, spread

_LOOPS = (N.While, N.For, N.Block, N.If)   # statements that may hold a loop
TOP_CHUNK = 64                   # top-level statements per part of a straight top level
PC = names.helper("pc")          # the block being run (a Python local of _S_unit)
K = names.helper("K")            # the continuation record (passed back to _S_play)


def has_play(s) -> bool:
    """Does statement ``s`` contain a ``play`` (at any depth)?"""
    return any(type(x) is N.Play for x in N.walk([s], (N.While, N.For)))


def has_free_jump(s) -> bool:
    """Does ``s`` contain a ``break``/``continue`` of an enclosing loop?"""
    return any(type(x) is N.Break or type(x) is N.Continue for x in N.walk([s], ()))


def _name(ident, store=False):
    return ast.Name(id=ident, ctx=ast.Store() if store else ast.Load())


def _loc(py, n):
    py.lineno = py.end_lineno = n.line
    py.col_offset = max(0, n.col - 1)
    py.end_col_offset = py.col_offset + 1
    return py


class Lowering:
    """Builds ``_S_unit`` from the top-level items of one unit, in text order.

    ``comp`` is the :class:`~script_addon.lang.codegen.CodeGen` (its
    ``stmt``, ``_test`` and ``script_args`` compile the pieces, so names
    are declared and checked in the same order as everywhere else)."""

    def __init__(self, comp, scope, sink=None):
        self.comp = comp
        self.scope = scope
        self.sink = sink         # takes the parts (None: no parts)
        self.parts = 0           # how many so far
        self.count = 0           # top-level items in the run since the last part
        self.run = 0             # where the run starts in the current block
        self.blocks = [[]]
        self.homes = [None]      # the statement each block belongs to (positions)
        self.cur = 0
        self.loops = []          # (break block, continue block) of lowered loops
        self.plays = 0

    # ------------------------------------------------------------ building
    def emit(self, stmts):
        self.blocks[self.cur].extend(stmts)

    def _new(self, home):
        self.blocks.append([])
        self.homes.append(home)
        return len(self.blocks) - 1

    def _jump(self, block, n):
        return [spread(ast.Assign(targets=[_name(PC, True)], value=ast.Constant(block)), n),
                _loc(ast.Continue(), n)]

    def _arm(self, n):
        call = ast.Call(func=_loc(_name(names.helper("arm")), n), args=[], keywords=[])
        return _loc(ast.Expr(value=_loc(call, n)), n)

    def _needs(self, s):
        return has_play(s) or (bool(self.loops) and has_free_jump(s))

    def item(self, s):
        """One top-level statement (not a declaration)."""
        arm = self._arm(s if s.line else N.Empty(1, 1))
        if self._needs(s):
            self._cut()
            self.emit([arm])
            self._lower(s)
            self.run = len(self.blocks[self.cur])
            return
        stmts = self._stmt(s)
        if stmts:
            self.emit([arm] + stmts)

    def _stmt(self, s):
        """Statement ``s`` compiled, its loops on registers (lang/promote.py)."""
        stmts = self.comp.stmt(s, self.scope)
        if type(s) in _LOOPS:
            return promote.loops(stmts, self._pure)
        return stmts

    def _pure(self, ident):
        """Is ``ident`` a built-in that is a plain function of its arguments?"""
        if not ident.startswith(names.BUILTIN):
            return False
        b = self.comp.check.builtins.get(ident[len(names.BUILTIN):])
        return b is not None and not b.rt

    def end_item(self):
        """After each top-level item: the run of items without a play is
        handed on as a part every TOP_CHUNK items."""
        if self.sink is None:
            return
        self.count += 1
        if self.count >= TOP_CHUNK:
            self._cut()

    def _cut(self):
        """The run of statements so far in the current block becomes a part,
        defined and called where it stood."""
        self.count = 0
        block = self.blocks[self.cur]
        stmts = block[self.run:]
        if self.sink is None or not stmts:
            return
        del block[self.run:]
        name = names.helper(f"top{self.parts}")
        self.parts += 1
        glob = sorted(self.scope.assigned_globals)
        line, col = stmts[0].lineno, stmts[0].col_offset
        head = [place(ast.Global(names=glob), line, col)] if glob else []
        self.sink([place(_function(name, [], head + stmts), line, col)])
        # a stub: the compiler grafts the part's code in
        stub = _function(name, [], [place(ast.Pass(), line, col)])
        run = ast.Expr(value=place(ast.Call(func=place(_name(name), line, col), args=[],
                                            keywords=[]), line, col))
        block += [place(stub, line, col), place(run, line, col)]
        self.run = len(block)

    def _lower(self, s):
        if not self._needs(s):
            self.emit(self._stmt(s))
            return
        comp, scope = self.comp, self.scope
        t = type(s)
        if t is N.Play:
            args = comp.script_args(s, scope)
            after = self._new(s)
            self.plays += 1
            call = ast.Call(func=_name(names.helper("play")),
                            args=[_name(K), ast.Constant(after), _name(names.script(s.name))] + args,
                            keywords=[])
            self.emit([spread(ast.Return(value=call), s)])
            self.cur = after
            self.emit([self._arm(s)])          # the budget restarts on resuming
        elif t is N.Block:
            for x in s.body:
                self._lower(x)
        elif t is N.If:
            test = comp._test(s.cond, scope)
            then_b, end_b = self._new(s.then), self._new(s)
            else_b = self._new(s.orelse) if s.orelse is not None else end_b
            self.emit([_loc(ast.If(test=test, body=self._jump(then_b, s.cond),
                                   orelse=self._jump(else_b, s.cond)), s.cond)])
            self.cur = then_b
            self._lower(s.then)
            self.emit(self._jump(end_b, s))
            if s.orelse is not None:
                self.cur = else_b
                self._lower(s.orelse)
                self.emit(self._jump(end_b, s))
            self.cur = end_b
        elif t is N.While:
            self._loop(s, None, s.cond, None, s.body)
        elif t is N.For:
            self._loop(s, s.init, s.cond, s.step, s.body)
        elif t is N.Break or t is N.Continue:
            if not self.loops:       # the compiler says "break outside a loop"
                self.emit(comp.stmt(s, scope))
                return
            brk, cont = self.loops[-1]
            self.emit(self._jump(brk if t is N.Break else cont, s))
        else:                        # pragma: no cover - _needs covers the rest
            self.emit(comp.stmt(s, scope))

    def _loop(self, s, init, cond, step, body):
        comp, scope = self.comp, self.scope
        if init is not None:
            self.emit(comp.stmt(N.ExprStmt(init.line, init.col, init), scope))
        # compiled in the compiler's order: condition, step, body
        test = comp._test(cond, scope) if cond is not None else ast.Constant(True)
        step_py = (comp.stmt(N.ExprStmt(step.line, step.col, step), scope)
                   if step is not None else [])
        cond_b, body_b = self._new(s), self._new(body)
        step_b, end_b = self._new(s), self._new(s)
        self.emit(self._jump(cond_b, s))
        self.cur = cond_b
        self.emit([_loc(ast.If(test=test, body=self._jump(body_b, s),
                               orelse=self._jump(end_b, s)), s)])
        self.cur = body_b
        self.loops.append((end_b, step_b))
        try:
            self._lower(body)
        finally:
            self.loops.pop()
        self.emit(self._jump(step_b, s))
        self.cur = step_b
        self.emit(step_py + self._jump(cond_b, s))
        self.cur = end_b

    # ------------------------------------------------------------ the function
    def function(self, glob, at):
        """The ``_S_unit(_S_K, _S_pc)`` FunctionDef; ``glob`` the globals it
        assigns."""
        head = [_loc(ast.Global(names=glob), at)] if glob else []
        if self.plays == 0:
            body = head + (self.blocks[0] or [_loc(ast.Pass(), at)])
        else:
            self.emit([spread(ast.Return(value=ast.Constant(None)), at)])
            loop = _loc(ast.While(test=_loc(ast.Constant(True), at),
                                  body=self._dispatch(0, len(self.blocks)), orelse=[]), at)
            body = head + [loop]
        return _function(names.UNIT, [K, PC], body, at)

    def _dispatch(self, lo, hi):
        """Blocks lo..hi-1 as a balanced tree of ``if _S_pc < mid`` tests
        (every block ends in a jump, a play's return or the final return)."""
        if hi - lo == 1:
            return self.blocks[lo] or [ast.Pass()]
        mid = (lo + hi) // 2
        test = ast.Compare(left=_name(PC), ops=[ast.Lt()], comparators=[ast.Constant(mid)])
        node = ast.If(test=test, body=self._dispatch(lo, mid),
                      orelse=self._dispatch(mid, hi))
        home = next((h for h in self.homes[lo:hi] if h is not None and h.line), None)
        if home is not None:
            spread(node.test, home)
            _loc(node, home)
        return [node]
