"""The pure object world: transforms, every object built-in and parameter,
aliases, copies, grouping, snapshots, dirty tracking and geometry()."""

import math
from pathlib import Path

import numpy as np
import pytest

from script_addon.builtins import objects  # noqa: F401  (registers the group)
from script_addon.builtins.registry import BUILTINS
from script_addon.errors import DataFileError, ScriptRuntimeError
from script_addon.scene import World, euler_xyz, local_matrix
from script_addon.formats import read_shp

DATA = Path(__file__).parent / "data"
SAMPLES = Path(__file__).parent.parent / "samples" / "data"


class FakeRuntime:
    """What the object built-ins use of the Runtime: world, find_data, warn."""

    def __init__(self, *folders):
        self.world = World()
        self.folders = folders or (DATA,)
        self.warnings = []

    def find_data(self, name, ext):
        for folder in self.folders:
            for cand in (name, name + ext):
                p = Path(folder) / cand
                if p.is_file():
                    return str(p)
        raise ScriptRuntimeError(f"cannot find the data file '{name}'")

    def warn(self, text):
        self.warnings.append(text)


def call(rt, name, *args):
    b = BUILTINS.get(name)
    assert b is not None and b.group == "objects"
    result = b.fn(rt, *args)
    assert type(result) in (float, str)
    return result


def fails(fn, *args, match):
    with pytest.raises(ScriptRuntimeError, match=match):
        fn(*args)


def world_pos(world, name, local=(0.0, 0.0, 0.0)):
    return (world.world_matrix(name) @ np.array([*local, 1.0]))[:3]


@pytest.fixture
def rt():
    return FakeRuntime(DATA, SAMPLES)


@pytest.fixture
def w(rt):
    return rt.world


# ------------------------------------------------------------ transforms
def rot_x(a):
    c, s = math.cos(a), math.sin(a)
    return np.array([[1, 0, 0], [0, c, -s], [0, s, c]])


def rot_y(a):
    c, s = math.cos(a), math.sin(a)
    return np.array([[c, 0, s], [0, 1, 0], [-s, 0, c]])


def rot_z(a):
    c, s = math.cos(a), math.sin(a)
    return np.array([[c, -s, 0], [s, c, 0], [0, 0, 1]])


def test_euler_xyz_is_rz_ry_rx():
    a, b, c = 0.3, -1.1, 2.5
    assert np.allclose(euler_xyz(a, b, c), rot_z(c) @ rot_y(b) @ rot_x(a))
    assert np.allclose(euler_xyz(0, 0, math.pi / 2) @ [1, 0, 0], [0, 1, 0])


def test_local_matrix_is_t_r_s():
    m = local_matrix((1, 2, 3), (0, 0, math.pi / 2), (2, 3, 4))
    assert np.allclose(m @ [1, 0, 0, 1], [1, 4, 3, 1])    # x scaled 2, turned to +y
    assert np.allclose(m @ [0, 1, 0, 1], [-2, 2, 3, 1])   # y scaled 3, turned to -x
    assert np.allclose(m @ [0, 0, 1, 1], [1, 2, 7, 1])


def test_two_level_arm_child_position_after_parent_rotation(w):
    w.add_primitive("hand", _tet())
    w.groupobj("elbow", "hand")
    w.groupobj("shoulder", "elbow")
    w.setobj("shoulder", "pxyz", 1, 2, 3)
    w.setobj("elbow", "pxyz", 4, 0, 0)             # elbow 4 along the upper arm
    w.setobj("hand", "pz", 2)                      # hand 2 up the forearm
    assert np.allclose(world_pos(w, "elbow"), [5, 2, 3])
    w.setobj("shoulder", "rz", math.pi / 2)         # swing the shoulder 90 about z
    assert np.allclose(world_pos(w, "elbow"), [1, 6, 3])
    w.setobj("elbow", "rx", math.pi / 2)            # bend the forearm about its x
    # the forearm's +z turns to -y in the elbow's parent (rx 90), then to +x (rz 90)
    assert np.allclose(world_pos(w, "hand"), [3, 6, 3])
    w.setobj("shoulder", "sxyz", 2, 2, 2)           # parent scale scales offsets
    assert np.allclose(world_pos(w, "hand"), [1 + 4, 2 + 8, 3])


