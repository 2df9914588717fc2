"""The screen areas of thesis §3.3 in the terminal: the built-ins, --set values,
waits from standard input, the board's histories, the layout and its hit tests,
and the areas drawn on the ReGIS and VS100 display devices. Pure: no bpy."""

from __future__ import annotations

import io
import math

import pytest

import regis_reader as rr
from script_addon.builtins.registry import BUILTINS
from script_addon.devices.regis_palette import WHITE
from script_addon.errors import ScriptError
from script_addon.interface import layout as L
from script_addon.interface.board import Board, Element, View
from script_addon.interface.strokes import layout_lines, layout_segments, text_segments
from script_addon.runtime.interp import Runtime

AREA_BUILTINS = ("selection", "selected", "push_selection", "pop_selection",
                 "wait_selection", "dial", "locator2", "wait_button", "wait_value",
                 "wait_text", "wait_point", "textlabel", "symbol", "vbar", "hbar", "scale",
                 "pie", "plot", "clearplot", "enable_area", "disable_area")


def run(src, sets=None, stdin="", options=None):
    out, err = io.StringIO(), io.StringIO()
    opts = {"set": dict(sets or {})}
    opts.update(options or {})
    rt = Runtime(out=out.write, err=err.write, options=opts, stdin=io.StringIO(stdin))
    rt.run_source(src, "areas.s")
    return rt, out.getvalue(), err.getvalue()


def test_every_block_is_in_the_one_table():
    for name in AREA_BUILTINS:
        b = BUILTINS.get(name)
        assert b is not None and b.group == "interface" and b.doc, name
    assert BUILTINS.get("wait_text").returns == "s"
    assert BUILTINS.get("selection").synopsis() == "selection(string, string, [real])"
    assert BUILTINS.get("pie").synopsis() == "pie(string, real...)"


def test_selection_exclusive_and_inclusive_with_set():
    src = ('print("%g %g %g %g %g\\n", selection("m", "a|b|c"), selection("n", "x|y|z", 1), '
           'selected("n", "x"), selected("n", 1), selected("m", "c"));')
    _, out, _ = run(src)
    assert out == "-1 0 0 0 0\n"
    _, out, _ = run(src, {"m": "c", "n": "x,z"})
    assert out == "2 2 1 0 1\n"


def test_menu_hierarchy_push_and_pop():
    src = """
    selection("top", "objects|lights"); selection("objects", "ball|cube");
    print("%g ", push_selection("top")); print("%g ", push_selection("top"));
    print("%g ", push_selection("objects")); print("%g\\n", pop_selection());
    """
    rt, out, _ = run(src)
    assert out == "1 1 2 1\n"
    assert rt.ui.board.view().stack == ("top",)
    with pytest.raises(ScriptError, match="no menu was pushed"):
        run('pop_selection();')
    with pytest.raises(ScriptError, match="no selection menu named 'x'"):
        run('push_selection("x");')


WAITS = """
real k, v, u;
string s;
selection("m", "ball|cube|arm", 1);
dial("d", 0, 10, 1);
textfield("f", "none");
locator2("p", 0);
script ask()
{
    k = wait_selection("m");
    wait_button("go");
    v = wait_value("d");
    s = wait_text("f");
    u = wait_point("p");
    print("%g %g %g %s %g %g %g\\n", k, selection("m", "ball|cube|arm", 1), v, s, u,
          locator2("p", 1), dial("d", 0, 10, 1));
    stop;
}
play ask();
"""


def test_waits_read_standard_input():
    _, out, err = run(WAITS, stdin="cube\n\n99\nhello there\n0.25,0.5\n")
    assert out == "1 1 10 hello there 0.25 0.5 10\n"
    assert "m (ball|cube|arm)? " in err and "d (0 to 10)? " in err
    with pytest.raises(ScriptError, match="standard input ended"):
        run(WAITS, stdin="cube\n")
    with pytest.raises(ScriptError, match="has no item 'sphere'"):
        run(WAITS, stdin="sphere\n")


