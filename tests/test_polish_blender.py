"""Blender polish (issue 18, point 4): undo steps that keep the sessions in step
with the scene, the run button and Alt P that cannot be confused with Blender's
Run Script, a render that keeps the extension repositories, errors shown once,
budget messages naming the preference, tooltips without docstring indentation."""

from __future__ import annotations

import os
import subprocess
import sys

import bpy
import pytest

from conftest import ROOT
from script_addon.bridge import session as S
from script_addon.bridge.progress import WindowProgress, progress
from script_addon.runtime.progress import TerminalBar, bar_text
from test_panel_text import Layout, new_text, text_editor

pytestmark = pytest.mark.bpy

PROGRAM = """
ldobj("data/ball");
script up() { setobj("ball", "pz", t); }
play up();
"""


def run_op(name):
    with bpy.context.temp_override(**text_editor(bpy.data.texts[name])):
        return bpy.ops.script_anim.run_text("EXEC_DEFAULT", True)   # True: an undo step


def ball():
    return [o for o in bpy.data.objects if o.get("script_name") == "ball"]


@pytest.fixture
def program(addon, tmp_path):
    (tmp_path / "data").mkdir()
    for f in ("ball.obj", "ball.prm", "sphere.shp"):
        (tmp_path / "data" / f).write_text((ROOT / "samples" / "data" / f).read_text())
    path = tmp_path / "up.s"
    path.write_text(PROGRAM)
    text = bpy.data.texts.load(str(path))
    bpy.ops.ed.undo_push(message="loaded")
    return text.name        # undo replaces the data-blocks: keep names, not references


@pytest.mark.parametrize("op", ["run_text", "run_script_text", "rewind", "stop", "reset",
                                "control_press", "controls_reset", "selection_pick",
                                "overlay_click", "export_regis", "export_vs100", "bake"])
def test_the_commands_are_undo_steps(addon, op):
    cls = getattr(bpy.types, f"SCRIPT_ANIM_OT_{op}")
    assert "UNDO" in cls.bl_options


def test_undo_of_run_forgets_the_session_and_redo_runs_it_again(program):
    assert run_op(program) == {"FINISHED"}
    bpy.context.scene.frame_set(5)
    assert len(ball()) == 1 and ball()[0].location.z == pytest.approx(4.0)
    bpy.ops.ed.undo_push(message="frame 5")
    bpy.ops.ed.undo()                       # back to frame 1, still run
    assert program in S.SESSIONS
    sess = S.SESSIONS[program]
    assert sess.done == sess.cycles_for(bpy.context.scene.frame_current)
    bpy.ops.ed.undo()                       # before the run: no objects, no session
    assert ball() == [] and program not in S.SESSIONS
    bpy.ops.ed.redo()                       # the run again: its binding is resumed
    assert program in S.SESSIONS
    sess = S.SESSIONS[program]
    assert sess.error is None and len(ball()) == 1
    assert ball()[0].location.z == pytest.approx(sess.cycles_for(bpy.context.scene.frame_current) - 1)


def test_undo_of_reset_brings_the_program_back(program):
    run_op(program)
    bpy.context.scene.frame_set(3)
    bpy.ops.ed.undo_push(message="frame 3")
    with bpy.context.temp_override(**text_editor(bpy.data.texts[program])):
        assert bpy.ops.script_anim.reset("EXEC_DEFAULT", True) == {"FINISHED"}
    assert program not in S.SESSIONS and ball() == []
    bpy.ops.ed.undo()
    assert program in S.SESSIONS and len(ball()) == 1
    sess = S.SESSIONS[program]
    assert sess.done == sess.cycles_for(bpy.context.scene.frame_current)
    assert ball()[0].location.z == pytest.approx(bpy.context.scene.frame_current - 1)


