"""Registering the extension under the real bpy module, and the layering rules
that make it loadable as a Blender extension."""

from __future__ import annotations

import ast
import subprocess
import sys
import textwrap
import types

import pytest

from conftest import ROOT

#: Types whose RNA properties an add-on might extend (bpy.types.Scene.x = ...).
ID_TYPES = ("Scene", "Object", "Text", "Action", "WindowManager", "Collection",
            "Camera", "Mesh")
#: Menus an add-on might append to.
MENUS = ("TOPBAR_MT_file_export", "TOPBAR_MT_file_import", "TEXT_MT_editor_menus",
         "TEXT_MT_text", "TEXT_MT_context_menu", "GRAPH_MT_key", "VIEW3D_MT_add")


def _state():
    """Everything registration could change, in comparable form."""
    import bpy

    handlers = {
        name: list(value) for name in dir(bpy.app.handlers)
        if isinstance(value := getattr(bpy.app.handlers, name), list)
    }
    props = {name: sorted(getattr(bpy.types, name).bl_rna.properties.keys())
             for name in ID_TYPES}
    # a menu's first append() turns its draw into a list that keeps the
    # menu's own draw (Blender's, left there on remove()): only the others count
    menus = {name: [f for f in getattr(getattr(bpy.types, name).draw, "_draw_funcs", None) or ()
                    if f.__qualname__ != f"{name}.draw"]
             for name in MENUS if hasattr(bpy.types, name)}
    keyconfig = bpy.context.window_manager.keyconfigs.addon
    # keyconfig.keymaps.new() of a keymap that exists returns it: an empty
    # keymap left in the add-on keyconfig is how Blender add-ons unregister
    keymaps = ({km.name: len(km.keymap_items) for km in keyconfig.keymaps if km.keymap_items}
               if keyconfig is not None else None)
    return {
        "types": sorted(dir(bpy.types)),
        "handlers": handlers,
        "props": props,
        "menus": menus,
        "keymaps": keymaps,
        "ops": sorted(dir(bpy.ops.script)) if hasattr(bpy.ops, "script") else [],
        "script_anim_ops": sorted(dir(bpy.ops.script_anim)),
        **_ui_state(),
    }


def _ui_state():
    """What the UI families add outside bpy.types: the console language modules,
    the CLI command, the built-ins' UI host and the preferences id."""
    from script_addon.bridge import cli_command, ui_state
    from script_addon.builtins import ui

    return {
        "console_languages": sorted(n for n in sys.modules
                                    if n.startswith(("console_", "_console_"))),
        "cli_command": cli_command.registered(),
        "ui_host": ui.HOST,
        "preferences_id": ui_state.PREFERENCES_ID,
    }


def _families(addon_module):
    return [*addon_module.script_addon.bridge._modules,
            *addon_module.operators._modules,
            *addon_module.panels._modules]


def test_register_unregister_three_times_leaves_blender_as_it_was(addon_module, empty_scene):
    before = _state()
    for _ in range(3):
        addon_module.register()
        for module in _families(addon_module):
            for cls in getattr(module, "classes", ()):
                assert cls.is_registered, cls
        addon_module.unregister()
        for module in _families(addon_module):
            for cls in getattr(module, "classes", ()):
                assert not cls.is_registered, cls
        assert _state() == before


def test_ui_families_register_what_they_add(addon):
    import bpy

    from script_addon.bridge import cli_command, console, handlers, ui_state
    from script_addon.builtins import ui

    assert isinstance(bpy.context.scene.script_anim, ui_state.SCRIPT_ANIM_PG_settings)
    assert handlers.on_frame_change_post in bpy.app.handlers.frame_change_post
    assert handlers.on_depsgraph_update in bpy.app.handlers.depsgraph_update_post
    assert sys.modules["console_script"] is console is sys.modules["_console_script"]
    assert cli_command.registered()
    assert ui.HOST is ui_state.blender_ui
    assert ui_state.PREFERENCES_ID == "script_animation"
    assert {"run_text", "rewind", "stop", "reset", "log_to_text", "control_press",
            "controls_reset"} <= set(dir(bpy.ops.script_anim))
    for name in ("TEXT_PT_script_run", "TEXT_PT_script_events", "TEXT_PT_script_controls",
                 "VIEW3D_PT_script_controls"):
        assert hasattr(bpy.types, name), name


