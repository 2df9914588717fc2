"""docs/tracks.md: the worked example's numbers are what the code computes, and
every track built-in is documented."""

import re
from pathlib import Path

import pytest

from script_addon.builtins import collision as _collision  # noqa: F401 (registers)
from script_addon.builtins import tracks as _tracks  # noqa: F401 (registers)
from script_addon.builtins.registry import BUILTINS
from script_addon.tracks import Track, accmotion_value, linear_value, parse_trk, spline_value

DOC = Path(__file__).resolve().parent.parent / "docs" / "tracks.md"
FUNCS = {"spline": spline_value, "linear": linear_value, "accmotion": accmotion_value}
RESULT = re.compile(r"^(spline|linear|accmotion)\((\w+), (-?[\d.]+)\) = (-?[\d.e+-]+)$")


def doc_tracks(text):
    tracks = {}
    for block in re.findall(r"```trk\n(.*?)```", text, re.S):
        name = re.match(r"# track (\w+)", block).group(1)
        marks, n = parse_trk(block, str(DOC))
        tracks[name] = Track(name, marks, n)
    return tracks


def test_worked_example_numbers():
    text = DOC.read_text()
    tracks = doc_tracks(text)
    assert set(tracks) == {"px", "py", "pz"}
    lines = [m for m in (RESULT.match(line) for line in text.splitlines()) if m]
    assert len(lines) >= 12
    for m in lines:
        fn, name, t, want = m.groups()
        got = FUNCS[fn](tracks[name], float(t))
        assert got == pytest.approx(float(want), rel=1e-15, abs=1e-15), m.group(0)


def test_every_track_and_collision_builtin_is_documented():
    text = DOC.read_text()
    names = [b.name for b in BUILTINS if b.group == "tracks"] + ["pscollision"]
    assert len(names) == 18
    for name in names:
        assert f"`{name}(" in text, name
    # the collision of objects (SPEC §17) is documented with the objects
    objects_md = (DOC.parent / "objects.md").read_text()
    others = [b.name for b in BUILTINS if b.group == "collision" and b.name != "pscollision"]
    assert len(others) == 6
    for name in others:
        assert f"`{name}(" in objects_md or f"`{name}`" in objects_md, name
