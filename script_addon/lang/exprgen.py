"""The code generator's expressions: Script expressions to Python expressions.

:class:`ExprGen` is the expression half of :class:`~.codegen.CodeGen`: one
method per node type, found in the table ``EXPRESSIONS`` (no if-chain), and
the one depth guard (:meth:`ExprGen.nested`) every recursive path of the
generator goes through. Each method returns ``(python expression, type)``;
the names and types come from the checking pass (:mod:`.checker`), the
Python names from :mod:`.names`. It raises the errors that need the code
being built (an operand's type); it declares nothing.
"""

from __future__ import annotations

import ast

from . import names
from . import nodes as N
from .pyast import LOAD, STORE, at, bool_to_real, call, const
from .symbols import CONSTANTS, value_type
from .types import TYPE_WORDS, is_array

MAX_DEPTH = 300          # nesting of expressions and statements
CHAIN_CHUNK = 100        # left-associative chains longer than this are split
LEFT_ARITH = ("+", "-", "*", "/", "%")
ARITH_OPS = frozenset(("+", "-", "*", "/", "%", "^"))
FAST_HEIGHT = 32         # the arithmetic fast path's trees (far below CHAIN_CHUNK
FAST_DEPTH = MAX_DEPTH - 2 * FAST_HEIGHT   # and, from here, below MAX_DEPTH)
LOGIC = ("&&", "||")
ARITH = {"+": ast.Add, "-": ast.Sub, "*": ast.Mult, "/": ast.Div}
RELOPS = {"<": ast.Lt, "<=": ast.LtE, ">": ast.Gt, ">=": ast.GtE,
          "==": ast.Eq, "!=": ast.NotEq}
CHECKERS = {t: names.helper(h) for t, h in (("real", "num"), ("string", "str"),
                                             ("event", "event"), ("track", "track"),
                                             ("vector", "vec"))}
#: One instance of each operator node for every use (compile() reads only
#: their type, as with the shared Load context of pyast)
_OPERATOR = {op: cls() for op, cls in ARITH.items()}
_COMPARISON = {op: cls() for op, cls in RELOPS.items()}
_NEG = ast.USub()
VAR = names.VAR          # (names.var(), inlined: the generator's hottest path)
_NUM = names.helper("num")
_FMOD = names.helper("fmod")
_POW = names.helper("pow")


