"""The Text Editor's Script tab: Run, Stop, Rewind, Reset, the log, errors that
move the text cursor, the events panel, and drawing the panels.

The panels are drawn into :class:`Layout`, a recorder that stands in for the
UILayout Blender passes to ``draw()`` (which only exists while a window
draws); it checks every property, operator and icon against the real RNA of
the running bpy, so a typo in a panel fails here.
"""

from __future__ import annotations

import os
import types

import bpy
import pytest

from conftest import ROOT
from script_addon.bridge import session as S

pytestmark = pytest.mark.bpy


# --------------------------------------------------------------- helpers
ICONS = set(bpy.types.UILayout.bl_rna.functions["label"].parameters["icon"].enum_items.keys())


class _OpProps:
    def __init__(self, idname, props):
        object.__setattr__(self, "_idname", idname)
        object.__setattr__(self, "_props", props)
        object.__setattr__(self, "values", {})

    def __setattr__(self, name, value):
        assert name in self._props, f"{self._idname} has no property {name!r}"
        self.values[name] = value


class Layout:
    """Records what a panel draws, checking it against the real RNA."""

    def __init__(self, log=None):
        self.log = [] if log is None else log
        self.alert = False
        self.enabled = True
        self.scale_y = 1.0
        self.use_property_split = False

    def _child(self, *args, **kw):
        return Layout(self.log)

    row = column = box = split = _child

    def separator(self, factor=1.0):
        self.log.append(("separator", factor))

    def _icon(self, icon):
        assert icon in ICONS, f"unknown icon {icon!r}"

    @staticmethod
    def _params(fn, kw):
        known = bpy.types.UILayout.bl_rna.functions[fn].parameters.keys()
        assert not set(kw) - set(known), f"UILayout.{fn} has no {set(kw) - set(known)}"

    def label(self, text="", icon="NONE", **kw):
        self._icon(icon)
        self._params("label", kw)
        self.log.append(("label", text, self.alert))

    def prop(self, data, prop, text=None, icon="NONE", **_kw):
        self._icon(icon)
        self._params("prop", _kw)
        assert prop in data.bl_rna.properties, f"{data!r} has no property {prop!r}"
        getattr(data, prop)
        self.log.append(("prop", prop, text))

    def operator(self, idname, text=None, icon="NONE", **_kw):
        self._icon(icon)
        self._params("operator", _kw)
        module, _, name = idname.partition(".")
        assert name in dir(getattr(bpy.ops, module)), f"operator {idname} is not registered"
        props = getattr(getattr(bpy.ops, module), name).get_rna_type().properties.keys()
        op = _OpProps(idname, props)
        self.log.append(("operator", idname, text, op))
        return op

    def texts(self, kind="label"):
        return [entry[1 if kind != "label" else 1] for entry in self.log if entry[0] == kind]


def draw(panel_cls, context):
    layout = Layout()
    panel_cls.draw(types.SimpleNamespace(layout=layout), context)
    return layout


def text_editor(text):
    """A Text Editor area of the window showing ``text``: temp_override kwargs."""
    window = bpy.context.window_manager.windows[0]
    area = window.screen.areas[0]
    area.type = "TEXT_EDITOR"
    space = area.spaces.active
    space.text = text
    region = next(r for r in area.regions if r.type == "WINDOW")
    return {"window": window, "area": area, "region": region, "space_data": space}


def new_text(name, source):
    text = bpy.data.texts.new(name)
    text.from_string(source)
    return text


COUNT = """real total;
script count(real n;)
{
    total = total + t;
    print("t=%g\\n", t);
    if (intr()) stop;
    if (t == n - 1) stop;
}
print("hello %d\\n", 5);
play count(50);
"""


@pytest.fixture
def panels(addon):
    return addon.panels.text


# ----------------------------------------------------------------- tests
def test_run_button_runs_the_edited_text_and_binds_its_plays(addon, panels):
    scene = bpy.context.scene
    text = new_text("count.s", COUNT)
    with bpy.context.temp_override(**text_editor(text)):
        assert bpy.ops.script_anim.run_text() == {"FINISHED"}
    sess = S.SESSIONS["count.s"]
    assert panels.log_tail(sess) == ["hello 5", "t=0"]
    assert panels.status_lines(sess, scene)[0].startswith("Play 1 of the program running, "
                                                          "frame 1")
    scene.frame_set(4)
    assert panels.log_tail(sess)[-1] == "t=3"
    assert panels.log_tail(sess, 2) == ["t=2", "t=3"]