def test_undo_of_rewind_puts_the_program_back_on_the_frame(program):
    run_op(program)
    bpy.context.scene.frame_set(9)
    bpy.ops.ed.undo_push(message="frame 9")
    assert bpy.ops.script_anim.rewind("EXEC_DEFAULT", True) == {"FINISHED"}
    assert bpy.context.scene.frame_current == 1 and ball()[0].location.z == 0.0
    bpy.ops.ed.undo()
    sess = S.SESSIONS[program]
    frame = bpy.context.scene.frame_current
    assert sess.done == sess.cycles_for(frame)
    assert ball()[0].location.z == pytest.approx(frame - 1)


def test_alt_p_runs_a_script_text_and_leaves_python_texts_to_blender(addon):
    script = new_text("spin.s", 'print("hi\\n");')
    python = new_text("tool.py", 'print("hi")')
    for text, ok in ((script, True), (python, False)):
        with bpy.context.temp_override(**text_editor(text)):
            assert bpy.ops.script_anim.run_script_text.poll() is ok
    with bpy.context.temp_override(**text_editor(script)):
        assert bpy.ops.script_anim.run_script_text() == {"FINISHED"}
    assert list(S.SESSIONS["spin.s"].log) == ["hi"]
    km = bpy.context.window_manager.keyconfigs.addon.keymaps["Text"]
    keys = [(k.idname, k.type, k.alt) for k in km.keymap_items]
    assert ("script_anim.run_script_text", "P", True) in keys
    # Blender's own Run Script keeps its name; ours is called otherwise
    assert bpy.types.SCRIPT_ANIM_OT_run_text.bl_label != bpy.ops.text.run_script.get_rna_type().name
    layout = Layout()
    addon.panels.text.TEXT_PT_script_run.draw(
        type("P", (), {"layout": layout})(), type("C", (), {
            "scene": bpy.context.scene, "space_data": type("S", (), {"text": script})(),
            "screen": None})())
    runs = [e for e in layout.log if e[0] == "operator" and e[1] == "script_anim.run_text"]
    assert runs and runs[0][2] == "Run Program"


def test_an_error_appears_once_in_the_panel(addon):
    text = new_text("bad.s", "real x;\nscript s() { print(\"x\\n\"); x = 1 / 0; }\nplay s();\n")
    sess = S.run_text(text, bpy.context.scene)
    bpy.context.scene.frame_set(3)
    assert sess.error is not None
    err = sess.error.format().split("\n")
    tail = addon.panels.text.log_tail(sess, without_error=True)
    assert tail == ["x"]
    assert addon.panels.text.log_tail(sess)[-len(err):] == err


def test_budget_errors_inside_blender_name_the_preference(addon):
    text = new_text("loop.s", "real i;\nfor (i = 0; i < 1; i = i) { }\n")
    sess = S.run_text(text, bpy.context.scene, budget=0.2)
    msg = sess.error.format()
    assert "Edit > Preferences > Add-ons > Script > Time Budget" in msg
    assert "--budget" not in msg


def test_tooltips_have_no_docstring_indentation(addon):
    found = 0
    for package in (addon.operators, addon.panels):
        for module in package._modules:
            for cls in getattr(module, "classes", ()):
                desc = cls.bl_rna.description
                found += 1
                assert "\n" not in desc and "  " not in desc, (cls.__name__, desc)
    assert found > 20


RENDER_IN_CUSTOM_REPO = r"""
import sys, io, bpy
repos = bpy.context.preferences.extensions.repos
repos.new(name="custom", module="custom18", custom_directory=sys.argv[1], source="USER")
from script_addon import cli
class TTY(io.StringIO):
    def isatty(self):
        return True
err = TTY()
code = cli.main([sys.argv[2], "--render", sys.argv[3], "--frames", "1:2"], stderr=err)
print("BAR", repr(err.getvalue()))
print("REPOS", sorted(r.module for r in bpy.context.preferences.extensions.repos), code)
"""


