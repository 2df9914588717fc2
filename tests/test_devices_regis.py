"""The regis (VT125) device: frame format, coordinate mapping, a golden cube, and
agreement with the VS100 raster through an independent ReGIS reader."""

import numpy as np
import pytest
from PIL import Image

import regis_reader as rr
from script_addon.devices.regis import (OFFSET_X, SCALE, SETUP, RegisDevice,
                                        regis_commands, to_vt125)
from script_addon.devices.vs100 import HEIGHT, WIDTH, VS100Device
from script_addon.view.pipeline import Viewing
from script_addon.view.wireframe import wireframe_segments
from test_view_support import cube

ESC = "\x1b"

# lookat(6,4,3, 0,0,0, 0), default perspective(PI/4, 4/3, 1, 1e5), the cube
# [-1,1]^3, all 12 edges. Checked by hand:
# - vertex 0 = (-1,-1,-1) projects to display (297.39, 208.15); ReGIS
#   X = 64.17 + 0.99792 * 297.39 = 360.95 -> 361, Y = 479 - 0.99792 * 208.15 =
#   271.28 -> 271: the first P[361,271];
# - the bottom face (z = -1, first polygon) lies below the centre row 239.5
#   (Y 271..402), the top face above it (Y 111..190);
# - the near vertical edge x = y = 1, (414,402)-(418,190), is the longest on
#   the screen (212 units; the far one, (361,271)-(359,111), 160) and nearly
#   upright, since the eye looks at it almost head on;
# - world +y goes to the right of the picture from this eye (right =
#   forward x up ~ (-4, 6, 0)), so (-1,1,1) is the rightmost top corner, X 523;
# - the bottom face closes its loop (V back to [361,271]); the next face
#   restarts with P; shared edges appear once: 4 + 4 + 4 vertical = 12 V.
PLAIN_CUBE = (
    "\x1bP0pS(E)W(I3)"
    "P[361,271]V[510,314]V[414,402]V[249,340]V[361,271]"
    "P[359,111]V[234,152]V[418,190]V[523,136]V[359,111]"
    "P[249,340]V[234,152]P[359,111]V[361,271]P[510,314]V[523,136]"
    "P[418,190]V[414,402]"
    "\n\x1b\\")
# The compact frame draws the same 12 lines: every cube corner has three
# edges, so the 8 odd corners need 4 polylines (4 P), one of them 9 long;
# "[+4,190]" is shorter than "[418,190]"; "[-2,111]" than "[359,111]".
GOLDEN_CUBE = (
    "\x1bP0pS(E)W(I3)"
    "P[249,340]V[234,152]P[414,402]V[+4,190]P[523,136]V[359,111]"
    "P[361,271]V[510,314][414,402][249,340][361,271][-2,111][234,152][418,190]"
    "[523,136][510,314]"
    "\n\x1b\\")


def cube_view():
    v = Viewing()
    v.lookat(6, 4, 3, 0, 0, 0, 0)
    return v


def cube_frame(compact=True):
    out = []
    dev = RegisDevice(out.append, compact=compact)
    dev.lines(wireframe_segments(cube_view(), [cube()]))
    dev.flush()
    return out


def test_golden_cube_frame():
    out = cube_frame()
    assert out == [SETUP, GOLDEN_CUBE]
    assert cube_frame(compact=False) == [SETUP, PLAIN_CUBE]
    compact, plain = (rr.read_frames(SETUP + f)[0] for f in (GOLDEN_CUBE, PLAIN_CUBE))
    assert compact.erased and len(compact.lines) == 12 and compact.positions == 4
    assert plain.positions == 6
    canon = {tuple(sorted([(a, b), (c, d)])) for a, b, c, d in plain.lines}
    assert {tuple(sorted([(a, b), (c, d)])) for a, b, c, d in compact.lines} == canon
    assert np.array_equal(compact.screen, plain.screen) and compact.lit().sum() > 1000
    assert len(GOLDEN_CUBE) == len(PLAIN_CUBE) - 30


def test_golden_cube_backface_culled_has_nine_edges_none_at_far_corner():
    v = cube_view()
    v.set_backface(True)
    out = []
    dev = RegisDevice(out.append)
    dev.lines(wireframe_segments(v, [cube()]))
    dev.flush()
    fr = rr.read_frames("".join(out))[0]
    assert len(fr.lines) == 9
    far = (361, 271)          # vertex (-1,-1,-1), from the golden frame
    assert all((a, b) != far and (c, d) != far for a, b, c, d in fr.lines)


def test_mapping_of_display_corners_and_centre():
    X, Y = to_vt125([0, 640, 0, 640, 320], [0, 0, 480, 480, 240])
    assert X.tolist() == [64, 703, 64, 703, 384]
    assert Y.tolist() == [479, 479, 0, 0, 240]
    assert SCALE == pytest.approx(479 / 480)
    assert OFFSET_X == pytest.approx((767 - 640 * 479 / 480) / 2)
    # aspect kept: a display square is a VT125 square (to rounding)
    X, Y = to_vt125([100, 300], [100, 300])
    assert abs(X[1] - X[0]) - abs(Y[1] - Y[0]) in (-1, 0, 1)


def test_frame_format_and_continuation():
    text, pos = regis_commands(np.array([[0, 0, 320, 240], [320, 240, 640, 0],
                                         [0, 480, 640, 480]]))
    assert text == "P[64,479]V[384,240][703,479]P[64,0]V[703]"
    assert pos == (703, 0)
    text, _ = regis_commands(np.array([[640, 480, 0, 480]]), start=(703, 0))
    assert text == "V[64]"                   # already there: no P


