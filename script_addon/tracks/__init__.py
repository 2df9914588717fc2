"""Tracks: marks, interpolation (linear, Kochanek-Bartels spline, accmotion),
the vectorised evaluator and ``.trk`` files. Pure Python (numpy for arrays)."""

from .interp import (SplineCurve, accmotion_value, hermite_coefficients, kb_tangents,
                     linear_value, mkspline, spline_curve, spline_value)
from .track import Track, fmt_num
from .trkfile import format_trk, load_trk, parse_trk, read_trk, save_trk, write_trk
from .vectorized import (accmotion_array, bezier_handles, linear_array, spline_array,
                         track_tangents)

__all__ = [
    "Track", "fmt_num",
    "linear_value", "spline_value", "accmotion_value", "spline_curve", "mkspline",
    "SplineCurve", "kb_tangents", "hermite_coefficients",
    "linear_array", "spline_array", "accmotion_array", "track_tangents",
    "bezier_handles",
    "parse_trk", "read_trk", "load_trk", "format_trk", "write_trk", "save_trk",
]