def test_the_status_counts_the_programs_plays_across_seeks(addon, panels):
    scene = bpy.context.scene
    scene.frame_set(1)
    text = new_text("three.s", "script s() { if (t == 4) stop; }\n"
                               "for (i = 0; i < 3; i++) play s();\nprint(\"end\\n\");\n")
    sess = S.run_text(text, scene)
    for frame, line in ((2, "Play 1 of the program running, frame 2 (cycle 2)"),
                        (8, "Play 2 of the program running, frame 8 (cycle 8)"),
                        (13, "Play 3 of the program running, frame 13 (cycle 13)"),
                        (4, "Play 1 of the program running, frame 4 (cycle 4)"),
                        (30, "Play 3 of the program has stopped, frame 30 (cycle 30)")):
        scene.frame_set(frame)
        assert sess.error is None
        assert panels.status_lines(sess, scene)[0] == line


def test_running_again_replaces_the_previous_run(addon):
    scene = bpy.context.scene
    text = new_text("obj.s", 'ldobj("cube"); script s() { setobj("cube", "px", t); }\n'
                             'play s();\n')
    settings = {"options": {"path": [os.fspath(ROOT / "samples" / "data")]}}
    first = S.run_text(text, scene, **settings)
    n_objects = len(bpy.data.objects)
    scene.frame_set(5)
    second = S.run_text(text, scene, **settings)
    assert S.SESSIONS["obj.s"] is second and second is not first
    assert first.roots == []                   # the old run is unbound
    assert len(bpy.data.objects) == n_objects  # its objects are reused, not copied
    assert [s.key for s in S.sessions_of(scene)] == ["obj.s"]
    scene.frame_set(7)
    assert second.world.getobj("cube", "px") == 6.0


def test_error_moves_the_cursor_and_is_reported(addon, panels):
    scene = bpy.context.scene
    text = new_text("bad.s", "real x;\nx = 1;\nx = x + undefined_thing(2);\n")
    with bpy.context.temp_override(**text_editor(text)):
        with pytest.raises(RuntimeError, match=r"bad\.s:3:\d+: error: .*undefined_thing"):
            bpy.ops.script_anim.run_text()
    assert text.current_line_index == 2
    assert text.current_character == text.lines[2].body.index("undefined_thing")
    sess = S.SESSIONS["bad.s"]
    assert sess.error is not None
    assert panels.status_lines(sess, scene) == ["Stopped by an error"]
    with bpy.context.temp_override(**text_editor(text)):
        layout = draw(panels.TEXT_PT_script_run, bpy.context)
    alerts = [e[1] for e in layout.log if e[0] == "label" and e[2]]
    assert alerts and alerts[0].startswith("bad.s:3:")
    assert any("^" in line for line in alerts)


def test_runtime_error_in_a_cycle_points_into_the_text(addon):
    text = new_text("div.s", "script d()\n    real q;\n{\n    q = 1 / (t - 3);\n}\nplay d();\n")
    scene = bpy.context.scene
    with bpy.context.temp_override(**text_editor(text)):
        bpy.ops.script_anim.run_text()
        scene.frame_set(10)
        sess = S.SESSIONS["div.s"]
        assert sess.error is not None and "division by zero" in sess.error.message
        # run again from the panel: the error is reported and the cursor moves
        with pytest.raises(RuntimeError, match="division by zero"):
            bpy.ops.script_anim.run_text()
    assert text.current_line_index == 3
    assert "in script d, t=3" in S.SESSIONS["div.s"].error.format()


def test_error_in_another_file_does_not_move_the_cursor(addon):
    text = new_text("data.s", 'real a;\n\nldobj("no_such_file");\n')
    text.cursor_set(0, character=0)
    with bpy.context.temp_override(**text_editor(text)):
        with pytest.raises(RuntimeError, match="no_such_file"):
            bpy.ops.script_anim.run_text()
    # the error is located in data.s (the ldobj call), so the cursor moves there
    assert text.current_line_index == 2
    from script_addon.errors import ScriptError
    other = ScriptError("bad", "arm.obj", 4, 2)
    assert addon.operators.run.jump_to_error(text, other) is False


