"""Controls inside Blender: values from the scene, changes at the next frame,
seeking that replays the same changes, locators from real positions, values
saved in the .blend, the Controls panel, and the add-on preferences."""

from __future__ import annotations

import os
import types

import bpy
import pytest

from script_addon.bridge import handlers
from script_addon.bridge import session as S
from script_addon.bridge import ui_state
from test_panel_text import Layout, draw, new_text, text_editor

pytestmark = pytest.mark.bpy

SPEED = """
real s;
script go()
{
    s = slider("speed", 0, 10, 2);
    if (button("kick")) print("kick t=%g\\n", t);
    print("t=%g s=%g m=%g f=%s\\n", t, s, menu("shape", "ball|cube|cone"),
          textfield("who", "nobody"));
    prompt("t is %g", t);
}
play go();
"""


def last(sess):
    return list(sess.log)[-1]


def item(name, program="speed.s"):
    return ui_state.find_item(bpy.context.scene, program, name)


@pytest.fixture
def speed(addon):
    return S.run_text(new_text("speed.s", SPEED), bpy.context.scene)


def test_controls_start_at_their_defaults_and_are_stored(speed):
    assert last(speed) == "t=0 s=2 m=0 f=nobody"
    assert list(speed.rt.controls) == ["speed", "kick", "shape", "who"]
    stored = {i.name: (i.kind, i.value, i.text) for i in bpy.context.scene.script_anim.controls}
    assert stored == {"speed": ("slider", 2.0, ""), "shape": ("menu", 0.0, ""),
                      "who": ("textfield", 0.0, "nobody"), "kick": ("button", 0.0, "")}
    assert item("kick").presses == ""          # a button keeps its presses (for undo)
    assert (item("speed").min, item("speed").max) == (0.0, 10.0)
    assert item("shape").items == "ball|cube|cone"


def test_a_change_takes_effect_at_the_next_frame_and_seeking_replays_it(speed):
    scene = bpy.context.scene
    scene.frame_set(5)                       # cycles 0..4 done: t=4 shown
    assert last(speed) == "t=4 s=2 m=0 f=nobody"
    item("speed").value = 7
    item("shape").choice = "2"
    item("who").text = "me"
    assert item("shape").value == 2.0
    scene.frame_set(7)
    assert list(speed.log)[-2:] == ["t=5 s=7 m=2 f=me", "t=6 s=7 m=2 f=me"]
    # seeking back and forth gives the same states as playing with those changes
    scene.frame_set(3)
    assert speed.rt.globals["s"] == 2.0
    scene.frame_set(12)
    assert speed.rt.globals["s"] == 7.0
    # a change made after going back replaces what followed it
    scene.frame_set(4)
    item("speed").value = 1
    scene.frame_set(12)
    assert speed.rt.globals["s"] == 1.0
    assert ui_state.ui_of_session(speed).values["speed"] == [(0, 2.0), (4, 1.0)]


def test_slider_values_are_clamped_to_the_range(speed):
    item("speed").value = 50
    assert item("speed").value == 10.0
    item("speed").value = -1
    assert item("speed").value == 0.0


def test_a_button_press_reads_1_during_the_next_cycle_only(speed):
    scene = bpy.context.scene
    scene.frame_set(3)
    assert bpy.ops.script_anim.control_press(program="speed.s", control="kick") == {"FINISHED"}
    scene.frame_set(6)
    kicks = [line for line in speed.log if line.startswith("kick")]
    assert kicks == ["kick t=3"]
    scene.frame_set(1)
    scene.frame_set(6)                       # replayed, not printed twice, still at t=3
    assert [line for line in speed.log if line.startswith("kick")] == ["kick t=3"]
    ui = ui_state.ui_of_session(speed)
    assert ui.presses["kick"] == [3]
    assert bpy.ops.script_anim.control_press(program="speed.s", control="nope") == \
        {"CANCELLED"}


def test_prompt_area_shows_the_last_prompt_of_the_frame(speed):
    scene = bpy.context.scene
    ui = ui_state.ui_of_session(speed)
    scene.frame_set(9)
    assert ui.current_prompt() == "t is 8"
    scene.frame_set(2)
    assert ui.current_prompt() == "t is 1"


