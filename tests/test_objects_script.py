"""Object built-ins driven from Script programs (end to end through the
Runtime): loading the thesis demo scene, movearm, copies and errors."""

from pathlib import Path

import numpy as np
import pytest

from script_addon.runtime import interp

from script_addon.errors import ScriptError  # noqa: E402

SAMPLES = Path(__file__).parent.parent / "samples" / "data"
PROGRAM = str(SAMPLES / "objects_test.s")      # not written: names the folder


def run(text, rt=None):
    out = []
    rt = rt or interp.Runtime(out=out.append, options={})
    rt.current_dir = str(SAMPLES)
    rt.run_source(text, PROGRAM)
    return rt, "".join(out)


MOVEARM = """
real theta0, theta1, theta2;
real l, l1, l2;
real ax, ay, az;
function l3manipulator(real x,y,z;)
    real costheta2, d;
{
    x = x - ax; y = y - ay; z = z - az;
    if (x == 0 && y == 0) theta0 = 0; else theta0 = atan2(y,x);
    if ((d=sqrt(x*x + y*y + z*z)) > l) {
        x = (x/d) * l; y = (y/d) * l; z = (z/d) * l;
    }
    x = sqrt(x*x + y*y);
    costheta2 = (x*x + z*z - l1*l1 - l2*l2) / (2 * l1 * l2);
    theta2 = -acos(costheta2);
    theta1 = atan2(z,x) - atan2(l2*sin(theta2), l1+l2*cos(theta2));
}
function movearm(real x,y,z;)
{
    l3manipulator(x,y,z);
    setobj("part0","rz",theta0);
    setobj("part1","ry",-theta1);
    setobj("part2","ry",-theta2);
}
function loadscene()
{
    ldobj("room"); ldobj("arm"); ldobj("ball");
    groupobj("scene", "room", "arm", "ball");
    setobj("arm", "pxyz", 0, -9, -10);
    ax = 0; ay = -9; az = -10;
    l1 = 10; l2 = 11; l = l1+l2;
    movearm(0, -9, 11);
    setobj("ball", "pxyz", 0, 0, -9);
}
loadscene();
"""


def hand(world):
    v = world.lookup("link2").shape.vertices
    tip = v[v[:, 2] == v[:, 2].max()].mean(axis=0)
    return (world.world_matrix("link2") @ np.array([*tip, 1.0]))[:3]


def test_demo_scene_loads_and_movearm_reaches_goals():
    rt, _ = run(MOVEARM)
    w = rt.world
    assert [c.name for c in w.lookup("scene").children] == ["room", "arm", "ball"]
    assert np.allclose(hand(w), [0, -9, 11], atol=1e-9)
    for goal in [(5, -3, 0), (-8, 2, -5), (0, 0, -9)]:
        run("movearm(%g, %g, %g);" % goal, rt)
        assert np.allclose(hand(w), goal, atol=1e-6)


def test_getobj_and_copies_from_script():
    rt, out = run('ldobj("ball"); setobj("ball", "pxyz", 1, 2, 3);'
                  'cpyobj("ball", "ball2"); setobj("ball2.ball_body", "sx", 2);'
                  'print("%g %g %g\\n", getobj("ball2", "py"),'
                  ' getobj("ball2.ball_body", "sx"), getobj("ball_body", "sx"));'
                  'aliasobj("ball2", "b"); print("%g\\n", getobj("b", "visible"));')
    assert out == "2 2 1\n1\n"
    assert rt.world.lookup("b") is rt.world.lookup("ball2")


def test_object_errors_carry_the_script_position():
    with pytest.raises(ScriptError) as ei:
        run('ldobj("ball");\nsetobj("ball", "pxyz", 1, 2);\n')
    e = ei.value
    assert "'pxyz' needs 3 values, got 2" in e.message
    assert e.file == PROGRAM and e.line == 2
    with pytest.raises(ScriptError) as ei:
        run('getobj("nobody", "px");')
    assert "no object named 'nobody'" in ei.value.message and ei.value.line == 1