def _tet():
    from script_addon.formats import read_prm
    return read_prm(DATA / "tet.prm")


# ------------------------------------------------------------ the robot arm
def l3manipulator(x, y, z, ax, ay, az, l1, l2):
    """The thesis's l3manipulator (example 7), in Python."""
    l = l1 + l2
    x, y, z = x - ax, y - ay, z - az
    theta0 = 0.0 if (x == 0 and y == 0) else math.atan2(y, x)
    d = math.sqrt(x * x + y * y + z * z)
    if d > l:
        x, y, z = x / d * l, y / d * l, z / d * l
    x = math.sqrt(x * x + y * y)
    costheta2 = (x * x + z * z - l1 * l1 - l2 * l2) / (2 * l1 * l2)
    theta2 = -math.acos(costheta2)
    theta1 = math.atan2(z, x) - math.atan2(l2 * math.sin(theta2),
                                           l1 + l2 * math.cos(theta2))
    return theta0, theta1, theta2


def hand(world):
    """World position of the far end of link2, from the link's own shape."""
    shape = world.lookup("link2").shape
    v = shape.vertices
    tip_local = v[v[:, 2] == v[:, 2].max()].mean(axis=0)
    return world_pos(world, "link2", tip_local)


def demo_scene(rt):
    for name in ("room", "arm", "ball"):
        call(rt, "ldobj", name)
    call(rt, "groupobj", "scene", "room", "arm", "ball")
    call(rt, "setobj", "arm", "pxyz", 0.0, -9.0, -10.0)
    return rt.world


def test_arm_as_loaded_stands_straight_up(rt):
    w = demo_scene(rt)
    assert np.allclose(hand(w), [0, -9, 11])
    w.setobj("part1", "ry", 0.0)              # every joint angle 0: along +x
    assert np.allclose(hand(w), [21, -9, -10])


@pytest.mark.parametrize("goal", [(0, -9, 11), (5, -3, 0), (-8, 2, -5), (12, -9, -10),
                                  (0, 0, -9), (-3, -20, 2), (1, -9, -10 + 1e-3)])
def test_arm_end_effector_reaches_the_ik_goal(rt, goal):
    w = demo_scene(rt)
    t0, t1, t2 = l3manipulator(*goal, 0, -9, -10, 10, 11)
    call(rt, "setobj", "part0", "rz", t0)      # movearm, as in the thesis
    call(rt, "setobj", "part1", "ry", -t1)
    call(rt, "setobj", "part2", "ry", -t2)
    assert np.allclose(hand(w), goal, atol=1e-6)


def test_arm_unreachable_goal_points_the_arm_at_it(rt):
    w = demo_scene(rt)
    goal = np.array([30.0, 21.0, 5.0])
    t0, t1, t2 = l3manipulator(*goal, 0, -9, -10, 10, 11)
    w.setobj("part0", "rz", t0)
    w.setobj("part1", "ry", -t1)
    w.setobj("part2", "ry", -t2)
    base = np.array([0, -9, -10.0])
    direction = (goal - base) / np.linalg.norm(goal - base)
    assert np.allclose(hand(w), base + 21 * direction, atol=1e-6)


# ------------------------------------------------------------ ldobj
def test_ldobj_compound_object_structure_and_transforms(rt, w):
    assert call(rt, "ldobj", "pair") == 0.0
    top = w.lookup("pair")
    assert top.kind == "joint" and top.parent is None
    assert [n.name for n in top.walk()] == ["pair", "left", "hinge", "right"]
    assert w.lookup("hinge").parent is top and w.lookup("right").parent.name == "hinge"
    assert w.lookup("left").shape is w.lookup("right").shape
    assert w.lookup("left").color == (0.0, 1.0, 0.0)
    assert call(rt, "getobj", "hinge", "rz") == pytest.approx(math.pi / 2)
    # right: pair (1,2,3) + hinge (0,0,2) + hinge's Rz(90)*2 applied to (1,0,0)
    assert np.allclose(world_pos(w, "right"), [1, 4, 5])
    assert top.source == str(DATA / "pair.obj")