def test_stop_makes_interrupt_true(addon, panels):
    scene = bpy.context.scene
    text = new_text("count.s", COUNT)
    with bpy.context.temp_override(**text_editor(text)):
        bpy.ops.script_anim.run_text()
        scene.frame_set(3)
        assert bpy.ops.script_anim.stop() == {"FINISHED"}
    sess = S.SESSIONS["count.s"]
    assert sess.rt.interrupted
    assert "Stop requested: interrupt() is 1" in panels.status_lines(sess, scene)
    scene.frame_set(4)
    assert panels.event_lines(sess) == [(0, "count  stopped")]


def test_rewind_goes_to_frame_start(addon):
    scene = bpy.context.scene
    scene.frame_start = 3
    scene.frame_set(40)
    assert bpy.ops.script_anim.rewind() == {"FINISHED"}
    assert scene.frame_current == 3


def test_reset_removes_the_run(addon):
    scene = bpy.context.scene
    text = new_text("count.s", COUNT)
    with bpy.context.temp_override(**text_editor(text)):
        bpy.ops.script_anim.run_text()
        assert bpy.ops.script_anim.reset() == {"FINISHED"}
    assert "count.s" not in S.SESSIONS
    assert S.sessions_of(scene) == []
    with bpy.context.temp_override(**text_editor(text)):
        assert bpy.ops.script_anim.reset() == {"CANCELLED"}     # nothing to reset


def test_log_to_text(addon):
    text = new_text("count.s", COUNT)
    with bpy.context.temp_override(**text_editor(text)):
        bpy.ops.script_anim.run_text()
        bpy.context.scene.frame_set(3)
        assert bpy.ops.script_anim.log_to_text() == {"FINISHED"}
    assert bpy.data.texts["count.s log"].as_string() == "hello 5\nt=0\nt=1\nt=2\n"


def test_events_and_globals_follow_the_timeline(addon, panels):
    scene = bpy.context.scene
    text = new_text("tree.s", """
real g; string label; event kid;
script child(real k;) { g = g + k; if (t == 2) stop; }
script parent()
{
    if (t == 0) kid = start child(10);
    label = "at";
}
play parent();
""")
    sess = S.run_text(text, scene)
    assert panels.event_lines(sess) == [(0, "parent  t=1"), (1, "child  t=1")]
    assert "g = 10" in panels.global_lines(sess)
    scene.frame_set(2)
    assert panels.event_lines(sess) == [(0, "parent  t=2"), (1, "child  t=2")]
    assert panels.global_lines(sess) == ['g = 20', 'kid = event child t=2', 'label = "at"']
    scene.frame_set(4)
    assert panels.event_lines(sess) == [(0, "parent  t=4")]
    assert "kid = event child stopped" in panels.global_lines(sess)
    scene.frame_set(1)                     # back: the state of frame 1 again
    assert panels.event_lines(sess) == [(0, "parent  t=1"), (1, "child  t=1")]
    with bpy.context.temp_override(**text_editor(text)):
        layout = draw(panels.TEXT_PT_script_events, bpy.context)
    labels = layout.texts()
    assert "parent  t=1" in labels and "child  t=1" in labels and "g = 10" in labels
    assert ("separator", 2.0) in layout.log     # the child is indented


def test_run_panel_draws_with_and_without_the_bake_operator(addon, panels):
    text = new_text("count.s", COUNT)
    with bpy.context.temp_override(**text_editor(text)):
        bpy.ops.script_anim.run_text()
        layout = draw(panels.TEXT_PT_script_run, bpy.context)
    ops = [e[1] for e in layout.log if e[0] == "operator"]
    for idname in ("script_anim.run_text", "screen.animation_play", "script_anim.rewind",
                   "script_anim.stop", "script_anim.reset"):
        assert idname in ops
    assert ("prop", "display", None) in layout.log and ("prop", "output", None) in layout.log
    assert "hello 5" in layout.texts() and "t=0" in layout.texts()
    bake = [c for c in bpy.types.Operator.__subclasses__()
            if getattr(c, "bl_idname", "") == "script_anim.bake" and c.is_registered]
    if bake:                      # the bake operator is there: the panel offers it
        assert "script_anim.bake" in ops
        bpy.utils.unregister_class(bake[0])
    try:                          # without it the panel still draws, with a note
        assert not panels.operator_available("script_anim.bake")
        with bpy.context.temp_override(**text_editor(text)):
            layout = draw(panels.TEXT_PT_script_run, bpy.context)
        assert "Bake (unavailable)" in layout.texts()
        assert "script_anim.run_text" in [e[1] for e in layout.log if e[0] == "operator"]
    finally:
        if bake:
            bpy.utils.register_class(bake[0])


