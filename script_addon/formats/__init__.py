"""Readers for the object data files: ``.shp`` shapes, ``.prm`` primitives and
``.obj`` compound objects (SPEC section 9). Every error names the file, line
and column (:class:`~script_addon.errors.DataFileError`)."""

from .objfile import CompoundData, Decl, Struct, parse_obj, read_obj, wavefront_line
from .prm import DEFAULT_COLOR, PrimData, parse_prm, read_prm
from .shp import ShapeData, clear_cache, parse_shp, read_shp

__all__ = [
    "CompoundData", "Decl", "Struct", "parse_obj", "read_obj", "wavefront_line",
    "DEFAULT_COLOR", "PrimData", "parse_prm", "read_prm",
    "ShapeData", "clear_cache", "parse_shp", "read_shp",
]
