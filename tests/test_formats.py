"""Readers for .shp, .prm and .obj: good files, and every malformed case with
its message, line and column."""

import math
import os
from pathlib import Path

import numpy as np
import pytest

from script_addon import errors
from script_addon.formats import (clear_cache, parse_obj, parse_prm, parse_shp,
                                  read_obj, read_prm, read_shp, wavefront_line)
from script_addon.formats.lexer import tokenize

DATA = Path(__file__).parent / "data"
SAMPLES = Path(__file__).parent.parent / "samples" / "data"


def err_of(fn, *args, **kw):
    with pytest.raises(errors.DataFileError) as ei:
        fn(*args, **kw)
    return ei.value


def write(folder, name, text):
    p = folder / name
    p.write_text(text)
    return p


# ---------------------------------------------------------------- lexer
def test_tokenizer_positions_comments_and_hash_marks():
    toks = tokenize("a: # 1 2 3  # note\n# 4 5 6\nb (x.prm) #-1 .5 +2e1\n",
                    ":()[]@$", hash_marks=True)
    got = [(t.kind, t.text, t.line, t.col) for t in toks]
    assert got[:6] == [("word", "a", 1, 1), (":", ":", 1, 2), ("#", "#", 1, 4),
                       ("number", "1", 1, 6), ("number", "2", 1, 8),
                       ("number", "3", 1, 10)]
    # '# note' and the whole line 2 are comments; line 3 has a translation
    assert [t.text for t in toks[6:]] == ["b", "(", "x.prm", ")", "#", "-1", ".5",
                                          "+2e1"]
    assert toks[10].line == 3 and toks[10].col == 11


# ---------------------------------------------------------------- .shp
def test_shp_good_file_with_comments():
    shape = read_shp(DATA / "tet.shp")
    assert shape.vertices.shape == (4, 3)
    assert shape.vertices[3].tolist() == [0.0, 0.0, 1.0]
    assert shape.polygons == [(0, 2, 1), (0, 1, 3), (0, 3, 2), (1, 2, 3)]
    assert not shape.vertices.flags.writeable
    assert len(shape.edges) == 6


def test_shp_edges_are_unique_and_undirected():
    shape = parse_shp("shp\n4 1\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n4 0 1 2 3\n")
    assert shape.edges.tolist() == [[0, 1], [0, 3], [1, 2], [2, 3]]


BAD_SHP = [
    ("", "empty shape file", 1, 1),
    ("# only a comment\n", "empty shape file", 1, 1),
    ("shq\n1 0\n0 0 0\n", "starts with the word 'shp', found 'shq'", 1, 1),
    ("shp 3 1\n", "unexpected data after 'shp'", 1, 5),
    ("shp\n", "file ends before the line 'nvertices npolygons'", 2, 1),
    ("shp\n3 x\n", "expected a whole number for the number of polygons, found 'x'",
     2, 3),
    ("shp\n3.5 1\n", "whole number for the number of vertices, found '3.5'", 2, 1),
    ("shp\n-3 1\n", "the number of vertices must be at least 0", 2, 1),
    ("shp\n3\n", "expected 2 numbers 'nvertices npolygons', found 1", 2, 1),
    ("shp\n3 1 4\n", "found 3", 2, 5),
    ("shp\n3 1\n0 0 0\n1 0\n", "vertex 1 needs 3 numbers 'x y z', found 2", 4, 3),
    ("shp\n3 1\n0 0 0\n1 0 0 7\n", "vertex 1 needs 3 numbers", 4, 7),
    ("shp\n3 1\n0 0 0\n1 a 0\n", "expected a number for y of vertex 1, found 'a'",
     4, 3),
    ("shp\n3 1\n0 0 0\n", "file ends after 1 of 3 vertices", 4, 1),
    ("shp\n3 1\n0 0 0\n1 0 0\n0 1 0", "file ends after 0 of 1 polygons", 5, 6),
    ("shp\n3 1\n0 0 0\n1 0 0\n0 1 0\n3 0 1 3\n", "vertex index 3 out of range 0..2",
     6, 7),
    ("shp\n3 1\n0 0 0\n1 0 0\n0 1 0\n3 0 -1 2\n", "vertex index -1 out of range",
     6, 5),
    ("shp\n3 1\n0 0 0\n1 0 0\n0 1 0\n3 0 1\n", "polygon 0 says 3 vertices but has 2",
     6, 5),
    ("shp\n3 1\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2 0\n", "says 3 vertices but has 4", 6, 9),
    ("shp\n3 1\n0 0 0\n1 0 0\n0 1 0\n2 0 1\n", "vertex count of polygon 0 must be "
     "at least 3", 6, 1),
    ("shp\n3 1\n0 0 0\n1 0 0\n0 1 0\n3 0 1 1\n", "vertex index 1 repeated", 6, 7),
    ("shp\n3 1\n0 0 0\n1 0 0\n0 1 0\n3 0 1.0 2\n", "whole number for a vertex index",
     6, 5),
    ("shp\n3 1\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n3 0 1 2\n",
     "extra data after the last polygon (the file declares 1 polygons)", 7, 1),
    ("# header\n\nshp # magic\n1 0\n# the vertex:\n1 2\n",
     "vertex 0 needs 3 numbers", 6, 3),
]


