"""The screen areas drawn over the 3D Viewport with ``gpu`` and ``blf``.

A thin layer: the pure :func:`~script_addon.interface.layout.layout` places a
program's screen (menus with blink and invert feedback, dials, sliders,
buttons, 2-D locators, labels, symbols, bars, scales, pie charts, 2-D plots,
the prompt) on the viewport's region; :func:`batches` turns its display list
into triangles, lines and texts per colour role (no GPU needed, tested), and
:func:`draw` sends them to the GPU. One ``POST_PIXEL`` draw handler on
``SpaceView3D`` is added on register (once) and removed on unregister.

Clicks go to ``script_anim.overlay_click`` (operators/overlay.py), which asks
:func:`click` whether the overlay takes them.

The overlay shows the program of the scene that declared areas last (one
program at a time), while ``scene.script_anim.overlay`` is on.
"""

from __future__ import annotations

import time

import bpy

from ..interface.layout import hit_test, layout
from . import session as S
from .ui_state import tag_redraw

COLORS = {
    "fg": (0.92, 0.92, 0.92, 1.0),
    "dim": (0.55, 0.55, 0.58, 0.9),
    "bg": (0.08, 0.08, 0.1, 0.6),
    "accent": (1.0, 0.62, 0.16, 1.0),
    "inverse": (0.08, 0.08, 0.1, 1.0),
    "blink": (1.0, 0.9, 0.3, 1.0),
}
_HANDLE = []           # the draw handler (at most one)
_BLINK_TIMER = []


def enabled(scene):
    settings = getattr(scene, "script_anim", None)
    return bool(getattr(settings, "overlay", True)) if settings is not None else False


def ui_for_scene(scene):
    """The BlenderUI whose screen the overlay shows, or None."""
    if scene is None or not enabled(scene):
        return None
    found = None
    for sess in S.sessions_of(scene):
        ui = getattr(sess.rt, "ui", None) if sess.rt is not None else None
        if ui is not None and hasattr(ui, "shown_view") and ui.board:
            found = ui
    return found


def region_layout(ui, width, height, now=None, inset=(0, 0, 0, 0)):
    """The layout of ``ui``'s screen on a ``width`` x ``height`` region."""
    return layout(ui.shown_view(), width, height, frozenset(ui.blinking(now)), inset)


def region_insets(area, preferences=None):
    """``(left, bottom, right, top)`` pixels of the viewport's window region that
    its toolbar, sidebar and headers cover (with region overlap on), so the
    screen areas are not drawn under them."""
    prefs = preferences or bpy.context.preferences
    if area is None or not getattr(prefs.system, "use_region_overlap", False):
        return (0, 0, 0, 0)
    left = right = top = bottom = 0
    for r in area.regions:
        if r.width <= 1 or r.height <= 1:
            continue                      # hidden
        if r.type == "TOOLS":
            left = max(left, r.width)
        elif r.type == "UI":
            right = max(right, r.width)
        elif r.type in ("HEADER", "TOOL_HEADER"):
            if r.alignment == "BOTTOM":
                bottom += r.height
            else:
                top += r.height
    return (left, bottom, right, top)


def batches(lay):
    """``({role: [tri vertices]}, {role: [line vertices]}, [(x, y, text, role)])``."""
    tris, lines, texts = {}, {}, []
    for p in lay.prims:
        q = p.pts
        if p.kind in ("rect", "backdrop"):
            x0, y0, x1, y1 = q
            tris.setdefault(p.role, []).extend(
                [(x0, y0), (x1, y0), (x1, y1), (x0, y0), (x1, y1), (x0, y1)])
        elif p.kind == "frame":
            x0, y0, x1, y1 = q
            lines.setdefault(p.role, []).extend(
                [(x0, y0), (x1, y0), (x1, y0), (x1, y1), (x1, y1), (x0, y1),
                 (x0, y1), (x0, y0)])
        elif p.kind == "poly":
            pts = list(zip(q[0::2], q[1::2]))
            out = tris.setdefault(p.role, [])
            for a, b in zip(pts[1:], pts[2:]):
                out.extend([pts[0], a, b])
        elif p.kind == "lines":
            lines.setdefault(p.role, []).extend(zip(q[0::2], q[1::2]))
        elif p.kind == "text":
            texts.append((q[0], q[1], p.text, p.role))
    return tris, lines, texts


def draw():
    """The draw handler: the overlay of the scene's program, if any."""
    try:
        context = bpy.context
        ui = ui_for_scene(context.scene)
        region = context.region
        if ui is None or region is None:
            return
        inset = region_insets(context.area)
        _draw_layout(region_layout(ui, region.width, region.height, inset=inset))
    except Exception as e:  # noqa: BLE001 - never raise into Blender's drawing
        if not getattr(draw, "_reported", False):
            draw._reported = True
            print(f"Script: cannot draw the interface overlay: {type(e).__name__}: {e}")


def _draw_layout(lay):
    import blf
    import gpu
    from gpu_extras.batch import batch_for_shader
    shader = gpu.shader.from_builtin("UNIFORM_COLOR")
    tris, lines, texts = batches(lay)
    gpu.state.blend_set("ALPHA")
    for role, verts in tris.items():
        batch = batch_for_shader(shader, "TRIS", {"pos": verts})
        shader.uniform_float("color", COLORS.get(role, COLORS["fg"]))
        batch.draw(shader)
    gpu.state.line_width_set(1.5)
    for role, verts in lines.items():
        batch = batch_for_shader(shader, "LINES", {"pos": verts})
        shader.uniform_float("color", COLORS.get(role, COLORS["fg"]))
        batch.draw(shader)
    gpu.state.line_width_set(1.0)
    font = 0
    blf.size(font, 12)
    for x, y, text, role in texts:
        blf.color(font, *COLORS.get(role, COLORS["fg"]))
        blf.position(font, x, y, 0)
        blf.draw(font, text)
    gpu.state.blend_set("NONE")


def click(scene, width, height, x, y, inset=(0, 0, 0, 0)):
    """A click at region pixel ``(x, y)``: True if the overlay took it."""
    ui = ui_for_scene(scene)
    if ui is None:
        return False
    hit = hit_test(region_layout(ui, width, height, inset=inset), x, y)
    if hit is None:
        return False
    name, kind, value = hit
    if kind == "pick":
        ui.pick(name, int(value))
        _blink_redraws()
    elif kind == "press":
        ui.press(name)
    elif kind == "point":
        ui.set_point(name, value)
    else:                                   # dial, slider: the stored value
        item = ui._find_item(name)
        if item is not None:
            item.value = float(value)       # its update records the change
        else:
            ui.changed(name, float(value))
    tag_redraw()
    return True


def _blink_redraws():
    """Redraw the viewports while a pick blinks."""
    if bpy.app.background or _BLINK_TIMER:
        return
    end = time.monotonic() + 0.7

    def tick():
        tag_redraw(("VIEW_3D",))
        if time.monotonic() < end:
            return 0.05
        _BLINK_TIMER.clear()
        return None

    _BLINK_TIMER.append(tick)
    bpy.app.timers.register(tick, first_interval=0.05)


def register():
    if not _HANDLE:
        _HANDLE.append(bpy.types.SpaceView3D.draw_handler_add(draw, (), "WINDOW",
                                                              "POST_PIXEL"))


def unregister():
    while _HANDLE:
        bpy.types.SpaceView3D.draw_handler_remove(_HANDLE.pop(), "WINDOW")
    for tick in _BLINK_TIMER:
        if bpy.app.timers.is_registered(tick):
            bpy.app.timers.unregister(tick)
    _BLINK_TIMER.clear()
