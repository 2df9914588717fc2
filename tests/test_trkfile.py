""".trk files: reading, writing, exact round trip, malformed files with positions."""

import math
import struct

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from script_addon.errors import DataFileError
from script_addon.tracks import Track, format_trk, load_trk, parse_trk, save_trk

FAST = settings(max_examples=200, deadline=None)


def bits(x):
    return struct.pack("<d", x)


def test_reads_comments_blank_lines_and_unsorted_marks():
    text = ("# a track\n"
            "\n"
            "trk   # the word\n"
            "  2\n"
            "10 1.5 -2   # last\n"
            "\t0 .5 1e3\n"
            "# between\n"
            "4 +3 2.5E-1\n")
    marks, n = parse_trk(text, "t.trk")
    assert n == 2
    assert marks == [(0.0, (0.5, 1000.0)), (4.0, (3.0, 0.25)), (10.0, (1.5, -2.0))]


def test_header_on_one_line_and_empty_track():
    assert parse_trk("trk 1\n0 5\n") == ([(0.0, (5.0,))], 1)
    assert parse_trk("trk\n3\n") == ([], 3)
    assert parse_trk("trk 0\n1\n2\n") == ([(1.0, ()), (2.0, ())], 0)


def test_infinite_and_nan_values_are_allowed():
    marks, _ = parse_trk("trk 3\n0 inf -inf nan\n")
    v = marks[0][1]
    assert v[0] == math.inf and v[1] == -math.inf and math.isnan(v[2])


def test_writer_format():
    t = Track("px", [(0, (1.0, 0.1)), (2.5, (-0.0, 1e300))])
    assert format_trk(t.marks(), 2, "px") == ("# track px\ntrk\n2\n"
                                              "0 1 0.1\n2.5 -0 1e+300\n")


floats = st.floats(allow_nan=False)              # includes inf, -0.0, subnormals
keys = st.floats(allow_nan=False, allow_infinity=False)


@FAST
@given(st.integers(0, 4).flatmap(
    lambda n: st.dictionaries(keys, st.tuples(*[floats] * n), max_size=12)
    .map(lambda d: (n, d))))
def test_save_then_load_is_bit_for_bit(tmp_path_factory, case):
    n, marks = case
    t = Track("px", list(marks.items()), n)
    path = tmp_path_factory.mktemp("trk") / "px.trk"
    assert save_trk(t, path) == len(t)
    u = load_trk(path)
    assert u.name == "px" and u.nvalues == n
    a, b = t.marks(), u.marks()
    assert len(a) == len(b)
    for (k1, v1), (k2, v2) in zip(a, b):
        assert bits(k1) == bits(k2)
        assert [bits(x) for x in v1] == [bits(x) for x in v2]


def test_nan_value_round_trips_as_nan(tmp_path):
    t = Track("px", [(1, (math.nan,))])
    save_trk(t, tmp_path / "n.trk")
    assert math.isnan(load_trk(tmp_path / "n.trk").values_at(1.0)[0])


BAD = [
    # (text, line, col, message fragment)
    ("", 1, 1, "truncated track file: expected the word 'trk'"),
    ("# only a comment\n", 2, 1, "expected the word 'trk'"),
    ("trak\n2\n", 1, 1, "expected the word 'trk'"),
    ("  3\n", 1, 3, "expected the word 'trk', found '3'"),
    ("trk", 1, 4, "expected the number of values per mark after 'trk'"),
    ("trk\n# n is missing\n", 3, 1, "expected the number of values"),
    ("trk\n2.5\n", 2, 1, "expected the number of values per mark (a whole number)"),
    ("trk\n-1\n", 2, 1, "a whole number"),
    ("trk two\n", 1, 5, "found 'two'"),
    ("trk 2 0 1 2\n", 1, 7, "unexpected '0' after the value count"),
    ("trk\n2\n0 1 2\n1 3\n", 4, 4, "wrong value count: mark at key 1 has 1 value, "
                                   "expected 2"),
    ("trk\n2\n0 1 2\n1 3 # short\n", 4, 4, "has 1 value, expected 2"),
    ("trk\n2\n0 1 2\n1 3 4 5\n", 4, 7, "too many values: expected 2 after the key, "
                                       "found '5'"),
    ("trk\n1\n0 1\n3 2\n0 5\n", 5, 1, "duplicate key 0 (already at line 3)"),
    ("trk\n1\n0 1\n0.0 5\n", 4, 1, "duplicate key 0"),
    ("trk\n1\n0 1\nx 2\n", 4, 1, "key 'x' is not a number"),
    ("trk\n1\n0 1\n1 2x\n", 4, 3, "value '2x' is not a number"),
    ("trk\n1\n0 1\n1 1_000\n", 4, 3, "value '1_000' is not a number"),
    ("trk\n1\n0 1\n1 0x10\n", 4, 3, "value '0x10' is not a number"),
    ("trk\n1\ninf 1\n", 3, 1, "key 'inf' is not a finite number"),
    ("trk\n1\nnan 1\n", 3, 1, "key 'nan' is not a finite number"),
    ("trk\n3\n0 1 2 3\n5 1 2", 4, 6, "wrong value count"),          # truncated mark
    ("trk\r\n1\r\n0 1\r\n1 z\r\n", 4, 3, "value 'z' is not a number"),
]


@pytest.mark.parametrize("text,line,col,fragment", BAD)
def test_malformed_files_name_file_line_and_column(tmp_path, text, line, col, fragment):
    path = tmp_path / "bad.trk"
    path.write_bytes(text.encode())
    with pytest.raises(DataFileError) as e:
        load_trk(path)
    err = e.value
    assert (err.line, err.col) == (line, col)
    assert fragment in err.message
    assert err.file == str(path)
    assert str(err).startswith(f"{path}:{line}:{col}: error: ")


def test_error_shows_the_line_and_a_caret(tmp_path):
    path = tmp_path / "bad.trk"
    path.write_text("trk\n1\n0 1\n1 oops\n")
    with pytest.raises(DataFileError) as e:
        load_trk(path)
    assert str(e.value).endswith("\n    1 oops\n      ^")


def test_utf8_bom_is_ignored(tmp_path):
    path = tmp_path / "bom.trk"
    path.write_bytes(b"\xef\xbb\xbftrk 1\n0 2\n")
    assert load_trk(path).marks() == [(0.0, (2.0,))]
