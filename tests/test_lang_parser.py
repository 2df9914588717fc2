"""The fast parser (issue 19, point 3), pure: no bpy.

``parser.parse`` runs its own lexer and LALR driver over lark's table, and
each rule's reduction is compiled once from the grammar (``_reduction``):
the builder's method gets the children lark's own tree builder would keep.
These tests hold that to lark itself: lark's standard LALR parser, with an
embedded transformer calling the same builder methods, builds the same
syntax tree from every sample and from a program that uses every rule; and
the lexer's fast cut of a line gives the tokens (and the errors) of its
exact path, one match at a time.
"""

from __future__ import annotations

from pathlib import Path

import pytest
from hypothesis import given, settings, strategies as st
from lark import Lark, Token, Transformer

from script_addon.errors import ScriptSyntaxError
from script_addon.lang import lexer, nodes as N, parser

ROOT = Path(__file__).resolve().parents[1]

#: every rule of script.lark at least once (both shapes of the optional parts)
EVERY_RULE = """
real a, b[3], c = 2; vector v; string s; track tk; tkptr p; event e, es[2];
real m[2][3];
function f(real x, y; string q; real arr[][3];) real u, w[4]; {
    u = -x + !y * 2 ^ 3 % 4 / 5 - 6;
    if (u > 1 && w[0] <= 2 || u != 3) u += 1; else { u -= 2; }
    for (u = 0; u < 3; u++) { w[0] *= u; continue; }
    for (;;) break;
    while (u >= 0) --u;
    ++w[1]; w[2]--;
    ;
    return u == 1;
}
function g() { return; }
script sc(real k) real z; vector d; {
    d.x = k; z = d.y;
    on (t == 2) stop;
    es[0] = start sc(1);
    e = start sc(2);
    start sc(3);
    stop e;
}
a = f(1, 2, "x\\n\\t\\"", m);
v = vec(1, 2, 3) * 2 + vec(0, 0, 1);
s = "plain";
play sc(4);
"""


def _lark_builder():
    """A lark Transformer that hands each rule's children, tokens as the fast
    lexer's tuples, to the parser's own builder methods."""
    b = parser._Builder(_fail)

    def tup(x):
        return (x.type, str(x), x.line, x.column) if isinstance(x, Token) else x

    def method(name):
        return lambda self, c: getattr(b, name)([tup(x) for x in c])

    names = {r.alias or str(r.origin.name) for r in parser._lark().rules}
    methods = {n: method(n) for n in names if hasattr(b, n) and not n.startswith("_")}
    return type("LarkBuilder", (Transformer,), methods)()


def _fail(msg, line, col, cls=ScriptSyntaxError):
    return cls(msg, "lark.s", line, col, None)


@pytest.fixture(scope="module")
def lark_parse():
    grammar = Path(parser.GRAMMAR_FILE).read_text(encoding="utf-8")
    lk = Lark(grammar, parser="lalr", lexer="basic", maybe_placeholders=False,
              transformer=_lark_builder())
    return lk.parse


def _dump(x):
    if isinstance(x, list):
        return [_dump(i) for i in x]
    if isinstance(x, N.Node):
        return (type(x).__name__, x.line, x.col) + tuple(_dump(getattr(x, f)) for f in x.fields)
    return x


def test_every_rule_builds_what_lark_builds(lark_parse):
    ours = parser.parse(EVERY_RULE, "every.s")
    assert _dump(ours) == _dump(lark_parse(EVERY_RULE))
    kinds = {type(x).__name__ for x in ours}
    assert {"Decl", "ProcDef", "ExprStmt"} <= kinds
    assert sum(type(x) is N.ProcDef for x in ours) == 3


@pytest.mark.parametrize("path", sorted((ROOT / "samples").glob("*.s")), ids=lambda p: p.name)
def test_samples_build_what_lark_builds(lark_parse, path):
    text = path.read_text(encoding="utf-8")
    assert _dump(parser.parse(text, path.name)) == _dump(lark_parse(text))