def test_controls_panel_rows_and_drawing(addon, speed):
    scene = bpy.context.scene
    rows_fn = addon.panels.controls.control_rows
    [(sess, prompt, rows)] = rows_fn(scene)
    assert sess is speed and prompt == "t is 0"
    assert [(c.kind, c.name, i.name if i else None) for c, i, _ in rows] == [
        ("slider", "speed", "speed"), ("button", "kick", None), ("menu", "shape", "shape"),
        ("textfield", "who", "who")]
    for cls in (addon.panels.controls.TEXT_PT_script_controls,
                addon.panels.controls.VIEW3D_PT_script_controls):
        layout = draw(cls, bpy.context)
        kinds = [(e[0], e[1]) for e in layout.log if e[0] in ("prop", "operator")]
        assert kinds == [("operator", "script_anim.controls_reset"), ("prop", "value"),
                         ("operator", "script_anim.control_press"), ("prop", "choice"),
                         ("prop", "text")]
        press = [e for e in layout.log if e[0] == "operator" and e[1].endswith("press")][0]
        assert press[3].values == {"program": "speed.s", "control": "kick"}
        assert "t is 0" in layout.texts()


def test_controls_panel_without_programs(addon):
    layout = Layout()
    addon.panels.controls.draw_controls(layout, bpy.context)
    assert layout.texts()[0].startswith("No controls")


def test_reset_controls_gives_back_the_defaults(speed):
    item("speed").value = 9
    item("who").text = "x"
    assert bpy.ops.script_anim.controls_reset(program="speed.s") == {"FINISHED"}
    assert (item("speed").value, item("who").text) == (2.0, "nobody")


def test_values_are_saved_in_the_blend_and_used_when_it_opens(speed, tmp_path):
    item("speed").value = 6
    item("shape").value = 1
    path = os.fspath(tmp_path / "controls.blend")
    bpy.ops.wm.save_as_mainfile(filepath=path)
    bpy.ops.wm.read_factory_settings(use_empty=True)
    assert "speed.s" not in S.SESSIONS
    bpy.ops.wm.open_mainfile(filepath=path)  # load_post resumes the program
    sess = S.SESSIONS["speed.s"]
    assert item("speed").value == 6.0
    assert last(sess) == "t=0 s=6 m=1 f=nobody"


def test_a_running_again_starts_from_the_current_values(speed):
    scene = bpy.context.scene
    scene.frame_set(4)
    item("speed").value = 3
    again = S.run_text(bpy.data.texts["speed.s"], scene)
    scene.frame_set(1)
    assert again.rt.globals["s"] == 3.0


LOCATE = """
real x, cz;
script follow()
{
    x = locator("Target", 0);
    cz = locator("cursor", 2);
}
play follow();
"""


def test_locator_reads_object_and_cursor_positions(addon):
    control_rows = addon.panels.controls.control_rows
    scene = bpy.context.scene
    parent = bpy.data.objects.new("Parent", None)
    target = bpy.data.objects.new("Target", None)
    for obj in (parent, target):
        scene.collection.objects.link(obj)
    target.parent = parent
    parent.location = (1.0, 0.0, 0.0)
    target.location = (2.0, 0.0, 0.0)         # world x = 3
    scene.cursor.location = (0.0, 0.0, 5.0)
    bpy.context.view_layer.update()
    sess = S.run_text(new_text("locate.s", LOCATE), scene)
    assert (sess.rt.globals["x"], sess.rt.globals["cz"]) == (3.0, 5.0)
    scene.frame_set(5)
    target.location.x = 10.0                  # the user moves it: noticed by the
    bpy.context.view_layer.update()           # depsgraph handler at cycle 5
    scene.cursor.location.z = -1.0
    scene.frame_set(6)                        # frame_change_post notices the cursor
    assert sess.rt.globals["x"] == 11.0
    scene.frame_set(8)
    assert sess.rt.globals["cz"] == -1.0
    scene.frame_set(3)                        # before the moves: the old positions
    assert (sess.rt.globals["x"], sess.rt.globals["cz"]) == (3.0, 5.0)
    [(_, _, rows)] = control_rows(scene)
    assert [(c.name, extra) for c, _, extra in rows] == [
        ("Target", (3.0, 0.0, 0.0)), ("cursor", (0.0, 0.0, 5.0))]


def test_locator_of_a_missing_object_is_a_script_error(addon):
    sess = S.run_text(new_text("lost.s", 'real x;\nx = locator("Nobody", 0);\n'),
                      bpy.context.scene)
    assert sess.error is not None
    text = sess.error.format()
    assert text.startswith("lost.s:2:5: error: locator: no object 'Nobody' in the scene")


