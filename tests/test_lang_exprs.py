"""Expressions (SPEC §4): precedence, associativity, evaluation, against a reference.

The property tests generate random expression trees, print them with the
fewest parentheses the precedence table allows, and compare what Script
computes with a direct evaluation of the tree with C semantics (``%`` is
``fmod``, ``^`` is ``pow``, ``&&``/``||`` evaluate both operands, true is 1).
"""

from __future__ import annotations

import math

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from script_addon.errors import ScriptRuntimeError, ScriptSyntaxError
from script_addon.runtime.interp import Runtime


def evaluate(expr, rt=None):
    rt = rt or Runtime(out=lambda s: None, budget=5.0)
    rt.run_source(f"x = {expr};", "e.s")
    return rt.globals["x"]


def printed(src):
    out = []
    Runtime(out=out.append, budget=5.0).run_source(src, "e.s")
    return "".join(out)


# ------------------------------------------------------- the precedence table

@pytest.mark.parametrize("expr, value", [
    # power above unary, right associative, accepts a sign on its right
    ("-2^2", -4.0), ("2^-1", 0.5), ("2^3^2", 512.0), ("(2^3)^2", 64.0),
    ("-2^-2", -0.25), ("!0^2", 1.0), ("2^!0", 2.0), ("2^- -2", 4.0),
    # unary above multiplicative
    ("-2 * -3", 6.0), ("!0 * 5", 5.0), ("- 6 / 2", -3.0),
    # multiplicative above additive, left associative
    ("1 + 2 * 3", 7.0), ("(1 + 2) * 3", 9.0), ("8 / 4 / 2", 1.0), ("8 - 4 - 2", 2.0),
    ("7 % 4 % 2", 1.0), ("2 * 3 % 4", 2.0), ("10 - 2 * 3 ^ 2", -8.0),
    # power binds tighter than multiplication
    ("2 * 3 ^ 2", 18.0), ("2 ^ 3 * 2", 16.0),
    # relational above equality
    ("1 < 2 == 1", 1.0), ("2 > 1 != 0", 1.0), ("1 == 1 < 2", 1.0),
    ("3 > 2 > 1", 0.0), ("1 <= 1 >= 1", 1.0),
    # equality above &&, && above ||
    ("1 == 1 && 0", 0.0), ("1 || 0 && 0", 1.0), ("(1 || 0) && 0", 0.0),
    ("0 && 1 || 1", 1.0), ("!1 == 0", 1.0),
    # additive above relational
    ("1 + 1 > 1", 1.0), ("2 < 1 + 2", 1.0),
    # unary chains
    ("!!5", 1.0), ("-(-3)", 3.0), ("!-1", 0.0), ("- -3", 3.0),
])
def test_precedence_table(expr, value):
    assert evaluate(expr) == value


@pytest.mark.parametrize("expr, value", [
    ("7 % 3", 1.0), ("-7 % 3", -1.0), ("7 % -3", 1.0), ("-7 % -3", -1.0),
    ("5.5 % 2", 1.5), ("-5.5 % 2", -1.5), ("0 % 5", 0.0), ("1e300 % 7", math.fmod(1e300, 7)),
])
def test_percent_is_fmod(expr, value):
    assert evaluate(expr) == value


def test_negative_zero_from_fmod_keeps_its_sign():
    assert math.copysign(1.0, evaluate("-4 % 2")) == -1.0


def test_assignment_is_right_associative_with_compound_operators():
    rt = Runtime(out=lambda s: None)
    rt.run_source("real a, b; a = 2; b = 3; x = a += b *= 2;", "e.s")
    g = rt.globals
    assert (g["a"], g["b"], g["x"]) == (8.0, 6.0, 8.0)


def test_postfix_binds_tighter_than_power_and_unary():
    rt = Runtime(out=lambda s: None)
    rt.run_source("real i; i = 3; x = -i++^2;", "e.s")
    assert rt.globals["x"] == -9.0 and rt.globals["i"] == 4.0


def test_prefix_increment_is_a_unary_operator():
    rt = Runtime(out=lambda s: None)
    rt.run_source("real i; i = 3; x = ++i * 2 + --i;", "e.s")
    assert rt.globals["x"] == 11.0 and rt.globals["i"] == 3.0


