"""print's C printf formatting, checked against the C library's own snprintf."""

from __future__ import annotations

import ctypes
import ctypes.util
import itertools
import math

import pytest

from script_addon.errors import ScriptRuntimeError
from script_addon.runtime.interp import Runtime
from script_addon.builtins.printf import format_c

_libc = ctypes.CDLL(ctypes.util.find_library("c") or None)
_libc.snprintf.restype = ctypes.c_int


def c_printf(fmt, arg):
    """What C prints: numbers are passed as C would see them after the conversion."""
    buf = ctypes.create_string_buffer(8192)
    conv = fmt[-1]
    if conv in "di":
        carg = ctypes.c_int(int(arg))
    elif conv in "ouxX":
        carg = ctypes.c_uint(int(arg) & 0xFFFFFFFF)
    elif conv == "c":
        carg = ctypes.c_int(int(arg))
    elif conv == "s":
        carg = ctypes.c_char_p(arg.encode())
    else:
        carg = ctypes.c_double(arg)
    n = _libc.snprintf(buf, len(buf), fmt.encode(), carg)
    assert 0 <= n < len(buf)
    return buf.value.decode()


FLAGS = ["", "-", "+", " ", "#", "0", "-0", "+0", "#0", "-#", "+ ", " 0", "-+#0"]
WIDTHS = ["", "1", "6", "12"]
PRECISIONS = ["", ".", ".0", ".1", ".3", ".8"]
INTS = [0.0, 1.0, -1.0, 7.0, 8.0, 255.0, -255.0, 4095.0, 123456.0, 2147483647.0,
        -2147483648.0, 3.99, -3.99]
FLOATS = [0.0, -0.0, 1.0, -1.5, 0.5, 2.5, 123.456, 1e-5, 1e10, 1e100, -3.14159e-10, 1e16,
          0.0001, 99999.95, 5e-324, 1.7976931348623157e308, math.pi, -math.e]
SPECIALS = [math.inf, -math.inf, math.nan]


def _specs(convs, precisions=PRECISIONS):
    for fl, w, p, conv in itertools.product(FLAGS, WIDTHS, precisions, convs):
        yield "%" + fl + w + p + conv


@pytest.mark.parametrize("conv", list("dioxXu"))
def test_integer_conversions_match_c(conv):
    bad = [(spec, v, format_c(spec, (v,)), c_printf(spec, v))
           for spec in _specs(conv) for v in INTS
           if format_c(spec, (v,)) != c_printf(spec, v)]
    assert bad == []


@pytest.mark.parametrize("conv", list("feEgG"))
def test_float_conversions_match_c(conv):
    bad = [(spec, v, format_c(spec, (v,)), c_printf(spec, v))
           for spec in _specs(conv) for v in FLOATS + SPECIALS
           if format_c(spec, (v,)) != c_printf(spec, v)]
    assert bad == []


def test_string_conversion_matches_c():
    values = ["", "a", "hello world", "tab\there", "100%"]
    bad = [(spec, v, format_c(spec, (v,)), c_printf(spec, v))
           for spec in _specs("s") for v in values
           if format_c(spec, (v,)) != c_printf(spec, v)]
    assert bad == []


def test_char_conversion_matches_c():
    bad = [(spec, v, format_c(spec, (v,)), c_printf(spec, v))
           for spec in _specs("c", [""]) for v in [65.0, 97.0, 48.0, 126.0, 32.0]
           if format_c(spec, (v,)) != c_printf(spec, v)]
    assert bad == []