# ------------------------------------------------------------ preferences
@pytest.fixture
def prefs(addon):
    from conftest import ADDON_NAME
    entry = bpy.context.preferences.addons.new()
    entry.module = ADDON_NAME
    try:
        yield entry.preferences
    finally:
        bpy.context.preferences.addons.remove(entry)


def test_preferences_class_is_the_addons(prefs, addon):
    assert type(prefs).bl_idname == "script_animation"
    assert ui_state.preferences() == prefs
    assert (prefs.search_paths, prefs.display, prefs.budget, prefs.trusted) == \
        ("", "NONE", 10.0, True)


def test_without_preferences_the_defaults_apply(addon):
    assert ui_state.preferences() is ui_state.DEFAULT_PREFERENCES
    settings = ui_state.run_settings(bpy.context.scene)
    assert settings == {"trusted": True, "budget": 10.0,
                        "options": {"display": "none", "output": None, "path": [],
                                    "output_granted": True,
                                    "memory": 1 << 30}}


def test_preferences_reach_the_programs(prefs, tmp_path):
    scene = bpy.context.scene
    data1, data2 = tmp_path / "one", tmp_path / "two"
    data1.mkdir()
    data2.mkdir()
    (data2 / "pts.trk").write_text("trk 1\n0 5\n10 7\n")
    prefs.search_paths = os.pathsep.join([str(data1), str(data2)])
    prefs.display = "VS100"
    prefs.budget = 0.25
    prefs.trusted = False
    settings = ui_state.run_settings(scene)
    assert settings["options"]["path"] == [str(data1), str(data2)]
    assert settings["options"]["display"] == "vs100"
    assert settings["options"]["output"].endswith("script_vs100" + os.sep)
    assert settings["budget"] == 0.25 and settings["trusted"] is False
    scene.script_anim.display = "NONE"        # the scene's choice wins over the default
    assert ui_state.run_settings(scene)["options"]["display"] == "none"
    text = new_text("prefs.s", 'track p; real r, h;\ntkload(p, "pts");\nr = linear(p, 5);\n'
                               'h = sh("true");\nwhile (1) { }\n')
    with bpy.context.temp_override(**text_editor(text)):
        with pytest.raises(RuntimeError, match="time budget of 0.25 s exceeded"):
            bpy.ops.script_anim.run_text()
    sess = S.SESSIONS["prefs.s"]
    assert sess.rt.globals["r"] == 6.0        # found in the second search folder
    assert sess.rt.globals["h"] == -1.0       # untrusted: sh() does nothing
    assert any("sh() is disabled" in line for line in sess.log)


def test_preferences_draw(prefs):
    layout = Layout()
    names = ("search_paths", "display", "budget", "memory", "trusted")
    proxy = types.SimpleNamespace(layout=layout, bl_rna=prefs.bl_rna,
                                  **{n: getattr(prefs, n) for n in names})
    type(prefs).draw(proxy, bpy.context)
    assert [e[1] for e in layout.log if e[0] == "prop"] == list(names)


def test_the_memory_budget_preference_reaches_the_programs(prefs):
    assert prefs.memory == 1024
    prefs.memory = 1
    settings = ui_state.run_settings(bpy.context.scene)
    assert settings["options"]["memory"] == 1 << 20
    text = new_text("mem.s", "track k;\nfor (i = 0; ; i++) tkinsert(k, i, 1);\n")
    with bpy.context.temp_override(**text_editor(text)):
        with pytest.raises(RuntimeError, match="memory budget of 1 MiB exceeded by track 'k'"):
            bpy.ops.script_anim.run_text()
    sess = S.SESSIONS["mem.s"]
    assert sess.error is not None and sess.error.line == 2
    assert bpy.context.scene is not None       # Blender goes on


def test_values_changed_behind_the_panel_are_taken_over_after_undo(speed):
    scene = bpy.context.scene
    scene.frame_set(4)
    item("speed")["value"] = 5.0              # as an undo step restores it: no update call
    assert ui_state.ui_of_session(speed).values["speed"] == [(0, 2.0)]
    handlers.on_undo()
    assert ui_state.ui_of_session(speed).values["speed"] == [(0, 2.0), (4, 5.0)]
    scene.frame_set(6)
    assert speed.rt.globals["s"] == 5.0