def test_a_wait_in_a_disabled_area_is_an_error():
    with pytest.raises(ScriptError, match="the menu area is disabled"):
        run('selection("m", "a|b"); disable_area("menu"); wait_selection("m");', stdin="a\n")
    _, out, _ = run('print("%g %g %g\\n", disable_area("view"), enable_area("view"), '
                    'enable_area("view"));')
    assert out == "1 0 1\n"
    with pytest.raises(ScriptError, match="no area 'sidebar'"):
        run('disable_area("sidebar");')


def test_output_formats_go_on_the_board_and_check_their_arguments():
    rt, out, _ = run("""
    print("%g %g %g %g %g\\n", vbar("v", 3, 0, 10), hbar("h", 2, 0, 4), scale("s", 7, 0, 10),
          pie("p", 1, -2, 3), plot("xy", 1, 5));
    plot("xy", 2, 6); textlabel("l", "t=%g", 4); symbol("sym", "arrow");
    """)
    assert out == "3 2 7 4 5\n"
    view = rt.ui.board.view()
    assert view.values["p"] == (1.0, 0.0, 3.0) and view.values["l"] == "t=4"
    assert view.plots["xy"] == [(1.0, 5.0), (2.0, 6.0)]
    rt, _, _ = run('plot("xy", 1, 5); clearplot("xy"); plot("xy", 3, 3);')
    assert rt.ui.board.view().plots["xy"] == [(3.0, 3.0)]
    for bad, msg in (('symbol("s", "blob");', "no shape 'blob'"),
                     ('vbar("v", 1, 5, 0);', "minimum 5 is above maximum 0"),
                     ('dial("d", 1, 0);', "minimum 1 is above maximum 0"),
                     ('vbar("v", 1, 0, 1); hbar("v", 1, 0, 1);', "cannot also be a hbar"),
                     ('locator2("p", 2);', "must be 0 or 1")):
        with pytest.raises(ScriptError, match=msg) as e:
            run(bad)
        assert e.value.format().startswith("areas.s:1:")


def test_board_histories_and_tokens():
    b = Board()
    b.declare(Element("vbar", "v"))
    b.begin(-1, None)
    b.set("v", -1, 1.0)
    for c in range(4):
        b.begin(c, ("run", c))
        b.set("v", c, float(c * 10))
        b.add_point("p", c, c, c)
    assert b.view(1).values["v"] == 10.0 and b.view(1).plots["p"] == [(0, 0), (1, 1)]
    assert b.view(-1).values["v"] == 1.0
    b.begin(2, ("again", 2))            # cycle 2 computed again: 2 and later forgotten
    assert b.view(None).values["v"] == 10.0 and b.view(None).plots["p"] == [(0, 0), (1, 1)]


def _view(**kw):
    return View(**kw)


def test_layout_places_the_four_areas_and_hit_tests_them():
    menu = Element("selection", "m", 0, 0, ("ball", "cube", "arm"))
    dial = Element("dial", "d", 0.0, 100.0)
    pad = Element("locator2", "p")
    bar = Element("vbar", "v", 0, 10)
    view = _view(elements=[menu, dial, pad, bar],
                 values={"m": 1.0, "d": 50.0, "p": (0.5, 0.5), "v": 5.0},
                 stack=("m",), enabled={a: True for a in ("menu", "control", "prompt",
                                                          "view")}, prompt="pick one")
    lay = L.layout(view, 800, 600)
    assert set(lay.areas) == {"menu", "control", "prompt", "view"}
    assert lay.areas["prompt"] == (L.M, L.M, 800 - L.M, L.M + L.PROMPT_H)
    assert lay.areas["menu"][0] == L.M and lay.areas["view"][2] == 800 - L.M
    # the selected item is inverted, the others framed
    picks = [h for h in lay.hits if h.kind == "pick"]
    assert [h.data for h in picks] == [(0,), (1,), (2,)]
    rect1 = picks[1].rect
    assert L.Prim("rect", "fg", tuple(map(float, rect1))) in lay.prims
    assert any(p.kind == "text" and p.role == "inverse" and p.text == "cube" for p in lay.prims)
    # the blink lights a picked item
    blinked = L.layout(view, 800, 600, blink={("m", 2)})
    assert L.Prim("rect", "blink", tuple(map(float, picks[2].rect))) in blinked.prims
    x0, y0, x1, y1 = picks[2].rect
    assert L.hit_test(lay, (x0 + x1) / 2, (y0 + y1) / 2) == ("m", "pick", 2)
    # dial: straight up is the middle of its range, the minimum at the bottom left
    cx, cy, lo, hi = next(h for h in lay.hits if h.kind == "dial").data
    assert L.hit_test(lay, cx, cy + 10)[2] == pytest.approx(50.0)
    a = L.DIAL_FROM
    assert L.hit_test(lay, cx + 10 * math.cos(a), cy + 10 * math.sin(a))[2] == \
        pytest.approx(0.0, abs=1e-9)
    px, py, s = next(h for h in lay.hits if h.kind == "point").data
    assert L.hit_test(lay, px + s, py) == ("p", "point", (1.0, 0.0))
    assert L.hit_test(lay, 400, 300) is None
    # a disabled area is not drawn and takes no clicks
    view.enabled["menu"] = False
    off = L.layout(view, 800, 600)
    assert "menu" not in off.areas and not [h for h in off.hits if h.kind == "pick"]
    assert "ball" not in off.texts()


