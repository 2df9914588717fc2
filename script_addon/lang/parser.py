"""Parser: the LALR grammar in ``script.lark`` turned into :mod:`nodes`.

lark builds the grammar's LALR(1) table once; the tokens come from
:mod:`.lexer`, and a loop of its own (:func:`_drive`) runs the table. Each
rule's reduction is compiled once (:func:`_reduction`) into a call of the
builder's method on the children lark's tree builder would keep, so no
parse tree and no lark object is made per token. Syntax errors become
:class:`ScriptSyntaxError` with the file, line and column;
:class:`Incomplete` marks input that ends in the middle of a statement (the
interactive interpreter then reads another line).
"""

from __future__ import annotations

import math
import os

from lark import Lark

from ..errors import ScriptSyntaxError, line_of
from . import nodes as N
from .lexer import OPERATORS, Incomplete, lines as _lines

GRAMMAR_FILE = os.path.join(os.path.dirname(__file__), "script.lark")
#: Characters in one program unit: 8 MiB. Parsing keeps about 0.8 KB of syntax
#: tree per statement and compiling about 0.5 KB more (functions are compiled
#: in batches; docs/language.md "Size limits", benchmarks/lang.py).
MAX_SOURCE = 8 * 1024 * 1024
_ESCAPES = {"n": "\n", "t": "\t", '"': '"', "\\": "\\", "r": "\r", "0": "\0",
            "a": "\a", "b": "\b", "f": "\f", "v": "\v", "'": "'"}


class _Builder:
    """Turns grammar rules into nodes as the parser reduces them.

    A method gets the rule's children that lark's tree builder would keep
    (nodes, lists, and tokens: ``(type, value, line, column)`` tuples), in
    order: :class:`_Tables` compiles each rule's filter once."""

    def __init__(self, err):
        self._err = err

    # -- program
    def start(self, items):
        return items

    # -- declarations
    def type(self, c):
        return c[0]

    def declarator(self, c):
        _, name, line, col = c[0]
        return N.Declarator(line, col, name, c[3] if len(c) > 3 else None, c[1])

    def dims(self, c):
        return [c[i] for i in range(1, len(c), 2)]

    def pname(self, c):
        return c

    def pdims(self, c):
        return c

    def pdim(self, c):
        return c[1] if len(c) > 1 else None

    def decl(self, c):
        _, word, line, col = c[0]
        return N.Decl(line, col, word, c[1:])

    def param_group(self, c):
        word = c[0][1]
        return [N.Param(n[2], n[3], word, n[1], dims) for n, dims in c[1:]]

    def params(self, c):
        return [p for group in c for p in group]

    def _proc(self, kind, c):
        _, name, line, col = c[0]
        return N.ProcDef(line, col, kind, name, c[1], c[2:-1], c[-1])

    def function_def(self, c):
        return self._proc("function", c)

    def script_def(self, c):
        return self._proc("script", c)

    # -- statements
    def expr_stmt(self, c):
        e = c[0]
        return N.ExprStmt(e.line, e.col, e)

    def empty_stmt(self, c):
        return N.Empty(0, 0)

    def block(self, c):
        brace = c[0]                  # the "{" token: a block's position
        return N.Block(brace[2], brace[3], c[1:])

    def if_stmt(self, c):
        return N.If(c[0].line, c[0].col, c[0], c[1], None)

    def if_else_stmt(self, c):
        return N.If(c[0].line, c[0].col, c[0], c[1], c[2])

    def for_stmt(self, c):
        kw = c[0]
        return N.For(kw[2], kw[3], c[1], c[2], c[3], c[4])

    def opt_expr(self, c):
        return c[0] if c else None

    def while_stmt(self, c):
        return N.While(c[0][2], c[0][3], c[1], c[2])

    def break_stmt(self, c):
        return N.Break(c[0][2], c[0][3])

    def continue_stmt(self, c):
        return N.Continue(c[0][2], c[0][3])

    def return_stmt(self, c):
        return N.Return(c[0][2], c[0][3], c[1] if len(c) > 1 else None)

    def play_stmt(self, c):
        kw, name, args = c
        return N.Play(kw[2], kw[3], name[1], args, name[3])

    def start_stmt(self, c):
        kw, name, args = c
        return N.Start(kw[2], kw[3], None, name[1], args, name[3])

    def start_assign_stmt(self, c):
        target, _eq, kw, name, args = c
        return N.Start(kw[2], kw[3], target, name[1], args, name[3])

    def stop_stmt(self, c):
        return N.Stop(c[0][2], c[0][3], c[1] if len(c) > 1 else None)

    def on_stmt(self, c):
        return N.On(c[0][2], c[0][3], c[1], c[2])

    # -- expressions
    def assign(self, c):
        target, (_, op, line, col), value = c
        self._lvalue(target, op)
        name = target.name if type(target) is N.Var else None
        return N.Assign(line, col, name, op, value, target)

    def _lvalue(self, target, op):
        if type(target) not in (N.Var, N.Index, N.Member):
            raise self._err(f"'{op}' needs a variable, an array element or a vector "
                            "component on its left", target.line, target.col)

    def index(self, c):
        base, bracket, index = c
        return N.Index(bracket[2], bracket[3], base, index)

    def member(self, c):
        base, dot, (_, comp, line, col) = c
        if comp not in ("x", "y", "z"):
            raise self._err(f"a vector has the components x, y and z, not '{comp}'",
                            line, col)
        return N.Member(dot[2], dot[3], base, "xyz".index(comp))

    def binop(self, c):
        left, (_, op, line, col), right = c
        return N.BinOp(line, col, op, left, right)

    def unop(self, c):
        (_, op, line, col), operand = c
        return N.UnOp(line, col, op, operand)

    def preinc(self, c):
        (_, op, line, col), target = c
        self._lvalue(target, op)
        name = target.name if type(target) is N.Var else None
        return N.IncDec(line, col, name, op, True, target)

    def postinc(self, c):
        target, (_, op, line, col) = c
        self._lvalue(target, op)
        name = target.name if type(target) is N.Var else None
        return N.IncDec(line, col, name, op, False, target)

    def number(self, c):
        _, text, line, col = c[0]
        value = float(text)
        if value == _INF:
            raise self._err("number out of range", line, col)
        return N.Num(line, col, value)

    def string(self, c):
        tok = c[0]
        return N.Str(tok[2], tok[3], self._unescape(tok))

    def var(self, c):
        _, name, line, col = c[0]
        return N.Var(line, col, name)

    def call(self, c):
        (_, name, line, col), args = c
        return N.Call(line, col, name, args)

    def args(self, c):
        return c

    def _unescape(self, tok):
        _, text, line, col = tok
        body = text[1:-1]
        if "\\" not in body:
            return body
        out, i = [], 0
        while i < len(body):
            ch = body[i]
            if ch == "\\":
                nxt = body[i + 1]
                if nxt not in _ESCAPES:
                    raise self._err(f"unknown escape sequence '\\{nxt}' in string",
                                    line, col + i + 1)
                out.append(_ESCAPES[nxt])
                i += 2
            else:
                out.append(ch)
                i += 1
        return "".join(out)