def test_render_keeps_the_preferences_and_their_extension_repositories(tmp_path):
    prog = tmp_path / "p.s"
    prog.write_text('ldobj("data/ball");\nscript s() { setobj("ball", "pz", t); }\nplay s();\n')
    (tmp_path / "data").mkdir()
    for f in ("ball.obj", "ball.prm", "sphere.shp"):
        (tmp_path / "data" / f).write_text((ROOT / "samples" / "data" / f).read_text())
    repo = tmp_path / "repo"
    repo.mkdir()
    env = dict(os.environ, PYTHONPATH=str(ROOT))
    res = subprocess.run([sys.executable, "-c", RENDER_IN_CUSTOM_REPO, str(repo), str(prog),
                          str(tmp_path / "out")], capture_output=True, text=True,
                         timeout=300, cwd=str(ROOT), env=env)
    line = [ln for ln in res.stdout.splitlines() if ln.startswith("REPOS")]
    assert line, res.stderr[-2000:]
    assert "custom18" in line[0] and line[0].endswith(" 0"), line[0]
    assert (tmp_path / "out" / "frame_0002.png").exists()
    bar = [ln for ln in res.stdout.splitlines() if ln.startswith("BAR")][0]
    assert "script: rendering [" in bar and "] 1/2" in bar and "] 2/2\\n" in bar


class Steps:
    """Records the progress steps a long job reports."""

    def __init__(self):
        self.steps, self.ended = [], False

    def step(self, done):
        self.steps.append(done)

    def end(self):
        self.ended = True


def test_progress_bar_text_and_terminal_bar():
    import io

    class TTY(io.StringIO):
        def isatty(self):
            return True

    assert bar_text("x", 3, 12, width=4) == "x [#...] 3/12"
    assert bar_text("x", 99, 2, width=2) == "x [##] 2/2"
    out = TTY()
    bar = TerminalBar("job", 2, out)
    bar.step(1)
    bar.step(2)
    bar.end()
    assert out.getvalue().endswith("\rjob [" + "#" * 24 + "] 2/2\n")
    pipe = io.StringIO()                  # not a terminal: nothing
    bar = TerminalBar("job", 2, pipe)
    bar.step(1)
    bar.end()
    assert pipe.getvalue() == ""


def test_bake_and_exports_report_progress(addon, tmp_path):
    from script_addon.bridge import bake, export
    scene = bpy.context.scene
    bpy.ops.object.camera_add(location=(0, -10, 2))
    scene.camera = bpy.context.object
    sess = S.run_text(new_text("up.s", "real h;\nscript s() { h = t; }\nplay s();"), scene)
    assert sess.error is None and sess.bound
    steps = Steps()
    export.export_scene(scene, "regis", str(tmp_path / "a.rgs"), 1, 5, progress=steps)
    assert steps.steps == [1, 2, 3, 4, 5] and steps.ended
    steps = Steps()
    bake.bake_scene(scene, 1, 4, progress=steps)
    assert steps.steps == [1, 2, 3, 4]
    assert isinstance(progress("x", 3), TerminalBar)     # background mode: a terminal bar
    wp = WindowProgress(bpy.context.window_manager, 3)   # the UI's: wm.progress_*
    wp.step(2)
    wp.end()
    assert wp.done == 2


def test_messages_from_sliders_go_to_the_info_area(addon):
    from script_addon.bridge import reports as ui_state
    with pytest.raises(RuntimeError, match="boom"):       # an ERROR report reaches Python
        bpy.ops.script_anim.report(level="ERROR", message="Script: boom")
    assert bpy.ops.script_anim.report(level="INFO", message="fine") == {"FINISHED"}
    ui_state.report_info("Script: track 'px' has no values")
    assert ui_state._REPORTS == [("ERROR", "Script: track 'px' has no values")]
    ui_state.flush_reports()                                # what the timer runs
    assert ui_state._REPORTS == []


def test_a_render_of_a_program_that_waits_is_a_clear_error(tmp_path):
    prog = tmp_path / "w.s"
    prog.write_text('selection("m", "a|b");\nscript s() {\n  if (t == 1) wait_selection("m");\n}\n'
                    'play s();\n')
    res = subprocess.run([sys.executable, "-m", "script_addon", str(prog), "--render",
                          str(tmp_path / "out"), "--frames", "1:3"], capture_output=True,
                         text=True, timeout=300, cwd=str(ROOT))
    assert res.returncode == 1
    assert f"{prog}:3:15: error: the program waits for 'm' at frame 2" in res.stderr
    assert "Traceback" not in res.stderr


