"""The Blender side of the interface building blocks, and the scene settings.

``bpy.types.Scene.script_anim`` (:class:`SCRIPT_ANIM_PG_settings`) holds what
the Text Editor panel sets for a scene: the display device, its output path,
and the values of the controls programs declare (``slider``, ``button``,
``menu``, ``textfield``; see ``builtins/ui.py``), one
:class:`SCRIPT_ANIM_PG_control` per program and control name, saved in the
.blend.

While the extension is registered, every session's runtime gets a
:class:`BlenderUI` (through ``builtins.ui.HOST``). The timeline decides the
state (SPEC §6), so control input is kept as a *history*: a change made
while the scene shows cycle ``D`` is recorded at ``D``, later entries of that
control are dropped, and the session's checkpoints after ``D`` are
invalidated: the change takes effect at the next frame, and seeking to any
frame gives the state that playing from the start, with the same changes at
the same frames, would give. A button press is a pulse: ``button()`` is 1
during the one cycle that follows the press. ``locator`` samples real object
positions (world space) or the 3D cursor the same way: the first read is
recorded at cycle 0, and a move the handlers notice (depsgraph updates,
frame changes) is recorded like a control change. Running the program again
starts a new history from the saved values; after an undo or redo, stored
values that changed are taken over as changes at the current frame.

This module also finds the add-on preferences (``operators/preferences.py``
registers the class and tells this module its id) and turns preferences and
scene settings into the keyword arguments of ``session.run_text``.

Owns the control histories and the scene settings; the application
handlers that call :func:`check_locators` and :func:`resync_controls` live
in ``bridge/handlers.py`` (this module adds none).
"""

from __future__ import annotations

import os
import tempfile
import types

import bpy
from bpy.props import (BoolProperty, CollectionProperty, EnumProperty, FloatProperty,
                       PointerProperty, StringProperty)
from bpy.types import PropertyGroup

from ..builtins import ui as pure_ui
from ..errors import ScriptRuntimeError
from . import session as S
from .ui_waits import AreaInputs

DISPLAYS = (
    ("DEFAULT", "Default", "The display device chosen in the add-on preferences"),
    ("NONE", "None", "No display output"),
    ("REGIS", "ReGIS (VT125)", "DEC VT125 ReGIS frames written to a .rgs file"),
    ("VS100", "VS100 bitmaps", "DEC VS100 1088 x 864 frames written as XBM files"),
)
#: Preferences when the add-on's preferences cannot be found (tests, scripts).
DEFAULT_PREFERENCES = types.SimpleNamespace(search_paths="", display="NONE",
                                            budget=10.0, trusted=True, memory=1024)
#: The add-on's package name, set by operators/preferences.py on register.
PREFERENCES_ID = None

_quiet = 0                  # >0 while this module writes control values itself
_enum_cache = {}            # items string -> enum items (Blender needs them kept)


# ------------------------------------------------------------ properties
def _session_of_item(item):
    scene = item.id_data
    sess = S.SESSIONS.get(item.program)
    if sess is None or scene is None or sess.scene_name != scene.name:
        return None
    return sess


def _item_changed(item, kind):
    if _quiet:
        return
    sess = _session_of_item(item)
    ui = getattr(sess.rt, "ui", None) if sess is not None and sess.rt is not None else None
    if isinstance(ui, BlenderUI):
        ui.changed(item.name, item.text if kind == "text" else item.value)
    tag_redraw()


def _on_value(self, _context):
    if self.kind == "slider" and self.min <= self.max:
        v = pure_ui.clamp(self.value, self.min, self.max)
        if v != self.value:
            self.value = v          # calls this update again with the clamped value
            return
    _item_changed(self, "value")


def _on_text(self, _context):
    _item_changed(self, "text")


def _menu_items(self, _context):
    key = self.items
    items = _enum_cache.get(key)
    if items is None:
        words = [w.strip() for w in key.split("|")] if key else []
        items = [(str(i), w or "?", "", i) for i, w in enumerate(words)] or \
            [("0", "(empty)", "", 0)]
        _enum_cache[key] = items
    return items


def _choice_get(self):
    n = max(1, len(self.items.split("|"))) if self.items else 1
    return int(pure_ui.clamp(round(self.value), 0, n - 1))


def _choice_set(self, value):
    self.value = float(value)