_LARK = None
_BUILDER = _Builder(None)
_INF = math.inf


def _lark():
    global _LARK
    if _LARK is None:
        with open(GRAMMAR_FILE, encoding="utf-8") as f:
            grammar = f.read()
        _LARK = Lark(grammar, parser="lalr", lexer="basic", propagate_positions=False,
                     maybe_placeholders=False)
    return _LARK


def _reduction(rule, builder):
    """What reducing ``rule`` makes of the values it pops (a list): the
    builder's method called on the children lark's tree builder would keep
    (its anonymous terminals filtered out, the lists of its ``_x`` repetition
    rules spliced in), compiled once into one small function; ``None`` for a
    pass-through ``?a: b``."""
    expansion = rule.expansion
    keep_all = rule.options.keep_all_tokens
    parts = []
    for i, sym in enumerate(expansion):
        if keep_all or not (sym.is_term and sym.filter_out):
            spliced = not sym.is_term and sym.name.startswith("_")
            parts.append(f"*c[{i}]" if spliced else f"c[{i}]")
    origin = str(rule.origin.name)
    method = getattr(builder, rule.alias or origin, None)
    single = rule.options.expand1 and not rule.alias
    if single and len(parts) == 1 and parts[0][0] != "*":
        if len(expansion) == 1:
            return None
        src = f"lambda c: {parts[0]}"
    elif method is None:
        # a repetition rule ("x*" becomes __rule_star_N): its value is the
        # list of its kept children, grown in place when it is left-recursive
        if not origin.startswith("_"):                    # pragma: no cover
            raise RuntimeError(f"grammar rule {origin!r} has no builder method")
        if parts and parts[0] == "*c[0]" and str(expansion[0].name) == origin:
            rest = ", ".join(parts[1:])
            src = (f"lambda c: (c[0].append({rest}), c[0])[1]" if len(parts) == 2
                   else f"lambda c: (c[0].extend(({rest},)), c[0])[1]")
        else:
            src = f"lambda c: [{', '.join(parts)}]"
    elif parts == [f"c[{i}]" for i in range(len(expansion))] and not single:
        return method                   # every child kept: the popped list as it is
    elif single:                                          # pragma: no cover
        src = f"lambda c: (lambda f: f[0] if len(f) == 1 else m(f))([{', '.join(parts)}])"
    else:
        src = f"lambda c: m([{', '.join(parts)}])"
    return eval(src, {"m": method})


