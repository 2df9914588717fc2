"""Compound object files (``.obj``) and the :class:`CompoundData` they hold.

Not Wavefront OBJ: a Script ``.obj`` declares joints and primitives, then
gives one bracketed structure::

    arm:                          # joint:  NAME ':' [trans] [rot] [scale]
    link1 (link.prm) $ 1 1 5      # prim:   NAME '(' FILE.prm ')' [trans] [rot] [scale]
    elbow: # 0 0 5
    link2 (link.prm) $ 1 1 5
    [arm link1 [elbow link2]]     # struct: '[' JOINT object... ']'  object: PRIM | struct

``trans`` is ``# x y z``, ``rot`` is ``@ rx ry rz`` (degrees, Euler XYZ; stored
in radians) and ``scale`` is ``$ sx sy sz``. After them, ``{ PARAM lo hi ... }``
bounds components of the local transform (motion constraints, SPEC §17):
``PARAM`` is one of ``px py pz rx ry rz sx sy sz``, rotations in degrees
(stored in radians); ``lo == hi`` locks the component. A ``#`` is a translation when it
follows a declaration's name on the same line and is followed by a number;
otherwise it starts a comment. Every name is unique, every name in the
structure is declared and used exactly once, every declaration is used, and
the outer joint names the loaded object.
"""

from __future__ import annotations

import math
import os
import re
from dataclasses import dataclass, field

from ..errors import AccessDenied
from .files import read_text, resolve
from .lexer import Reader, tokenize
from .prm import PrimData, read_prm

PUNCT = ":()[]@${}"
#: bound parameter -> (transform attribute, component)
BOUND_PARAMS = {f"{p}{a}": (attr, i) for p, attr in (("p", "loc"), ("r", "rot"),
                                                    ("s", "scale"))
                for i, a in enumerate("xyz")}
MARKS = {"#": "translation", "@": "rotation", "$": "scale"}

_WAVEFRONT_NUMERIC = {"v", "vn", "vt", "vp"}
_WAVEFRONT_FACES = {"f", "l", "p"}
_WAVEFRONT_NAMED = {"o", "g", "s", "mtllib", "usemtl"}
_FACE_VERTEX = re.compile(r"-?\d+(/-?\d*){0,2}\Z")
_NUM = re.compile(r"[-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?\Z")


@dataclass(eq=False)
class Decl:
    """One declaration: a joint, or a primitive with its loaded ``prim``.
    ``rot`` is in radians. ``file`` is the ``.prm`` name as written."""

    name: str
    kind: str                      # "joint" or "prim"
    loc: tuple = (0.0, 0.0, 0.0)
    rot: tuple = (0.0, 0.0, 0.0)
    scale: tuple = (1.0, 1.0, 1.0)
    file: str | None = None
    prim: PrimData | None = None
    bounds: dict = field(default_factory=dict)   # "ry" -> (lo, hi), radians for r*
    line: int = 0
    col: int = 0


@dataclass(eq=False)
class Struct:
    """``[joint items...]``: items are primitive names (str) or Structs."""

    joint: str
    items: list = field(default_factory=list)


@dataclass(eq=False)
class CompoundData:
    """A compound object: ``decls`` (name -> :class:`Decl`, in file order) and
    the ``structure`` tree; ``name`` is the outer joint."""

    decls: dict
    structure: Struct
    path: str = ""

    @property
    def name(self) -> str:
        return self.structure.joint


def wavefront_line(text: str):
    """(line, col) of the first line that shows ``text`` is a Wavefront OBJ
    file, or None. Only the first significant line is examined."""
    for lineno, line in enumerate(text.splitlines(), start=1):
        body = line.split("#", 1)[0]
        words = body.split()
        if not words:
            continue
        key, rest = words[0], words[1:]
        col = line.index(key) + 1
        if key in _WAVEFRONT_NUMERIC and rest and all(_NUM.match(w) for w in rest):
            return lineno, col
        if key in _WAVEFRONT_FACES and rest and all(_FACE_VERTEX.match(w) for w in rest):
            return lineno, col
        if key in _WAVEFRONT_NAMED and rest and rest[0][0] not in PUNCT:
            return lineno, col
        return None
    return None