class SCRIPT_ANIM_PG_control(PropertyGroup):
    """A control a program declared, and its value (saved in the .blend)."""

    program: StringProperty(name="Program", description="Key of the program (text name)")
    kind: StringProperty(name="Kind")
    value: FloatProperty(name="Value", update=_on_value,
                         description="Value of a slider, index of a menu choice")
    text: StringProperty(name="Text", update=_on_text, description="Text of a text field")
    min: FloatProperty(name="Minimum")
    max: FloatProperty(name="Maximum", default=1.0)
    items: StringProperty(name="Items", description="Menu items separated by '|'")
    presses: StringProperty(name="Presses", description="Cycles of a button's presses in "
                            "this run (undo takes a press back)")
    default_value: FloatProperty(name="Default")
    default_text: StringProperty(name="Default Text")
    choice: EnumProperty(name="Choice", items=_menu_items, get=_choice_get, set=_choice_set,
                         description="The chosen menu item")


class SCRIPT_ANIM_PG_settings(PropertyGroup):
    """Script settings of a scene (``scene.script_anim``)."""

    display: EnumProperty(name="Display", items=DISPLAYS, default="DEFAULT",
                          description="Display device of programs run in this scene")
    output: StringProperty(name="Output", subtype="FILE_PATH",
                           description="Where the display writes: a .rgs file for ReGIS, "
                                       "a folder for VS100 (empty: next to the .blend)")
    controls: CollectionProperty(type=SCRIPT_ANIM_PG_control)
    overlay: BoolProperty(name="Interface Overlay", default=True,
                          description="Draw the program's screen areas (menus, dials, bars, "
                                      "plots, the prompt) over the 3D Viewport")


classes = (SCRIPT_ANIM_PG_control, SCRIPT_ANIM_PG_settings)


def settings(scene):
    return scene.script_anim


def find_item(scene, program, name):
    for item in scene.script_anim.controls:
        if item.program == program and item.name == name:
            return item
    return None


def ensure_item(scene, program, control):
    """The stored item of ``control``, created with its default if missing."""
    global _quiet
    item = find_item(scene, program, control.name)
    new = {"kind": control.kind, "min": control.min, "max": control.max,
           "items": "|".join(control.items)}
    if control.kind == "textfield":
        new["default_text"] = control.default
    else:
        new["default_value"] = float(control.default)
    _quiet += 1
    try:
        created = item is None
        if created:
            item = scene.script_anim.controls.add()
            item.program = program
            item.name = control.name
        for attr, value in new.items():    # the range before the value (it clamps)
            if getattr(item, attr) != value:
                setattr(item, attr, value)
        if created:
            if control.kind == "textfield":
                item.text = control.default
            else:
                item.value = float(control.default)
    finally:
        _quiet -= 1
    return item


def reset_items(scene, program=None):
    """Give every stored control (of ``program``) its default value again."""
    for item in scene.script_anim.controls:
        if program is None or item.program == program:
            if item.kind == "textfield":
                item.text = item.default_text
            elif item.kind in ("slider", "menu", "dial", "selection"):
                item.value = item.default_value


# ------------------------------------------------------------- histories
def value_at(history, cycle):
    """The value of a ``[(cycle, value), ...]`` history at ``cycle``."""
    value = history[0][1]
    for c, v in history:
        if c > cycle:
            break
        value = v
    return value


def record(history, cycle, value):
    """A change at ``cycle``: later entries are dropped."""
    history[:] = [(c, v) for c, v in history if c < cycle] + [(cycle, value)]


