"""The screen areas inside Blender: the board follows the timeline, waits hold the
program and resume on an answer, overlay clicks (through the pure layout), the
draw handler added once and removed, and the same program in the terminal."""

from __future__ import annotations

import io

import bpy
import pytest

import regis_reader as rr
from script_addon.bridge import overlay
from script_addon.bridge import session as S
from script_addon.bridge import ui_state
from script_addon.interface.layout import layout
from script_addon.runtime.interp import Runtime
from test_panel_text import new_text

pytestmark = pytest.mark.bpy

W, H = 800, 600

PICK = """
real k;
selection("objects", "ball|cube|arm");
push_selection("objects");
script ui()
{
    print("before t=%g\\n", t);
    if (t == 3) {
        k = wait_selection("objects");
        print("picked %g\\n", k);
    }
    plot("h", t, t * t);
    vbar("speed", t, 0, 10);
    if (t == 6) stop;
}
play ui();
"""


def terminal(src, stdin=""):
    out, err = io.StringIO(), io.StringIO()
    rt = Runtime(out=out.write, err=err.write, stdin=io.StringIO(stdin))
    rt.run_source(src, "pick.s")
    return out.getvalue()


def centre_of_item(ui, menu, index):
    lay = layout(ui.shown_view(), W, H)
    for h in lay.hits:
        if h.name == menu and h.kind == "pick" and h.data == (index,):
            x0, y0, x1, y1 = h.rect
            return (x0 + x1) / 2, (y0 + y1) / 2
    raise AssertionError(f"no item {index} of {menu} on the overlay")


@pytest.fixture
def pick(addon):
    return S.run_text(new_text("pick.s", PICK), bpy.context.scene)


def test_a_wait_holds_the_program_until_a_pick_answers_it(pick):
    scene = bpy.context.scene
    scene.frame_set(10)                         # would be cycles 0..9
    assert pick.waiting is not None and pick.waiting.name == "objects"
    assert pick.waiting.cycle == 3 and pick.done == 3   # held after cycle 2
    log = list(pick.log)
    assert log == ["before t=0", "before t=1", "before t=2", "before t=3"]
    ui = ui_state.ui_of_session(pick)
    assert ui.shown_view().plots["h"] == [(0, 0), (1, 1), (2, 4)]
    scene.frame_set(12)                         # still held, nothing printed again
    assert pick.done == 3 and list(pick.log) == log
    # the timeline holds at the waiting frame (in Blender's UI from a timer)
    from script_addon.bridge import ui_waits
    ui_waits.hold_now(pick)
    assert scene.frame_current == 4 == ui_waits.waiting_frame(pick)
    assert pick.done == 3 and list(pick.log) == log
    scene.frame_set(12)
    x, y = centre_of_item(ui, "objects", 2)
    assert overlay.click(scene, W, H, x, y)
    assert pick.waiting is None and pick not in ui_waits._HELD
    # the cycle ran again with the answer; its output before the wait is not repeated
    assert list(pick.log)[4:] == ["picked 2", "before t=4", "before t=5", "before t=6"]
    assert pick.rt.globals["k"] == 2.0
    assert ui_state.find_item(scene, "pick.s", "objects").value == 2.0
    assert ui.shown_view().plots["h"][-1] == (6, 36)
    assert ("objects", 2) in ui.picked_at
    # the terminal runs the same program the same way with the pick on standard input
    assert terminal(PICK, "arm\n").splitlines() == list(pick.log)


def test_scrubbing_back_and_forth_after_the_answer_replays_it(pick):
    scene = bpy.context.scene
    scene.frame_set(6)
    ui = ui_state.ui_of_session(pick)
    assert overlay.click(scene, W, H, *centre_of_item(ui, "objects", 1))
    scene.frame_set(7)
    n = len(pick.log)
    scene.frame_set(2)
    assert pick.rt.globals["k"] == 0.0 and pick.waiting is None
    assert ui.shown_view().plots["h"] == [(0, 0), (1, 1)]
    scene.frame_set(7)
    assert pick.rt.globals["k"] == 1.0 and pick.waiting is None
    assert len(pick.log) == n                   # replayed cycles print nothing
    view = ui.shown_view()
    assert view.values["speed"] == 6.0 and len(view.plots["h"]) == 7