class _Parser:
    def __init__(self, text, path, resolver):
        self.rd = Reader(path, text)
        self.path = str(path)
        self.resolver = resolver
        self.toks = tokenize(text, PUNCT, hash_marks=True)
        self.i = 0
        self.decls = {}
        self.file_toks = {}
        self.used = set()

    # token helpers
    def peek(self):
        return self.toks[self.i] if self.i < len(self.toks) else None

    def take(self):
        tok = self.peek()
        self.i += 1
        return tok

    def err(self, where, msg):
        return self.rd.error(where, msg)

    def parse(self) -> CompoundData:
        if not self.toks:
            raise self.err((1, 1), "empty compound object file: expected "
                                   "declarations and a structure '[JOINT ...]'")
        while self.peek() is not None and self.peek().kind != "[":
            self.declaration()
        if self.peek() is None:
            raise self.err(None, "missing the structure '[JOINT object...]' after "
                                 "the declarations")
        structure = self.structure()
        extra = self.peek()
        if extra is not None:
            raise self.err(extra, f"extra data after the structure: '{extra.text}' "
                                  f"(a compound object has one structure)")
        for d in self.decls.values():
            if d.name not in self.used:
                raise self.err((d.line, d.col), f"'{d.name}' is declared but not "
                                                f"used in the structure")
        self.load_primitives()
        return CompoundData(self.decls, structure, self.path)

    def declaration(self):
        name = self.take()
        if name.kind != "word":
            raise self.err(name, f"expected a declaration 'NAME:' or "
                                 f"'NAME (FILE.prm)', found '{name.text}'")
        if name.text in self.decls:
            first = self.decls[name.text]
            raise self.err(name, f"'{name.text}' is declared twice (first at line "
                                 f"{first.line})")
        sep = self.take()
        if sep is not None and sep.kind == ":":
            decl = Decl(name.text, "joint", line=name.line, col=name.col)
        elif sep is not None and sep.kind == "(":
            ftok = self.take()
            if ftok is None or ftok.kind not in ("word", "number"):
                raise self.err(ftok if ftok else None,
                               f"expected a primitive file name after "
                               f"'{name.text} ('")
            close = self.take()
            if close is None or close.kind != ")":
                raise self.err(close, f"expected ')' after the file name "
                                      f"'{ftok.text}'")
            decl = Decl(name.text, "prim", file=ftok.text, line=name.line,
                        col=name.col)
            self.file_toks[name.text] = ftok
        else:
            raise self.err(sep if sep else None,
                           f"expected ':' (a joint) or '(FILE.prm)' (a primitive) "
                           f"after '{name.text}'")
        seen = set()
        while self.peek() is not None and self.peek().kind in MARKS:
            mark = self.take()
            what = MARKS[mark.kind]
            if mark.kind in seen:
                raise self.err(mark, f"'{name.text}' has two {what}s")
            seen.add(mark.kind)
            values = []
            for axis in "xyz":
                tok = self.take()
                if tok is None:
                    raise self.err(None, f"file ends inside the {what} of "
                                         f"'{name.text}'")
                values.append(self.rd.number(tok, f"{axis} of the {what} of "
                                                  f"'{name.text}'"))
            if mark.kind == "#":
                decl.loc = tuple(values)
            elif mark.kind == "@":
                decl.rot = tuple(math.radians(v) for v in values)
            else:
                decl.scale = tuple(values)
        if self.peek() is not None and self.peek().kind == "{":
            decl.bounds = self.bounds(decl)
        self.decls[name.text] = decl

    def bounds(self, decl):
        """``{ PARAM lo hi ... }`` after a declaration's transforms."""
        open_tok = self.take()
        out, where = {}, {}
        while True:
            tok = self.take()
            if tok is None:
                raise self.err(None, f"the bounds of '{decl.name}' are not closed: "
                                     f"missing '}}' for the '{{' at line "
                                     f"{open_tok.line}, column {open_tok.col}")
            if tok.kind == "}":
                break
            if tok.kind != "word" or tok.text not in BOUND_PARAMS:
                raise self.err(tok, f"expected a bound 'PARAM lo hi' (PARAM one of "
                                    f"{' '.join(BOUND_PARAMS)}) or '}}', found "
                                    f"'{tok.text}'")
            if tok.text in out:
                raise self.err(tok, f"'{tok.text}' is bounded twice for "
                                    f"'{decl.name}' (first at column "
                                    f"{where[tok.text].col})")
            lims = []
            for which in ("lower", "upper"):
                vt = self.take()
                if vt is None or vt.kind in "{}":
                    raise self.err(vt, f"'{tok.text}' needs a lower and an upper "
                                       f"bound")
                lims.append((self.rd.number(vt, f"the {which} bound of "
                                                f"'{tok.text}'"), vt))
            (lo, _), (hi, hi_tok) = lims
            if lo > hi:
                raise self.err(hi_tok, f"the upper bound of '{tok.text}' ({hi:g}) "
                                       f"is below its lower bound ({lo:g})")
            attr, i = BOUND_PARAMS[tok.text]
            if attr == "rot":
                lo, hi = math.radians(lo), math.radians(hi)
            value = getattr(decl, attr)[i]
            if not lo - 1e-9 <= value <= hi + 1e-9:
                shown = math.degrees(value) if attr == "rot" else value
                raise self.err(tok, f"'{decl.name}' has {tok.text} = {shown:g}, "
                                    f"outside its bounds {lims[0][0]:g} .. "
                                    f"{lims[1][0]:g}")
            out[tok.text] = (lo, hi)
            where[tok.text] = tok
        if not out:
            raise self.err(open_tok, f"empty bounds '{{ }}' for '{decl.name}'")
        return out

    def use(self, tok):
        if tok.text not in self.decls:
            raise self.err(tok, f"'{tok.text}' is not declared")
        if tok.text in self.used:
            raise self.err(tok, f"'{tok.text}' is used twice in the structure "
                                f"(every part appears once)")
        self.used.add(tok.text)
        return self.decls[tok.text]

    def open_struct(self):
        """``[ JOINT``: the new :class:`Struct` and its opening token."""
        open_tok = self.take()  # '['
        head = self.take()
        if head is None:
            raise self.err(None, "file ends inside the structure: expected a joint "
                                 "name after '['")
        if head.kind != "word":
            raise self.err(head, f"a structure starts with a joint name, found "
                                 f"'{head.text}'")
        decl = self.use(head)
        if decl.kind != "joint":
            raise self.err(head, f"a structure starts with a joint name; "
                                 f"'{head.text}' is a primitive")
        return Struct(head.text), open_tok

    def structure(self) -> Struct:
        """The bracketed structure, read with an explicit stack (any depth)."""
        node, open_tok = self.open_struct()
        stack = []
        while True:
            tok = self.peek()
            if tok is None:
                raise self.err(None, f"the structure is not closed: missing ']' for "
                                     f"the '[' at line {open_tok.line}, column "
                                     f"{open_tok.col}")
            if tok.kind == "]":
                self.take()
                if not stack:
                    return node
                parent, parent_open = stack.pop()
                parent.items.append(node)
                node, open_tok = parent, parent_open
                continue
            if tok.kind == "[":
                stack.append((node, open_tok))
                node, open_tok = self.open_struct()
                continue
            self.take()
            if tok.kind != "word":
                raise self.err(tok, f"unexpected '{tok.text}' in the structure "
                                    f"(expected a primitive name, '[' or ']')")
            d = self.use(tok)
            if d.kind == "joint":
                raise self.err(tok, f"'{tok.text}' is a joint: write it as "
                                    f"[{tok.text} ...]")
            node.items.append(tok.text)

    def load_primitives(self):
        base = os.path.dirname(self.path)
        for d in self.decls.values():
            if d.kind != "prim":
                continue
            ftok = self.file_toks[d.name]
            try:
                found = resolve(d.file, ".prm", base, self.resolver)
            except AccessDenied as e:
                raise self.err(ftok, e.message) from None
            if found is None:
                raise self.err(ftok, f"cannot find the primitive file '{d.file}' "
                                     f"(looked next to this file and in the "
                                     f"Script data path)")
            d.prim = read_prm(found, self.resolver)


def parse_obj(text: str, path="<object>", resolver=None) -> CompoundData:
    """Parse the text of a compound object file and load its primitives."""
    wf = wavefront_line(text)
    if wf is not None:
        raise Reader(path, text).error(
            wf, "this is a Wavefront OBJ mesh file, not a Script compound object "
                "(.obj): a Script .obj declares joints 'NAME:' and primitives "
                "'NAME (FILE.prm)' followed by a structure '[JOINT ...]'; make a "
                ".shp shape from the mesh and a .prm that names it")
    return _Parser(text, path, resolver).parse()


def read_obj(path, resolver=None) -> CompoundData:
    """Read a compound object file and the primitives it names."""
    return parse_obj(read_text(path), path, resolver)
