"""The interface built-ins (builtins/ui.py) in the terminal interpreter: defaults,
--set values, declarations, errors. Pure: no bpy."""

from __future__ import annotations

import io
import re

import pytest

from conftest import ROOT
from script_addon import cli
from script_addon.builtins import ui
from script_addon.builtins.registry import BUILTINS
from script_addon.errors import ScriptError
from script_addon.runtime.interp import Runtime

UI = ("slider", "button", "menu", "textfield", "prompt", "locator")


def run(src, sets=None):
    out, err = io.StringIO(), io.StringIO()
    rt = Runtime(out=out.write, err=err.write, options={"set": dict(sets or {})})
    rt.run_source(src, "ui.s")
    return rt, out.getvalue(), err.getvalue()


def test_registered_in_the_ui_group():
    for name in UI:
        b = BUILTINS.get(name)
        assert b is not None and b.group == "ui" and b.doc, name
    assert BUILTINS.get("textfield").returns == "s"
    assert BUILTINS.get("slider").synopsis() == "slider(string, real, real, [real])"
    assert BUILTINS.get("locator").synopsis() == "locator(string, real)"


def test_defaults_without_set():
    _, out, _ = run('print("%g %g %g %s %g %g\\n", slider("s", 0, 10, 2.5), button("b"), '
                    'menu("m", "a|b|c"), textfield("f", "dflt"), locator("cursor", 1), '
                    'slider("lo", -3, 3));')
    assert out == "2.5 0 0 dflt 0 -3\n"


def test_set_values_override_defaults():
    _, out, _ = run('print("%g %g %g %s %g %g %g\\n", slider("s", 0, 10, 2), '
                    'menu("m", "a|b|c"), menu("n", "x | y"), textfield("f", "d"), '
                    'locator("cam", 0), locator("cam", 1), locator("cam", 2));',
                    {"s": "7.5", "m": "c", "n": "1", "f": "hello world", "cam": "1,2"})
    assert out == "7.5 2 1 hello world 1 2 0\n"


def test_slider_clamps_to_its_range():
    _, out, _ = run('print("%g %g\\n", slider("s", 0, 10, 2), slider("d", 0, 1, 5));',
                    {"s": "99"})
    assert out == "10 1\n"


def test_button_set_is_pressed_once_in_a_play():
    src = """
    script poll() { if (button("go")) print("pressed at %g\\n", t); if (t == 3) stop; }
    play poll();
    """
    _, out, _ = run(src, {"go": "1"})
    assert out == "pressed at 0\n"
    _, out, _ = run(src, {"go": "0"})
    assert out == ""
    _, out, _ = run(src)
    assert out == ""


def test_controls_are_declared_in_order():
    rt, _, _ = run('slider("speed", 1, 5, 2); menu("shape", "ball|cube"); button("go"); '
                   'textfield("who", "me"); locator("cursor", 0);')
    assert list(rt.controls) == ["speed", "shape", "go", "who", "cursor"]
    speed = rt.controls["speed"]
    assert (speed.kind, speed.min, speed.max, speed.default) == ("slider", 1.0, 5.0, 2.0)
    assert rt.controls["shape"].items == ("ball", "cube")
    assert rt.controls["who"].default == "me"
    assert isinstance(rt.ui, ui.TerminalUI)


def test_prompt_goes_to_the_error_stream_once_per_change():
    src = """
    script ask() { prompt("frame %g of %d", floor(t / 2), 2); if (t == 3) stop; }
    play ask();
    """
    _, out, err = run(src)
    assert out == ""
    assert err == "frame 0 of 2\nframe 1 of 2\n"
    _, _, err = run('print("%g\\n", prompt("ready"));')
    assert err == "ready\n"


@pytest.mark.parametrize("src, sets, message", [
    ('slider("s", 5, 1);', {}, "minimum 5 is above maximum 1"),
    ('slider("s", 0, 1);', {"s": "fast"}, "--set s=fast: slider 's' needs a number"),
    ('menu("m", "a||b");', {}, "menu items must be words separated by '|'"),
    ('menu("m", "");', {}, "menu items must be words"),
    ('menu("m", "a|b");', {"m": "c"}, "menu 'm' has no item 'c'"),
    ('menu("m", "a|b");', {"m": "2"}, "choice 2 is not an item index 0 to 1"),
    ('slider("x", 0, 1); menu("x", "a|b");', {}, "control 'x' is a slider, it cannot "
                                                 "also be a menu"),
    ('button("");', {}, "a control needs a name"),
    ('locator("cursor", 3);', {}, "locator coordinate must be 0, 1 or 2, not 3"),
    ('locator("cursor", 0.5);', {}, "locator coordinate must be 0, 1 or 2"),
    ('locator("c", 0);', {"c": "1,2,3,4"}, "a locator takes up to three numbers"),
    ('button("go");', {"go": "yes"}, "--set go=yes: button 'go' needs a number"),
])
def test_mistakes_are_script_errors_at_the_call(src, sets, message):
    with pytest.raises(ScriptError) as info:
        run(src, sets)
    text = info.value.format()
    assert text.startswith("ui.s:1:"), text
    assert message in text
    assert "Traceback" not in text


def test_wrong_argument_types_are_compile_errors():
    with pytest.raises(ScriptError, match="ui.s:1"):
        run('slider(1, 2, 3);')


def test_terminal_interpreter_set_option(tmp_path):
    prog = tmp_path / "p.s"
    prog.write_text('print("%g %s\\n", slider("speed", 0, 10, 1), textfield("name", "x"));\n')
    out, err = io.StringIO(), io.StringIO()
    code = cli.main(["--set", "speed=4", "--set", "name=a=b", str(prog)], stdout=out,
                    stderr=err)
    assert code == 0, err.getvalue()
    assert out.getvalue() == "4 a=b\n"
    code = cli.main(["--set", "speed=oops", str(prog)], stdout=io.StringIO(), stderr=err)
    assert code == 1
    assert re.search(r"p\.s:1:\d+: error: --set speed=oops", err.getvalue())


def test_a_host_can_supply_the_values():
    class Host(ui.TerminalUI):
        def number(self, control):
            return 42.0

        def locator(self, name):
            return (1.0, 2.0, 3.0)

    old = ui.HOST
    ui.HOST = Host
    try:
        _, out, _ = run('print("%g %g\\n", slider("s", 0, 100), locator("anything", 2));')
    finally:
        ui.HOST = old
    assert out == "42 3\n"


def _documented_synopses():
    heads = set()
    for name in ("builtins.md", "ui.md"):
        path = ROOT / "docs" / name
        if path.is_file():
            heads |= set(re.findall(r"^### `([^`]+)`\s*$", path.read_text(), re.M))
    return heads


def test_every_ui_builtin_is_documented():
    heads = _documented_synopses()
    missing = [b.synopsis() for b in BUILTINS if b.group == "ui" and b.synopsis() not in heads]
    assert not missing, missing