class BlenderUI(AreaInputs, pure_ui.TerminalUI):
    """Control values from the scene, locators from real positions (see module doc);
    the screen areas' inputs and waits come from :class:`AreaInputs`."""

    def __init__(self, rt, session):
        super().__init__(rt)
        self._areas_init()
        self.sets = {}                # --set is the terminal's; Blender has the panel
        self.session = session
        self.values = {}              # name -> history of float or str values
        self.presses = {}             # name -> cycles in which button() reads 1
        self.points = {}              # locator name -> history of (x, y, z)
        self.prompts = {}             # cycle -> prompt text

    @property
    def cycle(self):
        return self.session.done

    @property
    def scene(self):
        return self.session.scene

    # ---------------------------------------------------------- reading
    def _history(self, control):
        hist = self.values.get(control.name)
        if hist is None:
            value = control.default
            scene = self.scene
            if scene is not None:
                try:
                    item = ensure_item(scene, self.session.key, control)
                    value = item.text if control.kind == "textfield" else item.value
                except (AttributeError, RuntimeError, TypeError):
                    pass          # writing not allowed here: the default it is
            hist = self.values[control.name] = [(0, value)]
        return hist

    def number(self, control):
        value = value_at(self._history(control), self.cycle)
        return float(value) if not isinstance(value, str) else float(control.default)

    def text(self, control):
        value = value_at(self._history(control), self.cycle)
        return value if isinstance(value, str) else control.default

    def pressed(self, control):
        if control.name not in self.presses:       # first read in this run: no presses
            self.presses[control.name] = []
            self._store_presses(control)
        return self.cycle in self.presses[control.name]

    def _store_presses(self, control):
        """Keep a button's presses in the scene, so that undo takes them back."""
        global _quiet
        scene = self.scene
        if scene is None:
            return
        try:
            item = ensure_item(scene, self.session.key, control)
            text = ",".join(str(c) for c in self.presses.get(control.name, ()))
            if item.presses != text:
                _quiet += 1
                try:
                    item.presses = text
                finally:
                    _quiet -= 1
        except (AttributeError, RuntimeError, TypeError):
            pass          # writing not allowed here: the history stays in memory

    def prompt(self, text):
        self.prompts[self.cycle] = text

    def current_prompt(self):
        shown = max(self.cycle - 1, 0)
        keys = [c for c in self.prompts if c <= shown]
        return self.prompts[max(keys)] if keys else ""

    def locator(self, name):
        hist = self.points.get(name)
        if hist is None:
            point = self.live_point(name)
            if point is None:
                raise ScriptRuntimeError(
                    f"locator: no object '{name}' in the scene (use \"cursor\" for the "
                    "3D cursor)")
            hist = self.points[name] = [(0, point)]
        return value_at(hist, self.cycle)

    def live_point(self, name):
        """World position of object ``name`` (or the 3D cursor), None if missing."""
        scene = self.scene
        if scene is None:
            return None
        if name == pure_ui.CURSOR:
            return tuple(float(x) for x in scene.cursor.location)
        obj = scene.objects.get(name)
        if obj is None:
            return None
        return tuple(float(x) for x in obj.matrix_world.translation)

    # ---------------------------------------------------------- changes
    def _changed_at(self):
        """Forget what was computed after the current cycle; returns it."""
        d = self.cycle
        self.session.invalidate(d)
        for c in [c for c in self.prompts if c >= d]:
            del self.prompts[c]
        return d

    def changed(self, name, value):
        """A slider, menu or text field got ``value`` from the panel."""
        d = self._changed_at()
        hist = self.values.get(name)
        if hist is None:   # not read in this run yet: the value holds from the start
            self.values[name] = [(0, value)]
        else:
            record(hist, d, value)
        self.answer(name, value)         # the answer of a wait_value / wait_text

    def press(self, name):
        """The panel's button ``name`` was pressed: 1 during the next cycle."""
        d = self._changed_at()
        self.presses[name] = [c for c in self.presses.get(name, []) if c < d] + [d]
        control = (getattr(self.rt, "controls", None) or {}).get(name)
        if control is not None:
            self._store_presses(control)
        self.answer(name, 1.0)           # the answer of a wait_button

    def _find_item(self, name):
        scene = self.scene
        return find_item(scene, self.session.key, name) if scene is not None else None

    @staticmethod
    def _store_quiet(item, value):
        """Write a stored control value without its update recording a change."""
        global _quiet
        if item is None:
            return
        _quiet += 1
        try:
            item.value = value
        finally:
            _quiet -= 1

    def check_locators(self):
        """Record locators that moved since they were last sampled; True if any.

        A move is measured from the last sample, not from the value at the
        current cycle: going back in time does not move anything."""
        moved = False
        for name, hist in list(self.points.items()):
            point = self.live_point(name)
            if point is None:
                continue
            old = hist[-1][1]
            if max(abs(a - b) for a, b in zip(point, old)) > 1e-7:
                record(hist, self._changed_at(), point)
                moved = True
                self.answer(name, point)         # the answer of a wait_locator
        return moved

    def resync(self):
        """Take over stored values that changed behind the panel's back (undo)."""
        scene = self.scene
        if scene is None:
            return False
        changed = False
        for name, hist in self.values.items():
            item = find_item(scene, self.session.key, name)
            if item is None:
                continue
            value = item.text if item.kind == "textfield" else item.value
            if value != value_at(hist, self.cycle):
                self.changed(name, value)
                changed = True
        return self._resync_presses(scene) or changed

    def _resync_presses(self, scene):
        """Presses the undo took back (or redo gave back): the program runs
        again from before the first one that differs."""
        first = None
        for name, cycles in self.presses.items():
            item = find_item(scene, self.session.key, name)
            if item is None:
                continue
            stored = [int(c) for c in item.presses.split(",") if c.strip()]
            if stored != cycles:
                diff = set(stored) ^ set(cycles)
                d = min(diff)
                first = d if first is None else min(first, d)
                self.presses[name] = stored
        if first is None:
            return False
        s = self.session
        s.invalidate(first)
        if s.done > first:                 # computed with the old presses: again
            frame = scene.frame_current
            s.seek(s.frame0 + first - 1)
            s.seek(frame)
        return True