def test_ldobj_primitive_gets_the_file_base_name(rt, w):
    call(rt, "ldobj", "tet")                   # no tet.obj: tet.prm
    node = w.lookup("tet")
    assert node.kind == "prim" and node.color == (0.0, 1.0, 0.0)
    call(rt, "ldobj", "plain.prm")
    assert w.lookup("plain").kind == "prim"


def test_ldobj_prefers_obj_over_prm(rt, w):
    call(rt, "ldobj", "ball")                  # samples have ball.obj and ball.prm
    assert w.lookup("ball").kind == "joint"
    assert [c.name for c in w.lookup("ball").children] == ["ball_body"]


def test_ldobj_again_from_the_same_file_keeps_the_object(rt, w):
    call(rt, "ldobj", "ball")
    call(rt, "setobj", "ball", "px", 7.0)
    n = len(w)
    w.drain_events()
    call(rt, "ldobj", "ball")                  # the thesis's bounce does this
    assert len(w) == n and call(rt, "getobj", "ball", "px") == 7.0
    assert w.drain_events() == []


def test_ldobj_name_clashes_are_errors(rt, w, tmp_path):
    call(rt, "ldobj", "ball")
    (tmp_path / "ball.prm").write_text(f"shape {DATA / 'tet.shp'}\n")
    fails(call, rt, "ldobj", str(tmp_path / "ball.prm"),
          match=r"an object named 'ball' already exists \(loaded from .*ball.obj\)")
    (tmp_path / "other.obj").write_text("other:\nball_body (ball.prm)\n"
                                        "[other ball_body]\n")
    (tmp_path / "ball.prm").write_text(f"shape {DATA / 'tet.shp'}\n")
    fails(call, rt, "ldobj", str(tmp_path / "other.obj"),
          match="the name 'ball_body' is already used by another object")
    assert "other" not in w                    # nothing half-loaded


def test_ldobj_missing_and_wrong_kind(rt):
    fails(call, rt, "ldobj", "nosuch", match=r"cannot find the object file "
          r"'nosuch.obj' or 'nosuch.prm'")
    fails(call, rt, "ldobj", "cube.shp", match="'cube.shp' is a shape")
    fails(call, rt, "ldobj", "", match="ldobj needs a file name")


def test_ldobj_data_errors_keep_their_file_position(rt, tmp_path):
    (tmp_path / "mesh.obj").write_text("o Cube\nv 0 0 0\n")
    rt.folders = (tmp_path,)
    with pytest.raises(DataFileError) as ei:
        call(rt, "ldobj", "mesh")
    assert "Wavefront OBJ" in ei.value.message and ei.value.line == 1


def test_world_default_finder_uses_find_data_attribute(tmp_path):
    w = World(find_data=lambda name, ext: str(DATA / (name + ext)))
    assert w.ldobj("pair").name == "pair"


# ------------------------------------------------------------ delete / alias / copy
def test_delobj_removes_subtree_names_and_aliases(rt, w):
    call(rt, "ldobj", "pair")
    call(rt, "aliasobj", "right", "r2")
    w.drain_events()
    call(rt, "delobj", "hinge")
    assert "hinge" not in w and "right" not in w and "r2" not in w
    assert [c.name for c in w.lookup("pair").children] == ["left"]
    ev = w.drain_events()
    assert [(e.kind, e.name) for e in ev] == [("deleted", "right"), ("deleted", "hinge")]
    fails(call, rt, "delobj", "hinge", match="no object named 'hinge'")


def test_aliasobj_names_the_same_node(rt, w):
    call(rt, "ldobj", "pair")
    call(rt, "aliasobj", "left", "port")
    assert w.lookup("port") is w.lookup("left")
    call(rt, "setobj", "port", "py", 5.0)
    assert call(rt, "getobj", "left", "py") == 5.0
    assert w.names_of(w.lookup("left")) == ["left", "port"]
    assert w.lookup("port").name == "left"      # identity stays the original
    call(rt, "aliasobj", "left", "port")        # same node again: harmless
    fails(call, rt, "aliasobj", "left", "right", match="'right' already exists")
    fails(call, rt, "aliasobj", "nobody", "x", match="no object named 'nobody'")
    call(rt, "delobj", "port")                  # deleting by alias deletes the node
    assert "left" not in w


