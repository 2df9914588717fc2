"""Parser: the LALR grammar in ``script.lark`` turned into :mod:`nodes`.

The lark parser runs with an embedded transformer, so no intermediate parse
tree is built. Syntax errors become :class:`ScriptSyntaxError` with the file,
line and column; :class:`Incomplete` marks input that ends in the middle of a
statement (the interactive interpreter then reads another line).
"""

from __future__ import annotations

import math
import os
import re
from sys import intern

from lark import Lark, Token, Transformer

from ..errors import ScriptSyntaxError, line_of
from . import nodes as N

GRAMMAR_FILE = os.path.join(os.path.dirname(__file__), "script.lark")
#: Characters in one program unit: 8 MiB. Parsing keeps about 0.8 KB of syntax
#: tree per statement and compiling about 0.5 KB more (functions are compiled
#: in batches; docs/language.md "Size limits", benchmarks/lang.py).
MAX_SOURCE = 8 * 1024 * 1024
_ESCAPES = {"n": "\n", "t": "\t", '"': '"', "\\": "\\", "r": "\r", "0": "\0",
            "a": "\a", "b": "\b", "f": "\f", "v": "\v", "'": "'"}



class Incomplete(ScriptSyntaxError):
    """The input ended before the statement did."""


class _Builder(Transformer):
    """Turns grammar rules into nodes as the parser reduces them."""

    def __init__(self, err):
        super().__init__()
        self._err = err

    # -- helpers
    @staticmethod
    def _pos(x):
        if isinstance(x, Token):
            return x.line, x.column
        return x.line, x.col

    # -- program
    def start(self, items):
        return items

    # -- declarations
    def type(self, c):
        return c[0]

    def declarator(self, c):
        name, dims = c[0], c[1]
        init = c[3] if len(c) > 3 else None
        return N.Declarator(name.line, name.column, str(name), init, dims)

    def dims(self, c):
        return [c[i] for i in range(1, len(c), 2)]

    def pname(self, c):
        return c

    def pdims(self, c):
        return list(c)

    def pdim(self, c):
        return c[1] if len(c) > 1 else None

    def decl(self, c):
        t = c[0]
        return N.Decl(t.line, t.column, str(t), c[1:])

    def param_group(self, c):
        t = c[0]
        return [N.Param(n.line, n.column, str(t), str(n), dims) for n, dims in c[1:]]

    def params(self, c):
        return [p for group in c for p in group]

    def _proc(self, kind, c):
        name, params, *rest = c
        body = rest[-1]
        decls = rest[:-1]
        return N.ProcDef(name.line, name.column, kind, str(name), params, decls, body)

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
        return N.Block(brace.line, brace.column, c[1:])

    def if_stmt(self, c):
        return N.If(c[0].line, c[0].col, c[0], c[1], None)

    def if_else_stmt(self, c):
        return N.If(c[0].line, c[0].col, c[0], c[1], c[2])

    def for_stmt(self, c):
        kw = c[0]
        return N.For(kw.line, kw.column, c[1], c[2], c[3], c[4])

    def opt_expr(self, c):
        return c[0] if c else None

    def while_stmt(self, c):
        return N.While(c[0].line, c[0].column, c[1], c[2])

    def break_stmt(self, c):
        return N.Break(c[0].line, c[0].column)

    def continue_stmt(self, c):
        return N.Continue(c[0].line, c[0].column)

    def return_stmt(self, c):
        return N.Return(c[0].line, c[0].column, c[1] if len(c) > 1 else None)

    def play_stmt(self, c):
        kw, name, args = c
        return N.Play(kw.line, kw.column, str(name), args, name.column)

    def start_stmt(self, c):
        kw, name, args = c
        return N.Start(kw.line, kw.column, None, str(name), args, name.column)

    def start_assign_stmt(self, c):
        target, _eq, kw, name, args = c
        return N.Start(kw.line, kw.column, target, str(name), args, name.column)

    def stop_stmt(self, c):
        return N.Stop(c[0].line, c[0].column, c[1] if len(c) > 1 else None)

    def on_stmt(self, c):
        return N.On(c[0].line, c[0].column, c[1], c[2])

    # -- expressions
    def assign(self, c):
        target, op, value = c
        self._lvalue(target, str(op))
        name = target.name if type(target) is N.Var else None
        return N.Assign(op.line, op.column, name, str(op), value, target)

    def _lvalue(self, target, op):
        if type(target) not in (N.Var, N.Index, N.Member):
            raise self._err(f"'{op}' needs a variable, an array element or a vector "
                            "component on its left", target.line, target.col)

    def index(self, c):
        base, bracket, index = c
        return N.Index(bracket.line, bracket.column, base, index)

    def member(self, c):
        base, dot, comp = c
        if str(comp) not in ("x", "y", "z"):
            raise self._err(f"a vector has the components x, y and z, not '{comp}'",
                            comp.line, comp.column)
        return N.Member(dot.line, dot.column, base, "xyz".index(str(comp)))

    def binop(self, c):
        left, op, right = c
        return N.BinOp(op.line, op.column, str(op), left, right)

    def unop(self, c):
        op, operand = c
        return N.UnOp(op.line, op.column, str(op), operand)

    def preinc(self, c):
        op, target = c
        self._lvalue(target, str(op))
        name = target.name if type(target) is N.Var else None
        return N.IncDec(op.line, op.column, name, str(op), True, target)

    def postinc(self, c):
        target, op = c
        self._lvalue(target, str(op))
        name = target.name if type(target) is N.Var else None
        return N.IncDec(op.line, op.column, name, str(op), False, target)

    def number(self, c):
        tok = c[0]
        value = float(tok)
        if math.isinf(value):
            raise self._err("number out of range", tok.line, tok.column)
        return N.Num(tok.line, tok.column, value)

    def string(self, c):
        tok = c[0]
        return N.Str(tok.line, tok.column, self._unescape(tok))

    def var(self, c):
        tok = c[0]
        return N.Var(tok.line, tok.column, str(tok))

    def call(self, c):
        name, args = c
        return N.Call(name.line, name.column, str(name), args)

    def args(self, c):
        return list(c)

    def _unescape(self, tok):
        body = str(tok)[1:-1]
        if "\\" not in body:
            return body
        out, i = [], 0
        while i < len(body):
            ch = body[i]
            if ch == "\\":
                nxt = body[i + 1]
                if nxt not in _ESCAPES:
                    raise self._err(f"unknown escape sequence '\\{nxt}' in string",
                                    tok.line, tok.column + i + 1)
                out.append(_ESCAPES[nxt])
                i += 2
            else:
                out.append(ch)
                i += 1
        return "".join(out)