@pytest.mark.parametrize("text,msg,line,col", BAD_SHP)
def test_shp_malformed(text, msg, line, col):
    e = err_of(parse_shp, text, "bad.shp")
    assert msg in e.message
    assert (e.file, e.line, e.col) == ("bad.shp", line, col)
    assert str(e).startswith(f"bad.shp:{line}:{col}: error: ")


def test_shp_cache_shares_and_notices_changes(tmp_path):
    clear_cache()
    p = write(tmp_path, "t.shp", "shp\n3 1\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n")
    a, b = read_shp(p), read_shp(p)
    assert a is b
    os.utime(p, ns=(1, 1))
    p.write_text("shp\n3 1\n0 0 0\n2 0 0\n0 1 0\n3 0 1 2\n")
    os.utime(p, ns=(10**18, 10**18))
    c = read_shp(p)
    assert c is not a and c.vertices[1, 0] == 2.0


def test_unreadable_and_binary_files(tmp_path):
    e = err_of(read_shp, tmp_path / "missing.shp")
    assert "cannot read the data file" in e.message and "missing.shp" in e.message
    assert e.line is None
    p = tmp_path / "bin.shp"
    p.write_bytes(b"\x00\x01\x02shp")
    assert "not a text data file" in err_of(read_shp, p).message


# ---------------------------------------------------------------- .prm
def test_prm_good_files():
    prim = read_prm(DATA / "tet.prm")
    assert prim.color == (0.0, 1.0, 0.0)
    assert prim.shape.vertices.shape == (4, 3)
    assert prim.attrs == {"shape": ("tet.shp",), "color": ("0", "1", "0")}
    plain = read_prm(DATA / "plain.prm")   # 'shape tet' finds tet.shp
    assert plain.color == (1.0, 1.0, 1.0)
    assert plain.shape is prim.shape       # one ShapeData per shape file


BAD_PRM = [
    ("shape tet.shp\nlabel \"open\n", "quoted string is not closed", 2, 7),
    ("shape tet.shp\n\"mass\" 1\n", "expected an attribute name", 2, 1),
    ("# no shape\ncolor 1 0 0\n", "needs a 'shape FILE.shp' line", 1, 1),
    ("", "needs a 'shape FILE.shp' line", 1, 1),
    ("shape nothere.shp\n", "cannot find the shape file 'nothere.shp'", 1, 7),
    ("shape tet.shp extra\n", "'shape' takes one file name", 1, 15),
    ("shape\n", "'shape' takes one file name", 1, 1),
    ("shape tet.shp\ncolor 1 0\n", "'color' takes 3 numbers 'r g b', found 2", 2, 9),
    ("shape tet.shp\ncolor 1 0 0 1\n", "found 4", 2, 13),
    ("shape tet.shp\ncolor 1 x 0\n", "expected a number for the green component",
     2, 9),
    ("shape tet.shp\ncolor 1 0 1.5\n", "between 0 and 1, found 1.5", 2, 11),
    ("shape tet.shp\n  shape tet.shp\n", "attribute 'shape' given twice (first at "
     "line 1)", 2, 3),
    ("3 tet.shp\n", "expected an attribute name (a word), found '3'", 1, 1),
    ("shape tet.shp\nmass 1\nmass 2\n", "attribute 'mass' given twice", 3, 1),
]


@pytest.mark.parametrize("text,msg,line,col", BAD_PRM)
def test_prm_malformed(text, msg, line, col):
    path = DATA / "bad.prm"   # not written: the text is parsed directly
    e = err_of(parse_prm, text, path)
    assert msg in e.message
    assert (e.file, e.line, e.col) == (str(path), line, col)


def test_prm_error_inside_shape_names_the_shape_file(tmp_path):
    write(tmp_path, "broken.shp", "shp\n1 0\n0 0\n")
    p = write(tmp_path, "b.prm", "shape broken.shp\n")
    e = err_of(read_prm, p)
    assert e.file == str(tmp_path / "broken.shp") and (e.line, e.col) == (3, 3)


