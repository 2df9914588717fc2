"""The vs100 device: pixel mapping, XBM files (read back with Pillow), file naming."""

import os

import numpy as np
import pytest
from PIL import Image

from script_addon.devices.vs100 import (HEIGHT, WIDTH, VS100Device, c_name, frame_path,
                                        to_pixels, write_xbm, xbm_text)
from script_addon.errors import ScriptRuntimeError


def read_xbm(path):
    with Image.open(path) as im:
        assert im.mode == "1" and im.size == (WIDTH, HEIGHT)
        return np.array(im, dtype=bool)


def test_display_corners_map_with_aspect_kept():
    cols, rows = to_pixels([0, 640, 0, 640, 320], [0, 0, 480, 480, 240])
    assert cols.tolist() == [0, 1087, 0, 1087, 544]
    assert rows.tolist() == [839, 839, 24, 24, 432]
    # a display square stays square (both axes scale by 1.7)
    c, r = to_pixels([100, 200], [100, 200])
    assert c[1] - c[0] == r[0] - r[1] == 170


def test_flush_writes_xbm_that_pillow_reads(tmp_path):
    dev = VS100Device(str(tmp_path / "frames"))
    dev.line(0, 0, 640, 0)           # bottom edge of the display: row 839
    dev.line(0, 0, 0, 480)           # left edge: column 0, rows 24..839
    dev.line(0, 0, 640, 480)         # diagonal
    dev.flush()
    dev.clear()
    dev.line(320, 0, 320, 480)
    dev.flush()
    dev.close()
    assert [os.path.basename(p) for p in dev.paths] == ["frame_0001.xbm",
                                                        "frame_0002.xbm"]
    a = read_xbm(dev.paths[0])
    assert np.array_equal(a, dev_raster_of([(0, 0, 640, 0), (0, 0, 0, 480),
                                            (0, 0, 640, 480)]))
    assert a[839].all() and a[24:840, 0].all() and not a[:24].any()
    assert not a[840:].any()
    # the diagonal runs (0, 839) -> (1087, 24): near row 839 - c * 815 / 1087
    for c in (170, 544, 900):
        ideal = 839 - c * 815 / 1087
        rows = np.flatnonzero(a[25:839, c]) + 25
        assert len(rows) == 1 and abs(rows[0] - ideal) <= 0.5
    b = read_xbm(dev.paths[1])
    assert b[24:840, 544].all() and b.sum() == 816    # the first frame was erased


def dev_raster_of(lines):
    from script_addon.devices.vs100 import draw_segments
    r = np.zeros((HEIGHT, WIDTH), dtype=bool)
    draw_segments(r, np.array(lines, dtype=float))
    return r


def test_xbm_bit_order_and_header(tmp_path):
    r = np.zeros((2, 16), dtype=bool)
    r[0, 0] = True          # leftmost pixel -> least significant bit of byte 0
    r[0, 7] = True
    r[1, 9] = True          # second byte of row 1, bit 1
    text = xbm_text(r, "pic")
    assert text.startswith("#define pic_width 16\n#define pic_height 2\n"
                           "static unsigned char pic_bits[] = {\n")
    assert text.endswith("{\n   0x81, 0x00, 0x00, 0x02 };\n")
    # twelve bytes a line, no comma after the last one
    t13 = xbm_text(np.ones((1, 104), dtype=bool), "w")
    assert t13.endswith("{\n   " + ", ".join(["0xff"] * 12) + ",\n   0xff };\n")
    p = tmp_path / "pic.xbm"
    write_xbm(p, r)
    with Image.open(p) as im:
        assert np.array_equal(np.array(im, dtype=bool), r)


def test_rows_are_padded_to_bytes(tmp_path):
    r = np.zeros((3, 10), dtype=bool)
    r[:, 9] = True
    r[2, 0] = True
    p = tmp_path / "odd.xbm"
    write_xbm(p, r)
    with Image.open(p) as im:
        assert im.size == (10, 3)
        assert np.array_equal(np.array(im, dtype=bool), r)
    assert xbm_text(r, "odd").count("0x") == 6


def test_random_raster_round_trip(tmp_path):
    r = np.random.default_rng(3).random((HEIGHT, WIDTH)) < 0.1
    p = tmp_path / "rnd.xbm"
    write_xbm(p, r)
    assert np.array_equal(read_xbm(p), r)


@pytest.mark.parametrize("output, n, want", [
    ("out", 3, os.path.join("out", "frame_0003.xbm")),
    ("out/shot_####.xbm", 12, "out/shot_0012.xbm"),
    ("a#/b_##.xbm", 7, "a#/b_07.xbm"),
    ("out/f%03d.xbm", 5, "out/f005.xbm"),
    ("movie.xbm", 2, "movie_0002.xbm"),
    (None, 1, os.path.join(".", "frame_0001.xbm")),
])
def test_frame_paths(output, n, want):
    assert frame_path(output, n) == want


def test_bad_pattern_is_a_script_error():
    with pytest.raises(ScriptRuntimeError, match="pattern"):
        frame_path("out/%s%s.xbm", 1)


def test_c_names():
    assert c_name("out/frame_0001.xbm") == "frame_0001"
    assert c_name("1-shot.xbm") == "_1_shot"


def test_pattern_output_creates_folder(tmp_path):
    dev = VS100Device(str(tmp_path / "sub" / "f_##.xbm"))
    dev.line(0, 0, 10, 10)
    dev.close()                         # close writes the pending frame
    assert dev.paths == [str(tmp_path / "sub" / "f_01.xbm")]
    assert read_xbm(dev.paths[0]).sum() == 18