def blender_ui(rt):
    """``builtins.ui.HOST``: a :class:`BlenderUI` for the runtime of a session."""
    for sess in S.SESSIONS.values():
        if sess.rt is rt:
            return BlenderUI(rt, sess)
    return None


def ui_of_session(sess):
    """The BlenderUI of a session (None before it declared anything)."""
    ui = getattr(sess.rt, "ui", None) if sess is not None and sess.rt is not None else None
    return ui if isinstance(ui, BlenderUI) else None


# ----------------------------------------------------------- preferences
def preferences(context=None):
    """The add-on preferences, or :data:`DEFAULT_PREFERENCES` when not found."""
    ctx = context or bpy.context
    if PREFERENCES_ID:
        addon = ctx.preferences.addons.get(PREFERENCES_ID)
        prefs = getattr(addon, "preferences", None) if addon is not None else None
        if prefs is not None:
            return prefs
    return DEFAULT_PREFERENCES


def display_kind(scene, prefs=None):
    """``regis``, ``vs100`` or ``none`` for ``scene``."""
    prefs = prefs or preferences()
    choice = scene.script_anim.display
    if choice == "DEFAULT":
        choice = prefs.display
    return choice.lower()


def output_path(scene, kind):
    """The display output path: the scene's, else beside the .blend (or in /tmp)."""
    path = scene.script_anim.output
    if path:
        return bpy.path.abspath(path)
    base = os.path.dirname(bpy.data.filepath) if bpy.data.filepath else tempfile.gettempdir()
    if kind == "regis":
        return os.path.join(base, "script.rgs")
    if kind == "vs100":
        return os.path.join(base, "script_vs100") + os.sep
    return None


def run_settings(scene, context=None):
    """Keyword arguments ``trusted``, ``budget``, ``options`` for ``session.run_text``."""
    prefs = preferences(context)
    kind = display_kind(scene, prefs)
    paths = [bpy.path.abspath(p.strip()) for p in (prefs.search_paths or "").split(os.pathsep)
             if p.strip()]
    # the default output (beside the .blend) is ours; a path stored in the
    # scene is the file's, which an untrusted program may not write outside
    # its folder (SPEC §11)
    options = {"display": kind, "output": output_path(scene, kind), "path": paths,
               "output_granted": not scene.script_anim.output,
               "memory": int(getattr(prefs, "memory", 1024)) << 20}
    return {"trusted": bool(prefs.trusted), "budget": float(prefs.budget), "options": options}


# --------------------------------------------------------------- redraw
def tag_redraw(kinds=("TEXT_EDITOR", "VIEW_3D")):
    """Redraw the editors that show Script panels."""
    wm = getattr(bpy.context, "window_manager", None)
    if wm is None:
        return
    for window in wm.windows:
        screen = window.screen
        if screen is None:
            continue
        for area in screen.areas:
            if area.type in kinds:
                area.tag_redraw()


def check_locators(scene=None):
    scenes = [scene] if scene is not None else list(bpy.data.scenes)
    moved = False
    for sc in scenes:
        for sess in S.sessions_of(sc):
            ui = ui_of_session(sess)
            if ui is not None and ui.points:
                moved = ui.check_locators() or moved
    return moved


def resync_controls():
    """After an undo or redo: every session's controls take the stored values
    back (changed ones become changes at the current frame)."""
    for sess in list(S.SESSIONS.values()):
        ui = ui_of_session(sess)
        if ui is not None:
            ui.resync()
    tag_redraw()


def register():
    bpy.types.Scene.script_anim = PointerProperty(type=SCRIPT_ANIM_PG_settings)
    pure_ui.HOST = blender_ui


def unregister():
    if pure_ui.HOST is blender_ui:
        pure_ui.HOST = None
    if hasattr(bpy.types.Scene, "script_anim"):
        del bpy.types.Scene.script_anim
    _enum_cache.clear()
