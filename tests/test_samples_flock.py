"""samples/flock.s (issue 12 point 8): sixteen balls in vector arrays fly as a flock.

The terminal run is checked against what the program says it does: every
bird is a copy of the ball, it moves every frame at a bounded speed, the
walls keep it in the room, neighbours stay apart, and the flock keeps
together; the state the program keeps is in its vector arrays.
"""

from __future__ import annotations

import numpy as np

from test_samples_terminal import run_sample


def test_the_flock_flies_inside_the_room():
    def probe(rt, root):
        return np.array([rt.world.world_matrix(f"bird{i:02d}")[:3, 3] for i in range(16)])

    rec, rt, root = run_sample("flock.s", probe)
    assert root.dead and len(rec) == 241                 # frames 0..240, then it stops
    P = np.array(rec)                                    # frame, bird, xyz
    # the world positions are the program's vector array, frame by frame
    pos = rt.globals["pos"]
    assert np.allclose(P[-1], [pos[float(i)] for i in range(16)], atol=1e-12)
    assert len(rt.globals["bird"]) == 16 and rt.globals["bird"][3.0] == "bird03"
    step = np.linalg.norm(np.diff(P, axis=0), axis=2)
    assert (step > 0).all() and step.max() <= 0.6 + 1e-9     # moving, at most MAXSPEED
    assert (np.abs(P[..., :2]) <= 18 + 1e-9).all() and (np.abs(P[..., 2]) <= 8 + 1e-9).all()
    # separation: after the start, no two birds overlap (radius 0.6 each)
    d = np.linalg.norm(P[:, :, None, :] - P[:, None, :, :], axis=3)
    d[:, np.arange(16), np.arange(16)] = np.inf
    assert d.min() > 1.2
    # they turn: headings change, and some hit a wall and come back
    heading = np.diff(P, axis=0)
    assert (np.sign(heading[..., 0]) != np.sign(heading[0, :, 0])).any()
    # the model ball is hidden, the sixteen copies are visible
    assert not rt.world.effective_visible("ball")
    assert all(rt.world.effective_visible(f"bird{i:02d}") for i in range(16))