def test_cpyobj_deep_copy_with_concatenated_names(rt, w):
    call(rt, "ldobj", "pair")
    call(rt, "setobj", "hinge", "px", 3.0)
    call(rt, "cpyobj", "pair", "pair2")
    copy = w.lookup("pair2")
    assert [n.name for n in copy.walk()] == ["pair2", "pair2.left", "pair2.hinge",
                                             "pair2.right"]
    assert copy.parent is None
    assert call(rt, "getobj", "pair2.hinge", "px") == 3.0
    assert w.lookup("pair2.right").shape is w.lookup("right").shape
    assert np.allclose(w.world_matrix("pair2.right"), w.world_matrix("right"))
    call(rt, "setobj", "pair2.hinge", "px", -1.0)   # independent of the original
    assert call(rt, "getobj", "hinge", "px") == 3.0
    call(rt, "cpyobj", "pair2", "pair3")             # prefix replaced, not stacked
    assert "pair3.hinge" in w and "pair3.pair2.hinge" not in w
    call(rt, "cpyobj", "left", "lone")               # a primitive copies alone
    assert w.lookup("lone").kind == "prim"
    fails(call, rt, "cpyobj", "pair", "pair2", match="'pair2' already exists")
    call(rt, "groupobj", "pair4.left", "lone")
    fails(call, rt, "cpyobj", "pair", "pair4", match="the name 'pair4.left' is "
          "already used")
    assert "pair4" not in w


# ------------------------------------------------------------ group / attach / detach
def test_groupobj_makes_a_joint_at_the_origin(rt, w):
    demo_scene(rt)
    scene = w.lookup("scene")
    assert scene.kind == "joint" and scene.parent is None
    assert scene.loc == (0, 0, 0) and scene.rot == (0, 0, 0) and scene.scale == (1, 1, 1)
    assert [c.name for c in scene.children] == ["room", "arm", "ball"]
    assert w.roots() == [scene]
    fails(call, rt, "groupobj", "scene", "ball", match="'scene' already exists")
    fails(call, rt, "groupobj", "g", "ball", "ghost", match="no object named 'ghost'")
    fails(call, rt, "groupobj", "g", "ball", "ball", match="'ball' is listed twice")
    assert "g" not in w


def test_groupobj_takes_members_from_their_old_parent(rt, w):
    call(rt, "ldobj", "pair")
    call(rt, "groupobj", "g", "right", "left")
    assert [c.name for c in w.lookup("g").children] == ["right", "left"]
    assert w.lookup("hinge").children == [] and w.lookup("pair").children[0].name == "hinge"


def test_attach_keeps_local_transform_and_detach_makes_a_root(rt, w):
    demo_scene(rt)
    call(rt, "setobj", "ball", "pxyz", 1.0, 2.0, 3.0)
    call(rt, "setobj", "room", "pz", 5.0)
    call(rt, "attachobj", "room", "ball")
    ball = w.lookup("ball")
    assert ball.parent.name == "room" and ball.loc == (1.0, 2.0, 3.0)
    assert ball not in w.lookup("scene").children
    assert np.allclose(world_pos(w, "ball"), [1, 2, 8])
    call(rt, "attachobj", "room", "ball")                 # already there: fine
    assert w.lookup("room").children.count(ball) == 1
    fails(call, rt, "detachobj", "scene", "ball",
          match=r"'ball' is not attached to 'scene' \(it is attached to 'room'\)")
    call(rt, "detachobj", "room", "ball")
    assert ball.parent is None and ball.loc == (1.0, 2.0, 3.0)
    fails(call, rt, "detachobj", "room", "ball", match="not attached to anything")


def test_attach_errors(rt, w):
    demo_scene(rt)
    fails(call, rt, "attachobj", "link1", "ball", match="cannot attach to 'link1': it is a primitive")
    fails(call, rt, "attachobj", "part1", "arm", match="'part1' is part of 'arm'")
    fails(call, rt, "attachobj", "arm", "arm", match="'arm' is part of 'arm'")
    fails(call, rt, "attachobj", "nope", "arm", match="no object named 'nope'")


# ------------------------------------------------------------ setobj / getobj
SINGLE = {"px": ("loc", 0), "py": ("loc", 1), "pz": ("loc", 2),
          "rx": ("rot", 0), "ry": ("rot", 1), "rz": ("rot", 2),
          "sx": ("scale", 0), "sy": ("scale", 1), "sz": ("scale", 2)}


