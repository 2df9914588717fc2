"""The code generator's statements and procedures: Script to Python AST.

The second stage of compiling a unit, after the checking pass
(:mod:`.checker`) has declared its names: :class:`CodeGen` emits one Python
function per Script function (``def f_NAME``), two per script (its
activation ``_S_act_NAME(_I)``, which unpacks the instance's memory into
Python locals, runs the body and stores back, in place, the slots it
assigns and ``t + 1``, and
``_S_new_NAME(args)``, which builds a new instance's memory), and the
statements of the top level (which :mod:`.toplevel` arranges into
``_S_unit``). Statements are dispatched by node type through the table
``STATEMENTS`` (a script's activation frame around its body is
:mod:`.activation`'s); expressions are :mod:`.exprgen`'s, the data side
(vectors, arrays, places, built-in calls) :mod:`.data`'s. It asks the
checker about every name and type, spells generated names through
:mod:`.names`, and never touches the session's symbols itself.
"""

from __future__ import annotations

import ast
import copy
from dataclasses import dataclass

from . import names
from . import nodes as N
from .activation import activation_frame
from .data import DataCompiler
from .exprgen import MAX_DEPTH, VAR, ExprGen
from .pyast import LOAD, STORE, at, call, const, function, spread
from .types import TYPE_WORDS, is_array


@dataclass
class ScriptLayout:
    """Where each private variable of a script lives in an instance's memory."""
    name: str
    slots: list                  # Python local names in memory order
    names: list                  # Script names (None for hidden on-flags)
    t_index: int
    nparams: int


def _assign(target, value, n=None):
    a = ast.Assign([target], value)
    return at(a, n) if n is not None else a