def test_operands_evaluate_left_to_right():
    out = printed('''
        function f(real v) { print("%g", v); return v; }
        x = f(1) + f(2) * f(3) - f(4) ^ f(5);
        print(" ");
        x = f(6) < f(7) == f(8) && f(9) || f(0);
        print(" ");
        x = max(f(1), f(2), f(3));
        print("\\n");
    ''')
    assert out == "12345 67890 123\n"


def test_both_operands_of_logic_run_even_when_the_result_is_known():
    out = printed('''
        real n;
        function bump() { n = n + 1; return n; }
        x = 0 && bump();
        y = 1 || bump();
        z = !(0 && bump() && bump()) || bump();
        print("%g %g %g %g\\n", x, y, z, n);
    ''')
    assert out == "0 1 1 5\n"


def test_non_zero_values_are_true():
    out = printed('''
        if (0.001) print("a"); if (-2) print("b"); if (0) print("c");
        if (!0.0) print("d"); x = 0.5 && -0.5; print("%g\\n", x);
    ''')
    assert out == "abd1\n"


def test_comparisons_of_strings_and_events():
    out = printed('''
        string a = "x", b = "x", c = "y";
        event e, f;
        print("%g%g%g%g%g\\n", a == b, a != b, a == c, e == f, e != f);
    ''')
    assert out == "10010\n"


def test_expression_statements_may_discard_values():
    assert printed('1 + 2; sin(1); "text"; print("ok\\n");') == "ok\n"


def test_huge_and_tiny_values_follow_ieee():
    rt = Runtime(out=lambda s: None)
    rt.run_source("a = HUGE * 2; b = -HUGE * 2; c = 1e-320 / 10; d = a - a;", "e.s")
    g = rt.globals
    assert g["a"] == math.inf and g["b"] == -math.inf and g["c"] == 1e-321
    assert math.isnan(g["d"])


@pytest.mark.parametrize("expr, message", [
    ("1 / 0", "division by zero"),
    ("5 % 0", "division by zero"),
    ("10 ^ 400", "number too large"),
    ("(-8) ^ 0.5", "math domain error"),
    ("0 ^ -1", "math domain error"),
])
def test_arithmetic_errors(expr, message):
    with pytest.raises(ScriptRuntimeError) as exc:
        evaluate(expr)
    assert message in exc.value.message


@pytest.mark.parametrize("src, message", [
    ('x = "a" * 2;', "'*' needs numbers, not a string"),
    ('x = -"a";', "'-' needs numbers, not a string"),
    ('x = !"a";', "'!' needs a number, not a string"),
    ('x = "a" && 1;', "'&&' needs numbers, not a string"),
    ('x = 1 || "a";', "'||' needs numbers, not a string"),
    ('if ("a") x = 1;', "a condition needs a number, not a string"),
    ('x = "a" < "b";', "'<' needs numbers, not a string"),
    ('x = 1 == "a";', "cannot compare a number with a string"),
    ('event e; x = e + 1;', "'+' needs numbers, not an event"),
    ('string s; s++;', "'++' needs a number, but 's' is a string"),
    ('string s; s += "a";', "'+=' needs a number, but 's' is a string"),
])
def test_type_errors_are_compile_errors(src, message):
    with pytest.raises(ScriptSyntaxError) as exc:
        Runtime(out=lambda s: None).run_source(src, "e.s")
    assert exc.value.message == message


# --------------------------------------------------- reference evaluation

LEVEL = {"||": 1, "&&": 2, "==": 3, "!=": 3, "<": 4, "<=": 4, ">": 4, ">=": 4,
         "+": 5, "-": 5, "*": 6, "/": 6, "%": 6}
UNARY_LEVEL, POWER_LEVEL, PRIMARY = 7, 8, 9
NUMBERS = ["0", "1", "2", "3", "0.5", "10", "1.5", "7", ".25", "1e3", "2.5e-1"]


class Boom(Exception):
    """The reference evaluation raised: Script must report a runtime error."""