@pytest.mark.parametrize("param", list(SINGLE))
def test_setobj_getobj_single_parameters(rt, w, param):
    call(rt, "ldobj", "pair")
    attr, i = SINGLE[param]
    before = list(getattr(w.lookup("hinge"), attr))
    call(rt, "setobj", "hinge", param, 0.625)
    assert call(rt, "getobj", "hinge", param) == 0.625
    after = list(getattr(w.lookup("hinge"), attr))
    before[i] = 0.625
    assert after == before                      # only that component changed


@pytest.mark.parametrize("param,attr", [("pxyz", "loc"), ("rxyz", "rot"),
                                        ("sxyz", "scale")])
def test_setobj_triples(rt, w, param, attr):
    call(rt, "ldobj", "pair")
    call(rt, "setobj", "left", param, 1.5, -2.0, 0.25)
    assert getattr(w.lookup("left"), attr) == (1.5, -2.0, 0.25)
    for axis, v in zip("xyz", (1.5, -2.0, 0.25)):
        assert call(rt, "getobj", "left", param[0] + axis) == v
    fails(call, rt, "setobj", "left", param, 1.0, 2.0, match=rf"'{param}' needs 3 "
          r"values, got 2")
    fails(call, rt, "getobj", "left", param, match=rf"use '{param[0]}x', "
          rf"'{param[0]}y', '{param[0]}z' instead of '{param}'")


def test_setobj_rotation_is_radians(rt, w):
    call(rt, "ldobj", "tet")
    call(rt, "setobj", "tet", "rz", math.pi / 2)
    assert np.allclose(w.world_matrix("tet") @ [1, 0, 0, 1], [0, 1, 0, 1])


def test_visible_and_color(rt, w):
    call(rt, "ldobj", "pair")
    assert call(rt, "getobj", "right", "visible") == 1.0
    call(rt, "setobj", "hinge", "visible", 0.0)
    assert call(rt, "getobj", "hinge", "visible") == 0.0
    assert call(rt, "getobj", "right", "visible") == 1.0      # its own flag
    assert not w.effective_visible("right")                   # hidden by its joint
    call(rt, "setobj", "hinge", "visible", 2.0)               # non-zero is true
    assert w.lookup("hinge").visible is True
    call(rt, "setobj", "left", "color", 0.1, 0.2, 0.3)
    assert w.lookup("left").color == (0.1, 0.2, 0.3)
    call(rt, "setobj", "pair", "color", 1.0, 0.5, 0.0)        # a joint paints its parts
    assert {n.color for n in w.lookup("pair").walk()} == {(1.0, 0.5, 0.0)}
    fails(call, rt, "setobj", "left", "color", 0.1, 1.2, 0.3, match="between 0 and 1")
    fails(call, rt, "setobj", "left", "color", 0.1, match="'color' needs 3 values, "
          "got 1")
    fails(call, rt, "getobj", "left", "color", match="'color' has three")
    fails(call, rt, "setobj", "left", "visible", match="'visible' needs 1 value, got 0")


def test_setobj_getobj_errors(rt):
    call(rt, "ldobj", "tet")
    fails(call, rt, "setobj", "tet", "pw", 1.0, match=r"unknown object parameter "
          r"'pw' \(known: px py pz pxyz rx ry rz rxyz sx sy sz sxyz visible color\)")
    fails(call, rt, "getobj", "tet", "PX", match="unknown object parameter 'PX'")
    fails(call, rt, "setobj", "tet", "px", 1.0, 2.0, match="'px' needs 1 value, got 2")
    fails(call, rt, "setobj", "ghost", "px", 1.0, match="no object named 'ghost'")
    fails(call, rt, "getobj", "ghost", "px", match="no object named 'ghost'")
    fails(call, rt, "setobj", "tet", "px", math.inf, match="finite")