class ExprGen:
    """Expressions; the state (``check``, ``unit``, ``depth``) is :class:`CodeGen`'s."""

    # ------------------------------------------------------------ the guard
    def nested(self, n, what, fn, *args):
        """``fn(*args)`` one nesting level deeper: the one depth guard."""
        self.depth += 1
        if self.depth > MAX_DEPTH:
            self.depth = 0
            raise self.error(n, f"{what} nested too deeply (more than {MAX_DEPTH} levels)")
        try:
            return fn(*args)
        finally:
            self.depth -= 1

    def _value(self, e, scope):
        """(python expression, type) of a Script expression."""
        fn = EXPRESSIONS.get(e.__class__)
        if fn is None:                                        # pragma: no cover
            raise self.error(e, f"not an expression: {type(e).__name__}")
        # nested(e, "expression", fn, ...) written out: the generator's
        # hottest call (the same counter, the same error)
        self.depth += 1
        if self.depth > MAX_DEPTH:
            self.depth = 0
            raise self.error(e, f"expression nested too deeply (more than {MAX_DEPTH} levels)")
        try:
            return fn(self, e, scope)
        finally:
            self.depth -= 1

    # ------------------------------------------------------------ names
    def _load_name(self, n, name, scope):
        return at(ast.Name(VAR + name, LOAD), n)

    def _store_name(self, n, name, scope):
        py = VAR + name
        if name not in scope.locals:
            scope.assigned_globals.add(py)
        return at(ast.Name(py, STORE), n)

    def _assigned_value(self, n, name, op, value_node, target_type, scope):
        return self.new_value(n, op, lambda: self._load_name(n, name, scope), target_type,
                              value_node, scope, f"'{name}'")

    def _coerce(self, e, want, scope, what):
        """Value of ``e`` for a slot of type ``want``; static check, else runtime check."""
        if want == "real":
            fast = self._real_operand(e, scope)
            if fast is not None:
                return fast
        value, t = self._value(e, scope)
        if t == want and t.__class__ is str:        # the common case
            return value
        want_v = value_type(want)
        if is_array(want_v) or is_array(t):
            if is_array(want_v) and want_v.accepts(t):
                return value
        elif t == want_v:
            return value
        elif t == "any":
            return call(CHECKERS[want_v], [value], e)
        raise self.error(e, f"{what} needs {TYPE_WORDS[want_v]}, not {TYPE_WORDS[t]}")

    # ------------------------------------------------------------ one per node type
    def expr_num(self, e, scope):
        return at(ast.Constant(e.value), e), "real"

    def expr_str(self, e, scope):
        return at(ast.Constant(e.value), e), "string"

    def expr_var(self, e, scope):
        vt = self.check.var_type(e, e.name, scope)
        if self.check.is_constant(e.name, scope):
            return at(ast.Constant(value=CONSTANTS[e.name]), e), "real"
        return self._load_name(e, e.name, scope), vt

    def expr_unop(self, e, scope):
        if e.op == "-" and self.check.static_type(e.operand, scope) == "vector":
            return self.vector_neg(e, scope), "vector"
        if e.op == "-":
            operand = self._numeric(e.operand, scope, "-")
            return at(ast.UnaryOp(_NEG, operand), e), "real"
        return bool_to_real(at(ast.UnaryOp(op=ast.Not(), operand=self._test(
            e.operand, scope, "!")), e), e), "real"

    def expr_assign(self, e, scope):
        if e.name is None:
            return self.assign_expr(e, scope)
        target_type = self.check.target_type(e, e.name, scope, creating=(e.op == "="))
        value = self._assigned_value(e, e.name, e.op, e.value, target_type, scope)
        target = self._store_name(e, e.name, scope)
        return at(ast.NamedExpr(target=target, value=value), e), value_type(target_type)

    def expr_incdec(self, e, scope):
        if e.name is None:
            return self.incdec_expr(e, scope)
        self.check.numeric_var(e, e.name, scope, e.op)
        op = ast.Add() if e.op == "++" else ast.Sub()
        new = at(ast.BinOp(self._load_name(e, e.name, scope), op, at(const(1.0), e)), e)
        walrus = at(ast.NamedExpr(target=self._store_name(e, e.name, scope), value=new), e)
        if e.prefix:
            return at(walrus, e), "real"
        old = ast.Subscript(value=at(ast.Tuple(elts=[self._load_name(e, e.name, scope), walrus],
                                               ctx=LOAD), e), slice=at(const(0), e), ctx=LOAD)
        return at(old, e), "real"

    def expr_call(self, e, scope):
        b = self.check.builtins.get(e.name)
        if b is not None and not self.check.hides(e.name, scope):
            return self.builtin_call(e, b, scope)
        proc = self.check.callee(e, scope)
        args = self._proc_args(e, proc, e.args, scope)
        self.unit.descriptions[(e.line, e.col)] = f"{e.name}()"
        return call(names.func(e.name), args, e), proc.ret or "any"

    def _proc_args(self, n, proc, args, scope):
        if len(args) != proc.arity:
            raise self.error(n, f"{proc.kind} '{proc.name}' takes {proc.arity} "
                                f"argument{'s' if proc.arity != 1 else ''}, not {len(args)}")
        return [self._coerce(a, t, scope, f"argument {i + 1} of '{proc.name}'")
                for i, (a, (t, _)) in enumerate(zip(args, proc.params))]

    # ------------------------------------------------------------ arithmetic
    def _real_operand(self, e, scope):
        """The Python of ``e`` if it is a number or a real variable, else
        None: the common operands without a call of _value (what expr_num
        and expr_var give; below the guard's limit they cannot raise)."""
        return self._real_leaf(e, scope) if self.depth < MAX_DEPTH else None

    def _real_leaf(self, e, scope):
        """A number or a real variable as Python, else None (no depth check)."""
        cls = e.__class__
        if cls is N.Num:
            return at(ast.Constant(e.value), e)
        if cls is N.Var:
            name = e.name
            t = scope.locals.get(name)
            if t is None:
                t = self.check.visible.get(name)
            if t == "real":
                return at(ast.Name(VAR + name, LOAD), e)
        return None

    def _numeric(self, e, scope, op):
        fast = self._real_operand(e, scope)
        if fast is not None:
            return fast
        value, t = self._value(e, scope)
        if t == "real":
            return value
        if t == "any":
            return call(_NUM, [value], e)
        if op == "condition":
            raise self.error(e, f"a condition needs a number, not {TYPE_WORDS[t]}")
        if op == "!":
            raise self.error(e, f"'!' needs a number, not {TYPE_WORDS[t]}")
        raise self.error(e, f"'{op}' needs numbers, not {TYPE_WORDS[t]}")

    def _arith(self, op, left, right, n):
        node = _OPERATOR.get(op)
        if node is not None:
            return at(ast.BinOp(left, node, right), n)
        return call(_FMOD if op == "%" else _POW, [left, right], n)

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
        name = names.helper(f"c{self.chains}")
        self.chains += 1
        elts = []
        for i in range(0, len(spine), CHAIN_CHUNK):
            for n in spine[i:i + CHAIN_CHUNK]:
                acc = combine(n, acc, operand(n.right, n.op))
            elts.append(at(ast.NamedExpr(target=at(ast.Name(id=name, ctx=STORE), spine[i]),
                                         value=acc), spine[i]))
            acc = at(ast.Name(id=name, ctx=LOAD), spine[i])
        return at(ast.Subscript(value=at(ast.Tuple(elts=elts, ctx=LOAD), e),
                                slice=at(const(-1), e), ctx=LOAD), e)

    def expr_binop(self, e, scope):
        op = e.op
        if op in ARITH_OPS and self.depth < FAST_DEPTH:
            py = self._real_arith(e, scope, FAST_HEIGHT)
            if py is not None:
                return py, "real"
        if op in ARITH and self.check.vector_involved(e, scope):
            return self.vector_binop(e, scope)
        if op in LEFT_ARITH:
            left = e.left
            if left.__class__ is not N.BinOp or left.op not in LEFT_ARITH:  # no chain
                return self._arith(op, self._numeric(left, scope, op),
                                   self._numeric(e.right, scope, op), e), "real"
            num = lambda x, o: self._numeric(x, scope, o)  # noqa: E731
            return self._chain(e, LEFT_ARITH, num, num,
                               lambda n, a, b: self._arith(n.op, a, b, n)), "real"
        if op == "^":
            left = self._numeric(e.left, scope, op)
            right = self._numeric(e.right, scope, op)
            return self._arith(op, left, right, e), "real"
        if op in LOGIC:
            return bool_to_real(self._btest(e, scope), e), "real"
        return bool_to_real(self._compare(e, scope), e), "real"

    def _real_arith(self, e, scope, height):
        """The Python expression of ``e`` when it is only numbers, real
        variables, + - * / % ^ and negation, at most ``height`` levels high; else None.

        It is what the general path (``expr_binop``, ``_chain``, ``_numeric``)
        makes of such a tree, without its type questions: no operand is a
        vector, no chain is long enough to be split, and (FAST_DEPTH) no
        nesting can reach MAX_DEPTH."""
        cls = e.__class__
        if cls is N.Num or cls is N.Var:
            return self._real_leaf(e, scope)
        if cls is N.UnOp and e.op == "-" and height:
            operand = self._real_arith(e.operand, scope, height - 1)
            return None if operand is None else at(ast.UnaryOp(_NEG, operand), e)
        if cls is not N.BinOp or not height or e.op not in ARITH_OPS:
            return None
        left = self._real_arith(e.left, scope, height - 1)
        if left is None:
            return None
        right = self._real_arith(e.right, scope, height - 1)
        if right is None:
            return None
        return self._arith(e.op, left, right, e)

    # ------------------------------------------------------------ conditions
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
            cmp = _COMPARISON[op]
        return at(ast.Compare(left, [cmp], [right]), e)

    def _test(self, e, scope, op="condition"):
        """A Python expression whose truth is the Script condition ``e``."""
        t = type(e)
        if t is N.BinOp and e.op in RELOPS:
            return self._compare(e, scope)
        if t is N.BinOp and e.op in LOGIC:
            return self._btest(e, scope)
        if t is N.UnOp and e.op == "!":
            return self.nested(e, "expression", self._not, e, scope)
        return self._numeric(e, scope, op)

    def _logic(self, e, scope):
        return at(ast.BinOp(left=self._btest(e.left, scope, e.op),
                            op=ast.BitAnd() if e.op == "&&" else ast.BitOr(),
                            right=self._btest(e.right, scope, e.op)), e)

    def _not(self, e, scope):
        return at(ast.UnaryOp(op=ast.Not(), operand=self._test(e.operand, scope, "!")), e)

    def _btest(self, e, scope, op="condition"):
        """Like :meth:`_test` but always a real bool (operands of ``&&``/``||``)."""
        t = type(e)
        if t is N.BinOp and e.op in LOGIC:
            # both operands are always evaluated, as the thesis says
            left = e.left
            if left.__class__ is not N.BinOp or left.op not in LOGIC:  # no chain
                return self.nested(e, "expression", self._logic, e, scope)
            test = lambda x, o: self._btest(x, scope, o)  # noqa: E731
            return self.nested(e, "expression", self._chain, e, LOGIC, test, test,
                               lambda n, a, b: at(ast.BinOp(
                                   left=a, op=ast.BitAnd() if n.op == "&&" else ast.BitOr(),
                                   right=b), n))
        if t is N.BinOp and e.op in RELOPS:
            return self._compare(e, scope)
        if t is N.UnOp and e.op == "!":
            return self.nested(e, "expression", self._not, e, scope)
        value = self._numeric(e, scope, op)
        return at(ast.Compare(value, [ast.NotEq()], [at(const(0.0), e)]), e)


#: The generator of each expression node type.
EXPRESSIONS = {
    N.Num: ExprGen.expr_num, N.Str: ExprGen.expr_str, N.Var: ExprGen.expr_var,
    N.BinOp: ExprGen.expr_binop, N.UnOp: ExprGen.expr_unop, N.Call: ExprGen.expr_call,
    N.Assign: ExprGen.expr_assign, N.IncDec: ExprGen.expr_incdec,
    N.Index: lambda self, e, scope: self.index_expr(e, scope),
    N.Member: lambda self, e, scope: self.member_expr(e, scope),
}
