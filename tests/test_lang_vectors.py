"""Vectors (SPEC §14, issue 12 point 1): type, vec, components, operators, by value,
dot cross norm unit dist, %v, a vector for three reals, getobjv."""

from __future__ import annotations

import math

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from script_addon.errors import ScriptRuntimeError, ScriptSyntaxError
from script_addon.runtime.interp import Runtime


def run(src, rt=None):
    out = []
    rt = rt or Runtime(out=out.append, options={"path": []})
    rt._out = out.append
    rt.run_source(src, "v.s")
    return "".join(out), rt


def printed(src):
    return run(src)[0]


def compile_error(src):
    with pytest.raises(ScriptSyntaxError) as exc:
        run(src)
    return exc.value


def test_declaration_starts_at_zero_and_vec_makes_one():
    out, rt = run('vector v, w = vec(1, 2, 3);\nprint("%v %v\\n", v, w);')
    assert out == "(0, 0, 0) (1, 2, 3)\n"
    assert rt.globals["w"] == (1.0, 2.0, 3.0)
    assert all(type(c) is float for c in rt.globals["w"])


def test_components_read_and_assign_on_variables_elements_and_call_results():
    out = printed('''
vector v, p[3];
function f() { return vec(7, 8, 9); }
v = vec(1, 2, 3);
v.y = 20; v.z += 1; v.x++;
p[2] = v; p[2].x = -1; p[1].z -= 4; ++p[1].y;
print("%v %v %v %g %g\\n", v, p[2], p[1], f().y, vec(4, 5, 6).z);
''')
    assert out == "(2, 20, 4) (-1, 20, 4) (0, 1, -4) 8 6\n"


def test_component_expressions_give_the_assigned_value():
    out = printed('vector v;\nx = (v.y = 3) + (v.x += 2);\ny = v.z++;\n'
                  'print("%g %g %v\\n", x, y, v);')
    assert out == "5 0 (2, 3, 1)\n"


@settings(max_examples=60, deadline=None)
@given(st.lists(st.floats(-1e3, 1e3), min_size=7, max_size=7))
def test_operators_against_componentwise_arithmetic(xs):
    a, b, s = xs[0:3], xs[3:6], xs[6]
    src = (f"vector a, b;\na = vec({a[0]!r}, {a[1]!r}, {a[2]!r});\n"
           f"b = vec({b[0]!r}, {b[1]!r}, {b[2]!r});\ns = {s!r};\n"
           "r1 = a + b; r2 = a - b; r3 = -a; r4 = a * s; r5 = s * a;\n")
    src = src.replace("r1 =", "vector r1, r2, r3, r4, r5, r6;\nr1 =")
    if s != 0:
        src += "r6 = a / s;\n"
    _, rt = run(src)
    g = rt.globals
    assert g["r1"] == tuple(x + y for x, y in zip(a, b))
    assert g["r2"] == tuple(x - y for x, y in zip(a, b))
    assert g["r3"] == tuple(-x for x in a)
    assert g["r4"] == tuple(x * s for x in a)
    assert g["r5"] == tuple(s * x for x in a)
    if s != 0:
        assert g["r6"] == tuple(x / s for x in a)


def test_compound_assignments_and_equality():
    out = printed('''
vector v, w;
v = vec(1, 2, 3); w = v;
v += vec(1, 1, 1); v -= vec(0, 0, 1); v *= 2; v /= 4;
print("%v %g %g %g %g\\n", v, v == vec(1, 1.5, 1.5), v != w, w == vec(1, 2, 3), w != w);
''')
    assert out == "(1, 1.5, 1.5) 1 1 1 0\n"


def test_operands_are_evaluated_once_and_left_to_right():
    out = printed('''
real n;
function f(real k) { n = n * 10 + k; return vec(k, k, k); }
vector v;
v = f(1) + f(2) * 3;
print("%v %g\\n", v, n);
''')
    assert out == "(7, 7, 7) 12\n"


@pytest.mark.parametrize("src, message", [
    ("vector v, w; v = v * w;", "'*' of two vectors is not defined: use dot(a, b) or cross(a, b)"),
    ("vector v; x = v < v;", "'<' needs numbers, not a vector"),
    ("vector v; v = v + 1;", "'+' needs two vectors or two numbers, not a vector and a number"),
    ("vector v; v = 1 - v;", "'-' needs two vectors or two numbers, not a number and a vector"),
    ("vector v; v = 2 / v;", "'/' needs a vector on the left and a number on the right"),
    ("vector v; v = v % 2;", "'%' needs numbers, not a vector"),
    ("vector v; x = !v;", "'!' needs a number, not a vector"),
    ("vector v; if (v) x = 1;", "a condition needs a number, not a vector"),
    ("vector v; x = v ^ 2;", "'^' needs numbers, not a vector"),
    ("vector v; v %= 2;", "'%=' is not defined for vectors"),
    ("vector v; v *= v;", "'*=' needs numbers, not a vector"),
    ("vector v; x = v;", "'x' needs a number, not a vector"),
    ("vector v; v = 3;", "'v' needs a vector, not a number"),
    ("real r; x = r.x;", "'.x' needs a vector, not a number"),
    ("vector v; v.w = 1;", "a vector has the components x, y and z, not 'w'"),
    ("vector v; v++;", "'++' needs a number, but 'v' is a vector"),
    ("string s; vector v; x = s == v;", "cannot compare a string with a vector"),
    ("function f() { return vec(1,2,3); } f().x = 2;", "not a call's result"),
    ("x = sin(vec(1, 2, 3));", "argument 1 of 'sin' needs a number, not a vector"),
])
def test_misuse_is_a_compile_error_naming_script_types(src, message):
    err = compile_error(src)
    assert message in err.message
    assert "tuple" not in err.message and "Python" not in err.message