def test_builtins_are_registered_with_their_signatures():
    sigs = {b.name: b.sig for b in BUILTINS if b.group == "objects"}
    assert sigs == {"ldobj": "s", "delobj": "s", "aliasobj": "s s", "cpyobj": "s s",
                    "groupobj": "s s+", "attachobj": "s s", "detachobj": "s s",
                    "setobj": "s s r*", "getobj": "s s", "getobjv": "s s",
                    "objattr": "s s r?", "objattrs": "s s", "ikchain": "s s a a? a? a?"}
    assert all(b.rt and b.returns == {"objattrs": "s", "getobjv": "v"}.get(b.name, "r")
               for b in BUILTINS if b.group == "objects")


# ------------------------------------------------------------ geometry
def test_geometry_world_vertices_polygons_and_colors(rt, w):
    call(rt, "ldobj", "cube")
    call(rt, "setobj", "cube", "pxyz", 1.0, 2.0, 3.0)
    call(rt, "setobj", "cube", "sxyz", 2.0, 2.0, 2.0)
    call(rt, "groupobj", "g", "cube")
    call(rt, "setobj", "g", "px", 10.0)
    (geo,) = list(w.geometry("g"))
    cube = read_shp(SAMPLES / "cube.shp")
    assert np.allclose(geo.verts, cube.vertices * 2 + [11, 2, 3])
    assert geo.polygons == cube.polygons and geo.color == (0.7, 0.7, 0.7)
    verts, polys, color = list(w.geometry("cube"))[0]       # a plain 3-tuple too
    assert np.allclose(verts, geo.verts)


def test_geometry_skips_hidden_subtrees_and_covers_the_scene(rt, w):
    demo_scene(rt)
    prims = {n.name for n in w.lookup("scene").walk() if n.kind == "prim"}
    assert len(list(w.geometry("scene"))) == len(prims) == 9
    call(rt, "setobj", "part2", "visible", 0.0)
    assert len(list(w.geometry("scene"))) == 8
    assert list(w.geometry("link2")) == []                  # hidden by its joint
    call(rt, "setobj", "scene", "visible", 0.0)
    assert list(w.geometry("ball")) == []
    names = [n.name for n, _m in w.primitives("room")]
    assert names == []


def test_geometry_of_one_part_uses_its_world_placement(rt, w):
    demo_scene(rt)
    (geo,) = list(w.geometry("link2"))
    assert np.allclose(geo.verts[:, 2].max(), 11.0)         # arm stands up to z=11
    assert np.allclose(geo.verts[:, 1].mean(), -9.0)


# ------------------------------------------------------------ snapshots, dirty, events
def test_snapshot_restore_round_trip(rt, w):
    demo_scene(rt)
    call(rt, "aliasobj", "ball", "sphere")
    snap = w.snapshot()
    before = {n.id: (n.name, n.loc, n.rot, n.scale, n.visible, n.color,
                     n.parent.id if n.parent else None, [c.id for c in n.children])
              for n in w.nodes()}
    hand_before = hand(w)
    ids_before = {n.name: n.id for n in w.nodes()}

    call(rt, "setobj", "part1", "ry", 0.3)
    call(rt, "setobj", "ball", "color", 0.0, 0.0, 1.0)
    call(rt, "attachobj", "room", "ball")
    call(rt, "cpyobj", "arm", "arm2x")
    call(rt, "delobj", "room")                 # takes the ball with it
    call(rt, "aliasobj", "arm", "robot")
    w.drain_events()
    w.clear_dirty()

    w.restore(snap)
    after = {n.id: (n.name, n.loc, n.rot, n.scale, n.visible, n.color,
                    n.parent.id if n.parent else None, [c.id for c in n.children])
             for n in w.nodes()}
    assert after == before
    assert {n.name: n.id for n in w.nodes()} == ids_before   # same identities
    assert w.lookup("sphere") is w.lookup("ball") and "robot" not in w
    assert np.allclose(hand(w), hand_before)
    kinds = {}
    for e in w.drain_events():
        kinds.setdefault(e.kind, set()).add(e.name)
    assert kinds["deleted"] == {
        "arm2x", "arm2x.part0", "arm2x.base", "arm2x.part1", "arm2x.link1",
        "arm2x.part2", "arm2x.link2"}
    assert kinds["created"] == {"room", "room_floor", "room_wall_xp", "room_wall_xn",
                                "room_wall_yp", "room_wall_yn", "ball", "ball_body"}
    assert kinds["unaliased"] == {"robot"} and kinds["aliased"] == {"sphere"}
    dirty_names = {w.node(i).name for i in w.dirty}
    assert {"part1", "ball", "ball_body", "room"} <= dirty_names
    assert "link2" not in dirty_names and "scene" not in dirty_names