KICK = """
real kicks;
script go() { if (button("kick")) kicks = kicks + 1; }
play go();
"""


def test_undo_of_a_button_press_takes_the_press_back(addon):
    scene = bpy.context.scene
    S.run_text(new_text("kick.s", KICK), scene)
    scene.frame_set(5)
    bpy.ops.ed.undo_push(message="frame 5")
    assert bpy.ops.script_anim.control_press("EXEC_DEFAULT", True, program="kick.s",
                                             control="kick") == {"FINISHED"}
    bpy.context.scene.frame_set(8)
    sess = S.SESSIONS["kick.s"]
    assert sess.rt.globals["kicks"] == 1.0
    bpy.ops.ed.undo()                                   # the press is taken back
    sess = S.SESSIONS["kick.s"]
    bpy.context.scene.frame_set(8)
    assert sess.rt.globals["kicks"] == 0.0
    bpy.ops.ed.redo()                                   # and given back
    sess = S.SESSIONS["kick.s"]
    bpy.context.scene.frame_set(9)
    assert sess.rt.globals["kicks"] == 1.0


def test_the_panels_redraw_after_a_graph_editor_edit(addon, monkeypatch):
    from script_addon.bridge import ui_state
    from test_fcurve_edits import PROGRAM as TRACKS
    from test_fcurve_util import run, tick
    sess = run(TRACKS)
    bpy.context.scene.frame_set(13)
    tick()
    redraws = []
    monkeypatch.setattr(ui_state, "tag_redraw", lambda *a: redraws.append(a))
    fc = sess.rt.G["v_px"].curve(0)
    fc.keyframe_points[2].co = (20.0, -3.0)          # as the Graph Editor does it
    fc.update()
    tick()
    assert redraws == [()]                           # the Text Editor's panels included


I18N_MODULES = ("operators/run.py", "operators/controls.py", "operators/overlay.py",
                "panels/controls.py", "panels/text.py")


@pytest.mark.parametrize("path", I18N_MODULES)
def test_ui_strings_go_through_the_translation_api(path):
    """Reports go through rpt(); labels made from a format translate the format
    (literal labels Blender translates itself)."""
    import ast
    tree = ast.parse((ROOT / path).read_text())

    def translated(node):
        if isinstance(node, ast.BinOp) and isinstance(node.op, ast.Mod):
            node = node.left
        if isinstance(node, ast.IfExp):
            return translated(node.body) and translated(node.orelse)
        return isinstance(node, ast.Call) and getattr(node.func, "id", "") in ("rpt", "_t")

    for node in ast.walk(tree):
        if not isinstance(node, ast.Call) or not isinstance(node.func, ast.Attribute):
            continue
        if node.func.attr == "report" and len(node.args) == 2:
            assert translated(node.args[1]), f"{path}:{node.lineno}: report not translated"
        if node.func.attr == "label":
            for kw in node.keywords:
                if kw.arg == "text" and isinstance(kw.value, ast.JoinedStr):
                    texts = [v for v in kw.value.values if isinstance(v, ast.Constant)
                             and v.value.strip(" :,")]
                    assert not texts, f"{path}:{node.lineno}: words in an f-string label"


STOPPABLE = """
script go() { if (intr()) stop; }
play go();
"""


def test_undo_of_stop_takes_the_request_back(addon):
    text = new_text("stop.s", STOPPABLE)
    S.run_text(text, bpy.context.scene)
    bpy.context.scene.frame_set(5)
    bpy.ops.ed.undo_push(message="frame 5")
    with bpy.context.temp_override(**text_editor(text)):
        assert bpy.ops.script_anim.stop("EXEC_DEFAULT", True) == {"FINISHED"}
    bpy.context.scene.frame_set(8)
    sess = S.SESSIONS["stop.s"]
    assert sess.roots[0].dead and sess.rt.interrupted
    bpy.ops.ed.undo()
    sess = S.SESSIONS["stop.s"]
    assert not sess.rt.interrupted
    bpy.context.scene.frame_set(9)
    assert not sess.roots[0].dead                      # the frames after it run again
    bpy.ops.ed.redo()
    sess = S.SESSIONS["stop.s"]
    bpy.context.scene.frame_set(10)
    assert sess.rt.interrupted and sess.roots[0].dead


