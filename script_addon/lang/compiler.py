"""Compiler: Script syntax trees to Python code objects.

Each program unit becomes one Python module AST, compiled with ``compile()``.
Script names are mangled (``v_`` variables, ``f_`` functions, ``s_`` scripts,
``b_`` built-ins) so no Python name is ever reachable from Script source, and
every generated node carries the Script line and column, so that a runtime
error can be traced back to the ``.s`` source through the code object's
position table.

Generated shapes:

* a function ``f`` becomes ``def f_f(v_x, ...)`` with Python locals;
* a script ``s`` becomes ``_S_act_s(_I)``, one activation: it unpacks the
  instance's private memory (parameters, locals, ``t``, one flag per ``on``)
  into Python locals, runs the body and stores back, in place, the slots it
  assigns and ``t + 1``; and
  ``_S_new_s(args)`` which builds the memory of a new instance;
* the unit's top-level statements become ``_S_unit(_S_K, _S_pc)``, arming
  the runaway guard before each statement; a top level with ``play`` in it
  is a resumable state machine whose continuation is a small record
  (lang/toplevel.py).
"""

from __future__ import annotations

import ast
import sys
from dataclasses import dataclass, field

from ..errors import ScriptSyntaxError
from . import nodes as N
from .activation import activation_frame
from .data import CHECKERS, DataCompiler
from .symbols import CONSTANTS, ProcSym, Symbols, value_type
from .toplevel import Lowering
from .types import TYPE_WORDS, is_array, spelled

MAX_DEPTH = 300          # nesting of expressions and statements
MAX_LOOPS = 20           # nested loops in one procedure (CPython's block limit)
CHAIN_CHUNK = 100        # left-associative chains longer than this are split
COMPILE_STACK = 20000    # Python frames allowed for compiling one unit
_LEFT_ARITH = ("+", "-", "*", "/", "%")
_LOGIC = ("&&", "||")
ARITH = {"+": ast.Add, "-": ast.Sub, "*": ast.Mult, "/": ast.Div}
RELOPS = {"<": ast.Lt, "<=": ast.LtE, ">": ast.Gt, ">=": ast.GtE,
          "==": ast.Eq, "!=": ast.NotEq}
COMPOUND = {"+=": "+", "-=": "-", "*=": "*", "/=": "/", "%=": "%", "^=": "^"}


@dataclass
class ScriptLayout:
    """Where each private variable of a script lives in an instance's memory."""
    name: str
    slots: list                  # Python local names in memory order
    names: list                  # Script names (None for hidden on-flags)
    t_index: int
    nparams: int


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


class _Scope:
    """Names visible inside one procedure (or the top level)."""

    def __init__(self, kind, name=None):
        self.kind = kind          # "top", "function" or "script"
        self.name = name
        self.locals = {}          # Script name -> type
        self.assigned_globals = set()
        self.returns = set()
        self.on_count = 0
        self.loops = []           # stack of step-statement lists (for `continue`)


def _loc(py, n):
    py.lineno = py.end_lineno = n.line
    py.col_offset = max(0, n.col - 1)
    py.end_col_offset = py.col_offset + 1
    return py


def _name(ident, ctx=None):
    return ast.Name(id=ident, ctx=ctx or ast.Load())


def _const(v):
    return ast.Constant(value=v)


def _call(fn, args, n=None):
    c = ast.Call(func=_name(fn), args=args, keywords=[])
    return _loc(c, n) if n is not None else c


def _bool_to_real(test):
    return ast.IfExp(test=test, body=_const(1.0), orelse=_const(0.0))