_HANDLER_KINDS = ("frame_change_pre", "frame_change_post", "depsgraph_update_post",
                  "load_post", "undo_post", "redo_post")


def _our_handlers():
    import bpy

    return {kind: [f for f in getattr(bpy.app.handlers, kind)
                   if getattr(f, "__module__", "").startswith("script_addon.")]
            for kind in _HANDLER_KINDS}


def test_every_application_handler_is_the_handlers_modules_and_added_once(addon):
    from script_addon.bridge import handlers

    listed = _our_handlers()
    assert listed == {kind: [h for k, h in handlers.HANDLERS if k == kind]
                      for kind in _HANDLER_KINDS}
    assert listed["undo_post"] == listed["redo_post"] == [handlers.on_undo]
    for kind, functions in listed.items():
        for handler in functions:
            assert handler.__module__ == "script_addon.bridge.handlers", handler
            assert hasattr(handler, "_bpy_persistent"), handler   # @persistent
    handlers.register()                     # a second add changes nothing
    assert _our_handlers() == listed
    addon.unregister()
    try:
        assert _our_handlers() == {kind: [] for kind in _HANDLER_KINDS}
    finally:
        addon.register()
    assert _our_handlers() == listed


def test_addon_fixture_registers(addon):
    for module in _families(addon):
        for cls in getattr(module, "classes", ()):
            assert cls.is_registered, cls


def test_module_lists_are_tuples_of_names(addon_module):
    for package in (addon_module.script_addon.bridge, addon_module.operators,
                    addon_module.panels):
        assert isinstance(package.MODULES, tuple)
        assert all(isinstance(name, str) for name in package.MODULES)
        assert [m.__name__.rsplit(".", 1)[-1] for m in package._modules] == list(package.MODULES)


def test_addon_shares_the_runtime_with_plain_imports(addon_module):
    import script_addon
    import script_addon.bridge

    assert addon_module.script_addon is script_addon
    assert addon_module.script_addon.bridge is script_addon.bridge


def _dummy_operator(name):
    import bpy

    return type(f"SCRIPT_OT_{name}", (bpy.types.Operator,), {
        "bl_idname": f"script.{name}",
        "bl_label": name,
        "execute": lambda self, context: {"FINISHED"},
    })


def test_register_modules_registers_classes_and_hooks(addon_module, empty_scene):
    import bpy

    bridge = addon_module.script_addon.bridge
    calls = []
    family = types.SimpleNamespace(
        classes=(_dummy_operator("test_first"), _dummy_operator("test_second")),
        register=lambda: calls.append("register"),
        unregister=lambda: calls.append("unregister"))
    before = _state()
    bridge.register_modules([family])
    assert hasattr(bpy.types, "SCRIPT_OT_test_first")
    assert "test_second" in dir(bpy.ops.script)
    assert calls == ["register"]
    bridge.unregister_modules([family])
    assert calls == ["register", "unregister"]
    assert _state() == before


def test_register_modules_is_all_or_nothing(addon_module, empty_scene):
    import bpy

    bridge = addon_module.script_addon.bridge
    calls = []
    good = types.SimpleNamespace(classes=(_dummy_operator("test_good"),),
                                 register=lambda: calls.append("good+"),
                                 unregister=lambda: calls.append("good-"))
    failing_hook = types.SimpleNamespace(classes=(_dummy_operator("test_hooked"),),
                                         register=lambda: 1 / 0)
    bad_class = type("NotAnOperator", (bpy.types.Operator,), {"bl_label": "x"})
    failing_class = types.SimpleNamespace(classes=(_dummy_operator("test_before_bad"), bad_class))
    before = _state()

    with pytest.raises(ZeroDivisionError):
        bridge.register_modules([good, failing_hook])
    assert calls == ["good+", "good-"]
    assert _state() == before

    with pytest.raises(RuntimeError):
        bridge.register_modules([good, failing_class])
    assert _state() == before
    for cls in (*good.classes, *failing_hook.classes, *failing_class.classes):
        assert not cls.is_registered