def test_prm_shape_found_through_resolver(tmp_path):
    lib = tmp_path / "lib"
    lib.mkdir()
    write(lib, "far.shp", "shp\n3 1\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n")
    p = write(tmp_path, "x.prm", "shape far.shp\n")
    asked = []

    def resolver(name, ext):
        asked.append((name, ext))
        cand = lib / name
        if cand.exists():
            return str(cand)
        raise errors.ScriptRuntimeError("not found")

    prim = read_prm(p, resolver)
    assert asked == [("far.shp", ".shp")]
    assert prim.shape.path == str(lib / "far.shp")
    e = err_of(read_prm, p)   # no resolver: not found, at the file name
    assert (e.line, e.col) == (1, 7)


# ---------------------------------------------------------------- .obj
def test_obj_good_file():
    data = read_obj(DATA / "pair.obj")
    assert data.name == "pair"
    assert list(data.decls) == ["pair", "left", "hinge", "right"]
    pair, left, hinge, right = data.decls.values()
    assert pair.kind == "joint" and pair.loc == (1.0, 2.0, 3.0)
    assert left.kind == "prim" and left.loc == (0.0, 0.0, 0.0) and left.file == "tet.prm"
    assert hinge.loc == (0.0, 0.0, 2.0) and hinge.scale == (2.0, 2.0, 2.0)
    assert hinge.rot == pytest.approx((0.0, 0.0, math.pi / 2))   # degrees -> radians
    assert right.rot == pytest.approx((math.pi / 2, 0.0, 0.0))
    assert right.prim.color == (1.0, 1.0, 1.0) and left.prim.color == (0.0, 1.0, 0.0)
    assert left.prim.shape is right.prim.shape
    s = data.structure
    assert s.joint == "pair" and s.items[0] == "left"
    assert s.items[1].joint == "hinge" and s.items[1].items == ["right"]


def test_obj_joint_named_like_a_wavefront_keyword_is_not_refused(tmp_path):
    write(tmp_path, "t.prm", "shape " + str(DATA / "tet.shp") + "\n")
    data = parse_obj("v:\nf (t.prm) # 0 0 1\n[v f]\n", tmp_path / "x.obj")
    assert data.name == "v" and data.decls["f"].loc == (0.0, 0.0, 1.0)


WAVEFRONT = [
    ("# Blender 4.2\nmtllib cube.mtl\no Cube\nv 1 1 1\n", 2, 1),
    ("v 1.0 1.0 -1.0\nv 1 2 3\nf 1 2 3\n", 1, 1),
    ("\n  o Cube\nv 0 0 0\n", 2, 3),
    ("g group1\nv 0 0 0\n", 1, 1),
    ("f 1/1/1 2/2/2 3//3\n", 1, 1),
]


@pytest.mark.parametrize("text,line,col", WAVEFRONT)
def test_obj_refuses_wavefront(text, line, col):
    e = err_of(parse_obj, text, "mesh.obj")
    assert "Wavefront OBJ" in e.message and "not a Script compound object" in e.message
    assert (e.line, e.col) == (line, col)
    assert wavefront_line(text) == (line, col)


def bad_obj_cases():
    P = "(tet.prm)"
    return [
        ("", "empty compound object file", 1, 1),
        ("a:\n", "missing the structure '[JOINT object...]'", 2, 1),
        (f"a:\nb {P}\n[a b c]\n", "'c' is not declared", 3, 6),
        (f"a:\nb {P}\n[a b b]\n", "'b' is used twice in the structure", 3, 6),
        (f"a:\nb {P}\n[a b [a]]\n", "'a' is used twice", 3, 7),
        (f"a:\nb {P}\nb {P}\n[a b]\n", "'b' is declared twice (first at line 2)", 3, 1),
        (f"a:\nb {P}\nc {P}\n[a b]\n", "'c' is declared but not used", 3, 1),
        (f"a:\nb {P}\n[b a]\n", "'b' is a primitive", 3, 2),
        (f"a:\nj:\nb {P}\n[a j b]\n", "'j' is a joint: write it as [j ...]", 4, 4),
        (f"a:\nb {P}\n[a b\n", "not closed: missing ']' for the '[' at line 3, "
         "column 1", 4, 1),
        (f"a:\nb {P}\n[a b]\n[a]\n", "extra data after the structure: '['", 4, 1),
        (f"a:\nb {P}\n[a b] junk\n", "extra data after the structure: 'junk'", 3, 7),
        (f"a: # 1 x 3\nb {P}\n[a b]\n", "expected a number for y of the translation "
         "of 'a', found 'x'", 1, 8),
        ("a: @ 1 2\n", "file ends inside the rotation of 'a'", 2, 1),
        (f"a: $ 1 1 1 $ 2 2 2\nb {P}\n[a b]\n", "'a' has two scales", 1, 12),
        ("a:\nb (tet.prm\n[a b]\n", "expected ')' after the file name 'tet.prm'", 3, 1),
        ("a:\nb ()\n", "expected a primitive file name after 'b ('", 2, 4),
        ("a:\nb tet.prm\n", "expected ':' (a joint) or '(FILE.prm)' (a primitive) "
         "after 'b'", 2, 3),
        ("a\n", "expected ':' (a joint) or '(FILE.prm)'", 2, 1),
        ("5:\n", "expected a declaration 'NAME:' or 'NAME (FILE.prm)', found '5'", 1, 1),
        ("a:\n[]\n", "a structure starts with a joint name, found ']'", 2, 2),
        ("a:\nb (nothere.prm)\n[a b]\n", "cannot find the primitive file "
         "'nothere.prm'", 2, 4),
        (f"a:\nb {P}\n[a b :]\n", "unexpected ':' in the structure", 3, 6),
    ]