class Compiler(DataCompiler):
    """Compiles units against a session's :class:`Symbols` and built-in table."""

    def __init__(self, symbols: Symbols, builtins):
        self.symbols = symbols
        self.builtins = builtins

    # ------------------------------------------------------------------ entry
    def compile_unit(self, items, filename, source_lines) -> Unit:
        self.filename = filename
        self.lines = source_lines
        self.unit = Unit(None, filename)
        self.depth = 0
        self.chains = 0
        sym = self.symbols
        # work on a copy so that a unit with an error declares nothing
        self.symbols = work = sym.copy()
        # MAX_DEPTH bounds the nesting; this lets both this compiler and
        # Python's compile() reach it whatever the caller's stack depth
        old_limit = sys.getrecursionlimit()
        sys.setrecursionlimit(max(old_limit, stack_depth() + COMPILE_STACK))
        try:
            module = self._unit(items)
            code = compile(module, filename, "exec", dont_inherit=True, optimize=0)
        except RecursionError:
            raise self.error(items[0] if items else N.Empty(1, 1),
                             "program nested too deeply") from None
        except SyntaxError as e:   # a CPython limit the checks above did not catch
            raise self.error(N.Empty(e.lineno or 1, e.offset or 1),
                             f"program too complex ({e.msg})") from None
        finally:
            sys.setrecursionlimit(old_limit)
            self.symbols = sym
        sym.globals.update(work.globals)
        sym.procs.update(work.procs)
        self.unit.code = code
        return self.unit

    def error(self, n, message):
        line = getattr(n, "line", 0) or 1
        col = getattr(n, "col", 0) or 1
        src = self.lines[line - 1] if 0 < line <= len(self.lines) else None
        return ScriptSyntaxError(message, self.filename, line, col, src)

    # ------------------------------------------------------------- the unit
    def _unit(self, items):
        procs = [i for i in items if isinstance(i, N.ProcDef)]
        defined_here = {}
        for p in procs:
            self._check_new_name(p, p.name, "function" if p.kind == "function" else "script")
            if p.name in defined_here:
                raise self.error(p, f"{p.kind} '{p.name}' is defined twice")
            params = self._params(p)
            old = self.symbols.procs.get(p.name)
            if old is not None and (old.kind != p.kind or
                                    [t for t, _ in old.params] != [t for t, _ in params]):
                raise self.error(p, f"{p.kind} '{p.name}' redefined with a different "
                                    f"kind or parameter list (first defined at "
                                    f"{old.file}:{old.line})")
            sym = ProcSym(p.name, p.kind, params, old.ret if old else None,
                          self.filename, p.line)
            self.symbols.procs[p.name] = sym
            defined_here[p.name] = p
        top = _Scope("top")
        self.top = top
        defs = []
        lowering = Lowering(self, top)        # the top level (lang/toplevel.py)
        visible = dict(self.symbols.globals)   # globals declared so far, in text order
        self._visible = visible
        for item in items:
            if isinstance(item, N.ProcDef):
                defs.extend(self._procdef(item))
            elif isinstance(item, N.Decl):
                lowering.emit(self._top_decl(item))
            else:
                lowering.item(item)
        fn = lowering.function(sorted(top.assigned_globals),
                               items[0] if items and items[0].line else N.Empty(1, 1))
        body = defs + [fn]
        module = ast.Module(body=body, type_ignores=[])
        _fix_locations(module)
        return module

    # ----------------------------------------------------------- declarations
    def _check_new_name(self, n, name, what):
        if name in CONSTANTS:
            raise self.error(n, f"'{name}' is a constant and cannot be redefined")
        if self.reserved(name):
            raise self.error(n, f"'{name}' is a built-in function and cannot be redefined")
        if what in ("function", "script"):
            if name in self.symbols.globals:
                raise self.error(n, f"'{name}' is already a variable")
        else:
            if name in self.symbols.procs:
                kind = self.symbols.procs[name].kind
                raise self.error(n, f"'{name}' is already a {kind}")

    def _params(self, p):
        seen, out = set(), []
        for prm in p.params:
            if prm.type == "track" and not prm.dims:
                raise self.error(prm, f"parameter '{prm.name}' cannot be a track; "
                                      "use tkptr to pass a track")
            if prm.name in seen:
                raise self.error(prm, f"parameter '{prm.name}' declared twice")
            if prm.name in CONSTANTS or self.reserved(prm.name):
                raise self.error(prm, f"'{prm.name}' cannot be used as a parameter name")
            seen.add(prm.name)
            out.append((self.declared_type(prm, prm.type, prm.dims, param=True), prm.name))
        return out

    def _top_decl(self, d):
        out = []
        for item in d.items:
            self._check_new_name(item, item.name, "variable")
            t = self.decl_type(item, d.type)
            old = self.symbols.globals.get(item.name)
            if old is not None and old != t:
                raise self.error(item, f"'{item.name}' redeclared as {spelled(t)} "
                                       f"(it is a {spelled(old)})")
            if t == "track" and item.init is not None:
                raise self.error(item.init, "a track cannot have an initial value")
            if old is None:
                self.symbols.globals[item.name] = t
                self.unit.new_globals[item.name] = t
                self.unit.declared[item.name] = (item.line, item.col)
            self._visible[item.name] = t
            if item.init is not None:
                out.extend(self._assign_stmt(item, item.name, "=", item.init, self.top))
        return out

    # ------------------------------------------------------------- procedures
    def _infer_return(self, p):
        """Return type of function ``p`` from its return statements."""
        scope = self._proc_scope(p)
        saved = self.unit.descriptions
        self.unit.descriptions = {}
        try:
            for s in p.body.body:
                self._stmt(s, scope)
        finally:
            self.unit.descriptions = saved
        types = scope.returns or {"real"}
        return types.pop() if len(types) == 1 else "any"

    def _proc_scope(self, p):
        scope = _Scope(p.kind, p.name)
        for t, name in self.symbols.procs[p.name].params:
            scope.locals[name] = t
        if p.kind == "script":
            if "t" in scope.locals:
                raise self.error(p, "'t' is the script's local time; it cannot be a parameter")
            scope.locals["t"] = "real"
        for d in p.locals:
            for item in d.items:
                if d.type == "track":
                    raise self.error(item, f"track '{item.name}' must be declared at top "
                                           "level (use tkptr for a local reference)")
                if item.name in scope.locals:
                    raise self.error(item, f"'{item.name}' declared twice in {p.kind} "
                                           f"'{p.name}'")
                if item.name in CONSTANTS or self.reserved(item.name):
                    raise self.error(item, f"'{item.name}' cannot be used as a variable name")
                scope.locals[item.name] = self.decl_type(item, d.type)
        return scope

    def _procdef(self, p):
        scope = self._proc_scope(p)
        saved_visible = self._visible
        # a procedure sees the globals declared before it (and those of earlier units)
        self._visible = dict(self._visible)
        try:
            if p.kind == "function":
                sym = self.symbols.procs[p.name]
                sym.ret = self._infer_return(p)
                if sym.ret == "any":   # again: a recursive call now sees the estimate
                    sym.ret = self._infer_return(p)
                return self._function(p, scope)
            return self._script(p, scope)
        finally:
            self._visible = saved_visible

    def _local_inits(self, p, scope):
        out = []
        for d in p.locals:
            for item in d.items:
                target = _name("v_" + item.name, ast.Store())
                t = scope.locals[item.name]
                if item.init is not None:
                    value = self._coerce(item.init, t, scope, f"'{item.name}'")
                else:
                    value = self.default_value(t)
                out.append(_loc(ast.Assign(targets=[target], value=value), item))
        return out

    def _function(self, p, scope):
        params = self.symbols.procs[p.name].params
        body = self._local_inits(p, scope)
        for s in p.body.body:
            body.extend(self._stmt(s, scope))
        body.append(ast.Return(value=_const(0.0)))
        if scope.assigned_globals:
            body.insert(0, ast.Global(names=sorted(scope.assigned_globals)))
        fn = ast.FunctionDef(
            name="f_" + p.name,
            args=ast.arguments(posonlyargs=[], args=[ast.arg(arg="v_" + n) for _, n in params],
                               vararg=None, kwonlyargs=[], kw_defaults=[], kwarg=None,
                               defaults=[]),
            body=body, decorator_list=[], returns=None)
        self.unit.functions.append(p.name)
        return [_loc(fn, p)]

    def _script(self, p, scope):
        params = self.symbols.procs[p.name].params
        pnames = [n for _, n in params]
        lnames = [item.name for d in p.locals for item in d.items]
        act_body = []
        for s in p.body.body:
            act_body.extend(self._stmt(s, scope))
        names = pnames + lnames + ["t"] + [None] * scope.on_count
        slots = ["v_" + n for n in pnames + lnames + ["t"]] + \
                [f"_S_on{i}" for i in range(scope.on_count)]
        t_index = len(pnames) + len(lnames)
        unpack, pack = activation_frame(slots, t_index, act_body)
        body = [_loc(s, p) for s in unpack] + act_body + [_loc(s, p) for s in pack]
        if scope.assigned_globals:
            body.insert(0, ast.Global(names=sorted(scope.assigned_globals)))
        act = ast.FunctionDef(
            name="_S_act_" + p.name,
            args=ast.arguments(posonlyargs=[], args=[ast.arg(arg="_I")], vararg=None,
                               kwonlyargs=[], kw_defaults=[], kwarg=None, defaults=[]),
            body=body, decorator_list=[], returns=None)
        # the constructor of an instance's memory
        new_scope = _Scope("script", p.name)
        new_scope.locals = dict(scope.locals)
        new_body = [_loc(ast.Assign(targets=[_name("v_t", ast.Store())], value=_const(0.0)), p)]
        new_body += self._local_inits(p, new_scope)
        mem = [_name(s) for s in slots[:t_index + 1]] + [_const(False)] * scope.on_count
        new_body.append(ast.Return(value=ast.List(elts=mem, ctx=ast.Load())))
        if new_scope.assigned_globals:
            new_body.insert(0, ast.Global(names=sorted(new_scope.assigned_globals)))
        new = ast.FunctionDef(
            name="_S_new_" + p.name,
            args=ast.arguments(posonlyargs=[], args=[ast.arg(arg="v_" + n) for n in pnames],
                               vararg=None, kwonlyargs=[], kw_defaults=[], kwarg=None,
                               defaults=[]),
            body=new_body, decorator_list=[], returns=None)
        self.unit.scripts.append(ScriptLayout(p.name, slots, names, t_index, len(pnames)))
        return [_loc(act, p), _loc(new, p)]

    # ------------------------------------------------------------- statements
    def _stmt(self, s, scope):
        self.depth += 1
        if self.depth > MAX_DEPTH:
            self.depth = 0
            raise self.error(s, f"statements nested too deeply (more than {MAX_DEPTH} levels)")
        try:
            return self._stmt_inner(s, scope)
        finally:
            self.depth -= 1

    def _stmt_inner(self, s, scope):
        t = type(s)
        if t is N.ExprStmt:
            e = s.expr
            if type(e) is N.Assign:
                if e.name is None:
                    return self.assign_stmts(e, scope)
                return self._assign_stmt(e, e.name, e.op, e.value, scope)
            if type(e) is N.IncDec and e.name is None:
                return [_loc(ast.Expr(value=self.incdec_expr(e, scope)[0]), e)]
            if type(e) is N.IncDec:
                self._numeric_var(e, e.name, scope, e.op)
                target = self._store_name(e, e.name, scope)
                op = ast.Add() if e.op == "++" else ast.Sub()
                return [_loc(ast.AugAssign(target=target, op=op, value=_const(1.0)), e)]
            value, _ = self._value(e, scope)
            return [_loc(ast.Expr(value=value), e)]
        if t is N.Empty:
            return []
        if t is N.Block:
            out = []
            for x in s.body:
                out.extend(self._stmt(x, scope))
            return out
        if t is N.If:
            test = self._test(s.cond, scope)
            body = self._stmt(s.then, scope) or [ast.Pass()]
            orelse = self._stmt(s.orelse, scope) if s.orelse is not None else []
            return [_loc(ast.If(test=test, body=body, orelse=orelse), s.cond)]
        if t is N.While:
            self._check_loops(s, scope)
            test = self._test(s.cond, scope)
            scope.loops.append([])
            try:
                body = self._stmt(s.body, scope) or [ast.Pass()]
            finally:
                scope.loops.pop()
            return [_loc(ast.While(test=test, body=body, orelse=[]), s)]
        if t is N.For:
            self._check_loops(s, scope)
            out = []
            if s.init is not None:
                out.extend(self._stmt(N.ExprStmt(s.init.line, s.init.col, s.init), scope))
            test = self._test(s.cond, scope) if s.cond is not None else _const(True)
            step = (self._stmt(N.ExprStmt(s.step.line, s.step.col, s.step), scope)
                    if s.step is not None else [])
            scope.loops.append(step)
            try:
                body = self._stmt(s.body, scope)
            finally:
                scope.loops.pop()
            out.append(_loc(ast.While(test=test, body=(body + step) or [ast.Pass()],
                                      orelse=[]), s))
            return out
        if t is N.Break:
            if not scope.loops:
                raise self.error(s, "break outside a loop")
            return [_loc(ast.Break(), s)]
        if t is N.Continue:
            if not scope.loops:
                raise self.error(s, "continue outside a loop")
            step = [_clone(x) for x in scope.loops[-1]]
            return step + [_loc(ast.Continue(), s)]
        if t is N.Return:
            if scope.kind == "script":
                raise self.error(s, "return is not allowed in a script (use stop)")
            if scope.kind == "top":
                raise self.error(s, "return outside a function")
            if s.value is None:
                value, vt = _const(0.0), "real"
            else:
                value, vt = self._value(s.value, scope)
                if is_array(vt):
                    raise self.error(s.value, "a function cannot return an array")
            scope.returns.add(vt)
            return [_loc(ast.Return(value=value), s)]
        if t is N.Play:   # at top level, lang/toplevel.py lowers it
            raise self.error(s, "play is only allowed at top level (use start in a script)")
        if t is N.Start:
            if scope.kind != "script":
                raise self.error(s, "start is only allowed inside a script "
                                    "(use play at top level)")
            args = self._script_args(s, scope)
            call = _call("_S_start", [_name("_I"), _name("s_" + s.name)] + args, s)
            self.unit.descriptions[(s.line, s.col)] = f"start {s.name}"
            if s.target is None:
                return [_loc(ast.Expr(value=call), s)]
            if type(s.target) is not N.Var:
                return self.start_into(s, call, scope)
            vt = self._var_type(s.target, s.target.name, scope)
            if vt != "event":
                raise self.error(s.target, f"'{s.target.name}' is not an event variable")
            target = self._store_name(s.target, s.target.name, scope)
            return [_loc(ast.Assign(targets=[target], value=call), s)]
        if t is N.Stop:
            if scope.kind != "script":
                raise self.error(s, "stop is only allowed inside a script")
            if s.event is None:
                return [_loc(ast.Expr(value=_call("_S_kill", [_name("_I")], s)), s),
                        _loc(ast.Return(value=None), s)]
            ev, et = self._value(s.event, scope)
            if et not in ("event", "any"):
                raise self.error(s.event, f"stop needs an event, not {TYPE_WORDS[et]}")
            test = _call("_S_stop", [ev, _name("_I")], s)
            return [_loc(ast.If(test=test, body=[ast.Return(value=None)], orelse=[]), s)]
        if t is N.On:
            if scope.kind != "script":
                raise self.error(s, "on is only allowed inside a script")
            flag = f"_S_on{scope.on_count}"
            scope.on_count += 1
            test = self._test(s.cond, scope)
            body = self._stmt(s.body, scope)
            inner = ast.If(test=ast.UnaryOp(op=ast.Not(), operand=_name(flag)),
                           body=[ast.Assign(targets=[_name(flag, ast.Store())],
                                            value=_const(True))] + body, orelse=[])
            off = ast.Assign(targets=[_name(flag, ast.Store())], value=_const(False))
            return [_loc(ast.If(test=test, body=[inner], orelse=[off]), s)]
        if t is N.Decl:
            raise self.error(s, "declarations must come before the statements")
        if t is N.ProcDef:
            raise self.error(s, f"a {s.kind} cannot be defined inside another")
        raise self.error(s, f"unsupported statement {t.__name__}")  # pragma: no cover

    def _check_loops(self, s, scope):
        if len(scope.loops) >= MAX_LOOPS:
            raise self.error(s, f"loops nested too deeply (at most {MAX_LOOPS} loops "
                                "inside one another)")

    def _script_args(self, s, scope):
        word = "play" if type(s) is N.Play else "start"
        proc = self.symbols.procs.get(s.name)
        if proc is None:
            if s.name in self.builtins or s.name in self._visible or s.name in scope.locals:
                raise self.error(_at(s, s.name_col), f"'{s.name}' is not a script")
            raise self.error(_at(s, s.name_col), f"undeclared script '{s.name}'")
        if proc.kind != "script":
            raise self.error(_at(s, s.name_col), f"'{s.name}' is a function, not a script; "
                                                 f"{word} needs a script")
        return self._proc_args(_at(s, s.name_col), proc, s.args, scope)

    def _proc_args(self, n, proc, args, scope):
        if len(args) != proc.arity:
            raise self.error(n, f"{proc.kind} '{proc.name}' takes {proc.arity} "
                                f"argument{'s' if proc.arity != 1 else ''}, not {len(args)}")
        return [self._coerce(a, t, scope, f"argument {i + 1} of '{proc.name}'")
                for i, (a, (t, _)) in enumerate(zip(args, proc.params))]

    # ------------------------------------------------------------ assignment
    def _assign_stmt(self, n, name, op, value_node, scope):
        target_type = self._target_type(n, name, scope, creating=(op == "="))
        value = self._assigned_value(n, name, op, value_node, target_type, scope)
        target = self._store_name(n, name, scope)
        return [_loc(ast.Assign(targets=[target], value=value), n)]

    def _assigned_value(self, n, name, op, value_node, target_type, scope):
        return self.new_value(n, op, lambda: self._load_name(n, name, scope), target_type,
                              value_node, scope, f"'{name}'")

    def _target_type(self, n, name, scope, creating=False):
        if name in CONSTANTS:
            raise self.error(n, f"'{name}' is a constant and cannot be assigned")
        if name in scope.locals:
            t = scope.locals[name]
        elif name in self._visible:
            t = self._visible[name]
        elif name in self.symbols.procs:
            raise self.error(n, f"'{name}' is a {self.symbols.procs[name].kind}, "
                                "not a variable")
        elif self.reserved(name):
            raise self.error(n, f"'{name}' is a built-in function, not a variable")
        elif scope.kind == "top" and creating:
            # hoc rule: assigning an undeclared name at top level makes a global real
            self.symbols.globals[name] = "real"
            self.unit.new_globals[name] = "real"
            self._visible[name] = "real"
            t = "real"
        else:
            raise self.error(n, f"undeclared identifier '{name}'")
        if t == "track":
            raise self.error(n, f"track '{name}' cannot be assigned; use the tk* built-ins")
        if is_array(t):
            raise self.error(n, f"'{name}' is an array: whole arrays cannot be assigned "
                                "(assign its elements)")
        return t

    def _store_name(self, n, name, scope):
        if name not in scope.locals:
            scope.assigned_globals.add("v_" + name)
        return _loc(_name("v_" + name, ast.Store()), n)

    def _load_name(self, n, name, scope):
        return _loc(_name("v_" + name), n)

    def _numeric_var(self, n, name, scope, op):
        t = self._target_type(n, name, scope)
        if t != "real":
            raise self.error(n, f"'{op}' needs a number, but '{name}' is "
                                f"{TYPE_WORDS[value_type(t)]}")

    def _coerce(self, e, want, scope, what):
        """Value of ``e`` for a slot of type ``want``; static check, else runtime check."""
        value, t = self._value(e, scope)
        want_v = value_type(want)
        if is_array(want_v) or is_array(t):
            if is_array(want_v) and want_v.accepts(t):
                return value
        elif t == want_v:
            return value
        elif t == "any":
            return _call(CHECKERS[want_v], [value], e)
        raise self.error(e, f"{what} needs {TYPE_WORDS[want_v]}, not {TYPE_WORDS[t]}")

    # ------------------------------------------------------------ expressions
    def _var_type(self, n, name, scope):
        if name in scope.locals:
            return value_type(scope.locals[name])
        if name in self._visible:
            return value_type(self._visible[name])
        if name in CONSTANTS:
            return "real"
        if name in self.symbols.procs:
            raise self.error(n, f"'{name}' is a {self.symbols.procs[name].kind}; "
                                f"call it with ()" if self.symbols.procs[name].kind ==
                                "function" else f"'{name}' is a script, not a variable")
        if name in self.builtins:
            raise self.error(n, f"'{name}' is a built-in function; call it with ()")
        if name == "t" and scope.kind != "script":
            raise self.error(n, "'t' (local time) exists only inside scripts")
        raise self.error(n, f"undeclared identifier '{name}'")

    def _value(self, e, scope):
        """(python expression, type) of a Script expression."""
        self.depth += 1
        if self.depth > MAX_DEPTH:
            self.depth = 0
            raise self.error(e, f"expression nested too deeply (more than {MAX_DEPTH} levels)")
        try:
            return self._value_inner(e, scope)
        finally:
            self.depth -= 1

    def _value_inner(self, e, scope):
        t = type(e)
        if t is N.Num:
            return _loc(_const(e.value), e), "real"
        if t is N.Str:
            return _loc(_const(e.value), e), "string"
        if t is N.Var:
            vt = self._var_type(e, e.name, scope)
            if e.name in CONSTANTS and e.name not in scope.locals and e.name not in self._visible:
                return _loc(_const(CONSTANTS[e.name]), e), "real"
            return self._load_name(e, e.name, scope), vt
        if t is N.BinOp:
            return self._binop(e, scope)
        if t is N.UnOp:
            if e.op == "-" and self.static_type(e.operand, scope) == "vector":
                return self.vector_neg(e, scope), "vector"
            if e.op == "-":
                operand = self._numeric(e.operand, scope, "-")
                return _loc(ast.UnaryOp(op=ast.USub(), operand=operand), e), "real"
            return _loc(_bool_to_real(ast.UnaryOp(op=ast.Not(), operand=self._test(
                e.operand, scope, "!"))), e), "real"
        if t is N.Call:
            return self._callexpr(e, scope)
        if t is N.Index:
            return self.index_expr(e, scope)
        if t is N.Member:
            return self.member_expr(e, scope)
        if t is N.Assign and e.name is None:
            return self.assign_expr(e, scope)
        if t is N.IncDec and e.name is None:
            return self.incdec_expr(e, scope)
        if t is N.Assign:
            target_type = self._target_type(e, e.name, scope, creating=(e.op == "="))
            value = self._assigned_value(e, e.name, e.op, e.value, target_type, scope)
            target = self._store_name(e, e.name, scope)
            return _loc(ast.NamedExpr(target=target, value=value), e), value_type(target_type)
        if t is N.IncDec:
            self._numeric_var(e, e.name, scope, e.op)
            op = ast.Add() if e.op == "++" else ast.Sub()
            new = ast.BinOp(left=self._load_name(e, e.name, scope), op=op, right=_const(1.0))
            walrus = ast.NamedExpr(target=self._store_name(e, e.name, scope), value=new)
            if e.prefix:
                return _loc(walrus, e), "real"
            old = ast.Subscript(value=ast.Tuple(elts=[self._load_name(e, e.name, scope), walrus],
                                                ctx=ast.Load()),
                                slice=_const(0), ctx=ast.Load())
            return _loc(old, e), "real"
        raise self.error(e, f"not an expression: {t.__name__}")  # pragma: no cover

    def _numeric(self, e, scope, op):
        value, t = self._value(e, scope)
        if t == "real":
            return value
        if t == "any":
            return _call("_S_num", [value], e)
        if op == "condition":
            raise self.error(e, f"a condition needs a number, not {TYPE_WORDS[t]}")
        if op == "!":
            raise self.error(e, f"'!' needs a number, not {TYPE_WORDS[t]}")
        raise self.error(e, f"'{op}' needs numbers, not {TYPE_WORDS[t]}")

    def _arith(self, op, left, right, n):
        if op in ARITH:
            return _loc(ast.BinOp(left=left, op=ARITH[op](), right=right), n)
        fn = "_S_fmod" if op == "%" else "_S_pow"
        return _call(fn, [left, right], n)

    def _chain(self, e, ops, first, operand, combine):
        """Fold the left-associative chain of ``ops`` at ``e`` without recursion.

        ``a + b + c ...`` is a left-deep tree; it is compiled iteratively, and
        a chain longer than CHAIN_CHUNK becomes ``(_c := ..., _c := _c ..., ...)[-1]``
        so the Python expression stays shallow (operands still run left to right).
        """
        spine = []
        x = e
        while type(x) is N.BinOp and x.op in ops:
            spine.append(x)
            x = x.left
        spine.reverse()
        acc = first(x, spine[0].op)
        if len(spine) <= CHAIN_CHUNK:
            for n in spine:
                acc = combine(n, acc, operand(n.right, n.op))
            return acc
        name = f"_S_c{self.chains}"
        self.chains += 1
        elts = []
        for i in range(0, len(spine), CHAIN_CHUNK):
            for n in spine[i:i + CHAIN_CHUNK]:
                acc = combine(n, acc, operand(n.right, n.op))
            elts.append(_loc(ast.NamedExpr(target=_name(name, ast.Store()), value=acc),
                             spine[i]))
            acc = _name(name)
        return _loc(ast.Subscript(value=ast.Tuple(elts=elts, ctx=ast.Load()),
                                  slice=_const(-1), ctx=ast.Load()), e)

    def _binop(self, e, scope):
        op = e.op
        if op in ARITH and self.vector_involved(e, scope):
            return self.vector_binop(e, scope)
        if op in _LEFT_ARITH:
            left = e.left
            if left.__class__ is not N.BinOp or left.op not in _LEFT_ARITH:  # no chain
                return self._arith(op, self._numeric(left, scope, op),
                                   self._numeric(e.right, scope, op), e), "real"
            num = lambda x, o: self._numeric(x, scope, o)  # noqa: E731
            return self._chain(e, _LEFT_ARITH, num, num,
                               lambda n, a, b: self._arith(n.op, a, b, n)), "real"
        if op == "^":
            left = self._numeric(e.left, scope, op)
            right = self._numeric(e.right, scope, op)
            return self._arith(op, left, right, e), "real"
        if op in ("&&", "||"):
            return _loc(_bool_to_real(self._btest(e, scope)), e), "real"
        return _loc(_bool_to_real(self._compare(e, scope)), e), "real"

    def _compare(self, e, scope):
        op = e.op
        if op in ("==", "!="):
            left, lt = self._value(e.left, scope)
            right, rt = self._value(e.right, scope)
            if is_array(lt) or is_array(rt):
                raise self.error(e, "whole arrays cannot be compared (compare elements)")
            if lt != rt and "any" not in (lt, rt):
                raise self.error(e, f"cannot compare {TYPE_WORDS[lt]} with {TYPE_WORDS[rt]}")
            if lt in ("event", "track") or rt in ("event", "track"):
                cmp = ast.Is() if op == "==" else ast.IsNot()
            else:
                cmp = RELOPS[op]()
        else:
            left = self._numeric(e.left, scope, op)
            right = self._numeric(e.right, scope, op)
            cmp = RELOPS[op]()
        return _loc(ast.Compare(left=left, ops=[cmp], comparators=[right]), e)

    def _test(self, e, scope, op="condition"):
        """A Python expression whose truth is the Script condition ``e``."""
        t = type(e)
        if t is N.BinOp and e.op in RELOPS:
            return self._compare(e, scope)
        if t is N.BinOp and e.op in ("&&", "||"):
            return self._btest(e, scope)
        if t is N.UnOp and e.op == "!":
            return self._nested(e, self._not, e, scope)
        return self._numeric(e, scope, op)

    def _nested(self, e, fn, *args):
        """``fn(*args)`` one nesting level deeper (for paths that bypass _value)."""
        self.depth += 1
        if self.depth > MAX_DEPTH:
            self.depth = 0
            raise self.error(e, f"expression nested too deeply (more than {MAX_DEPTH} levels)")
        try:
            return fn(*args)
        finally:
            self.depth -= 1

    def _logic(self, e, scope):
        return _loc(ast.BinOp(left=self._btest(e.left, scope, e.op),
                              op=ast.BitAnd() if e.op == "&&" else ast.BitOr(),
                              right=self._btest(e.right, scope, e.op)), e)

    def _not(self, e, scope):
        return _loc(ast.UnaryOp(op=ast.Not(), operand=self._test(e.operand, scope, "!")), e)

    def _btest(self, e, scope, op="condition"):
        """Like :meth:`_test` but always a real bool (operands of ``&&``/``||``)."""
        t = type(e)
        if t is N.BinOp and e.op in _LOGIC:
            # both operands are always evaluated, as the thesis says
            left = e.left
            if left.__class__ is not N.BinOp or left.op not in _LOGIC:  # no chain
                return self._nested(e, self._logic, e, scope)
            test = lambda x, o: self._btest(x, scope, o)  # noqa: E731
            return self._nested(e, self._chain, e, _LOGIC, test, test,
                                lambda n, a, b: _loc(ast.BinOp(
                                    left=a, op=ast.BitAnd() if n.op == "&&" else ast.BitOr(),
                                    right=b), n))
        if t is N.BinOp and e.op in RELOPS:
            return self._compare(e, scope)
        if t is N.UnOp and e.op == "!":
            return self._nested(e, self._not, e, scope)
        value = self._numeric(e, scope, op)
        return _loc(ast.Compare(left=value, ops=[ast.NotEq()], comparators=[_const(0.0)]), e)

    def _callexpr(self, e, scope):
        name = e.name
        b = self.builtins.get(name)
        if b is not None and not self.hides(name, scope):
            return self.builtin_call(e, b, scope)
        proc = self.symbols.procs.get(name)
        if proc is None:
            if name in scope.locals or name in self._visible:
                raise self.error(e, f"'{name}' is a variable, not a function")
            raise self.error(e, f"undeclared function '{name}'")
        if proc.kind == "script":
            raise self.error(e, f"script '{name}' must be started with start or play")
        args = self._proc_args(e, proc, e.args, scope)
        self.unit.descriptions[(e.line, e.col)] = f"{name}()"
        return _call("f_" + name, args, e), proc.ret or "any"


def _at(n, col):
    return N.Empty(n.line, col)


def stack_depth():
    """How many Python frames are below the caller (for recursion limits)."""
    f = sys._getframe(1)
    n = 0
    while f is not None:
        n += 1
        f = f.f_back
    return n


def _fix_locations(root):
    """Give every node without a position its parent's (iterative, for speed)."""
    AST = ast.AST
    stack = [(root, 1, 0)]
    pop, push = stack.pop, stack.append
    while stack:
        node, line, col = pop()
        if "lineno" in node._attributes:
            if getattr(node, "lineno", None) is None:
                node.lineno = node.end_lineno = line
                node.col_offset = col
                node.end_col_offset = col + 1
            else:
                line, col = node.lineno, node.col_offset
                if getattr(node, "end_lineno", None) is None:
                    node.end_lineno = line
                    node.end_col_offset = col + 1
        for name in node._fields:
            value = getattr(node, name, None)
            if value.__class__ is list:
                for item in value:
                    if isinstance(item, AST):
                        push((item, line, col))
            elif isinstance(value, AST):
                push((value, line, col))


def _clone(node):
    import copy
    return copy.deepcopy(node)