class _Tables:
    """What the fast driver needs from lark: terminal names, the LALR table
    and each rule's reduction (:func:`_reduction`)."""

    def __init__(self, lk, builder):
        import re as _re
        self.keywords, self.ops = {}, {}
        for t in lk.terminals:
            if t.pattern.type == "str":
                if t.pattern.value[:1].isalpha():
                    self.keywords[t.pattern.value] = t.name
        for op in OPERATORS:
            for t in lk.terminals:
                pat = t.pattern
                if (pat.type == "str" and pat.value == op) or (
                        pat.type == "re" and t.name not in ("WS",) and
                        _re.fullmatch(pat.value, op)):
                    self.ops[op] = t.name
                    break
        inner = lk.parser.parser.parser
        table = inner.parse_table
        rules = {rule: (len(rule.expansion), str(rule.origin.name), _reduction(rule, builder))
                 for rule in inner.callbacks}
        # plain-str keys and precomputed reductions: the driver's hot loop
        # then does no lark object comparisons
        states = {
            state: {str(tok): (True, arg) if action is _SHIFT else (False, rules[arg])
                    for tok, (action, arg) in actions.items()}
            for state, actions in table.states.items()}
        # a list indexed by the state (lark numbers them 0, 1, 2 ...)
        self.states = [states[i] for i in range(len(states))]
        self.start = table.start_states["start"]
        self.end = table.end_states["start"]
        self.terminal_names = {t.name for t in lk.terminals}
        self.gotos = {}          # (below, rule, token) -> top after the goto (_goto)


_TABLES = None


def _tables():
    global _TABLES
    if _TABLES is None:
        _TABLES = _Tables(_lark(), _BUILDER)
    return _TABLES


def _drive(tokens, tables, err, lark_names):
    """The LALR(1) loop over lark's parse table, calling the reductions;
    ``tokens`` yields lists of tokens (:func:`.lexer.lines`)."""
    states = tables.states
    gotos = tables.gotos
    state_stack = [tables.start]
    value_stack = []
    end_state = tables.end
    push_state = state_stack.append
    push_value = value_stack.append
    top = state_stack[-1]
    for line in tokens:            # (the lexer's lists of tokens)
        for tok in line:
            ttype = tok[0]
            while True:
                try:
                    shift, arg = states[top][ttype]
                except KeyError:
                    _syntax_error(tok, states[top], err, lark_names)
                if shift:
                    push_state(arg)
                    push_value(tok)
                    top = arg
                    break
                size, origin, callback = arg
                # the goto after the reduction, and the pass-through reductions
                # ("?a: b", no call) that follow it, depend on the state below
                # the rule's children, the rule and the token alone: looked up
                # once, then remembered (most reductions are such chains)
                if size == 1:
                    value_stack[-1] = callback([value_stack[-1]])
                    key = (state_stack[-2], origin, ttype)
                    top = gotos.get(key)
                    if top is None:
                        top = gotos[key] = _goto(states, key)
                    state_stack[-1] = top
                else:
                    if size:
                        children = value_stack[-size:]
                        del state_stack[-size:]
                        del value_stack[-size:]
                    else:
                        children = []
                    key = (state_stack[-1], origin, ttype)
                    top = gotos.get(key)
                    if top is None:
                        top = gotos[key] = _goto(states, key)
                    push_state(top)
                    push_value(callback(children))
                if top == end_state and ttype == "$END":
                    return value_stack[-1]
    raise err("unexpected end of input", 1, 1, Incomplete)


def _goto(states, key):
    """The state on top after reducing ``origin`` over state ``below`` with
    ``ttype`` next: the goto, then the pass-through reductions it starts."""
    below, origin, ttype = key
    top = states[below][origin][1]
    while True:
        action = states[top].get(ttype)
        if action is None or action[0] or action[1][2] is not None:
            return top
        top = states[below][action[1][1]][1]


def _syntax_error(tok, actions, err, lark_names):
    ttype, value, line, col = tok
    if ttype == "$END":
        raise err("unexpected end of input", line, col, Incomplete)
    expected = sorted(lark_names.get(t, t) for t in actions if t.isupper() or t == "$END")
    hint = ""
    if expected and len(expected) <= 4:
        hint = "; expected " + " or ".join(expected)
    what = value if ttype != "STRING" else "string"
    raise err(f"syntax error: unexpected '{what}'{hint}", line, col)


from lark.parsers.lalr_analysis import Shift as _SHIFT  # noqa: E402

_NAMES = None


def _names():
    global _NAMES
    if _NAMES is None:
        _NAMES = {"NAME": "a name", "NUMBER": "a number", "STRING": "a string",
                  "$END": "end of input"}
        for t in _lark().terminals:
            if t.pattern.type == "str":
                _NAMES.setdefault(t.name, f"'{t.pattern.value}'")
    return _NAMES


def parse(text: str, filename: str = "<input>", line_offset: int = 0):
    """Parse a program unit into a list of top-level nodes.

    ``line_offset`` is added to every line number (the interactive interpreter
    numbers lines across its whole session).
    """
    if len(text) > MAX_SOURCE:
        raise ScriptSyntaxError(
            f"program too large ({len(text)} characters; the limit is {MAX_SOURCE})",
            filename, 1, 1, line_of(text, 1))
    if line_offset:
        text = "\n" * line_offset + text
    lines = text.split("\n")

    def err(msg, line, col, cls=ScriptSyntaxError):
        src = lines[line - 1] if 0 < line <= len(lines) else None
        return cls(msg, filename, line, col, src)

    tables = _tables()
    _BUILDER._err = err
    return _drive(_lines(text, tables.keywords, tables.ops, err), tables, err, _names())