@pytest.mark.parametrize("text,msg,line,col", bad_obj_cases())
def test_obj_malformed(text, msg, line, col):
    path = DATA / "bad.obj"
    e = err_of(parse_obj, text, path)
    assert msg in e.message
    assert (e.file, e.line, e.col) == (str(path), line, col)
    assert e.source_line is not None


def test_obj_error_in_a_primitive_file_points_into_that_file(tmp_path):
    write(tmp_path, "p.prm", "shape " + str(DATA / "tet.shp") + "\ncolor 1 0 2\n")
    e = err_of(parse_obj, "a:\nb (p.prm)\n[a b]\n", tmp_path / "x.obj")
    assert e.file == str(tmp_path / "p.prm") and (e.line, e.col) == (2, 11)
    assert "between 0 and 1, found 2" in e.message


def test_obj_primitive_found_through_resolver(tmp_path):
    lib = tmp_path / "lib"
    lib.mkdir()
    write(lib, "q.prm", "shape " + str(DATA / "tet.shp") + "\n")
    found = parse_obj("a:\nb (q)\n[a b]\n", tmp_path / "x.obj",
                      resolver=lambda n, e: str(lib / (n + e)))
    assert found.decls["b"].prim.path == str(lib / "q.prm")


# ---------------------------------------------------------------- samples
SAMPLE_SHAPES = ["cube.shp", "sphere.shp", "cylinder.shp", "link.shp"]


def newell_normal(pts):
    return np.cross(pts, np.roll(pts, -1, axis=0)).sum(axis=0)


@pytest.mark.parametrize("name", SAMPLE_SHAPES)
def test_sample_shapes_are_closed_and_face_outwards(name):
    shape = read_shp(SAMPLES / name)
    v = shape.vertices
    centre = (v.min(axis=0) + v.max(axis=0)) / 2
    for poly in shape.polygons:
        pts = v[list(poly)]
        assert np.dot(newell_normal(pts), pts.mean(axis=0) - centre) > 0, poly
    # closed: every edge is shared by exactly two polygons, in opposite directions
    directed = [(p[i], p[(i + 1) % len(p)]) for p in shape.polygons for i in range(len(p))]
    assert len(set(directed)) == len(directed)
    assert all((b, a) in set(directed) for a, b in directed)


def test_sample_shape_sizes():
    cube = read_shp(SAMPLES / "cube.shp")
    assert np.allclose(cube.vertices.min(0), -0.5) and np.allclose(cube.vertices.max(0), 0.5)
    assert len(cube.polygons) == 6
    sphere = read_shp(SAMPLES / "sphere.shp")
    assert np.allclose(np.linalg.norm(sphere.vertices, axis=1), 1.0, atol=1e-5)
    cyl = read_shp(SAMPLES / "cylinder.shp")
    assert np.allclose(np.hypot(cyl.vertices[:, 0], cyl.vertices[:, 1]), 1.0, atol=1e-5)
    link = read_shp(SAMPLES / "link.shp")
    assert link.vertices[:, 2].min() == 0.0 and link.vertices[:, 2].max() == 1.0


@pytest.mark.parametrize("name", sorted(p.name for p in SAMPLES.glob("*.obj")))
def test_sample_compound_objects_load(name):
    data = read_obj(SAMPLES / name)
    assert data.name == Path(name).stem
    assert (SAMPLES / name).read_text().startswith("#")


@pytest.mark.parametrize("name", sorted(p.name for p in SAMPLES.glob("*.prm")))
def test_sample_primitives_load(name):
    prim = read_prm(SAMPLES / name)
    assert all(0 <= c <= 1 for c in prim.color)
    assert (SAMPLES / name).read_text().startswith("#")


def test_obj_joint_without_parts_and_transforms_in_any_order(tmp_path):
    data = parse_obj(f"a: $ 2 2 2 # 1 2 3\ntip: @ 90 0 0\nb ({DATA / 'tet.prm'})\n"
                     "[a b [tip]]\n", tmp_path / "x.obj")
    assert data.decls["a"].loc == (1.0, 2.0, 3.0) and data.decls["a"].scale == (2, 2, 2)
    assert data.structure.items[1].joint == "tip" and data.structure.items[1].items == []