_LARK = None
_BUILDER = _Builder(None)


def _lark():
    global _LARK
    if _LARK is None:
        with open(GRAMMAR_FILE, encoding="utf-8") as f:
            grammar = f.read()
        _LARK = Lark(grammar, parser="lalr", lexer="basic", propagate_positions=False,
                     maybe_placeholders=False, transformer=_BUILDER)
    return _LARK


class Tok:
    """A token: lighter than lark's, with the attributes the builder reads."""

    __slots__ = ("type", "value", "line", "column")

    def __init__(self, type_, value, line, column):
        self.type = type_
        self.value = value
        self.line = line
        self.column = column

    def __str__(self):
        return self.value

    def __float__(self):
        return float(self.value)

    def __repr__(self):
        return f"Tok({self.type}, {self.value!r}, {self.line}:{self.column})"


_OPERATORS = ["||", "&&", "==", "!=", ">=", "<=", "++", "--", "+=", "-=", "*=", "/=",
              "%=", "^=", ">", "<", "+", "-", "*", "/", "%", "^", "!", "=", ",", ";",
              "(", ")", "{", "}", "[", "]", "."]
# the blanks before a token are part of its match (one match per token)
_BLANKS = re.compile(r"[ \t\f\r]*")
_TOKEN_RE = re.compile(r"""[ \t\f\r]*(?:
    (?P<nl>\n)
  | (?P<comment>/\*)
  | (?P<line_comment>//[^\n]*)
  | (?P<NUMBER>(?:\d+\.\d*|\.\d+|\d+)(?:[eE][-+]?\d+)?)
  | (?P<NAME>[A-Za-z_][A-Za-z0-9_]*)
  | (?P<STRING>"(?:[^"\\\n]|\\.)*")
  | (?P<op>""" + "|".join(re.escape(o) for o in _OPERATORS) + r""")
)""", re.VERBOSE)


class _Tables:
    """What the fast driver needs from lark: terminal names and the LALR table."""

    def __init__(self, lk):
        import re as _re
        self.keywords, self.ops = {}, {}
        for t in lk.terminals:
            if t.pattern.type == "str":
                if t.pattern.value[:1].isalpha():
                    self.keywords[t.pattern.value] = t.name
        for op in _OPERATORS:
            for t in lk.terminals:
                pat = t.pattern
                if (pat.type == "str" and pat.value == op) or (
                        pat.type == "re" and t.name not in ("WS",) and
                        _re.fullmatch(pat.value, op)):
                    self.ops[op] = t.name
                    break
        inner = lk.parser.parser.parser
        table = inner.parse_table
        rules = {}
        for rule, cb in inner.callbacks.items():
            if rule.options.expand1 and not rule.alias and len(rule.expansion) == 1 \
                    and not rule.expansion[0].is_term:
                cb = None         # "?a: b": b's value is a's, no call (most reductions)
            rules[rule] = (len(rule.expansion), str(rule.origin.name), cb)
        # plain-str keys and precomputed reductions: the driver's hot loop
        # then does no lark object comparisons
        self.states = {
            state: {str(tok): (True, arg) if action is _SHIFT else (False, rules[arg])
                    for tok, (action, arg) in actions.items()}
            for state, actions in table.states.items()}
        self.start = table.start_states["start"]
        self.end = table.end_states["start"]
        self.terminal_names = {t.name for t in lk.terminals}
        self.chains = {}         # (below, top, token) -> top after pass-throughs


