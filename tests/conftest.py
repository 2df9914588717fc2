"""Shared fixtures.

Pure tests stay free of bpy: this file imports ``bpy`` only inside the
fixtures that need it, so a test that uses none of them never loads Blender.

Fixtures:

``repo_root``
    The repository root (a :class:`pathlib.Path`).
``empty_scene``
    Resets Blender to factory settings with an empty scene
    (``bpy.ops.wm.read_factory_settings(use_empty=True)``) and returns
    ``bpy.context.scene``.
``addon``
    The repository loaded as a Blender add-on under the package name
    :data:`ADDON_NAME`, registered on a fresh empty scene; unregistered after
    the test. Returns the package module.

Markers: a test file that needs ``bpy`` for all its tests says so with
``pytestmark = pytest.mark.bpy`` (tests/test_architecture.py checks that
every file importing ``bpy`` at its top does); single tests that run bpy in
a subprocess carry ``@pytest.mark.bpy``; tests using ``empty_scene`` or
``addon`` get the marker here. ``pytest -m "not bpy"`` runs the pure tests
only, and in an environment without ``bpy`` (tools/test.sh's ``.venv-pure``)
the files marked ``bpy`` are not even imported.

The repository root is the add-on package (it has an ``__init__.py`` that
imports ``bpy``); a plugin registered here makes pytest collect it as a
plain directory, so pytest never imports it (see ``_Layout``).

One runtime: ``python -m pytest`` puts the repository root on ``sys.path``,
so ``import script_addon`` works in tests. The add-on package contains the
same code as ``script_animation.script_addon``; to keep a single copy of the
runtime (one built-in registry, one ``ScriptError`` class), a meta-path alias
makes ``script_animation.script_addon[.X]`` *the same module objects* as
``script_addon[.X]``. So ``addon.script_addon is script_addon``. The runtime
must therefore use relative imports only (tests/test_register.py checks),
which is also what Blender needs: there it is
``bl_ext.<repository>.script_animation.script_addon``.

Do not add ``tests/__init__.py``: the repository root has an ``__init__.py``
(the add-on's), and pytest would then import the tests as a submodule of the
add-on package.
"""

from __future__ import annotations

import ast
import importlib
import importlib.abc
import importlib.util
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent

#: The package name the add-on is imported under in tests (the manifest's id).
ADDON_NAME = "script_animation"

_BPY_FIXTURES = {"empty_scene", "addon", "addon_module"}


#: Whether this environment has Blender's bpy module (found, not imported).
HAVE_BPY = importlib.util.find_spec("bpy") is not None


class _Layout:
    """Collection rules of this repository's layout (a plugin, so that they
    also hold for the repository root, which no conftest below it governs)."""

    def __init__(self):
        self.not_collected = set()

    @pytest.hookimpl(tryfirst=True)
    def pytest_collect_directory(self, path, parent):
        # The root __init__.py makes the repository a package (the add-on's);
        # pytest would import it, and with it bpy, to look for setup_module,
        # and put the folder above the repository on sys.path. It is not a
        # test package: collect it as a plain directory.
        if path == ROOT:
            return pytest.Dir.from_parent(parent, path=path)
        return None

    def pytest_ignore_collect(self, collection_path, config):
        # Without bpy, a test file marked bpy is not imported at all.
        if HAVE_BPY or collection_path.suffix != ".py" or \
                not collection_path.name.startswith("test_"):
            return None
        if _declares_bpy(collection_path):
            self.not_collected.add(collection_path.name)
            return True
        return None

    def pytest_terminal_summary(self, terminalreporter):
        if self.not_collected:
            terminalreporter.write_line(
                f"bpy is not installed: {len(self.not_collected)} test files marked bpy "
                "were not collected")


def _declares_bpy(path):
    """A module-level ``pytestmark`` naming ``pytest.mark.bpy`` (read with ast)."""
    tree = ast.parse(path.read_text(encoding="utf-8"))
    for node in tree.body:
        if isinstance(node, ast.Assign) and \
                any(isinstance(t, ast.Name) and t.id == "pytestmark" for t in node.targets):
            return "pytest.mark.bpy" in ast.unparse(node.value)
    return False


def pytest_configure(config):
    config.pluginmanager.register(_Layout(), "script-for-blender-layout")


def pytest_collection_modifyitems(config, items):
    for item in items:
        if _BPY_FIXTURES.intersection(getattr(item, "fixturenames", ())):
            item.add_marker(pytest.mark.bpy)


@pytest.fixture(scope="session")
def repo_root() -> Path:
    return ROOT


class _RuntimeAlias(importlib.abc.MetaPathFinder, importlib.abc.Loader):
    """Import ``<ADDON_NAME>.script_addon[.X]`` as the module ``script_addon[.X]``."""

    def __init__(self, addon_name: str):
        self.prefix = addon_name + ".script_addon"
        self._real_specs = {}

    def find_spec(self, fullname, path=None, target=None):
        if fullname != self.prefix and not fullname.startswith(self.prefix + "."):
            return None
        real_name = "script_addon" + fullname[len(self.prefix):]
        real = importlib.import_module(real_name)
        self._real_specs[fullname] = real.__spec__
        return importlib.util.spec_from_loader(
            fullname, self, is_package=hasattr(real, "__path__"))

    def create_module(self, spec):
        return importlib.import_module("script_addon" + spec.name[len(self.prefix):])

    def exec_module(self, module):
        # The import system pointed __spec__ at the alias; point it back.
        module.__spec__ = self._real_specs[module.__spec__.name]


def _import_addon(name: str = ADDON_NAME):
    """Import the repository root as the package ``name`` (no registration)."""
    if name in sys.modules:
        return sys.modules[name]
    sys.meta_path.insert(0, _RuntimeAlias(name))
    spec = importlib.util.spec_from_file_location(
        name, ROOT / "__init__.py", submodule_search_locations=[str(ROOT)])
    module = importlib.util.module_from_spec(spec)
    sys.modules[name] = module
    try:
        spec.loader.exec_module(module)
    except BaseException:
        del sys.modules[name]
        raise
    return module


@pytest.fixture(scope="session")
def addon_module():
    """The add-on package, imported once per session, not registered."""
    import bpy  # noqa: F401  (the add-on needs it; fail here if missing)

    return _import_addon()


@pytest.fixture
def empty_scene():
    """Factory settings and an empty scene; returns ``bpy.context.scene``."""
    import bpy

    bpy.ops.wm.read_factory_settings(use_empty=True)
    return bpy.context.scene


@pytest.fixture
def addon(addon_module, empty_scene):
    """The add-on, registered on an empty scene for the test's duration."""
    addon_module.register()
    try:
        yield addon_module
    finally:
        addon_module.unregister()


@pytest.fixture
def keys_are_frames(addon):
    """The scene starts at frame 0, so that a track key k sits at frame
    ``frame_start + k == k`` in the Graph Editor (SPEC §6): for tests that
    edit F-curves by keys; tests/test_fcurve_offset.py checks other starts."""
    import bpy

    scene = bpy.context.scene
    scene.frame_start = scene.frame_current = 0
    return addon
