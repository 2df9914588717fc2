"""SPEC §17: ikchain, damped least squares over the free rotation axes of a
chain, inside the bounds. On example 7's arm (samples/data/arm_ik.obj: only
the analytic solution's axes free) it agrees with l3manipulator within 1e-6;
a 6-link chain with bounds converges; it is deterministic. Pure: no bpy."""

import math
from pathlib import Path

import numpy as np
import pytest

from script_addon.builtins import BUILTINS
from script_addon.errors import ScriptError
from script_addon.runtime import interp
from script_addon.scene import World
from script_addon.scene.ik import ikchain

SAMPLES = Path(__file__).parent.parent / "samples" / "data"
L1, L2 = 10.0, 11.0


def l3manipulator(x, y, z):
    """The thesis's analytic solution (example 7), as samples/ex7_arm.s has it."""
    t0 = math.atan2(y, x) if (x or y) else 0.0
    d = math.sqrt(x * x + y * y + z * z)
    if d > L1 + L2:
        x, y, z = (v / d * (L1 + L2) for v in (x, y, z))
    x = math.sqrt(x * x + y * y)
    c = max(-1.0, min(1.0, (x * x + z * z - L1 * L1 - L2 * L2) / (2 * L1 * L2)))
    t2 = -math.acos(c)
    t1 = math.atan2(z, x) - math.atan2(L2 * math.sin(t2), L1 + L2 * math.cos(t2))
    return t0, t1, t2


def analytic_pose(goal):
    """Elbow and hand positions of the analytic solution, in world coordinates."""
    w = World()
    w.ldobj(str(SAMPLES / "arm_ik"))
    t0, t1, t2 = l3manipulator(*goal)
    w.setobj("part0", "rz", t0)
    w.setobj("part1", "ry", -t1)
    w.setobj("part2", "ry", -t2)
    return w.world_matrix("part2")[:3, 3], w.world_matrix("hand")[:3, 3]


def arm():
    w = World()
    w.ldobj(str(SAMPLES / "arm_ik"))
    return w


REACHABLE = [(5, 3, 4), (12, -5, 3), (-8, 2, -6), (1, 1, 1), (-3, -15, -2), (2, 0, 1.5),
             (0, 14, 9), (15, 9, -7)]


@pytest.mark.parametrize("goal", REACHABLE)
def test_reachable_goals_agree_with_the_analytic_solution(goal):
    w = arm()
    d = ikchain(w, "part0", "hand", goal)
    elbow, hand = analytic_pose(goal)
    assert d < 1e-6
    assert np.allclose(w.world_matrix("hand")[:3, 3], goal, atol=1e-6)
    assert np.allclose(w.world_matrix("hand")[:3, 3], hand, atol=1e-6)
    assert np.allclose(w.world_matrix("part2")[:3, 3], elbow, atol=1e-6)
    # the locked axes did not move, the elbow stayed inside its bound
    assert w.get("part0").rot[:2] == (0.0, 0.0)
    assert w.get("part1").rot[0] == 0.0 and w.get("part1").rot[2] == 0.0
    assert 0.0 <= w.get("part2").rot[1] <= math.pi


@pytest.mark.parametrize("goal", [(30, 10, 5), (0, -40, 3), (-20, 0, -20)])
def test_unreachable_goals_are_pointed_at(goal):
    w = arm()
    d = ikchain(w, "part0", "hand", goal)
    shoulder = w.world_matrix("part1")[:3, 3]
    hand = w.world_matrix("hand")[:3, 3]
    g = np.asarray(goal, float)
    assert d == pytest.approx(np.linalg.norm(g - shoulder) - (L1 + L2), abs=1e-6)
    direction = (hand - shoulder) / np.linalg.norm(hand - shoulder)
    assert np.allclose(direction, (g - shoulder) / np.linalg.norm(g - shoulder), atol=1e-6)
    # the stretched arm is singular: convergence there is linear, not quadratic
    assert np.allclose(hand, analytic_pose(goal)[1], atol=1e-4)


def chain_obj(folder, n, bounds=True):
    lines = ["chain:"]
    struct = "]"
    for i in range(n):
        b = " { rx 0 0 ry -100 100 rz -60 60 }" if bounds else ""
        lines.append(f"j{i}: # {0 if i == 0 else 2} 0 0{b}")
        struct = f"[j{i} " + ("" if i == n - 1 else "") + "{}" + "]"
    lines.append("tip: # 2 0 0")
    inner = "[tip]"
    for i in reversed(range(n)):
        inner = f"[j{i} {inner}]"
    lines.append(f"[chain {inner}]")
    p = folder / f"chain{n}.obj"
    p.write_text("\n".join(lines) + "\n")
    return p


def test_a_six_link_chain_with_bounds_converges_inside_them(tmp_path):
    w = World()
    w.ldobj(str(chain_obj(tmp_path, 6)))
    goal = (4.0, 6.0, 3.0)
    d = ikchain(w, "j0", "tip", goal)
    assert d < 1e-6
    assert np.allclose(w.world_matrix("tip")[:3, 3], goal, atol=1e-6)
    for i in range(6):
        rx, ry, rz = w.get(f"j{i}").rot
        assert rx == 0.0
        assert -math.radians(100) - 1e-12 <= ry <= math.radians(100) + 1e-12
        assert -math.radians(60) - 1e-12 <= rz <= math.radians(60) + 1e-12
    # deterministic: the same solve from the same start gives the same angles
    w2 = World()
    w2.ldobj(str(chain_obj(tmp_path, 6)))
    ikchain(w2, "j0", "tip", goal)
    assert [w.get(f"j{i}").rot for i in range(6)] == [w2.get(f"j{i}").rot for i in range(6)]


def test_ikchain_from_script_and_its_errors():
    out = []
    rt = interp.Runtime(out=out.append, options={})
    rt.current_dir = str(SAMPLES)
    rt.run_source('ldobj("arm_ik");\nsetobj("arm_ik", "pxyz", 0, -9, -10);\n'
                  'print("%.9f\\n", ikchain("part0", "hand", 5, -6, -6));\n'
                  'print("%.3f\\n", ikchain("part0", "hand", 5, -6, -6, 0));\n',
                  str(SAMPLES / "t.s"))
    assert out[0] == "0.000000000\n" and out[1] == "0.000\n"
    assert np.allclose(rt.world.world_matrix("hand")[:3, 3], (5, -6, -6), atol=1e-6)
    fn = BUILTINS.get("ikchain").fn
    assert fn(rt, "part0", "hand", (5.0, -5.0, -6.0)) < 1e-6       # a vector goal
    for bad, msg in [('ikchain("link1", "hand", 1, 2, 3)', "not inside the structure"),
                     ('ikchain("part0", "hand", 1, 2)', "goal a vector or three reals"),
                     ('ikchain("part0", "hand", 1, 2, 3, 2.5)', "whole number")]:
        with pytest.raises(ScriptError) as ei:
            rt.run_source(f'\n{bad};\n', str(SAMPLES / "t.s"))
        assert msg in ei.value.message and ei.value.line == 2