def test_panels_draw_without_a_text(addon, panels):
    with bpy.context.temp_override(**text_editor(None)):
        layout = draw(panels.TEXT_PT_script_run, bpy.context)
        events = draw(panels.TEXT_PT_script_events, bpy.context)
    assert "Open or create a text to run it" in layout.texts()
    assert events.texts() == ["No events"]


def test_display_settings_reach_the_program(addon, tmp_path):
    scene = bpy.context.scene
    out = tmp_path / "frames.rgs"
    scene.script_anim.display = "REGIS"
    scene.script_anim.output = str(out)
    text = new_text("draw.s", "initdisplay(); displayline(0, 0, 640, 480); flushdisplay(); "
                              "closedisplay();\n")
    with bpy.context.temp_override(**text_editor(text)):
        assert bpy.ops.script_anim.run_text() == {"FINISHED"}
    data = out.read_text()
    assert data.startswith("\x1bP") and "V[" in data


def test_describe_values(panels):
    from script_addon.tracks import Track
    assert panels.describe(2.5) == "2.5"
    assert panels.describe('a "b"\n') == '"a \\"b\\"\\n"'
    assert panels.describe(None) == "(unset)"
    assert panels.describe(Track("px", [(0, [1.0]), (5, [2.0])])) == "track, 2 marks"


def test_a_blend_opened_untrusted_says_why_its_builtins_are_missing(addon, panels, tmp_path):
    """Issue 15, point 5: a program that needs script_builtins.py, resumed from a
    .blend opened with Auto Run off, explains itself and offers the one click."""
    from script_addon.bridge import handlers

    (tmp_path / "script_builtins.py").write_text("def seven():\n    return 7\n")
    text = new_text("needs.s", 'print("%g\\n", seven());\n'
                               'script s() { if (t == 2) stop; }\nplay s();\n')
    bpy.ops.wm.save_as_mainfile(filepath=str(tmp_path / "needs.blend"))
    with bpy.context.temp_override(**text_editor(text)):
        assert bpy.ops.script_anim.run_text() == {"FINISHED"}   # trusted: it runs
    bpy.ops.wm.save_mainfile()
    assert "7" in panels.log_tail(S.SESSIONS["needs.s"])
    bpy.ops.wm.open_mainfile(filepath=str(tmp_path / "needs.blend"))
    S.clear()                           # what load_post resumed, if anything
    resumed = handlers.resume_bindings(trusted=False)            # Auto Run off
    sess = S.SESSIONS["needs.s"]
    assert resumed and sess.error is not None and not sess.trusted
    assert "undeclared function 'seven'" in sess.error.message
    why = panels.untrusted_lines(sess)
    assert why[0] == "This program needs the Python built-ins of script_builtins.py"
    assert str(tmp_path) in why[1] and "Auto Run Python Scripts off" in why[2]
    assert why[-1] == "If you trust this file, press Run Program: it runs as yours."
    text = bpy.data.texts["needs.s"]
    with bpy.context.temp_override(**text_editor(text)):
        layout = draw(panels.TEXT_PT_script_run, bpy.context)
        texts = layout.texts()
        head = texts[:texts.index("Output")] if "Output" in texts else texts
        assert why[0] in head and not any("undeclared function" in t for t in head)
        assert "Trust and Run Program" in [e[2] for e in layout.log if e[0] == "operator"] \
            or "script_anim.run_text" in [e[1] for e in layout.log if e[0] == "operator"]
        assert bpy.ops.script_anim.run_text() == {"FINISHED"}      # the one click
    sess = S.SESSIONS["needs.s"]
    assert sess.error is None and sess.trusted and "7" in panels.log_tail(sess)
    assert panels.untrusted_lines(sess) == []
    assert panels.untrusted_lines(sess, trust_from_ui=False) == []
