"""The demo's main job, ``tools/demo.py`` (issue 8, point 2): every step runs
and writes what it says, checked by reading the files back with independent
readers (the ReGIS frame markers, Pillow for XBM and PNG, Blender's own movie
clip loader for the MP4), under the real ``bpy`` module.

The whole demo runs once (``--frames 6``, from the repository root, with this
Python) for the module; ``--only`` and an unknown step run separately.
"""

from __future__ import annotations

import json
import os
import re
import subprocess
import sys

import bpy
import numpy as np
import pytest
from PIL import Image

import regis_reader as rr
from conftest import ROOT

pytestmark = pytest.mark.bpy

FRAMES = 6
STEPS = ["regis", "vs100", "render", "mp4", "sheet"]
#: A ReGIS frame: ESC P [digits] p ... ESC \  (SPEC §10)
REGIS_FRAME = re.compile(rb"\x1bP\d*p(.*?)\x1b\\", re.S)


def demo(*args, timeout=300):
    env = dict(os.environ)
    for var in ("SCRIPT_PATH", "SCRIPT_DISPLAY"):
        env.pop(var, None)
    return subprocess.run([sys.executable, "tools/demo.py", *map(str, args)], cwd=str(ROOT),
                          env=env, capture_output=True, text=True, timeout=timeout)


@pytest.fixture(scope="module")
def out(tmp_path_factory):
    folder = tmp_path_factory.mktemp("demo") / "out"
    proc = demo("--out", folder, "--frames", FRAMES)
    assert proc.returncode == 0, (proc.stdout[-3000:], proc.stderr[-3000:])
    ran = re.findall(r"^demo: \[(\w+)\] wrote ", proc.stdout, re.M)
    assert ran == STEPS                                  # every step, in order
    return folder


def frame_names(ext):
    return [f"frame_{f:04d}.{ext}" for f in range(1, FRAMES + 1)]


def rgb(path):
    with Image.open(path) as img:
        return np.asarray(img.convert("RGB"), dtype=np.float64)


def test_regis_stream_has_one_frame_per_cycle(out):
    data = (out / "dm.rgs").read_bytes()
    setup, *frames = REGIS_FRAME.findall(data)
    assert setup.startswith(b"S(A[0,0][767,479])")      # the whole screen, colours
    assert len(frames) == FRAMES
    assert data.count(b"\x1bP") == data.count(b"\x1b\\") == FRAMES + 1
    for body in frames:
        assert body.startswith(b"S(E)")                  # each frame erases first
    drawn = rr.read_frames(data.decode("ascii"))
    assert len(drawn) == FRAMES
    assert all(len(f.lines) > 50 for f in drawn)         # and draws the scene's lines
    assert frames[0] != frames[-1]                       # the arm moves


def test_vs100_frames_are_xbm_bitmaps(out):
    folder = out / "vs100"
    assert sorted(p.name for p in folder.iterdir()) == frame_names("xbm")
    bits = []
    for name in frame_names("xbm"):
        with Image.open(folder / name) as img:
            assert img.format == "XBM" and img.size == (1088, 864)
            bits.append(np.asarray(img.convert("L")) > 0)
    for b in bits:
        assert 0.001 < b.mean() < 0.5                    # lines, not blank or filled
    assert (bits[0] != bits[-1]).any()


def test_render_writes_png_frames_and_the_motion_file(out):
    folder = out / "frames"
    assert sorted(p.name for p in folder.glob("*.png")) == frame_names("png")
    for name in frame_names("png"):
        px = rgb(folder / name)
        assert px.shape == (480, 640, 3)
        assert px.std() > 2.0
    motion = json.loads((folder / "motion.json").read_text())
    assert motion["format"] == "script-motion"
    assert motion["program"] == str(ROOT / "samples" / "dm.s")
    assert (motion["frame_start"], motion["frame_end"]) == (1, FRAMES)
    assert [fr["frame"] for fr in motion["frames"]] == list(range(1, FRAMES + 1))
    for fr in motion["frames"]:
        assert {"room", "ball", "arm", "link2"} <= set(fr["objects"])
        assert fr["camera"] is not None
    hands = [np.array(fr["objects"]["link2"]) for fr in motion["frames"]]
    assert not np.allclose(hands[0], hands[-1])          # the arm moves


def test_mp4_has_every_frame(out):
    path = out / "dm.mp4"
    assert path.stat().st_size > 1000
    clip = bpy.data.movieclips.load(str(path))
    try:
        assert clip.frame_duration == FRAMES
        assert tuple(clip.size) == (640, 480)
        assert clip.fps == 24
    finally:
        bpy.data.movieclips.remove(clip)


def test_contact_sheet_starts_with_frame_one(out):
    sheet = rgb(out / "dm_sheet.png")
    frame = rgb(out / "frames" / "frame_0001.png")
    h, w = sheet.shape[:2]
    assert w > h
    # 4 columns of tiles with a border of 4 around and between them; the
    # frames keep their aspect
    border, columns = 4, 4
    tw = (w - (columns + 1) * border) // columns
    th = round(tw * frame.shape[0] / frame.shape[1])
    tile = sheet[border:border + th, border:border + tw]

    def small(name):
        with Image.open(out / "frames" / name) as img:
            return np.asarray(img.convert("RGB").resize((tw, th), Image.BOX),
                              dtype=np.float64)

    thumbs = [small(name) for name in frame_names("png")]
    first = thumbs[0]
    assert np.abs(tile.mean(axis=(0, 1)) - first.mean(axis=(0, 1))).max() < 3.0
    assert tile.std() > 2.0
    diffs = [np.abs(tile - t).mean() for t in thumbs]
    assert diffs[0] < 3.0
    assert np.argmin(diffs) == 0, diffs                  # frame 1, not a later one
    assert np.abs(tile - first[::-1]).mean() > 10        # the right way up
    # the background around the tiles is not a frame
    assert np.abs(sheet[:border].mean(axis=(0, 1)) - first.mean(axis=(0, 1))).max() > 10


def test_only_runs_the_steps_named(tmp_path):
    folder = tmp_path / "out"
    proc = demo("--out", folder, "--frames", 2, "--only", "regis")
    assert proc.returncode == 0, proc.stderr[-2000:]
    assert re.findall(r"^demo: \[(\w+)\] wrote ", proc.stdout, re.M) == ["regis"]
    assert sorted(p.name for p in folder.iterdir()) == ["dm.rgs"]
    assert len(REGIS_FRAME.findall((folder / "dm.rgs").read_bytes())) == 1 + 2


def test_unknown_step_is_a_usage_error(tmp_path):
    folder = tmp_path / "out"
    proc = demo("--out", folder, "--only", "regis,bogus")
    assert proc.returncode == 2
    assert "unknown step 'bogus'" in proc.stderr
    assert not folder.exists()                           # nothing ran


def test_contact_sheet_picks_include_the_given_frame():
    from script_addon.bridge.movie import pick_frames
    files = [f"frame_{i:04d}.png" for i in range(1, 206)]
    even = pick_frames(files, 12)
    assert len(even) == 12 and even[0] == files[0] and even[-1] == files[-1]
    picks = pick_frames(files, 12, ["frame_0084.png"])
    assert "frame_0084.png" in picks and len(picks) == 12
    assert picks == sorted(picks) and picks[0] == files[0] and picks[-1] == files[-1]
    assert len(set(even) - set(picks)) == 1          # one sampled frame gave way
    assert pick_frames(files, 12, ["frame_0999.png"]) == even   # not rendered: ignored
    assert pick_frames(files[:3], 12, ["frame_0002.png"]) == files[:3]