def test_handlers_are_added_once_and_removed_safely(addon_module):
    import bpy

    bridge = addon_module.script_addon.bridge

    @bpy.app.handlers.persistent
    def on_frame(scene, depsgraph=None):
        pass

    before = list(bpy.app.handlers.frame_change_post)
    bridge.add_handler("frame_change_post", on_frame)
    bridge.add_handler("frame_change_post", on_frame)
    assert list(bpy.app.handlers.frame_change_post) == before + [on_frame]
    bridge.remove_handler("frame_change_post", on_frame)
    bridge.remove_handler("frame_change_post", on_frame)
    assert list(bpy.app.handlers.frame_change_post) == before


# ---------------------------------------------------------------------------
# Layering: pure runtime without bpy, relative imports only


def test_pure_runtime_imports_without_bpy():
    # Import every module of script_addon except the bridge (and __main__,
    # which would run the interpreter) in a fresh Python: bpy must stay unloaded.
    # (Not pkgutil.walk_packages: it imports every package, the bridge too.)
    names = []
    for path in sorted((ROOT / "script_addon").rglob("*.py")):
        parts = list(path.relative_to(ROOT).with_suffix("").parts)
        if parts[:2] == ["script_addon", "bridge"] or parts[-1] == "__main__":
            continue
        if parts[-1] == "__init__":
            parts.pop()
        names.append(".".join(parts))
    code = textwrap.dedent("""
        import importlib, sys
        failed = []
        for name in NAMES:
            try:
                importlib.import_module(name)
            except Exception as exc:
                failed.append(f"{name}: {type(exc).__name__}: {exc}")
        assert "bpy" not in sys.modules, "bpy imported by the pure runtime"
        assert "script_addon.bridge" not in sys.modules, "bridge imported by the pure runtime"
        assert not failed, failed
        print("ok")
    """).replace("NAMES", repr(["script_addon", *names]))
    result = subprocess.run([sys.executable, "-c", code], cwd=ROOT,
                            capture_output=True, text=True)
    assert result.returncode == 0, result.stdout + result.stderr
    assert result.stdout.strip().endswith("ok")


def test_pytest_does_not_import_the_root_package():
    # the root __init__.py is the add-on (it imports bpy); tests import it only
    # on purpose, as ADDON_NAME (conftest's _Layout keeps pytest off it)
    from conftest import ADDON_NAME

    root_init = str(ROOT / "__init__.py")
    imported = [name for name, m in list(sys.modules.items())
                if getattr(m, "__file__", None) == root_init and name != ADDON_NAME]
    assert not imported
    assert str(ROOT.parent) not in sys.path     # no sibling folder became importable


def _python_files():
    for folder in ("script_addon", "operators", "panels"):
        yield from sorted((ROOT / folder).rglob("*.py"))
    yield ROOT / "__init__.py"


def test_extension_code_uses_relative_imports_only():
    # Inside Blender the package is bl_ext.<repo>.script_animation: an absolute
    # `import script_addon` (or `operators`, `panels`) would not be found there.
    own = {"script_addon", "operators", "panels", "script_animation"}
    offenders = []
    for path in _python_files():
        tree = ast.parse(path.read_text(), filename=str(path))
        for node in ast.walk(tree):
            if isinstance(node, ast.Import):
                names = [alias.name for alias in node.names]
            elif isinstance(node, ast.ImportFrom) and node.level == 0 and node.module:
                names = [node.module]
            else:
                continue
            for name in names:
                if name.split(".")[0] in own:
                    offenders.append(f"{path.relative_to(ROOT)}:{node.lineno}: {name}")
    assert not offenders, "absolute imports of the extension's own packages:\n" + "\n".join(offenders)


def test_only_the_bridge_and_ui_import_bpy():
    offenders = []
    for path in sorted((ROOT / "script_addon").rglob("*.py")):
        rel = path.relative_to(ROOT)
        if rel.parts[:2] == ("script_addon", "bridge"):
            continue
        tree = ast.parse(path.read_text(), filename=str(path))
        for node in ast.walk(tree):
            if isinstance(node, ast.Import):
                names = [alias.name for alias in node.names]
            elif isinstance(node, ast.ImportFrom) and node.level == 0 and node.module:
                names = [node.module]
            else:
                continue
            for name in names:
                if name.split(".")[0] in {"bpy", "mathutils", "bmesh", "bpy_extras", "gpu"}:
                    offenders.append(f"{rel}:{node.lineno}: {name}")
    assert not offenders, "bpy-family imports outside script_addon/bridge:\n" + "\n".join(offenders)