class CodeGen(ExprGen, DataCompiler):
    """Emits the Python AST of one unit's procedures and statements."""

    def __init__(self, check, unit):
        self.check = check
        self.unit = unit
        self.depth = 0
        self.chains = 0
        self.temps = 0

    def error(self, n, message):
        return self.check.error(n, message)

    # ------------------------------------------------------------- procedures
    def procedure(self, p):
        """The FunctionDefs of function or script ``p`` (its return type inferred
        first, without compiling, so that a recursive call sees it)."""
        check = self.check
        scope = check.proc_scope(p)
        saved_visible = check.visible
        # a procedure sees the globals declared before it (and those of earlier units)
        check.visible = dict(saved_visible)
        try:
            if p.kind == "function":
                check.symbols.procs[p.name].ret = check.infer_return(p, scope)
                return self._function(p, scope)
            return self._script(p, scope)
        finally:
            check.visible = saved_visible

    def _local_inits(self, p, scope):
        out = []
        for d in p.locals:
            for item in d.items:
                t = scope.locals[item.name]
                target = ast.Name(VAR + item.name, STORE)
                if item.init is not None:
                    value = self._coerce(item.init, t, scope, f"'{item.name}'")
                else:
                    value = self.default_value(t)
                    if value.__class__ is ast.Constant:       # (what spread gives it)
                        out.append(at(ast.Assign([at(target, item)], at(value, item)), item))
                        continue
                out.append(spread(_assign(target, value), item))
        return out

    def _function(self, p, scope):
        params = self.check.symbols.procs[p.name].params
        body = self._local_inits(p, scope)
        for s in p.body.body:
            body.extend(self.stmt(s, scope))
        body.append(at(ast.Return(value=at(const(0.0), p)), p))
        if scope.assigned_globals:
            body.insert(0, at(ast.Global(names=sorted(scope.assigned_globals)), p))
        fn = function(names.func(p.name), [names.var(n) for _, n in params], body, p)
        self.unit.functions.append(p.name)
        return [fn]

    def _script(self, p, scope):
        params = self.check.symbols.procs[p.name].params
        pnames = [n for _, n in params]
        lnames = [item.name for d in p.locals for item in d.items]
        act_body = []
        for s in p.body.body:
            act_body.extend(self.stmt(s, scope))
        memory = names.helper("on")
        names_ = pnames + lnames + ["t"] + [None] * scope.on_count
        slots = [names.var(n) for n in pnames + lnames + ["t"]] + \
                [f"{memory}{i}" for i in range(scope.on_count)]
        t_index = len(pnames) + len(lnames)
        unpack, pack = activation_frame(slots, t_index, act_body)     # lang/activation.py
        body = [spread(x, p) for x in unpack] + act_body + [spread(x, p) for x in pack]
        if scope.assigned_globals:
            body.insert(0, at(ast.Global(names=sorted(scope.assigned_globals)), p))
        act = function(names.activation(p.name), [names.INSTANCE], body, p)
        # the constructor of an instance's memory
        new_scope = type(scope)("script", p.name)
        new_scope.locals = dict(scope.locals)
        new_body = [_assign(ast.Name(id=names.var("t"), ctx=STORE), const(0.0), p)]
        new_body += self._local_inits(p, new_scope)
        mem = [ast.Name(id=s, ctx=LOAD) for s in slots[:t_index + 1]] + \
            [const(False)] * scope.on_count
        new_body[0] = spread(new_body[0], p)
        new_body.append(spread(ast.Return(value=ast.List(elts=mem, ctx=LOAD)), p))
        if new_scope.assigned_globals:
            new_body.insert(0, at(ast.Global(names=sorted(new_scope.assigned_globals)), p))
        new = function(names.creation(p.name), [names.var(n) for n in pnames], new_body, p)
        self.unit.scripts.append(ScriptLayout(p.name, slots, names_, t_index, len(pnames)))
        return [act, new]

    def top_decl(self, d, scope):
        """A top-level declaration: its globals declared, their initial values stored."""
        out = []
        for item in d.items:
            self.check.declare_global(item, d.type)
            if item.init is not None:
                out.extend(self._assign_stmt(item, item.name, "=", item.init, scope))
        return out

    # ------------------------------------------------------------- statements
    def stmt(self, s, scope):
        """The Python statements of Script statement ``s`` (a list)."""
        fn = STATEMENTS.get(s.__class__)
        if fn is None:                                        # pragma: no cover
            raise self.error(s, f"unsupported statement {type(s).__name__}")
        self.depth += 1                  # nested(s, "statements", ...), written out
        if self.depth > MAX_DEPTH:
            self.depth = 0
            raise self.error(s, f"statements nested too deeply (more than {MAX_DEPTH} levels)")
        try:
            return fn(self, s, scope)
        finally:
            self.depth -= 1

    def s_expr(self, s, scope):
        e = s.expr
        te = type(e)
        if te is N.Assign:
            if e.name is None:
                return self.assign_stmts(e, scope)
            return self._assign_stmt(e, e.name, e.op, e.value, scope)
        if te is N.IncDec and e.name is None:
            return [at(ast.Expr(value=self.incdec_expr(e, scope)[0]), e)]
        if te is N.IncDec:
            self.check.numeric_var(e, e.name, scope, e.op)
            target = self._store_name(e, e.name, scope)
            op = ast.Add() if e.op == "++" else ast.Sub()
            return [at(ast.AugAssign(target=target, op=op, value=at(const(1.0), e)), e)]
        value, _ = self._value(e, scope)
        return [at(ast.Expr(value=value), e)]

    def s_empty(self, s, scope):
        return []

    def s_block(self, s, scope):
        out = []
        for x in s.body:
            out.extend(self.stmt(x, scope))
        return out

    def s_if(self, s, scope):
        test = self._test(s.cond, scope)
        body = self.stmt(s.then, scope) or [at(ast.Pass(), s.cond)]
        orelse = self.stmt(s.orelse, scope) if s.orelse is not None else []
        return [at(ast.If(test=test, body=body, orelse=orelse), s.cond)]

    def s_while(self, s, scope):
        self.check.check_loops(s, scope)
        test = self._test(s.cond, scope)
        scope.loops.append([])
        try:
            body = self.stmt(s.body, scope) or [at(ast.Pass(), s)]
        finally:
            scope.loops.pop()
        return [at(ast.While(test=test, body=body, orelse=[]), s)]

    def s_for(self, s, scope):
        self.check.check_loops(s, scope)
        out = []
        if s.init is not None:
            out.extend(self.stmt(N.ExprStmt(s.init.line, s.init.col, s.init), scope))
        test = self._test(s.cond, scope) if s.cond is not None else at(const(True), s)
        step = (self.stmt(N.ExprStmt(s.step.line, s.step.col, s.step), scope)
                if s.step is not None else [])
        scope.loops.append(step)
        try:
            body = self.stmt(s.body, scope)
        finally:
            scope.loops.pop()
        out.append(at(ast.While(test=test, body=(body + step) or [at(ast.Pass(), s)],
                                orelse=[]), s))
        return out

    def s_break(self, s, scope):
        if not scope.loops:
            raise self.error(s, "break outside a loop")
        return [at(ast.Break(), s)]

    def s_continue(self, s, scope):
        if not scope.loops:
            raise self.error(s, "continue outside a loop")
        step = [copy.deepcopy(x) for x in scope.loops[-1]]
        return step + [at(ast.Continue(), s)]

    def s_return(self, s, scope):
        if scope.kind == "script":
            raise self.error(s, "return is not allowed in a script (use stop)")
        if scope.kind == "top":
            raise self.error(s, "return outside a function")
        if s.value is None:
            value = at(const(0.0), s)
        else:
            value, vt = self._value(s.value, scope)
            if is_array(vt):
                raise self.error(s.value, "a function cannot return an array")
        return [at(ast.Return(value=value), s)]

    def s_play(self, s, scope):     # at top level, lang/toplevel.py lowers it
        raise self.error(s, "play is only allowed at top level (use start in a script)")

    def script_args(self, s, scope):
        """The checked arguments of ``play``/``start`` statement ``s``."""
        proc = self.check.script_of(s, scope)
        return self._proc_args(N.Empty(s.line, s.name_col), proc, s.args, scope)

    def s_start(self, s, scope):
        if scope.kind != "script":
            raise self.error(s, "start is only allowed inside a script "
                                "(use play at top level)")
        args = self.script_args(s, scope)
        instance = at(ast.Name(id=names.INSTANCE, ctx=LOAD), s)
        script = at(ast.Name(id=names.script(s.name), ctx=LOAD), s)
        value = call(names.helper("start"), [instance, script] + args, s)
        self.unit.descriptions[(s.line, s.col)] = f"start {s.name}"
        if s.target is None:
            return [at(ast.Expr(value=value), s)]
        if type(s.target) is not N.Var:
            return self.start_into(s, value, scope)
        vt = self.check.var_type(s.target, s.target.name, scope)
        if vt != "event":
            raise self.error(s.target, f"'{s.target.name}' is not an event variable")
        target = self._store_name(s.target, s.target.name, scope)
        return [_assign(target, value, s)]

    def s_stop(self, s, scope):
        if scope.kind != "script":
            raise self.error(s, "stop is only allowed inside a script")
        instance = at(ast.Name(id=names.INSTANCE, ctx=LOAD), s)
        if s.event is None:
            return [at(ast.Expr(value=call(names.helper("kill"), [instance], s)), s),
                    at(ast.Return(value=None), s)]
        ev, et = self._value(s.event, scope)
        if et not in ("event", "any"):
            raise self.error(s.event, f"stop needs an event, not {TYPE_WORDS[et]}")
        test = call(names.helper("stop"), [ev, instance], s)
        return [at(ast.If(test=test, body=[at(ast.Return(value=None), s)], orelse=[]), s)]

    def s_on(self, s, scope):
        if scope.kind != "script":
            raise self.error(s, "on is only allowed inside a script")
        flag = names.helper(f"on{scope.on_count}")
        scope.on_count += 1
        test = self._test(s.cond, scope)
        body = self.stmt(s.body, scope)
        inner = ast.If(test=spread(ast.UnaryOp(op=ast.Not(),
                                               operand=ast.Name(id=flag, ctx=LOAD)), s),
                       body=[spread(_assign(ast.Name(id=flag, ctx=STORE), const(True)), s)]
                       + body, orelse=[])
        off = spread(_assign(ast.Name(id=flag, ctx=STORE), const(False)), s)
        return [at(ast.If(test=test, body=[at(inner, s)], orelse=[off]), s)]

    def s_decl(self, s, scope):
        raise self.error(s, "declarations must come before the statements")

    def s_procdef(self, s, scope):
        raise self.error(s, f"a {s.kind} cannot be defined inside another")

    # ------------------------------------------------------------ assignment
    def _assign_stmt(self, n, name, op, value_node, scope):
        target_type = self.check.target_type(n, name, scope, creating=(op == "="))
        if op == "=":                    # (what _assigned_value gives, one call less)
            value = self._coerce(value_node, target_type, scope, f"'{name}'")
        else:
            value = self._assigned_value(n, name, op, value_node, target_type, scope)
        target = self._store_name(n, name, scope)
        return [at(ast.Assign([target], value), n)]


#: The generator of each statement node type.
STATEMENTS = {
    N.ExprStmt: CodeGen.s_expr, N.Empty: CodeGen.s_empty, N.Block: CodeGen.s_block,
    N.If: CodeGen.s_if, N.While: CodeGen.s_while, N.For: CodeGen.s_for,
    N.Break: CodeGen.s_break, N.Continue: CodeGen.s_continue, N.Return: CodeGen.s_return,
    N.Play: CodeGen.s_play, N.Start: CodeGen.s_start, N.Stop: CodeGen.s_stop,
    N.On: CodeGen.s_on, N.Decl: CodeGen.s_decl, N.ProcDef: CodeGen.s_procdef,
}
