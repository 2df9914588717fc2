"""String built-ins (SPEC §14, issue 12 point 3) and the 16 MiB string bound."""

from __future__ import annotations

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from script_addon.builtins import strings as S
from script_addon.errors import ScriptRuntimeError, ScriptSyntaxError
from script_addon.runtime.interp import Runtime


def value(expr, decl="string"):
    rt = Runtime(out=lambda s: None)
    rt.run_source(f"{decl} r;\nr = {expr};", "s.s")
    return rt.globals["r"]


@pytest.mark.parametrize("expr, want", [
    ('strcat("a")', "a"), ('strcat("ab", "", "c", "de")', "abcde"),
    ('substr("hello", 1, 3)', "ell"), ('substr("hello", 3, 10)', "lo"),
    ('substr("hello", 9, 2)', ""), ('substr("hello", 0, 0)', ""),
    ('sprintf("%s=%5.2f|%-3d|%v", "x", 3.14159, 7, vec(1, 2, 3))', "x= 3.14|7  |(1, 2, 3)"),
    ('sprintf("plain")', "plain"),
])
def test_string_results(expr, want):
    assert value(expr) == want


@pytest.mark.parametrize("expr, want", [
    ('strcmp("abc", "abd")', -1.0), ('strcmp("b", "a")', 1.0), ('strcmp("x", "x")', 0.0),
    ('strcmp("", "a")', -1.0), ('strcmp("Z", "a")', -1.0), ('strcmp("é", "z")', 1.0),
    ('strlen("")', 0.0), ('strlen("héllo\\n")', 6.0),
    ('strindex("hello", "l")', 2.0), ('strindex("hello", "lo")', 3.0),
    ('strindex("hello", "z")', -1.0), ('strindex("hello", "")', 0.0),
    ('atof("3.5kg")', 3.5), ('atof("  -2.5e2 ")', -250.0), ('atof(".5")', 0.5),
    ('atof("kg")', 0.0), ('atof("")', 0.0), ('atof("1e")', 1.0), ('atof("+7")', 7.0),
])
def test_number_results(expr, want):
    assert value(expr, "real") == want


@settings(max_examples=100, deadline=None)
@given(st.text(max_size=20), st.integers(0, 25), st.integers(0, 25))
def test_substr_and_strindex_agree_with_slicing(s, i, n):
    assert S.substr(s, float(i), float(n)) == s[i:i + n]
    sub = s[i:i + n]
    assert S.strindex(s, sub) == float(s.find(sub))
    assert S.strcmp(s, sub) == float((s > sub) - (s < sub))


@pytest.mark.parametrize("expr, message", [
    ('substr("abc", -1, 2)', "substr: index -1 is negative"),
    ('substr("abc", 1, -2)', "substr: length -2 is negative"),
    ('substr("abc", 0.5, 2)', "substr: index 0.5 is not a whole number"),
])
def test_runtime_errors(expr, message):
    with pytest.raises(ScriptRuntimeError) as exc:
        value(expr)
    assert exc.value.message == message and exc.value.line == 2


def test_type_errors_are_compile_errors():
    with pytest.raises(ScriptSyntaxError, match="argument 1 of 'strlen' needs a string"):
        value("strlen(3)", "real")
    with pytest.raises(ScriptSyntaxError, match="'\\+' needs numbers, not a string"):
        value('"a" + "b"')


def test_a_doubling_loop_stops_at_16_mib():
    rt = Runtime(out=lambda s: None)
    with pytest.raises(ScriptRuntimeError) as exc:
        rt.run_source('string s;\ns = "ab";\nfor (i = 0; i < 40; i++)\n  s = strcat(s, s);',
                      "s.s")
    assert exc.value.line == 4
    assert "at most 16777216" in exc.value.message and "16 MiB" in exc.value.message
    assert len(rt.globals["s"]) == 2 ** 24          # exactly 16 MiB still fits
    with pytest.raises(ScriptRuntimeError, match="sprintf: the string would have"):
        rt.run_source('r = strlen(sprintf("%s%s%s", s, s, s));', "t.s")


def test_names_are_not_reserved():
    rt = Runtime(out=lambda s: None)
    rt.run_source("real strlen;\nfunction atof(real x) { return x * 2; }\n"
                  "strlen = 4;\nr = atof(strlen);", "s.s")
    assert rt.globals["r"] == 8.0
