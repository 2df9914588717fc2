"""Validate and build the Blender extension with Blender's own tool.

Blender's extension builder/validator, ``blender_ext.py``, ships inside the
``bpy`` wheel (``bpy/<version>/scripts/addons_core/bl_pkg/cli/blender_ext.py``);
this script finds it and runs it with the current Python, passing Blender's
own list of valid tags as ``blender --command extension ...`` does. Set
``BLENDER=/path/to/blender`` to use a real Blender instead, or
``BLENDER_EXT=/path/to/blender_ext.py`` to use another copy of the tool.

Usage:
  python tools/extension.py validate [PATH]     PATH: the repository (default) or a .zip
  python tools/extension.py build [--output-dir DIR]
        fetch the wheels, build DIR/<id>-<version>.zip (DIR defaults to dist/),
        validate the zip and check what it contains
  python tools/extension.py where               print the blender_ext.py used
"""

from __future__ import annotations

import argparse
import importlib.util
import os
import subprocess
import sys
import tomllib
import zipfile
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(Path(__file__).resolve().parent))

import fetch_wheels  # noqa: E402  (tools/fetch_wheels.py)

#: Paths that must never be in the built package (prefix match on archive names).
MUST_EXCLUDE = ("tests/", "benchmarks/", "tools/", ".ci/", ".git/", ".venv/",
                "out/", "dist/", "pyproject.toml", "requirements.txt")
#: Paths that must be in it.
MUST_INCLUDE = ("blender_manifest.toml", "__init__.py", "operators/__init__.py",
                "panels/__init__.py", "script_addon/bridge/__init__.py")


def manifest(root: Path = ROOT) -> dict:
    with open(root / "blender_manifest.toml", "rb") as fh:
        return tomllib.load(fh)


def package_filename(root: Path = ROOT) -> str:
    data = manifest(root)
    return f"{data['id']}-{data['version']}.zip"


def find_blender_ext() -> tuple[Path, Path | None]:
    """Return ``(blender_ext.py, tags.py or None)`` from the installed bpy."""
    override = os.environ.get("BLENDER_EXT")
    if override:
        return Path(override), None
    spec = importlib.util.find_spec("bpy")
    if spec is None or not spec.submodule_search_locations:
        raise SystemExit("extension: error: bpy is not installed in this Python "
                         "(run tools/test.sh once, or set BLENDER or BLENDER_EXT)")
    bpy_dir = Path(list(spec.submodule_search_locations)[0])
    found = sorted(bpy_dir.glob("*/scripts/addons_core/bl_pkg/cli/blender_ext.py"))
    if not found:
        raise SystemExit(f"extension: error: no blender_ext.py under {bpy_dir}")
    tool = found[-1]
    scripts = tool.parents[3]
    tags = scripts / "modules" / "_bpy_internal" / "extensions" / "tags.py"
    return tool, (tags if tags.is_file() else None)


def blender_ext_command(subcommand: str, *args: str) -> list[str]:
    blender = os.environ.get("BLENDER")
    if blender:
        return [blender, "--factory-startup", "--command", "extension", subcommand, *args]
    tool, tags = find_blender_ext()
    cmd = [sys.executable, str(tool), subcommand]
    if tags is not None:
        cmd.append(f"--valid-tags={tags}")
    return cmd + list(args)


def run(cmd: list[str]) -> int:
    print("extension: " + " ".join(cmd), flush=True)
    return subprocess.run(cmd).returncode


def validate(path: Path) -> int:
    return run(blender_ext_command("validate", str(path)))


def check_archive(zip_path: Path, root: Path = ROOT) -> list[str]:
    """Problems with what the built package contains (empty list if none)."""
    with zipfile.ZipFile(zip_path) as zf:
        names = zf.namelist()
    problems = []
    for wheel in manifest(root).get("wheels", []):
        name = os.path.normpath(wheel).replace(os.sep, "/")
        if name not in names:
            problems.append(f"missing bundled wheel {name}")
    for name in MUST_INCLUDE:
        if name not in names:
            problems.append(f"missing {name}")
    for name in names:
        if name.startswith(MUST_EXCLUDE) or "__pycache__/" in name or name.endswith(".pyc"):
            problems.append(f"should not contain {name}")
    return problems


def build(output_dir: Path, root: Path = ROOT) -> int:
    if fetch_wheels.fetch(root) != 0:
        return 1
    output_dir.mkdir(parents=True, exist_ok=True)
    if run(blender_ext_command("build", "--source-dir", str(root),
                               "--output-dir", str(output_dir))) != 0:
        return 1
    zip_path = output_dir / package_filename(root)
    if not zip_path.is_file():
        print(f"extension: error: {zip_path} was not built", file=sys.stderr)
        return 1
    if validate(zip_path) != 0:
        return 1
    problems = check_archive(zip_path, root)
    for problem in problems:
        print(f"extension: error: {zip_path.name}: {problem}", file=sys.stderr)
    if problems:
        return 1
    with zipfile.ZipFile(zip_path) as zf:
        count = len(zf.namelist())
    print(f"extension: built {zip_path} ({count} files, {zip_path.stat().st_size} bytes)")
    return 0


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description="Validate and build the Blender extension.")
    sub = parser.add_subparsers(dest="command", required=True)
    p_validate = sub.add_parser("validate", help="validate the repository or a built .zip")
    p_validate.add_argument("path", nargs="?", default=str(ROOT))
    p_build = sub.add_parser("build", help="fetch wheels, build, validate and check the .zip")
    p_build.add_argument("--output-dir", default=str(ROOT / "dist"))
    sub.add_parser("where", help="print the blender_ext.py that is used")
    args = parser.parse_args(argv)
    if args.command == "validate":
        return validate(Path(args.path))
    if args.command == "build":
        return build(Path(args.output_dir))
    tool, tags = find_blender_ext()
    print(tool)
    if tags:
        print(tags)
    return 0


if __name__ == "__main__":
    sys.exit(main())