def test_restore_then_new_nodes_get_fresh_ids(rt, w):
    call(rt, "ldobj", "tet")
    snap = w.snapshot()
    call(rt, "cpyobj", "tet", "t2")
    used = w.lookup("t2").id
    w.restore(snap)
    call(rt, "cpyobj", "tet", "t3")
    assert w.lookup("t3").id > used


def test_snapshot_is_not_changed_by_later_edits(rt, w):
    call(rt, "ldobj", "pair")
    snap = w.snapshot()
    call(rt, "setobj", "left", "pxyz", 9.0, 9.0, 9.0)
    call(rt, "groupobj", "g", "left")
    w.restore(snap)
    assert w.lookup("left").loc == (0.0, 0.0, 0.0)
    assert w.lookup("left").parent.name == "pair" and "g" not in w
    w.restore(snap)                                   # a snapshot restores twice
    assert w.lookup("left").parent.name == "pair"


def test_dirty_tracking(rt, w):
    call(rt, "ldobj", "pair")
    ids = {n.name: n.id for n in w.nodes()}
    assert w.dirty == set(ids.values())               # new nodes are dirty
    w.clear_dirty()
    call(rt, "getobj", "left", "px")
    assert w.dirty == set()                           # reading changes nothing
    call(rt, "setobj", "hinge", "rz", 1.0)
    assert w.dirty == {ids["hinge"]}
    call(rt, "setobj", "hinge", "visible", 0.0)       # visibility: whole subtree
    assert w.take_dirty() == {ids["hinge"], ids["right"]}
    assert w.dirty == set()
    call(rt, "setobj", "pair", "color", 0.5, 0.5, 0.5)
    assert w.take_dirty() == set(ids.values())
    call(rt, "groupobj", "g", "left")
    assert w.take_dirty() == {ids["left"], w.lookup("g").id}
    call(rt, "setobj", "right", "px", 2.0)
    call(rt, "delobj", "hinge")
    assert w.dirty == set()                           # deleted nodes leave the set


def test_structure_events(rt, w):
    call(rt, "ldobj", "pair")
    ev = w.drain_events()
    ids = {n.name: n.id for n in w.nodes()}
    assert ev == [("created", ids["pair"], "pair", None),
                  ("created", ids["left"], "left", ids["pair"]),
                  ("created", ids["hinge"], "hinge", ids["pair"]),
                  ("created", ids["right"], "right", ids["hinge"])]
    assert w.drain_events() == []
    call(rt, "groupobj", "g", "right")
    call(rt, "aliasobj", "g", "gee")
    call(rt, "detachobj", "g", "right")
    g = w.lookup("g").id
    assert w.drain_events() == [("created", g, "g", None),
                                ("reparented", ids["right"], "right", g),
                                ("aliased", g, "gee", None),
                                ("reparented", ids["right"], "right", None)]


def test_event_overflow_collapses_to_reset(rt, w, monkeypatch):
    from script_addon.scene import model
    monkeypatch.setattr(model, "EVENT_LIMIT", 5)
    call(rt, "ldobj", "pair")
    call(rt, "cpyobj", "pair", "p2")
    assert w.drain_events() == [("reset", 0, "", None)]
    call(rt, "delobj", "p2")
    assert len(w.drain_events()) == 4


def test_node_identity_is_stable(rt, w):
    call(rt, "ldobj", "pair")
    node = w.lookup("left")
    call(rt, "aliasobj", "left", "l")
    call(rt, "groupobj", "g", "l")
    assert w.lookup("left") is node and w.node(node.id) is node
    call(rt, "delobj", "g")
    assert w.node(node.id) is None
    call(rt, "ldobj", "tet")
    assert w.lookup("tet").id not in (node.id,)


def test_empty_names_are_refused(rt):
    call(rt, "ldobj", "tet")
    fails(call, rt, "groupobj", "", "tet", match="a joint name cannot be empty")
    fails(call, rt, "cpyobj", "tet", "", match="an object name cannot be empty")
    fails(call, rt, "aliasobj", "tet", "", match="an alias cannot be empty")