def test_a_click_elsewhere_passes_through(pick):
    scene = bpy.context.scene
    scene.frame_set(2)
    assert not overlay.click(scene, W, H, W / 2, H / 2)
    scene.script_anim.overlay = False
    assert overlay.ui_for_scene(scene) is None
    assert not overlay.click(scene, W, H, *centre_of_item(ui_state.ui_of_session(pick),
                                                          "objects", 0))


DIALS = """
real r, u;
script ui()
{
    r = dial("rot", 0, 360, 90);
    u = locator2("pad", 0);
    if (button("go")) print("go t=%g\\n", t);
    textlabel("angle", "%g", r);
}
play ui();
"""


def _hit(ui, kind, name):
    lay = layout(ui.shown_view(), W, H)
    return next(h for h in lay.hits if h.kind == kind and h.name == name)


def test_dials_buttons_and_the_2d_locator_take_clicks(addon):
    scene = bpy.context.scene
    sess = S.run_text(new_text("dials.s", DIALS), scene)
    scene.frame_set(4)
    ui = ui_state.ui_of_session(sess)
    assert sess.rt.globals["r"] == 90.0 and sess.rt.globals["u"] == 0.5
    cx, cy, lo, hi = _hit(ui, "dial", "rot").data
    assert overlay.click(scene, W, H, cx, cy + 20)          # straight up: the middle
    assert ui_state.find_item(scene, "dials.s", "rot").value == pytest.approx(180.0)
    x0, y0, s = _hit(ui, "point", "pad").data
    assert overlay.click(scene, W, H, x0 + 0.25 * s, y0 + 0.75 * s)
    b = _hit(ui, "press", "go").rect
    assert overlay.click(scene, W, H, (b[0] + b[2]) / 2, (b[1] + b[3]) / 2)
    scene.frame_set(6)
    assert sess.rt.globals["r"] == pytest.approx(180.0)
    assert sess.rt.globals["u"] == pytest.approx(0.25)
    assert "go t=4" in list(sess.log)
    scene.frame_set(2)                                     # before the clicks
    assert sess.rt.globals["r"] == 90.0 and sess.rt.globals["u"] == 0.5


def test_the_draw_handler_is_added_once_and_removed_on_unregister(addon):
    assert len(overlay._HANDLE) == 1
    overlay.register()                                     # again: still one
    assert len(overlay._HANDLE) == 1
    handle = overlay._HANDLE[0]
    overlay.unregister()
    assert overlay._HANDLE == []
    with pytest.raises((ValueError, RuntimeError, TypeError)):
        bpy.types.SpaceView3D.draw_handler_remove(handle, "WINDOW")  # really gone
    overlay.register()
    assert len(overlay._HANDLE) == 1


def test_batches_cover_every_primitive(pick):
    bpy.context.scene.frame_set(3)
    ui = ui_state.ui_of_session(pick)
    lay = overlay.region_layout(ui, W, H)
    tris, lines, texts = overlay.batches(lay)
    assert sum(len(v) for v in tris.values()) % 3 == 0
    assert sum(len(v) for v in lines.values()) % 2 == 0
    assert [t[2] for t in texts] == lay.texts()
    assert set(tris) | set(lines) | {t[3] for t in texts} <= set(overlay.COLORS)
    # drawing needs a GPU: in background mode the handler reports it and raises nothing
    overlay.draw()


def test_a_wait_in_the_top_level_is_a_clear_error(addon):
    sess = S.run_text(new_text("top.s", 'selection("m", "a|b"); wait_selection("m");'),
                      bpy.context.scene)
    assert sess.error is not None
    assert "cannot be in the top level inside Blender" in sess.error.format()
    assert sess.error.format().startswith("top.s:1:")