def test_reductions_splice_repetitions_and_pass_through():
    """A repetition rule's list is grown in place and spliced into its parent;
    ``?a: b`` reductions call nothing; ``( e )`` is e itself."""
    items = parser.parse("real a, b, c; a = ((b)) + (c);\n{ a; b; c; }\n", "r.s")
    decl, stmt, block = items
    assert [d.name for d in decl.items] == ["a", "b", "c"]
    value = stmt.expr.value
    assert type(value) is N.BinOp and (value.left.name, value.right.name) == ("b", "c")
    assert [s.expr.name for s in block.body] == ["a", "b", "c"]
    rules = {r.alias or str(r.origin.name): r for r in parser._lark().rules
             if len(r.expansion) == 1 and not r.expansion[0].is_term}
    assert parser._reduction(rules["postfix"], parser._BUILDER) is None


# ---------------------------------------------------------------- the lexer
def _exact_tokens(text):
    """The tokens of ``text`` lexed one match at a time throughout (the
    lexer's exact path, which the fast cut of a line must agree with)."""
    tables = parser._tables()
    out, pos, i, n = [], 0, 0, text.count("\n") + 1
    while i < n:
        toks, pos, i = lexer._exact(text, pos, i + 1, tables.keywords, tables.ops, _fail)
        out += toks
    return out + [("$END", "", n, len(text.split("\n")[-1]) + 1)]


def _fast_tokens(text):
    tables = parser._tables()
    return [t for line in lexer.lines(text, tables.keywords, tables.ops, _fail) for t in line]


def _outcome(fn, text):
    try:
        return fn(text)
    except ScriptSyntaxError as e:
        return (type(e).__name__, e.message, e.line, e.col)


LEXER_CASES = [
    "a = 1;\n", "a = 1;   \n\t b=2 ;\t\n", "a = 1;\r\nb = 2; // c\r\n", "x = .5 + 1. + 1.e3 + 2e-3;",
    "s = \"a // b /* c\"; // tail /* not a comment */", "/* a\nb */ c = 1; /* d */ e = 2;\n f = 3;",
    "a = b /* x */ + c; // y\n// z\n", "q = \"esc \\\" \\n\" + r;", "a.x = b[1].y;\n\n\n",
    "a = 1 @ 2;", "x = \"abc", "y = 1;\n/* open", "a\v= 1;", "b = 1 \\ 2;", "\t\f", "",
    "// only a comment", "c = 1;// touching", "n = 2x + 3.y;", "a = 1; /**/ b = 2;",
]


@pytest.mark.parametrize("text", LEXER_CASES)
def test_fast_lines_lex_as_the_exact_path(text):
    assert _outcome(_fast_tokens, text) == _outcome(_exact_tokens, text)


def test_fast_lines_lex_every_sample_as_the_exact_path():
    for path in sorted((ROOT / "samples").glob("*.s")):
        text = path.read_text(encoding="utf-8")
        assert _fast_tokens(text) == _exact_tokens(text), path.name


@settings(max_examples=400, deadline=None)
@given(st.lists(st.sampled_from(["a", "b1", "for", " ", "\t", "\r", "\n", "1", ".5", "2e3",
                                 "\"s\"", "\"t", "\\", "/", "*", "//", "/*", "*/", "+", "=",
                                 "==", ";", "(", ")", "@", "\v", "."]), max_size=30))
def test_fast_lines_lex_random_text_as_the_exact_path(parts):
    text = "".join(parts)
    assert _outcome(_fast_tokens, text) == _outcome(_exact_tokens, text)


def test_long_blank_runs_lex_in_linear_time():
    """A line of a million blanks, before the end or before a bad character,
    is cut at once (a cut that retried at every blank would take hours)."""
    toks = _fast_tokens("a = 1;" + " " * 1_000_000)
    assert [t[1] for t in toks] == ["a", "=", "1", ";", ""]
    with pytest.raises(ScriptSyntaxError) as e:
        _fast_tokens("a = 1;" + " " * 1_000_000 + "@")
    assert (e.value.line, e.value.col) == (1, 1_000_007)
    assert "unexpected character '@'" in e.value.message
