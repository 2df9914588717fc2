"""The code generator's data side (SPEC §14): vectors, arrays, places, built-in calls.

:class:`DataCompiler` is a mixin of :class:`~.codegen.CodeGen`: it holds
what the generator does with vectors (``vec`` arithmetic inlined as tuple
expressions), arrays (fresh values, indexing, element stores with their
index checks), the assignable places other than plain variables (``a[i]``,
``v.x``, ``p[i].y``) and the type-checked calls of built-ins (a vector
argument standing for three reals; every built-in is called the same way,
from the registry's signature, with no special case here). Types and names
come from the checking pass (``self.check``, :mod:`.checker`); the
run-time helpers it calls are those of :mod:`script_addon.runtime.data`;
the representations are those of :mod:`.types`.
"""

from __future__ import annotations

import ast

from . import names
from . import nodes as N
from .checker import RETURNS as _RETURNS
from .exprgen import CHECKERS
from .pyast import at as _loc, call as _call, fix_locations, name as _name, sub as _sub
from .symbols import value_type
from .types import VECTOR_ZERO, TYPE_WORDS, is_array

_VOPS = ("+", "-", "*", "/")
_KIND_TYPES = {"r": "real", "s": "string", "k": "track", "e": "event", "v": "vector"}


def _placed(py):
    """``py`` (placed) with every node below it that has no place yet at its
    nearest placed ancestor's: what the batch's whole-tree fix_locations
    would give them (lang/compiler.py), done here on the small tree, so that
    a batch with vectors or arrays compiles at the first try."""
    fix_locations(py)
    return py


def _simple(a):
    return isinstance(a, (ast.Name, ast.Constant))


def _copy(a):
    if isinstance(a, ast.Name):
        return ast.Name(id=a.id, ctx=ast.Load())
    return ast.Constant(value=a.value)


def _seq(binds, final):
    """``(bind, ..., final)[-1]``: the binds run first, left to right."""
    if not binds:
        return final
    return ast.Subscript(value=ast.Tuple(elts=binds + [final], ctx=ast.Load()),
                         slice=ast.Constant(value=-1), ctx=ast.Load())


def _seq_at(binds, final, n):
    """:func:`_seq` at ``n``'s position, keeping ``final``'s own position if it has one."""
    if not binds and getattr(final, "lineno", None) is not None:
        return final
    return _loc(_seq(binds, final), n)


class _Ref:
    """An operand used several times: its first use evaluates and binds it."""

    def __init__(self, compiler, value):
        if _simple(value):
            self.first, self.name = value, None
            self._value = value
        else:
            self.name = compiler.temp()
            self.first = ast.NamedExpr(target=_name(self.name, ast.Store()), value=value)
        self.used = False

    def bind(self, binds):
        """Evaluate it now (as one of ``binds``) when it is not a plain name."""
        if self.name is not None and not self.used:
            binds.append(self.use())

    def use(self):
        if not self.used:
            self.used = True
            return self.first
        return _name(self.name) if self.name else _copy(self._value)