def test_the_controls_panel_shows_dials_menus_points_and_the_wait(addon, pick):
    from test_panel_text import Layout
    scene = bpy.context.scene
    scene.frame_set(8)
    assert addon.panels.controls.waiting_line(pick) == "Waiting for a pick in 'objects'"
    layout = Layout()
    addon.panels.controls.draw_controls(layout, bpy.context)
    assert "Waiting for a pick in 'objects'" in layout.texts()
    picks = [e for e in layout.log if e[0] == "operator" and e[1] == "script_anim.selection_pick"]
    assert [e[2] for e in picks] == ["ball", "cube", "arm"]
    assert picks[0][3].values == {"program": "pick.s", "control": "objects", "index": 0}
    # the panel's button answers the wait as a click in the overlay does
    assert bpy.ops.script_anim.selection_pick(program="pick.s", control="objects",
                                              index=1) == {"FINISHED"}
    assert pick.waiting is None and pick.rt.globals["k"] == 1.0
    sess = S.run_text(new_text("dials.s", DIALS), scene)
    scene.frame_set(2)
    layout = Layout()
    addon.panels.controls.draw_controls(layout, bpy.context)
    assert ("prop", "value", "rot (0 to 360)") in layout.log
    assert "pad: 0.50, 0.50" in layout.texts()
    assert sess.rt.controls["pad"].kind == "locator2"


def test_the_empty_controls_panel_lists_every_kind(addon):
    from test_panel_text import Layout
    from script_addon.builtins.ui import KINDS
    layout = Layout()
    addon.panels.controls.draw_controls(layout, bpy.context)
    text = " ".join(layout.texts())
    assert text.startswith("No controls")
    for kind in KINDS:
        assert kind in text, kind
    assert not any(e[0] == "label" and e[2] for e in layout.log)   # nothing in red


FRAMES = """
selection("objects", "ball|cube|arm");
push_selection("objects");
initdisplay();
script ui() { dial("rot", 0, 360, 90); vbar("speed", t, 0, 10); prompt("frame %g", t);
              cleardisplay(); flushdisplay(); }
play ui();
"""


def test_the_display_device_of_a_blender_session_shows_the_areas(addon, tmp_path):
    out = tmp_path / "ui.rgs"
    sess = S.run_text(new_text("frames.s", FRAMES), bpy.context.scene,
                      options={"display": "regis", "output": str(out)})
    bpy.context.scene.frame_set(4)
    sess.rt.display.close()
    stream = out.read_text()
    frames = rr.read_frames(stream)
    assert len(frames) == 4
    terminal_out = tmp_path / "t.rgs"
    rt = Runtime(out=io.StringIO().write, err=io.StringIO().write,
                 options={"display": "regis", "output": str(terminal_out), "frames": 4})
    rt.run_source(FRAMES, "frames.s")
    rt.close()
    assert stream == terminal_out.read_text()                  # the terminal's frames
    assert all(len(f.lines) > 100 for f in frames)


def test_the_overlay_keeps_off_the_toolbar_sidebar_and_header(addon):
    window = bpy.context.window_manager.windows[0]
    area = window.screen.areas[0]
    area.type = "VIEW_3D"
    inset = overlay.region_insets(area)
    assert len(inset) == 4 and all(v >= 0 for v in inset)
    prefs = bpy.context.preferences
    old = prefs.system.use_region_overlap
    try:
        prefs.system.use_region_overlap = False
        assert overlay.region_insets(area) == (0, 0, 0, 0)
    finally:
        prefs.system.use_region_overlap = old
    assert overlay.region_insets(None) == (0, 0, 0, 0)


def test_wait_locator_holds_until_the_cursor_moves(addon):
    scene = bpy.context.scene
    scene.cursor.location = (0, 0, 0)
    sess = S.run_text(new_text("where.s", 'real x, z;\nscript s() {\n  if (t == 2) {\n'
                                          '    x = wait_locator("cursor"); '
                                          'z = locator("cursor", 2);\n  }\n}\nplay s();'), scene)
    scene.frame_set(6)
    assert sess.waiting is not None and sess.waiting.how == "point3" and sess.done == 2
    scene.cursor.location = (1.5, 2.0, 3.0)
    assert ui_state.check_locators(scene)        # what the depsgraph handler does
    assert sess.waiting is None
    assert (sess.rt.globals["x"], sess.rt.globals["z"]) == (1.5, 3.0)