def test_every_frame_erases_and_shows_the_whole_screen():
    out = []
    dev = RegisDevice(out.append)
    dev.line(0, 0, 640, 480)
    dev.flush()
    dev.line(0, 480, 640, 0)
    dev.flush()                      # no clear: both lines are still on screen
    dev.clear()
    dev.flush()                      # erased: empty frame
    assert out[0] == SETUP
    frames = rr.read_frames("".join(out))
    assert [len(f.lines) for f in frames] == [1, 2, 0]
    assert all(f.erased for f in frames)
    assert [f.lit().sum() for f in frames][2] == 0
    for f in out[1:]:
        assert f.startswith(ESC + "P0pS(E)") and f.endswith("\n" + ESC + "\\")
    assert out[3] == ESC + "P0pS(E)\n" + ESC + "\\"


def test_lines_off_the_display_are_cut():
    out = []
    dev = RegisDevice(out.append)
    dev.line(-320, 240, 960, 240)
    dev.line(-10, -10, -5, -20)      # entirely off: dropped
    dev.flush()
    fr = rr.read_frames("".join(out))[0]
    assert fr.lines == [(64, 240, 703, 240)]


def test_close_writes_pending_frame_once():
    out, closed = [], []
    dev = RegisDevice(out.append, finish=lambda: closed.append(1))
    dev.line(0, 0, 10, 10)
    dev.close()
    dev.close()
    assert len(out) == 2 and closed == [1] and dev.frames == 1     # setup, frame
    out2 = []
    dev = RegisDevice(out2.append)
    dev.line(0, 0, 10, 10)
    dev.flush()
    dev.close()                      # nothing new since the flush
    assert len(out2) == 2


def test_reader_understands_general_regis():
    """The test reader is not tied to our output: relative, partial and chained
    coordinates, pixel vectors, options, whitespace, line feeds."""
    s = ("\x1bP1p S(E) W(V) P[10,20] V[+5,][,+5][-5,-5] P[100] V[,30]\n"
         " 00 7 P[0,0]V[,2]\x1b\\")
    fr = rr.read_frames(s)[0]
    assert fr.lines == [(10, 20, 15, 20), (15, 20, 15, 25), (15, 25, 10, 20),
                        (100, 20, 100, 30), (100, 30, 101, 30), (101, 30, 102, 30),
                        (102, 30, 103, 31), (0, 0, 0, 2)]
    assert fr.screen[30, 100:103].all() and fr.screen[31, 103] and fr.screen[0:3, 0].all()
    # xterm's line pixels: ordered along the major axis, minor = floor(k d / n)
    xs, ys = rr.line_pixels(0, 0, 4, 2)
    assert list(zip(xs, ys)) == [(0, 0), (1, 0), (2, 1), (3, 1), (4, 2)]
    xs2, ys2 = rr.line_pixels(4, 2, 0, 0)
    assert sorted(zip(xs2, ys2)) == sorted(zip(xs, ys))
    with pytest.raises(ValueError, match="unsupported"):
        rr.read_frames("\x1bP0pC[10]\x1b\\")


def scene_frames():
    """A few frames of a small scene from different views."""
    parts = [cube(), cube((2, 0, 0), 0.5), cube((0, -2.5, 0.5), 0.7),
             cube((-1, 2, -0.5), 1.3)]
    views = []
    for eye, roll in [((6, 4, 3), 0.0), ((5, -7, 2), 0.3), ((0.5, 8, 6), -0.5),
                      ((2, 2, 2.5), 0.0)]:        # the last one is cut by the window
        v = Viewing()
        v.lookat(*eye, 0, 0, 0, roll)
        views.append(wireframe_segments(v, parts))
    return views


def tolerant_iou(a, b, r=1):
    """IoU where a line pixel counts as matched if the other raster has a pixel
    within ``r`` pixels (a dilation by ``r``): (matched A + matched B) / (A + B).

    A plain IoU cannot reach 0.95 here: the VT125 grid is 1.7 VS100 pixels wide,
    so rounding to ReGIS addresses moves lines by up to 0.85 pixel and about half
    of the line pixels land one pixel off (plain IoU ~0.5, IoU of the two dilated
    rasters ~0.8). One pixel of tolerance absorbs that, and still fails for a
    shift of one VT125 unit (checked below)."""
    ma = (a & rr.dilate(b, r)).sum()
    mb = (b & rr.dilate(a, r)).sum()
    return (ma + mb) / (a.sum() + b.sum())


def test_regis_stream_draws_what_vs100_draws(tmp_path):
    rgs = []
    regis = RegisDevice(rgs.append)
    vs = VS100Device(str(tmp_path))
    for segs in scene_frames():
        for dev in (regis, vs):
            dev.clear()
            dev.lines(segs)
            dev.flush()
    frames = rr.read_frames("".join(rgs))
    assert len(frames) == 4 and len(vs.paths) == 4
    for fr, path in zip(frames, vs.paths):
        with Image.open(path) as im:          # our VS100 frame, as written
            ours = np.array(im, dtype=bool)
        assert ours.shape == (HEIGHT, WIDTH)
        theirs = rr.rasterise(fr.lines)
        assert ours.sum() > 2000 and theirs.sum() > 2000
        assert tolerant_iou(ours, theirs) >= 0.95
        # the metric can fail: the same lines one VT125 unit to the right,
        # or upside down, do not match
        shifted = rr.rasterise([(a + 1, b, c + 1, d) for a, b, c, d in fr.lines])
        assert tolerant_iou(ours, shifted) < 0.95
        flipped = rr.rasterise([(a, 479 - b, c, 479 - d) for a, b, c, d in fr.lines])
        assert tolerant_iou(ours, flipped) < 0.5