_TABLES = None


def _tables():
    global _TABLES
    if _TABLES is None:
        _TABLES = _Tables(_lark())
    return _TABLES


def _tokens(text, tables, err):
    """Yield :class:`Tok` for ``text``; comments and blanks are skipped."""
    keywords, ops = tables.keywords, tables.ops
    match = _TOKEN_RE.match
    pos, n, line, line_start = 0, len(text), 1, 0
    while pos < n:
        m = match(text, pos)
        if m is None:
            pos = _BLANKS.match(text, pos).end()
            if pos == n:
                break
            col = pos - line_start + 1
            if text[pos] == '"':
                raise err("unterminated string", line, col)
            raise err(f"unexpected character {text[pos]!r}", line, col)
        kind = m.lastgroup
        end = m.end()
        if kind == "op":                  # the common kinds first
            value = m[kind]
            yield Tok(ops[value], value, line, end - len(value) - line_start + 1)
        elif kind == "NAME":
            value = intern(m[kind])       # one string per name, not per use
            yield Tok(keywords.get(value, "NAME"), value, line,
                      end - len(value) - line_start + 1)
        elif kind == "nl":
            line += 1
            line_start = end
        elif kind == "NUMBER" or kind == "STRING":
            value = m[kind]
            yield Tok(kind, value, line, end - len(value) - line_start + 1)
        elif kind == "comment":
            start = m.start(kind)
            close = text.find("*/", end)
            if close < 0:
                raise err("unterminated comment", line, start - line_start + 1, Incomplete)
            end = close + 2
            nls = text.count("\n", start, end)
            if nls:
                line += nls
                line_start = text.rfind("\n", start, end) + 1
        pos = end                         # (a line comment: nothing to do)
    yield Tok("$END", "", line, pos - line_start + 1)


def _drive(tokens, tables, err, lark_names):
    """The LALR(1) loop over lark's parse table, calling the builder's callbacks."""
    states = tables.states
    chains = tables.chains
    state_stack = [tables.start]
    value_stack = []
    end_state = tables.end
    push_state = state_stack.append
    push_value = value_stack.append
    for tok in tokens:
        ttype = tok.type
        while True:
            try:
                shift, arg = states[state_stack[-1]][ttype]
            except KeyError:
                _syntax_error(tok, states[state_stack[-1]], err, lark_names)
            if shift:
                push_state(arg)
                push_value(tok)
                break
            size, origin, callback = arg
            if callback is None:
                # "?a: b": the value stays on the stack and only the top state
                # changes; a chain of them (an operand climbing the precedence
                # levels) depends on the state below, the top one and the
                # token alone: it is looked up once, then remembered
                key = (state_stack[-2], state_stack[-1], ttype)
                top = chains.get(key)
                if top is None:
                    top = chains[key] = _chain_end(states, key)
                state_stack[-1] = top
                continue
            if size:
                children = value_stack[-size:]
                del state_stack[-size:]
                del value_stack[-size:]
            else:
                children = []
            new_state = states[state_stack[-1]][origin][1]
            push_state(new_state)
            push_value(callback(children))
            if new_state == end_state and ttype == "$END":
                return value_stack[-1]
    raise err("unexpected end of input", 1, 1, Incomplete)


def _chain_end(states, key):
    """The top state after the pass-through reductions that ``key`` (state
    below, top state, token) starts."""
    below, top, ttype = key
    while True:
        action = states[top].get(ttype)
        if action is None or action[0] or action[1][2] is not None:
            return top
        top = states[below][action[1][1]][1]


def _syntax_error(tok, actions, err, lark_names):
    if tok.type == "$END":
        raise err("unexpected end of input", tok.line, tok.column, Incomplete)
    expected = sorted(lark_names.get(t, t) for t in actions if t.isupper() or t == "$END")
    hint = ""
    if expected and len(expected) <= 4:
        hint = "; expected " + " or ".join(expected)
    what = tok.value if tok.type != "STRING" else "string"
    raise err(f"syntax error: unexpected '{what}'{hint}", tok.line, tok.column)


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
    return _drive(_tokens(text, tables, err), tables, err, _names())
