"""Script as a language of Blender's Python Console (bridge/console.py), driven
through Blender's own console operators in a Console area of the window."""

from __future__ import annotations

import sys

import bpy
import pytest

from script_addon.bridge import console as C
from script_addon.bridge import session as S
from test_panel_text import Layout, new_text, text_editor

pytestmark = pytest.mark.bpy


@pytest.fixture
def console(addon):
    """A Console area switched to Script; returns its temp_override kwargs."""
    window = bpy.context.window_manager.windows[0]
    area = window.screen.areas[1]
    area.type = "CONSOLE"
    space = area.spaces.active
    region = next(r for r in area.regions if r.type == "WINDOW")
    ctx = {"window": window, "area": area, "region": region, "space_data": space}
    with bpy.context.temp_override(**ctx):
        assert bpy.ops.console.language(language="script") == {"FINISHED"}
    assert space.language == "script"
    return ctx


def type_line(ctx, line):
    space = ctx["space_data"]
    before = len(space.scrollback)
    with bpy.context.temp_override(**ctx):
        bpy.ops.console.insert(text=line)
        assert bpy.ops.console.execute(interactive=True) == {"FINISHED"}
    return [(s.type, s.body) for s in list(space.scrollback)[before:]]


def test_language_module_is_offered_by_the_console(addon):
    for name in C.MODULE_NAMES:
        assert sys.modules[name] is C
    # the header's Languages menu lists console_* modules with execute()
    layout = Layout()
    menu = bpy.types.CONSOLE_MT_language
    import types
    menu.draw(types.SimpleNamespace(layout=layout), bpy.context)
    offered = [e[3].values.get("language") for e in layout.log if e[0] == "operator"]
    assert "script" in offered


def test_banner_and_prompt(console):
    assert C.CONSOLE_KEY not in S.SESSIONS     # made at the first statement only
    space = console["space_data"]
    bodies = [s.body for s in space.scrollback]
    assert bodies[0].startswith("Script, the animation language")
    assert "console session of its own" in bodies[1]
    assert space.prompt == C.PROMPT


def test_statements_run_one_at_a_time_and_definitions_accumulate(console):
    assert type_line(console, "real x = 3;") == [("INPUT", "script> real x = 3;")]
    assert type_line(console, "function sq(real a)") == [("INPUT", "script> function sq(real a)")]
    assert console["space_data"].prompt == C.MORE          # continuation
    assert type_line(console, "{ return a * a; }") == [("INPUT", "...> { return a * a; }")]
    assert console["space_data"].prompt == C.PROMPT
    out = type_line(console, 'print("%g\\n", sq(x) + 1);')
    assert out[1:] == [("OUTPUT", "10")]


def test_errors_are_shown_and_the_session_goes_on(console):
    type_line(console, "real x = 2;")
    out = type_line(console, "x = x / 0;")
    assert out[1] == ("ERROR", "<console>:2:7: error: division by zero")
    assert out[2:] == [("ERROR", "    x = x / 0;"), ("ERROR", "    " + " " * 6 + "^")]
    out = type_line(console, "x = ;")
    assert out[1][0] == "ERROR" and "<console>:3:5: error: syntax error" in out[1][1]
    out = type_line(console, 'print("x is %g\\n", x);')
    assert out[1:] == [("OUTPUT", "x is 2")]
    # an error inside a function typed earlier points at its own line
    type_line(console, "function bad() { return sqrt(-1); }")
    out = type_line(console, "bad();")
    assert out[1][1].startswith("<console>:4:25: error: math domain error")
    assert out[2] == ("ERROR", "    function bad() { return sqrt(-1); }")


def test_play_binds_to_the_timeline_from_frame_start(console):
    scene = bpy.context.scene
    scene.frame_set(3)
    type_line(console, "real n;")
    type_line(console, 'script tick() { n = n + 1; print("tick %g\\n", t); }')
    out = type_line(console, "play tick();")
    # started at frame_start: the cycles up to the current frame ran and printed
    assert out[1:] == [("OUTPUT", "tick 0"), ("OUTPUT", "tick 1"), ("OUTPUT", "tick 2")]
    sess = S.SESSIONS[C.CONSOLE_KEY]
    assert sess.rt.globals["n"] == 3.0
    scene.frame_set(10)
    assert sess.rt.globals["n"] == 10.0
    scene.frame_set(2)                      # scrubbing keeps the play
    assert sess.rt.globals["n"] == 2.0
    # a statement changes the top level: the timeline is computed from it again
    out = type_line(console, "n = 100;")
    assert out[1:] == []                    # frames already shown are not printed again
    assert sess.rt.globals["n"] == 102.0
    out = type_line(console, 'print("n=%g\\n", n);')
    assert out[1:] == [("OUTPUT", "n=100")]  # statements run at the top level


def test_console_uses_the_session_of_the_text_in_the_editor(console):
    scene = bpy.context.scene
    text = new_text("prog.s", "real speed = 4;\nscript s() { }\nplay s();\n")
    window = console["window"]
    editor = text_editor(text)                  # area 0 of the same window
    assert editor["window"] == window
    with bpy.context.temp_override(**editor):
        bpy.ops.script_anim.run_text()
    sess = S.SESSIONS["prog.s"]
    out = type_line(console, 'print("%g\\n", speed);')
    assert out[1:] == [("OUTPUT", "4")]
    type_line(console, "speed = 9;")
    assert sess.rt.globals["speed"] == 9.0
    assert C.CONSOLE_KEY not in S.SESSIONS     # no console session was needed
    with bpy.context.temp_override(**console):
        assert C.target_session(bpy.context) is sess
    # the text's binding survives the console statement
    assert scene[S.PROP_SESSIONS]["prog.s"]["bound"] == 1


def test_autocomplete(console):
    space = console["space_data"]
    type_line(console, "real velocity;")
    with bpy.context.temp_override(**console):
        bpy.ops.console.insert(text="velo")
        assert bpy.ops.console.autocomplete() == {"FINISHED"}
    assert space.history[-1].body == "velocity"
    with bpy.context.temp_override(**console):
        bpy.ops.console.clear_line()
        bpy.ops.console.insert(text="tk")
        bpy.ops.console.autocomplete()
    listed = space.scrollback[-1].body.split()
    assert {"tkload", "tksave", "tkinsert", "tkptr"} <= set(listed)


def test_unregister_removes_the_language_and_gives_consoles_back(addon_module, empty_scene):
    addon_module.register()
    assert "console_script" in sys.modules
    window = bpy.context.window_manager.windows[0]
    area = window.screen.areas[1]
    area.type = "CONSOLE"
    area.spaces.active.language = "script"
    addon_module.unregister()
    assert "console_script" not in sys.modules and "_console_script" not in sys.modules
    assert area.spaces.active.language == "python"
