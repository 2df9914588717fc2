"""Primitive object files (``.prm``) and the :class:`PrimData` they hold.

A ``.prm`` is a list of ``attribute value...`` lines::

    shape sphere.shp         # required: the polygonal shape file
    color 0.9 0.2 0.1        # optional: r g b, each 0..1 (default 1 1 1)
    mass 2.5                 # any other NAME value...: a free attribute
    label "the red ball"     # (numbers, words or "quoted strings")

The shape file is looked for next to the ``.prm`` first, then through the
resolver (the runtime's ``find_data``).
"""

from __future__ import annotations

import os
from dataclasses import dataclass, field

from ..errors import AccessDenied
from .files import read_text, resolve
from .lexer import Reader, token_lines, tokenize
from .shp import ShapeData, read_shp

DEFAULT_COLOR = (1.0, 1.0, 1.0)
ATTRIBUTES = ("shape", "color")     # the attributes with a fixed meaning


@dataclass(eq=False)
class PrimData:
    """A primitive: its ``shape``, ``color`` (r, g, b) and the raw ``attrs``
    (attribute -> tuple of value strings, quoted strings without their
    quotes; every line of the file, ``shape`` and ``color`` included) as
    written in ``path``."""

    shape: ShapeData
    color: tuple = DEFAULT_COLOR
    attrs: dict = field(default_factory=dict)
    path: str = ""


def parse_prm(text: str, path="<primitive>", resolver=None) -> PrimData:
    """Parse the text of a ``.prm`` file and read the shape it names."""
    rd = Reader(path, text)
    attrs, where = {}, {}
    color = DEFAULT_COLOR
    shape_tok = None
    for toks in token_lines(tokenize(text, quotes=True)):
        name = toks[0]
        bad = next((t for t in toks if t.kind == "unclosed"), None)
        if bad is not None:
            raise rd.error(bad, "the quoted string is not closed on its line")
        if name.kind != "word":
            raise rd.error(name, f"expected an attribute name (a word), found "
                                 f"'{name.text}'")
        if name.text in attrs:
            first = where[name.text]
            raise rd.error(name, f"attribute '{name.text}' given twice (first at "
                                 f"line {first.line})")
        values = toks[1:]
        if name.text == "shape":
            if len(values) != 1:
                at = values[1] if len(values) > 1 else name
                raise rd.error(at, "'shape' takes one file name")
            shape_tok = values[0]
        elif name.text == "color":
            if len(values) != 3:
                at = values[3] if len(values) > 3 else (values[-1] if values else name)
                raise rd.error(at, f"'color' takes 3 numbers 'r g b', found "
                                   f"{len(values)}")
            rgb = []
            for tok, comp in zip(values, ("red", "green", "blue")):
                v = rd.number(tok, f"the {comp} component")
                if not 0.0 <= v <= 1.0:
                    raise rd.error(tok, f"colour components are between 0 and 1, "
                                        f"found {tok.text}")
                rgb.append(v)
            color = tuple(rgb)
        # any other attribute is free: kept as written, read by objattr
        attrs[name.text] = tuple(t.text for t in values)
        where[name.text] = name

    if shape_tok is None:
        raise rd.error((1, 1), "a primitive file needs a 'shape FILE.shp' line")
    try:
        found = resolve(shape_tok.text, ".shp", os.path.dirname(str(path)), resolver)
    except AccessDenied as e:
        raise rd.error(shape_tok, e.message) from None
    if found is None:
        raise rd.error(shape_tok, f"cannot find the shape file '{shape_tok.text}' "
                                  f"(looked next to this file and in the Script "
                                  f"data path)")
    shape = read_shp(found)
    return PrimData(shape, color, attrs, str(path))


def read_prm(path, resolver=None) -> PrimData:
    """Read a ``.prm`` file (and its shape)."""
    return parse_prm(read_text(path), path, resolver)
