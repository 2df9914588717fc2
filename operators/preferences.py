"""The add-on preferences (Edit > Preferences > Add-ons > Script).

- *Data Search Paths*: folders searched for data files (.trk .shp .prm .obj)
  and ``script_builtins.py``, separated by the system's path separator
  (``:`` on Linux and macOS, ``;`` on Windows); passed to every program run
  from the UI as ``options["path"]``.
- *Default Display*: the device of scenes whose display is *Default*.
- *Time Budget*: seconds one activation cycle (or the top level) may run
  before it is stopped with an error (SPEC §11).
- *Trust Programs Run from the UI*: ``sh()`` and user Python built-ins work
  in programs started with the Run button and the console (on by default;
  programs resumed when a .blend opens follow Blender's Auto Run setting).

``bl_idname`` must be the add-on's package name: the parent of this
package (``bl_ext.<repository>.script_animation`` in Blender).
"""

from __future__ import annotations

from bpy.props import BoolProperty, EnumProperty, FloatProperty, IntProperty, StringProperty
from bpy.types import AddonPreferences

from ..script_addon.bridge import ui_state

#: The add-on's package name (this package's parent).
ADDON_ID = __package__.rpartition(".")[0]


class ScriptAnimPreferences(AddonPreferences):
    bl_idname = ADDON_ID

    search_paths: StringProperty(
        name="Data Search Paths",
        description="Folders searched for data files and script_builtins.py, after the "
                    "program's own folder; separate them with the system's path "
                    "separator (':' on Linux and macOS, ';' on Windows)",
        default="")
    display: EnumProperty(
        name="Default Display",
        description="Display device of scenes whose display is Default",
        items=[item for item in ui_state.DISPLAYS if item[0] != "DEFAULT"],
        default="NONE")
    budget: FloatProperty(
        name="Time Budget", description="Seconds an activation cycle (or the top level "
                                        "of a program) may run before it is stopped",
        default=10.0, min=0.1, max=3600.0, subtype="TIME_ABSOLUTE", unit="TIME_ABSOLUTE")
    memory: IntProperty(
        name="Memory Budget", description="Mebibytes a program's tracks, events, objects, "
                                          "arrays, strings and display lines may hold "
                                          "(0: no limit); "
                                          "a program past it stops with an error",
        default=1024, min=0, max=1 << 20)
    trusted: BoolProperty(
        name="Trust Programs Run from the UI",
        description="Let programs started from the Text Editor panel or the console run "
                    "sh() and load user Python built-ins",
        default=True)

    def draw(self, _context):
        layout = self.layout
        layout.use_property_split = True
        layout.prop(self, "search_paths")
        layout.prop(self, "display")
        layout.prop(self, "budget")
        layout.prop(self, "memory")
        layout.prop(self, "trusted")


classes = (ScriptAnimPreferences,)


def register():
    ui_state.PREFERENCES_ID = ADDON_ID


def unregister():
    if ui_state.PREFERENCES_ID == ADDON_ID:
        ui_state.PREFERENCES_ID = None