def test_layout_reports_what_does_not_fit():
    bars = [Element("vbar", f"b{i}", 0, 1) for i in range(20)]
    lay = L.layout(_view(elements=bars, enabled={}), 640, 480)
    assert lay.hidden and lay.hidden[-1] == "b19"
    assert all(p.pts[1] >= 0 for p in lay.prims)


def test_blink_is_a_short_flash():
    assert L.blinking(10.0, 10.0) and not L.blinking(10.0, 10.0 + L.BLINK_PERIOD)
    assert not L.blinking(10.0, 11.0) and not L.blinking(None, 1.0)


def test_stroke_text_and_layout_segments():
    segs = text_segments("AB 1", 10, 20)
    assert len(segs) > 0 and segs[:, [0, 2]].min() >= 10 and segs[:, [1, 3]].min() >= 20
    assert segs[:, [0, 2]].max() < 10 + 4 * 0.6 * L.TEXT
    lay = L.Layout(100, 100)
    lay.add("frame", "fg", (0, 0, 10, 10))
    assert layout_segments(lay).shape == (4, 4)
    lay.add("rect", "accent", (0, 0, 10, 10))       # outline + hatching
    assert layout_segments(lay).shape[0] > 8


AREA_FRAME = """
initdisplay();
selection("objects", "ball|cube|arm");
push_selection("objects");
script ui() {
    dial("rot", 0, 360, 90); vbar("speed", t, 0, 10); plot("h", t, t * t);
    prompt("frame %g", t);
    cleardisplay(); flushdisplay();
    if (t == 2) stop;
}
play ui();
"""


def test_the_areas_are_drawn_on_the_regis_and_vs100_devices(tmp_path):
    rgs = tmp_path / "ui.rgs"
    run(AREA_FRAME, options={"display": "regis", "output": str(rgs)})
    frames = rr.read_frames(rgs.read_text())
    assert len(frames) == 3
    plain = tmp_path / "plain.rgs"
    run(AREA_FRAME.replace('selection("objects", "ball|cube|arm");\npush_selection'
                           '("objects");', "").replace(
        'dial("rot", 0, 360, 90); vbar("speed", t, 0, 10); plot("h", t, t * t);\n'
        '    prompt("frame %g", t);', ""),
        options={"display": "regis", "output": str(plain)})
    assert all(not f.lines for f in rr.read_frames(plain.read_text()))
    assert all(len(f.lines) > 100 for f in frames)      # menus, dial, bar, plot, text
    assert all(set(f.colors) == {WHITE} for f in frames)  # areas are drawn in white
    assert frames[0].lines != frames[2].lines            # the bar and prompt moved
    out = tmp_path / "vs"
    run(AREA_FRAME, options={"display": "vs100", "output": str(out) + "/"})
    xbm = sorted(out.iterdir())
    assert len(xbm) == 3
    bits = xbm[0].read_text()
    assert bits.count("0x00") < bits.count("0x") * 0.995  # something is drawn


