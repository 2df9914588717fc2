"""Helpers of the F-curve track tests (no tests here).

``GraphEditor`` turns the biggest area of the factory screen into a Graph
Editor and runs Blender's own operators in it (``graph.clickselect``,
``transform.translate``, ``graph.delete`` ...) through context overrides, as
a user's clicks and drags would. After an operator, Blender's event loop
evaluates the depsgraph (which runs ``depsgraph_update_post``); under the
bpy module :meth:`GraphEditor.tick` does that step.
"""

from __future__ import annotations

import contextlib

import bpy
import numpy as np
import pytest

from script_addon.bridge import session as S

pytestmark = pytest.mark.bpy


def run(source, name="prog.s", scene=None, **kw):
    """Run ``source`` as the Text ``name`` bound to the scene."""
    text = bpy.data.texts.get(name) or bpy.data.texts.new(name)
    text.clear()
    text.write(source)
    sess = S.run_text(text, scene or bpy.context.scene, **kw)
    assert sess.error is None, sess.error and sess.error.format()
    return sess


def tick():
    """What Blender's event loop does after an operator: evaluate the depsgraph."""
    bpy.context.view_layer.update()


class GraphEditor:
    def __init__(self):
        self.window = bpy.context.window_manager.windows[0]
        self.area = max(self.window.screen.areas, key=lambda a: a.width * a.height)
        self.area.type = "GRAPH_EDITOR"
        self.region = next(r for r in self.area.regions if r.type == "WINDOW")

    @contextlib.contextmanager
    def ctx(self, **members):
        with bpy.context.temp_override(window=self.window, area=self.area,
                                       region=self.region, **members):
            yield bpy.context

    def op(self, name, **props):
        module, _, fn = name.partition(".")
        with self.ctx():
            return getattr(getattr(bpy.ops, module), fn)(**props)

    def deselect(self):
        return self.op("graph.select_all", action="DESELECT")

    def click(self, frame, value):
        """Click the keyframe drawn at (frame, value): selects it and makes its
        F-curve the active one."""
        with self.ctx():
            bpy.ops.graph.view_all()
            x, y = self.region.view2d.view_to_region(frame, value, clip=False)
            return bpy.ops.graph.clickselect(mouse_x=x, mouse_y=y, deselect_all=True)

    def drag(self, dx, dy):
        """``G`` on the selection: move it by (dx frames, dy)."""
        return self.op("transform.translate", value=(dx, dy, 0.0))


def keyframes(fc):
    """(co, handle_left, handle_right) arrays of an F-curve."""
    kp = fc.keyframe_points
    n = len(kp)
    out = []
    for attr in ("co", "handle_left", "handle_right"):
        a = np.empty(2 * n, np.float32)
        kp.foreach_get(attr, a)
        out.append(a.reshape(n, 2).astype(float))
    return out