def test_pass_and_return_by_value():
    out = printed('''
vector v;
function f(vector w) { w.x = 100; w += vec(1, 1, 1); return w; }
script s(vector w;) { w.z = t; if (t == 2) { print("%v %v\\n", w, v); stop; } }
v = vec(1, 2, 3);
print("%v %v\\n", f(v), v);
play s(v);
''')
    assert out == "(101, 3, 4) (1, 2, 3)\n(1, 2, 2) (1, 2, 3)\n"


def test_vector_builtins():
    out = printed('''
vector a, b;
a = vec(1, 2, 3); b = vec(-2, 0, 4);
print("%g %v %g %g %.4v\\n", dot(a, b), cross(a, b), norm(vec(2, 3, 6)), dist(a, b), unit(a));
''')
    assert out == ("10 (8, -10, 4) 7 %g (%.4g, %.4g, %.4g)\n"
                   % (math.sqrt(9 + 4 + 1), 1 / math.sqrt(14), 2 / math.sqrt(14),
                      3 / math.sqrt(14)))
    with pytest.raises(ScriptRuntimeError) as exc:
        run("vector z;\nz = unit(z);")
    assert exc.value.line == 2 and "zero vector" in exc.value.message


def test_percent_v_in_print_and_sprintf():
    out = printed('''
vector v;
v = vec(1 / 3, -2, 1e10);
print("%v|%.2v|%8.3v|%s\\n", v, v, vec(1, 2, 3), v);
''')
    assert out == ("(0.333333, -2, 1e+10)|(0.33, -2, 1e+10)|(       1,        2,        3)|"
                   "(0.333333, -2, 1e+10)\n")
    _, rt = run('string s; s = sprintf("<%.1v>", vec(0.25, 2, 3));')
    assert rt.globals["s"] == "<(0.2, 2, 3)>"
    with pytest.raises(ScriptRuntimeError, match="not a vector"):
        run('vector v; print("%g", v);')
    with pytest.raises(ScriptRuntimeError, match="needs a vector"):
        run('print("%v", 1);')


def test_a_vector_stands_for_three_reals_in_builtins():
    out, rt = run('''
vector p;
track trk;
p = vec(1, 2, 3);
tkinsert(trk, 4, p);
print("%g %g\\n", tkget(trk, 4, 2), max(p));
print("%g %g\\n", pscollision(0, 0, 1, 0, vec(0, 0, 5), vec(0, 0, -5), 1),
      pscollision(0, 0, 1, 0, 0, 0, 5, 0, 0, -5, 1));
lookat(vec(10, 10, 10), vec(0, 0, 0), 0);
''')
    assert out == "3 3\n0.4 0.4\n"
    err = compile_error("vector v; x = atan2(v);")
    assert "needs a number, not a vector" in err.message
    err = compile_error("vector v; x = pscollision(0, 0, 1, 0, v, v, 1, 2);")
    assert "takes 11 arguments, not 12 (a vector counts as three)" in err.message


def test_setobj_and_getobjv_with_vectors(tmp_path):
    (tmp_path / "t.shp").write_text("shp\n4 1\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 1 2\n")
    (tmp_path / "t.prm").write_text("shape t.shp\n")
    out, rt = run(f'''
ldobj("t");
groupobj("j", "t");
setobj("j", "pxyz", vec(10, 0, 0));
setobj("j", "rz", PI / 2);
setobj("t", "pxyz", vec(1, 2, 3));
setobj("t", "color", vec(0.5, 0.25, 1));
print("%v %v %.6v %v\\n", getobjv("t", "pxyz"), getobjv("t", "color"),
      getobjv("t", "wpxyz"), getobjv("j", "sxyz"));
''', Runtime(options={"path": [str(tmp_path)]}))
    assert out == "(1, 2, 3) (0.5, 0.25, 1) (8, 1, 3) (1, 1, 1)\n"
    with pytest.raises(ScriptRuntimeError, match="getobjv returns a vector"):
        run('vector v;\nv = getobjv("t", "px");', rt)


def test_new_builtin_names_are_not_reserved():
    out = printed('''
real dot, dist;
function norm(real a) { return a * 2; }
function f(real unit) { return unit + 1; }
dot = 3; dist = 4;
len = 7;
print("%g %g %g %g %g\\n", dot, dist, norm(5), f(1), len);
''')
    assert out == "3 4 10 2 7\n"
    err = compile_error("real dot;\nx = dot(vec(1,0,0), vec(1,0,0));")
    assert "'dot' is a variable, not a function" in err.message
    # reserved ones stay reserved
    assert "cannot be redefined" in compile_error("real sin;").message


@pytest.mark.parametrize("name", ["objattr", "objcollision", "colnormal", "sscollision",
                                  "ikchain", "scale", "plot", "dial", "selection", "vbar",
                                  "textlabel", "enable_area"])
def test_the_new_object_and_interface_built_ins_are_not_reserved_either(name):
    """Built-ins added after the thesis (§17, §3.3) never break an older program
    that uses their names."""
    out = []
    rt = Runtime(out=out.append)
    rt.run_source(f"real {name};\n{name} = 2;\nfunction f(real {name}) {{ return {name} + 1; }}\n"
                  f'print("%g %g\\n", {name}, f(4));\n', "old.s")
    assert "".join(out) == "2 5\n"