def test_a_bake_past_an_unanswered_wait_fails_and_leaves_the_scene(pick):
    scene = bpy.context.scene
    with pytest.raises(RuntimeError, match="waits for 'objects' at frame 4: answer it"):
        bpy.ops.script_anim.bake(use_scene_range=False, frame_start=1, frame_end=10)
    assert "pick.s" in S.SESSIONS and S.SESSIONS["pick.s"].bound
    scene.frame_set(6)
    ui = ui_state.ui_of_session(pick)
    assert overlay.click(scene, W, H, *centre_of_item(ui, "objects", 0))
    assert bpy.ops.script_anim.bake(use_scene_range=False, frame_start=1,
                                    frame_end=10) == {"FINISHED"}


AREAS = """
selection("m", "a|b");
script s() { dial("d", 0, 1); if (t == 3) disable_area("menu"); if (t == 6) enable_area("menu"); }
play s();
"""


def test_areas_are_enabled_and_disabled_by_the_program_frame_by_frame(addon):
    scene = bpy.context.scene
    sess = S.run_text(new_text("areas.s", AREAS), scene)
    ui = ui_state.ui_of_session(sess)

    def picks():
        return [h for h in layout(ui.shown_view(), W, H).hits if h.kind == "pick"]

    scene.frame_set(3)                          # cycles 0..2: the menu is on
    assert len(picks()) == 2
    scene.frame_set(5)                          # cycle 3 disabled it
    assert picks() == [] and not overlay.click(scene, W, H, 60, H - 50)
    assert [h.kind for h in layout(ui.shown_view(), W, H).hits] == ["dial"]
    scene.frame_set(8)                          # cycle 6 enabled it again
    assert len(picks()) == 2
    scene.frame_set(2)                          # scrubbing back: on
    assert len(picks()) == 2
    scene.frame_set(6)
    assert picks() == []


def test_a_wait_typed_in_the_console_is_a_clear_error(addon):
    from test_console import type_line
    window = bpy.context.window_manager.windows[0]
    area = window.screen.areas[1]
    area.type = "CONSOLE"
    space = area.spaces.active
    region = next(r for r in area.regions if r.type == "WINDOW")
    ctx = {"window": window, "area": area, "region": region, "space_data": space}
    with bpy.context.temp_override(**ctx):
        assert bpy.ops.console.language(language="script") == {"FINISHED"}
    type_line(ctx, 'selection("m", "a|b");')
    out = type_line(ctx, 'wait_selection("m");')
    assert out[1] == ("ERROR", "<console>:2:1: error: cannot wait for 'm' here: a wait "
                               "must be in a script (it holds the timeline)")
    out = type_line(ctx, 'print("%g\\n", selection("m", "a|b"));')
    assert out[1:] == [("OUTPUT", "-1")]                 # the console goes on


def test_reset_controls_gives_dials_and_menus_their_defaults(pick):
    scene = bpy.context.scene
    sess = S.run_text(new_text("dials.s", DIALS), scene)
    scene.frame_set(3)
    ui_state.find_item(scene, "dials.s", "rot").value = 300
    scene.frame_set(6)
    ui = ui_state.ui_of_session(pick)
    scene.frame_set(2)
    assert ui.pick("objects", 1)           # (the overlay shows dials.s, run last)
    assert ui_state.find_item(scene, "pick.s", "objects").value == 1.0
    for program in ("dials.s", "pick.s"):
        assert bpy.ops.script_anim.controls_reset(program=program) == {"FINISHED"}
    assert ui_state.find_item(scene, "dials.s", "rot").value == 90.0
    assert ui_state.find_item(scene, "pick.s", "objects").value == -1.0
    assert sess.error is None