class DataCompiler:
    """Mixin: the data side of :class:`~.codegen.CodeGen`."""

    # ------------------------------------------------------------ helpers
    def temp(self):
        """A fresh name for an operand evaluated once (``_S_tN``)."""
        self.temps += 1
        return names.helper(f"t{self.temps}")

    # ------------------------------------------------------------ types
    def default_value(self, t):
        """The Python expression of a fresh variable of type ``t`` (locals)."""
        if is_array(t):
            elem = t.elem
            default = ast.Constant(value=VECTOR_ZERO if elem == "vector" else
                                   {"real": 0.0, "string": "", "event": None}[elem])
            return _call(names.helper("array"), [ast.Constant(value=t.dims), default])
        if t == "vector":
            return ast.Constant(value=VECTOR_ZERO)
        return ast.Constant(value={"real": 0.0, "string": "", "event": None,
                                   "tkptr": None}[t])

    def array_label(self, e):
        """How an error names the array indexed at ``e``: "array 'a'" or
        "dimension 2 of array 'm'"."""
        depth, base = 1, e.base
        while type(base) is N.Index:
            depth += 1
            base = base.base
        name = f"array '{base.name}'" if type(base) is N.Var else "the array"
        return name if depth == 1 else f"dimension {depth} of {name}"

    def note_subscript(self, e, bt):
        """Record what a bad index at ``e`` must say (read by the runtime's errors)."""
        size, pyname = bt.dims[0], None
        if size is None and type(e.base) is N.Var:
            pyname = names.var(e.base.name)
        self.unit.subscripts[(e.line, e.col)] = (self.array_label(e), size, pyname)

    # ------------------------------------------------------------ expressions
    def index_expr(self, e, scope):
        base, bt = self._value(e.base, scope)
        if not is_array(bt):
            raise self.error(e, f"'[]' needs an array, not {TYPE_WORDS[bt]}")
        index = self._numeric_index(e.index, scope)
        self.note_subscript(e, bt)
        return _sub(base, index, e), bt.row()

    def _numeric_index(self, e, scope):
        value, t = self._value(e, scope)
        if t == "real":
            return value
        if t == "any":
            return _call(names.helper("num"), [value], e)
        raise self.error(e, f"an array index needs a number, not {TYPE_WORDS[t]}")

    def member_expr(self, e, scope):
        base, bt = self._value(e.base, scope)
        if bt == "any":
            base = _call(names.helper("vec"), [base], e)
        elif bt != "vector":
            raise self.error(e, f"'.{'xyz'[e.comp]}' needs a vector, not {TYPE_WORDS[bt]}")
        return _sub(base, e.comp, e), "real"

    def vector_binop(self, e, scope):
        """A vector expression as one tuple of three scalar expressions: the
        operators of a tree like ``p + v * dt`` are fused per component, each
        operand that is not a plain name evaluated once (in component 0, left
        to right)."""
        return _placed(_loc(ast.Tuple(elts=self.components(e, scope), ctx=ast.Load()), e)), \
            "vector"

    def components(self, e, scope):
        t = type(e)
        if t is N.BinOp and e.op in _VOPS:
            op = e.op
            lt, rt = self.check.static_type(e.left, scope), self.check.static_type(e.right, scope)
            pyop = {"+": ast.Add, "-": ast.Sub, "*": ast.Mult, "/": ast.Div}[op]
            if op in "+-" and lt == rt == "vector":
                L, R = self.components(e.left, scope), self.components(e.right, scope)
                return [_loc(ast.BinOp(left=L[i], op=pyop(), right=R[i]), e) for i in range(3)]
            if op in "*/" and lt == "vector" and rt == "real":
                V = self.components(e.left, scope)
                s = _Ref(self, self._numeric(e.right, scope, op))
                return [_loc(ast.BinOp(left=V[i], op=pyop(), right=s.use()), e)
                        for i in range(3)]
            if op == "*" and lt == "real" and rt == "vector":
                s = _Ref(self, self._numeric(e.left, scope, op))
                first = s.use()
                V = self.components(e.right, scope)
                return [_loc(ast.BinOp(left=first if i == 0 else s.use(), op=pyop(),
                                       right=V[i]), e) for i in range(3)]
            left, lt = self._value(e.left, scope)     # errors, and values of unknown type
            right, rt = self._value(e.right, scope)
            value = self.vector_arith(e, op, left, lt, right, rt)
        elif t is N.UnOp and e.op == "-" and self.check.static_type(e.operand, scope) == "vector":
            return [_loc(ast.UnaryOp(op=ast.USub(), operand=c), e)
                    for c in self.components(e.operand, scope)]
        else:
            value, vt = self._value(e, scope)
            if vt == "any":
                value = _call(names.helper("vec"), [value], e)
            elif vt != "vector":     # pragma: no cover - static_type said vector
                raise self.error(e, f"expected a vector, not {TYPE_WORDS[vt]}")
        v = _Ref(self, value)
        return [_sub(v.use(), i) for i in range(3)]

    def vector_arith(self, n, op, left, lt, right, rt):
        """``left op right`` with at least one vector operand, as a tuple expression."""
        if lt == "any":
            left, lt = _call(names.helper("vec") if rt == "vector" and op in "+-" else names.helper("num"),
                             [left], n), ("vector" if op in "+-" else "real")
        if rt == "any":
            right, rt = _call(names.helper("vec") if op in "+-" else names.helper("num"), [right], n), \
                ("vector" if op in "+-" else "real")
        words = f"{TYPE_WORDS[lt]} and {TYPE_WORDS[rt]}"
        if op in "+-":
            if lt != "vector" or rt != "vector":
                raise self.error(n, f"'{op}' needs two vectors or two numbers, not {words}")
            a, b = _Ref(self, left), _Ref(self, right)
            pyop = ast.Add if op == "+" else ast.Sub
            elts = []
            for i in range(3):
                elts.append(ast.BinOp(left=_sub(a.use(), i), op=pyop(), right=_sub(b.use(), i)))
        elif op == "*":
            if lt == "vector" and rt == "vector":
                raise self.error(n, "'*' of two vectors is not defined: use dot(a, b) "
                                    "or cross(a, b)")
            if lt == "vector" and rt == "real":
                v, s, vfirst = _Ref(self, left), _Ref(self, right), True
            elif lt == "real" and rt == "vector":
                s, v, vfirst = _Ref(self, left), _Ref(self, right), False
            else:
                raise self.error(n, f"'*' needs a vector and a number, not {words}")
            elts = []
            for i in range(3):
                if vfirst:
                    vi = _sub(v.use(), i)
                    elts.append(ast.BinOp(left=vi, op=ast.Mult(), right=s.use()))
                else:
                    si = s.use()
                    elts.append(ast.BinOp(left=si, op=ast.Mult(), right=_sub(v.use(), i)))
        elif op == "/":
            if lt != "vector" or rt != "real":
                raise self.error(n, f"'/' needs a vector on the left and a number on "
                                    f"the right, not {words}")
            v, s = _Ref(self, left), _Ref(self, right)
            elts = [ast.BinOp(left=_sub(v.use(), i), op=ast.Div(), right=s.use())
                    for i in range(3)]
        else:
            raise self.error(n, f"'{op}' is not defined for vectors (only + - * / "
                                f"== != and -v)")
        return _loc(ast.Tuple(elts=elts, ctx=ast.Load()), n)

    def vector_neg(self, e, scope):
        return _placed(_loc(ast.Tuple(elts=self.components(e, scope), ctx=ast.Load()), e))

    # ------------------------------------------------------------ places
    def place(self, target, scope, what="'='"):
        """Resolve an assignable place: ("name", name, type) or ("elem", container,
        index, type, label, node) or ("comp", inner place, component)."""
        t = type(target)
        if t is N.Var:
            vt = self.check.target_type(target, target.name, scope)
            if is_array(vt):
                raise self.error(target, f"'{target.name}' is an array: whole arrays "
                                         "cannot be assigned (assign its elements)")
            return ("name", target.name, vt)
        if t is N.Index:
            base, bt = self._value(target.base, scope)
            if not is_array(bt):
                raise self.error(target, f"'[]' needs an array, not {TYPE_WORDS[bt]}")
            et = bt.row()
            if is_array(et):
                raise self.error(target, "whole arrays cannot be assigned (give every index)")
            if et in ("track", "tkptr"):
                raise self.error(target, "a track cannot be assigned; use the tk* built-ins")
            index = self._numeric_index(target.index, scope)
            self.note_subscript(target, bt)
            return ("elem", base, index, et, self.array_label(target), target)
        if t is N.Member:
            if type(target.base) not in (N.Var, N.Index):
                raise self.error(target, "only a vector variable or array element can have "
                                         "a component assigned (not a call's result)")
            inner = self.place(target.base, scope, what)
            it = inner[2] if inner[0] == "name" else inner[3]
            if it != "vector":
                raise self.error(target, f"'.{'xyz'[target.comp]}' needs a vector, "
                                         f"not {TYPE_WORDS[value_type(it)]}")
            return ("comp", inner, target.comp)
        raise self.error(target, "this cannot be assigned")  # pragma: no cover

    def place_type(self, p):
        return {"name": lambda: p[2], "elem": lambda: p[3], "comp": lambda: "real"}[p[0]]()

    def new_value(self, n, op, current, ptype, value_node, scope, what):
        """The value ``op`` stores: ``value`` for '=', ``current OP value`` else."""
        if op == "=":
            return self._coerce(value_node, ptype, scope, what)
        sym = op[:-1]
        if ptype == "vector":
            if sym in "+-" and self.check.static_type(value_node, scope) == "vector":
                cur = _Ref(self, current())
                C = [_sub(cur.use(), i) for i in range(3)]
                R = self.components(value_node, scope)
                pyop = ast.Add if sym == "+" else ast.Sub
                return _placed(_loc(ast.Tuple(elts=[ast.BinOp(left=C[i], op=pyop(), right=R[i])
                                                    for i in range(3)], ctx=ast.Load()), n))
            if sym in "+-":
                right, rt = self._value(value_node, scope)
                return _placed(self.vector_arith(n, sym, current(), "vector", right, rt))
            if sym in "*/":
                right = self._numeric(value_node, scope, op)
                return _placed(self.vector_arith(n, sym, current(), "vector", right, "real"))
            raise self.error(n, f"'{op}' is not defined for vectors (use += -= *= /=)")
        if ptype != "real":
            raise self.error(n, f"'{op}' needs a number, but {what} is "
                                f"{TYPE_WORDS[value_type(ptype)]}")
        right = self._numeric(value_node, scope, op)
        return self._arith(sym, current(), right, n)

    def store(self, n, p, op, value_node, scope, binds, value_fn=None):
        """The expression that stores into place ``p`` and gives the stored value;
        ``binds`` receives the walrus bindings that must run first."""
        kind = p[0]
        if kind == "name":
            name = p[1]
            cur = lambda: self._load_name(n, name, scope)  # noqa: E731
            new = value_fn(cur) if value_fn else self.new_value(
                n, op, cur, p[2], value_node, scope, f"'{name}'")
            return ast.NamedExpr(target=self._store_name(n, name, scope), value=new)
        if kind == "elem":
            _, container, index, et, label, node = p
            c, k = _Ref(self, container), _Ref(self, index)
            c.bind(binds)
            k.bind(binds)
            cur = lambda: _sub(c.use(), k.use(), node)  # noqa: E731
            new = value_fn(cur) if value_fn else self.new_value(
                n, op, cur, et, value_node, scope, f"an element of {label}")
            return _call(names.helper("setix"), [c.use(), k.use(), new,
                                                 ast.Constant(value=label)], node)
        _, inner, comp = p
        holder = {}

        def comp_value(cur_vec):
            v = _Ref(self, cur_vec())
            v.bind(binds)
            holder["v"] = v
            cur = lambda: _sub(v.use(), comp)  # noqa: E731
            new = value_fn(cur) if value_fn else self.new_value(
                n, op, cur, "real", value_node, scope, "a vector component")
            return _call(names.helper("with"), [v.use(), ast.Constant(value=comp), new])

        return _sub(self.store(n, inner, op, None, scope, binds, comp_value), comp)

    def assign_expr(self, e, scope):
        p = self.place(e.target, scope)
        binds = []
        expr = self.store(e, p, e.op, e.value, scope, binds)
        return _placed(_seq_at(binds, expr, e)), value_type(self.place_type(p))

    def assign_stmts(self, e, scope):
        p = self.place(e.target, scope)
        if p[0] == "elem" and e.op == "=":
            # the common statement a[i] = x: an inline index check and a store
            _, container, index, et, label, node = p
            out = []
            c, k = container, index
            if not _simple(c):
                name = self.temp()
                out.append(ast.Assign(targets=[_name(name, ast.Store())], value=c))
                c = _name(name)
            if not _simple(k):
                name = self.temp()
                out.append(ast.Assign(targets=[_name(name, ast.Store())], value=k))
                k = _name(name)
            value = self._coerce(e.value, et, scope, f"an element of {label}")
            store = ast.Assign(targets=[ast.Subscript(value=_copy(c), slice=_copy(k),
                                                      ctx=ast.Store())], value=value)
            bad = ast.Expr(value=_call(names.helper("badix"), [_copy(c), _copy(k),
                                                    ast.Constant(value=label)], node))
            test = ast.Compare(left=_copy(k), ops=[ast.In()], comparators=[_copy(c)])
            out.append(ast.If(test=test, body=[store], orelse=[bad]))
            return [_placed(_loc(s, e)) for s in out]
        binds = []
        expr = self.store(e, p, e.op, e.value, scope, binds)
        return [_placed(_loc(ast.Expr(value=_seq(binds, expr)), e))]

    def incdec_expr(self, e, scope):
        p = self.place(e.target, scope, f"'{e.op}'")
        pt = self.place_type(p)
        if pt != "real":
            raise self.error(e, f"'{e.op}' needs a number, not {TYPE_WORDS[value_type(pt)]}")
        binds = []
        old = self.temp()
        pyop = ast.Add if e.op == "++" else ast.Sub

        def bump(cur):
            if e.prefix:
                return ast.BinOp(left=cur(), op=pyop(), right=ast.Constant(value=1.0))
            return ast.BinOp(left=ast.NamedExpr(target=_name(old, ast.Store()), value=cur()),
                             op=pyop(), right=ast.Constant(value=1.0))

        expr = self.store(e, p, None, None, scope, binds, bump)
        if not e.prefix:
            expr = ast.Subscript(value=ast.Tuple(elts=[expr, _name(old)], ctx=ast.Load()),
                                 slice=ast.Constant(value=1), ctx=ast.Load())
        return _placed(_seq_at(binds, expr, e)), "real"

    # ------------------------------------------------------------ built-ins
    def builtin_call(self, e, b, scope):
        name = e.name
        args, pos = [], 0
        hi = b.max_args
        for i, a in enumerate(e.args):
            kind = b.kind_of_arg(pos)
            value, t = self._value(a, scope)
            if t == "vector" and kind == "r" and (hi is None or pos + 3 <= hi) and \
                    b.kind_of_arg(pos + 1) == "r" and b.kind_of_arg(pos + 2) == "r":
                args.append(_loc(ast.Starred(value=value, ctx=ast.Load()), e))   # three reals
                pos += 3
                continue
            pos += 1
            if kind != "x" and is_array(t):
                raise self.error(a, f"argument {i + 1} of '{name}' cannot be an array "
                                    "(pass an element)")
            if kind == "a":
                args.append(value)
            elif kind == "x":
                if not is_array(t):
                    raise self.error(a, f"argument {i + 1} of '{name}' needs an array, "
                                        f"not {TYPE_WORDS[t]}")
                args.append(value)
            else:
                want = _KIND_TYPES[kind]
                if t == want:
                    args.append(value)
                elif t == "any":
                    args.append(_call(CHECKERS[want], [value], a))
                else:
                    raise self.error(a, f"argument {i + 1} of '{name}' needs "
                                        f"{TYPE_WORDS[want]}, not {TYPE_WORDS[t]}")
        if pos < b.min_args or (hi is not None and pos > hi):
            vec = " (a vector counts as three)" if pos != len(e.args) else ""
            raise self.error(e, f"built-in '{name}' takes {b.arity_text()} "
                                f"argument{'s' if b.arity_text() != '1' else ''}, "
                                f"not {pos}{vec}")
        self.unit.descriptions[(e.line, e.col)] = f"{name}()"
        return _call(names.builtin(name), args, e), _RETURNS[b.returns]

    def start_into(self, s, call, scope):
        """``e[i] = start name(...)``: the new instance stored in an event element."""
        p = self.place(s.target, scope)
        if self.place_type(p) != "event":
            raise self.error(s.target, "start can only be assigned to an event")
        binds = []
        expr = self.store(s, p, None, None, scope, binds, lambda cur: call)
        return [_placed(_loc(ast.Expr(value=_seq(binds, expr)), s))]