def test_a_failing_tcb_slider_reports_in_the_info_area(addon, capfd):
    """A real T/C/B slider of the Graph Editor's Script panel set with no mark
    selected: its failure is queued, and the timer's flush reports it through
    Blender's reports (the bpy module writes reports to the terminal)."""
    from script_addon.bridge import reports
    from test_fcurve_util import GraphEditor, run
    sess = run("track px;\nreal v;\ntkinsert(px, 0, 0, 0, 0, 0);\ntkinsert(px, 10, 4, 0.5, 0, 0);\n"
               "script s() { v = spline(px, t); }\nplay s();\n", name="tcb.s")
    bpy.context.scene.frame_set(2)
    px = sess.rt.G["v_px"]
    for fc in px.curves():
        for kp in fc.keyframe_points:
            kp.select_control_point = kp.select_left_handle = kp.select_right_handle = False
    capfd.readouterr()
    with GraphEditor().ctx(active_editable_fcurve=px.curves()[0]) as ctx:
        ctx.window_manager.script_anim_track.tension = 0.25     # the slider's setter
    assert reports._REPORTS == [("ERROR", "Script: select the keyframes of the marks to change")]
    assert px.marks() == [(0.0, (0.0, 0.0, 0.0, 0.0)), (10.0, (4.0, 0.5, 0.0, 0.0))]
    reports.flush_reports()                                     # what the timer runs
    assert reports._REPORTS == []
    assert "Error: Script: select the keyframes of the marks to change" in capfd.readouterr().out


def test_ui_strings_go_through_blenders_translation_api(addon, monkeypatch):
    """The i18n layer is Blender's own pgettext; a translation given to it changes
    what a panel draws and what an operator reports. (This bpy build has no
    international support, so Blender's tables cannot be filled here: the
    translation is put in at our layer's names, where the panels and
    operators look it up.)"""
    from bpy.app import translations
    from script_addon.bridge import i18n
    assert i18n.iface is translations.pgettext_iface
    assert i18n.tip is translations.pgettext_tip
    assert i18n.rpt is getattr(translations, "pgettext_rpt", translations.pgettext_tip)
    french = {"Play %d of the program running, frame %d (cycle %d)":
              "Lecture %d du programme, image %d (cycle %d)",
              "No text to run: open a Script program in the Text Editor":
              "Aucun texte : ouvrez un programme Script"}
    if bpy.app.build_options.international:            # a full Blender: its own tables
        translations.register("script_anim_test", {"fr_FR": {
            ("*", k): v for k, v in french.items()}})
        bpy.context.preferences.view.language = "fr_FR"
    else:
        translate = lambda msg, *ctx: french.get(msg, msg)   # noqa: E731
        monkeypatch.setattr(addon.panels.text, "_t", translate)
        monkeypatch.setattr(addon.operators.run, "rpt", translate)
    try:
        text = new_text("fr.s", "script s() { if (t == 9) stop; }\nplay s();\n")
        sess = S.run_text(text, bpy.context.scene)
        bpy.context.scene.frame_set(3)
        layout = Layout()
        addon.panels.text.TEXT_PT_script_run.draw(
            type("P", (), {"layout": layout})(), type("C", (), {
                "scene": bpy.context.scene, "space_data": type("S", (), {"text": text})(),
                "screen": None})())
        drawn = [e[1] for e in layout.log if e[0] == "label"]
        assert "Lecture 1 du programme, image 3 (cycle 3)" in drawn, drawn
        assert sess.error is None
        with pytest.raises(RuntimeError, match="Aucun texte : ouvrez un programme Script"):
            bpy.ops.script_anim.run_text(text="")          # no text in this context
    finally:
        if bpy.app.build_options.international:
            bpy.context.preferences.view.language = "DEFAULT"
            translations.unregister("script_anim_test")