def test_the_interface_sample_picks_turns_plots_and_shows_speed(monkeypatch):
    from conftest import ROOT
    from script_addon import cli
    monkeypatch.chdir(ROOT)
    seen = {}

    def probe(rt, root, count):
        seen[count] = {n: (rt.world.getobj(n, "pz"), rt.world.getobj(n, "rz"))
                       for n in ("ball", "cylinder", "arm2")}

    out, err = io.StringIO(), io.StringIO()
    args = cli.build_parser().parse_args(["samples/interface.s", "--set", "scene=objects",
                                          "--set", "objects=cylinder", "--set", "turn=90"])
    rt = cli.make_runtime(args, out=out.write, err=err.write, stdin=io.StringIO(""))
    rt.options["after_cycle"] = probe
    rt.run_file("samples/interface.s")
    assert err.getvalue() == ""
    view = rt.ui.board.view()
    assert view.stack == ("scene",)                    # objects was pushed, then popped
    assert view.values["object"] == "cylinder"
    assert len(view.plots["height"]) == 97 and max(y for _, y in view.plots["height"]) > 2.9
    assert 0 <= view.values["speed"] <= 0.5
    assert seen[13]["cylinder"][0] == pytest.approx(3.0)           # it hops
    assert seen[13]["cylinder"][1] == pytest.approx(math.pi / 2)   # turned by the dial
    assert seen[13]["ball"][0] == 0.0                               # the others rest


def test_an_inset_keeps_the_screen_off_the_edges():
    menu = Element("selection", "m", 0, 0, ("a", "b"))
    dial = Element("dial", "d", 0.0, 10.0)
    pad = Element("locator2", "p")
    view = View(elements=[menu, dial, pad], values={"d": 5.0}, enabled={}, prompt="hi")
    plain = L.layout(view, 800, 600)
    inset = L.layout(view, 840, 650, inset=(30, 20, 10, 30))
    assert [p.kind for p in inset.prims] == [p.kind for p in plain.prims]
    for a, b in zip(plain.prims, inset.prims):
        assert b.pts == tuple(v + (30 if i % 2 == 0 else 20) for i, v in enumerate(a.pts))
    assert len(plain.hits) == 4
    for h in plain.hits:
        x, y = (h.rect[0] + h.rect[2]) / 2 + 1, (h.rect[1] + h.rect[3]) / 2 + 1
        assert L.hit_test(plain, x, y) is not None
        assert L.hit_test(inset, x + 30, y + 20) == L.hit_test(plain, x, y)
    cx, cy, _, _ = next(h for h in plain.hits if h.kind == "dial").data
    assert L.hit_test(inset, cx + 30, cy + 20 + 10)[2] == pytest.approx(5.0)


def test_wait_locator_reads_a_point_and_menu_items_can_be_symbols():
    _, out, err = run('script s() { print("%g %g %g\\n", wait_locator("cursor"), '
                      'locator("cursor", 1), locator("cursor", 2)); stop; } play s();',
                      stdin="1, 2 3\n")
    assert out == "1 2 3\n" and "cursor (x,y,z)? " in err
    menu = Element("selection", "m", 0, 0, ("@circle", "@cross", "word"))
    lay = L.layout(View(elements=[menu], values={"m": 0.0}, enabled={}), 640, 480)
    assert lay.texts() == ["m [1]", "word"]                # the symbols are drawn
    assert any(p.kind == "lines" and p.role == "inverse" for p in lay.prims)


def test_the_terminal_board_keeps_only_the_latest_state():
    rt, _, _ = run('script s() { vbar("v", t, 0, 5000); plot("p", t, t); prompt("%g", t); '
                   'if (t == 2999) stop; } play s();')
    b = rt.ui.board
    assert not b.history and b.values["v"] == [(2999, 2999.0)]
    assert b.prompts == [(2999, "2999")] and len(b.plots["p"]) == 512
    assert b.view().values["v"] == 2999.0


def test_device_lines_are_white_unless_an_area_has_a_colour():
    lay = L.Layout(640, 480)
    lay.add("frame", "fg", (10, 10, 50, 40))
    lay.add("lines", "accent", (0, 0, 5, 5), color=(1.0, 0.0, 0.0))
    lay.add("backdrop", "bg", (0, 0, 640, 480))
    segs, colors = layout_lines(lay)
    assert segs.shape == (5, 4) and colors.shape == (5, 3)
    assert (segs == layout_segments(lay)).all()
    assert colors[:4].tolist() == [[1.0, 1.0, 1.0]] * 4 and colors[4].tolist() == [1, 0, 0]
