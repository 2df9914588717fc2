"""The extension manifest, checked with Blender's own validator and builder."""

from __future__ import annotations

import functools
import importlib.metadata
import importlib.util
import os
import re
import shutil
import subprocess
import sys
import textwrap
import tomllib
import zipfile

import pytest

from conftest import ADDON_NAME, ROOT


def _load_tool(name):
    spec = importlib.util.spec_from_file_location(
        f"_tools_{name}", ROOT / "tools" / f"{name}.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


extension = _load_tool("extension")
fetch_wheels = extension.fetch_wheels

#: Blender's extension tool ships in the bpy wheel; these tests run it.
needs_bpy = pytest.mark.bpy


def _manifest(root=ROOT):
    with open(root / "blender_manifest.toml", "rb") as fh:
        return tomllib.load(fh)


def _validate(path):
    return subprocess.run(
        [sys.executable, str(ROOT / "tools" / "extension.py"), "validate", str(path)],
        capture_output=True, text=True)


@needs_bpy
def test_blender_validator_accepts_the_repository():
    result = _validate(ROOT)
    assert result.returncode == 0, result.stdout + result.stderr
    assert "Success" in result.stdout


@needs_bpy
def test_blender_validator_is_really_consulted(tmp_path):
    # The same manifest with a tagline ending in '.' must be refused, which
    # shows the check above runs Blender's validator and reads its status.
    shutil.copy(ROOT / "__init__.py", tmp_path / "__init__.py")
    text = (ROOT / "blender_manifest.toml").read_text()
    text = re.sub(r'(?m)^tagline = "(.*)"$', r'tagline = "\1."', text)
    (tmp_path / "blender_manifest.toml").write_text(text)
    result = _validate(tmp_path)
    assert result.returncode != 0
    assert "tagline" in result.stdout + result.stderr


def test_manifest_fields():
    data = _manifest()
    assert data["schema_version"] == "1.0.0"
    assert data["id"] == ADDON_NAME
    assert re.fullmatch(r"[a-z][a-z0-9_]*", data["id"])
    assert data["name"] == "Script"
    assert data["type"] == "add-on"
    assert data["version"] == "0.1.0"
    assert data["blender_version_min"] == "4.2.0"
    assert data["license"] == ["SPDX:GPL-3.0-or-later"]
    assert set(data["permissions"]) == {"files"}


def test_version_agrees_with_pyproject():
    with open(ROOT / "pyproject.toml", "rb") as fh:
        project = tomllib.load(fh)["project"]
    assert project["version"] == _manifest()["version"]


def test_bundled_lark_wheel_matches_requirements():
    pins = fetch_wheels.requirement_pins()
    wheels = _manifest()["wheels"]
    lark = [w for w in wheels if w.rsplit("/", 1)[-1].startswith("lark-")]
    assert lark == [f"./wheels/lark-{pins['lark']}-py3-none-any.whl"]
    assert fetch_wheels.check_pins() == []
    # The lark the tests run with is the one the extension bundles.
    assert importlib.metadata.version("lark") == pins["lark"]


@pytest.fixture(scope="module")
def built_package(tmp_path_factory):
    """Build the extension once with tools/extension.py build; the zip's path."""
    out = tmp_path_factory.mktemp("dist")
    result = subprocess.run(
        [sys.executable, str(ROOT / "tools" / "extension.py"), "build",
         "--output-dir", str(out)],
        capture_output=True, text=True)
    assert result.returncode == 0, result.stdout + result.stderr
    return out / extension.package_filename()


@needs_bpy
def test_build_makes_a_valid_package_with_the_wheel(built_package):
    assert built_package.name == f"{ADDON_NAME}-0.1.0.zip"
    assert built_package.is_file()
    assert extension.check_archive(built_package) == []
    with zipfile.ZipFile(built_package) as zf:
        names = set(zf.namelist())
    for wheel in _manifest()["wheels"]:
        assert wheel.removeprefix("./") in names
    for sample in (ROOT / "samples").rglob("*"):
        if sample.is_file() and "__pycache__" not in sample.parts:
            assert sample.relative_to(ROOT).as_posix() in names
    assert not any(n.startswith(("tests/", "benchmarks/", "tools/", ".ci/")) for n in names)


@needs_bpy
def test_built_package_installs_and_enables_as_an_extension(built_package, tmp_path):
    # Blender's own extension installer (in the bpy module), into a private
    # user-resources folder: the package unpacks under
    # extensions/user_default/<id>, imports as bl_ext.user_default.<id> and
    # registers.
    code = textwrap.dedent(f"""
        import sys
        import bpy
        import addon_utils
        name = "bl_ext.user_default.{ADDON_NAME}"
        result = bpy.ops.extensions.package_install_files(
            filepath={str(built_package)!r}, repo="user_default", enable_on_install=True)
        assert result == {{"FINISHED"}}, result
        assert addon_utils.check(name) == (True, True), addon_utils.check(name)
        module = sys.modules[name]
        assert module.__file__.startswith({str(tmp_path)!r}), module.__file__
        assert sys.modules[name + ".script_addon.bridge"]
        # a sample runs through the installed extension's session API
        import os
        session = sys.modules[name + ".script_addon.bridge.session"]
        sample = os.path.join(os.path.dirname(module.__file__), "samples", "hello.s")
        sess = session.run_file(sample, bpy.context.scene)
        assert sess.error is None, sess.error
        bpy.context.scene.frame_set(5)             # cycles 0..4: the play's last
        assert list(sess.log) == ["Script says hello; counting to 5"] + [
            f"t={{t}}  t^2={{t * t}}" for t in range(5)], list(sess.log)
        bpy.context.scene.frame_set(6)             # past it: the rest of the top level
        assert list(sess.log)[-1] == "done", list(sess.log)
        # the UI parts are there: preferences, console language, panels
        prefs = bpy.context.preferences.addons[name].preferences
        assert (prefs.trusted, prefs.budget, prefs.display) == (True, 10.0, "NONE")
        assert sys.modules["console_script"].__name__ == name + ".script_addon.bridge.console"
        assert hasattr(bpy.types, "TEXT_PT_script_run")
        bpy.ops.preferences.addon_disable(module=name)
        assert "console_script" not in sys.modules
        assert addon_utils.check(name) == (False, False), addon_utils.check(name)
        print("ok")
    """)
    env = dict(os.environ, BLENDER_USER_RESOURCES=str(tmp_path))
    result = subprocess.run([sys.executable, "-c", code], cwd=tmp_path, env=env,
                            capture_output=True, text=True, timeout=300)
    assert result.returncode == 0, result.stdout + result.stderr
    assert result.stdout.strip().endswith("ok"), result.stdout + result.stderr


@needs_bpy
@pytest.mark.parametrize("path", ["tests/conftest.py", "tools/test.sh", ".ci/run", ".venv/bin/python",
                                  ".git/HEAD", ".hypothesis/x", "requirements.txt", "pyproject.toml",
                                  "requirements-pure.txt", ".venv-pure/bin/python",
                                  "benchmarks/", "out/x", "dist/y.zip", "a/__pycache__/b.pyc",
                                  "x.blend1", "wheels/old-0.1-py3-none-any.whl"])
def test_exclude_patterns_drop_development_files(path):
    assert _excluded(path), path


@needs_bpy
@pytest.mark.parametrize("path", ["__init__.py", "samples/hello.s", "samples/arm/arm.obj",
                                  "docs/language.md", "script_addon/lang/script.lark",
                                  "script_addon/bridge/__init__.py", "operators/run.py",
                                  "README.md"])
def test_exclude_patterns_keep_package_files(path):
    assert not _excluded(path), path


@functools.lru_cache(maxsize=None)
def _blender_path_matcher():
    tool, _tags = extension.find_blender_ext()
    spec = importlib.util.spec_from_file_location("_blender_ext", tool)
    module = importlib.util.module_from_spec(spec)
    sys.modules[spec.name] = module  # dataclasses look their module up here
    spec.loader.exec_module(module)
    return module.PathPatternMatch(_manifest()["build"]["paths_exclude_pattern"])


def _excluded(path):
    """Whether Blender's builder leaves ``path`` out: the builder stops at an
    excluded folder, so a path is out if it or any folder above it matches."""
    matcher = _blender_path_matcher()
    parts = path.rstrip("/").split("/")
    for i in range(1, len(parts) + 1):
        is_dir = i < len(parts) or path.endswith("/")
        candidate = "/".join(parts[:i]) + ("/" if is_dir else "")
        if matcher.test_path(candidate):
            return True
    return False