def ref_eval(node):
    kind = node[0]
    if kind == "num":
        return float(node[1])
    if kind == "un":
        v = ref_eval(node[2])
        return -v if node[1] == "-" else (0.0 if v else 1.0)
    op, a, b = node[1], ref_eval(node[2]), ref_eval(node[3])
    try:
        if op == "+":
            return a + b
        if op == "-":
            return a - b
        if op == "*":
            return a * b
        if op == "/":
            return a / b
        if op == "%":
            if b == 0.0:
                raise ZeroDivisionError
            return math.fmod(a, b)
        if op == "^":
            return math.pow(a, b)
    except (ZeroDivisionError, ValueError, OverflowError):
        raise Boom from None
    truth = {"<": a < b, "<=": a <= b, ">": a > b, ">=": a >= b, "==": a == b,
             "!=": a != b, "&&": a != 0 and b != 0, "||": a != 0 or b != 0}[op]
    return 1.0 if truth else 0.0


def render(node):
    """(text, level) with the fewest parentheses the grammar needs."""
    kind = node[0]
    if kind == "num":
        return node[1], PRIMARY
    if kind == "un":
        text, level = render(node[2])
        if level < UNARY_LEVEL:
            text = f"({text})"
        return f"{node[1]} {text}", UNARY_LEVEL
    op = node[1]
    lt, ll = render(node[2])
    rt, rl = render(node[3])
    if op == "^":
        # left operand: a postfix/primary only; right operand: a unary expression
        if ll < PRIMARY:
            lt = f"({lt})"
        if rl < UNARY_LEVEL:
            rt = f"({rt})"
        return f"{lt} ^ {rt}", POWER_LEVEL
    level = LEVEL[op]
    if ll < level:
        lt = f"({lt})"
    if rl <= level:
        rt = f"({rt})"
    return f"{lt} {op} {rt}", level


exprs = st.recursive(
    st.sampled_from(NUMBERS).map(lambda n: ("num", n)),
    lambda sub: st.one_of(
        st.tuples(st.just("un"), st.sampled_from(["-", "!"]), sub),
        st.tuples(st.just("bin"), st.sampled_from(sorted(LEVEL) + ["^"]), sub, sub)),
    max_leaves=12)

_RT = Runtime(out=lambda s: None, budget=5.0)


def same(a, b):
    return (math.isnan(a) and math.isnan(b)) or a == b


@settings(max_examples=400, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(exprs)
def test_random_expressions_match_the_reference(node):
    text, _ = render(node)
    try:
        want = ref_eval(node)
    except Boom:
        with pytest.raises(ScriptRuntimeError):
            evaluate(text, _RT)
        return
    got = evaluate(text, _RT)
    assert same(got, want), (text, got, want)


@settings(max_examples=150, deadline=None)
@given(exprs)
def test_fully_parenthesised_expressions_give_the_same_value(node):
    def paren(n):
        if n[0] == "num":
            return n[1]
        if n[0] == "un":
            return f"({n[1]} {paren(n[2])})"
        return f"({paren(n[2])} {n[1]} {paren(n[3])})"
    text, _ = render(node)
    try:
        a = evaluate(text, _RT)
    except ScriptRuntimeError:
        with pytest.raises(ScriptRuntimeError):
            evaluate(paren(node), _RT)
        return
    assert same(a, evaluate(paren(node), _RT))


# ------------------------------------------------------------- long chains

@pytest.mark.parametrize("op, n, value", [
    ("+", 1000, 1000.0), ("-", 1000, -998.0), ("*", 1000, 1.0), ("&&", 1000, 1.0),
    ("||", 1000, 1.0),
])
def test_long_left_associative_chains(op, n, value):
    assert evaluate(op.join(["1"] * n)) == value


def test_long_chain_evaluates_every_operand_in_order():
    terms = [f"f({i})" for i in range(500)]
    out = printed('real n; function f(real i) { if (i != n) print("out of order"); '
                  'n = n + 1; return 0; } x = ' + " || ".join(terms) + '; '
                  'print("%g %g\\n", n, x);')
    assert out == "500 0\n"


def test_long_mixed_chain():
    expr = " + ".join(["2 * 3"] * 400) + " - " + " - ".join(["1"] * 200)
    assert evaluate(expr) == 400 * 6 - 200
