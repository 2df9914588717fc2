"""The object built-ins of SPEC §17 with the vectors of §14, from Script:
objcollision with vector points, colnormal()/colpoint() as vectors, ikchain
with a vector goal, getobjv of the effector; the same answers as the six-reals
forms (tests/test_meshcollision.py, tests/test_ik.py)."""

from __future__ import annotations

from pathlib import Path

import pytest

from script_addon.runtime.interp import Runtime

SAMPLES = Path(__file__).resolve().parent.parent / "samples"


def run(text):
    out = []
    rt = Runtime(out=out.append)
    rt.current_dir = str(SAMPLES / "data")
    rt.run_source(text, str(SAMPLES / "data" / "v.s"))
    return rt, "".join(out)


def test_objcollision_with_vectors_and_the_contact_as_vectors():
    _, out = run('ldobj("room");\n'
                 'vector p0, p1, n, c;\n'
                 'p0 = vec(0, 0, 0);\np1 = vec(30, 0, 0);\n'
                 'real f, g;\n'
                 'f = objcollision("room", p0, p1, 1);\n'
                 'g = objcollision("room", 0, 0, 0, 30, 0, 0, 1);\n'
                 'n = colnormal();\nc = colpoint();\n'
                 'print("%g %g %v %v %g\\n", f, g, n, c, dot(n, unit(p1 - p0)));\n'
                 'print("%g\\n", objcollision("room", p0, vec(0, 0, -30), 1));\n'
                 'print("%v\\n", colnormal());\n')
    assert out == (f"{19 / 30:g} {19 / 30:g} (-1, 0, 0) (20, 0, 0) -1\n"
                   f"{9 / 30:g}\n(0, 0, 1)\n")


def test_sscollision_with_vectors():
    _, out = run('print("%g %g\\n", sscollision(vec(0,0,0), vec(6,0,0), 1, vec(8,0,0), '
                 'vec(4,0,0), 2), sscollision(0,0,0, 6,0,0, 1, 8,0,0, 4,0,0, 2));\n')
    assert out == "0.5 0.5\n"


@pytest.mark.parametrize("goal", [(5, 3, 4), (12, -5, 3), (-8, 2, -6)])
def test_ikchain_with_a_vector_goal_reaches_it(goal):
    x, y, z = goal
    _, out = run(f'ldobj("arm_ik");\nvector g, h;\ng = vec({x}, {y}, {z});\n'
                 f'real d;\nd = ikchain("part0", "hand", g);\n'
                 f'h = getobjv("hand", "wpxyz");\n'
                 f'print("%d %.6v\\n", d < 1e-6, h - g);\n')
    flag, rest = out.split(" ", 1)
    assert flag == "1"
    comps = [float(v) for v in rest.strip().strip("()").split(",")]
    assert all(abs(c) < 1e-6 for c in comps), out
