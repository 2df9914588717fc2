"""Download the Python wheels that blender_manifest.toml bundles.

The wheels are not kept in git (wheels/*.whl is ignored). For every path in
the manifest's ``wheels`` list that is missing, this runs

    python -m pip download NAME==VERSION --no-deps --only-binary=:all: -d DIR

with the version taken from the wheel's file name, which must agree with the
pin in requirements.txt. pip's own cache makes repeated runs cheap.

Usage: python tools/fetch_wheels.py [--check]
  --check   only report, download nothing; exit 1 if a wheel is missing.
"""

from __future__ import annotations

import argparse
import re
import subprocess
import sys
import tomllib
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent


def canonical(name: str) -> str:
    """PEP 503 normalised project name."""
    return re.sub(r"[-_.]+", "-", name).lower()


def manifest_wheels(root: Path = ROOT) -> list[str]:
    with open(root / "blender_manifest.toml", "rb") as fh:
        return list(tomllib.load(fh).get("wheels", []))


def wheel_name_version(wheel: str) -> tuple[str, str]:
    """``./wheels/lark-1.3.1-py3-none-any.whl`` -> ``("lark", "1.3.1")``."""
    parts = Path(wheel).name[: -len(".whl")].split("-")
    if len(parts) not in (5, 6):
        raise ValueError(f"not a wheel file name: {wheel!r}")
    return parts[0], parts[1]


def requirement_pins(root: Path = ROOT) -> dict[str, str]:
    """``{canonical name: version}`` of the ``name==version`` lines of requirements.txt."""
    pins = {}
    for line in (root / "requirements.txt").read_text().splitlines():
        line = line.split("#", 1)[0].strip()
        match = re.fullmatch(r"([A-Za-z0-9_.\-]+)\s*==\s*([^\s;]+)", line)
        if match:
            pins[canonical(match.group(1))] = match.group(2)
    return pins


def check_pins(root: Path = ROOT) -> list[str]:
    """Errors for bundled wheels whose version differs from requirements.txt."""
    pins = requirement_pins(root)
    errors = []
    for wheel in manifest_wheels(root):
        name, version = wheel_name_version(wheel)
        pinned = pins.get(canonical(name))
        if pinned is None:
            errors.append(f"{wheel}: {name} is not pinned in requirements.txt")
        elif pinned != version:
            errors.append(f"{wheel}: version {version} but requirements.txt pins {name}=={pinned}")
    return errors


def fetch(root: Path = ROOT, check_only: bool = False) -> int:
    errors = check_pins(root)
    for error in errors:
        print(f"fetch_wheels: error: {error}", file=sys.stderr)
    if errors:
        return 1
    status = 0
    for wheel in manifest_wheels(root):
        path = (root / wheel).resolve()
        if path.is_file():
            print(f"fetch_wheels: have {wheel}")
            continue
        if check_only:
            print(f"fetch_wheels: missing {wheel}", file=sys.stderr)
            status = 1
            continue
        name, version = wheel_name_version(wheel)
        path.parent.mkdir(parents=True, exist_ok=True)
        cmd = [sys.executable, "-m", "pip", "download", f"{name}=={version}",
               "--no-deps", "--only-binary=:all:", "--disable-pip-version-check",
               "-q", "-d", str(path.parent)]
        print("fetch_wheels: " + " ".join(cmd[2:]))
        result = subprocess.run(cmd)
        if result.returncode != 0 or not path.is_file():
            print(f"fetch_wheels: error: could not download {wheel}", file=sys.stderr)
            status = 1
        else:
            print(f"fetch_wheels: got {wheel}")
    return status


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--check", action="store_true",
                        help="only report missing wheels, download nothing")
    args = parser.parse_args(argv)
    return fetch(ROOT, check_only=args.check)


if __name__ == "__main__":
    sys.exit(main())