@pytest.mark.parametrize("fmt, args, want", [
    ("%%", (), "%"),
    ("100%% sure", (), "100% sure"),
    ("%d%%", (50.0,), "50%"),
    ("[%5d|%-5d|%05d]", (42.0, 42.0, 42.0), "[   42|42   |00042]"),
    ("%d %i", (3.99, -3.99), "3 -3"),            # truncation toward zero, as (int) in C
    ("%x %X %o", (255.0, 255.0, 8.0), "ff FF 10"),
    ("%#x %#o %#X", (255.0, 8.0, 0.0), "0xff 010 0"),
    ("%x", (-1.0,), "ffffffff"),                 # the unsigned view of a negative int
    ("%.0d|%.0x|%#.0o", (0.0, 0.0, 0.0), "||0"),
    ("%.3d", (5.0,), "005"),
    ("%f %e %g", (1.5, 1.5, 1.5), "1.500000 1.500000e+00 1.5"),
    ("%.2f %.3e %.4g", (math.pi,) * 3, "3.14 3.142e+00 3.142"),
    ("%g %g %g", (1e-5, 123456789.0, 100000.0), "1e-05 1.23457e+08 100000"),
    ("%#g %#.0f", (1.0, 2.0), "1.00000 2."),
    ("%+.1f % .1f", (2.0, 2.0), "+2.0  2.0"),
    ("%f %f %f", (math.inf, -math.inf, math.nan), "inf -inf nan"),
    ("%05f", (math.inf,), "  inf"),
    ("%s|%10s|%-10s|%.2s", ("abc",) * 4, "abc|       abc|abc       |ab"),
    ("%s", (2.5,), "2.5"),                       # a number given to %s prints as %g
    ("%c%c%c", (83.0, "cript", 33.0), "Sc!"),    # %c of a string: its first character
    ("%ld %lf %lu %hd %lld %Lf", (1.0, 2.0, 3.0, 4.0, 5.0, 6.0),
     "1 2.000000 3 4 5 6.000000"),               # C length modifiers are accepted
    ("%.f|%.e", (2.5, 2.5), "2|2e+00"),           # "." alone means precision 0
    ("no conversions\n", (), "no conversions\n"),
    ("%d", (1.0, 2.0, 3.0), "1"),                 # extra arguments are ignored
    ("%5.1f|%-8.3e|%+d", (3.14159, 31415.9, 7.0), "  3.1|3.142e+04|+7"),
])
def test_examples(fmt, args, want):
    assert format_c(fmt, args) == want


@pytest.mark.parametrize("fmt, args, message", [
    ("%d %d", (1.0,), "print: too few arguments for format '%d %d'"),
    ("%q", (1.0,), "bad conversion in print format at '%q'"),
    ("%q and %d", (1.0,), "bad conversion in print format at '%q and '"),
    ("50%", (), "bad conversion in print format at '%'"),
    ("%*d", (1.0, 2.0), "bad conversion in print format at '%*d'"),
    ("%d", ("text",), "print: %d needs a number, not a string"),
    ("%f", ("text",), "print: %f needs a number, not a string"),
    ("%200000d", (1.0,), "print: field width or precision 200000 is too large (at most 100000)"),
    ("%.200000f", (1.0,), "print: field width or precision 200000 is too large (at most 100000)"),
])
def test_errors(fmt, args, message):
    with pytest.raises(ScriptRuntimeError) as exc:
        format_c(fmt, args)
    assert exc.value.message == message


def test_print_builtin_from_script():
    out = []
    rt = Runtime(out=out.append)
    rt.run_source('string who = "Script"; real n = 3;\n'
                  'print("%s has %d %s, %5.2f%%\\n", who, n, "parts", 12.345);\n'
                  'print("no newline");', "p.s")
    assert "".join(out) == "Script has 3 parts, 12.35%\nno newline"


def test_print_error_is_located_at_the_call():
    rt = Runtime(out=lambda s: None)
    with pytest.raises(ScriptRuntimeError) as exc:
        rt.run_source('x = 1;\n  print("%d and %d\\n", x);', "p.s")
    assert (exc.value.line, exc.value.col) == (2, 3)
    assert exc.value.message.startswith("print: too few arguments")


def test_print_returns_zero():
    rt = Runtime(out=lambda s: None)
    rt.run_source('x = print("") + 1;', "p.s")
    assert rt.globals["x"] == 1.0
