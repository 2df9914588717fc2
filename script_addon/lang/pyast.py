"""Small builders of Python AST nodes, shared by the code generator's modules.

Owns how a generated node gets its Script position (``at``: line, and the
column as a 0-based offset) and the one shared ``Load``/``Store`` context
objects (CPython's compile() only reads their type, so one instance serves
every node: fewer objects, less memory per compiled statement). Pure helpers
over :mod:`ast`; they know nothing of Script's names or types.
"""

from __future__ import annotations

import ast

LOAD = ast.Load()
STORE = ast.Store()


def at(py, n):
    """``py`` placed at Script node ``n`` (its line, its column)."""
    py.lineno = py.end_lineno = n.line
    py.col_offset = c = max(0, n.col - 1)
    py.end_col_offset = c + 1
    return py


def name(ident, ctx=None):
    return ast.Name(id=ident, ctx=ctx or LOAD)


def store(ident):
    return ast.Name(id=ident, ctx=STORE)


def const(v):
    return ast.Constant(value=v)


def call(fn, args, n=None):
    c = ast.Call(func=ast.Name(id=fn, ctx=LOAD), args=args, keywords=[])
    return at(c, n) if n is not None else c


def sub(value, index, n=None):
    """``value[index]`` (``index`` a node or a constant)."""
    s = ast.Subscript(value=value, slice=index if isinstance(index, ast.AST)
                      else ast.Constant(value=index), ctx=LOAD)
    return at(s, n) if n is not None else s


def bool_to_real(test):
    return ast.IfExp(test=test, body=ast.Constant(value=1.0), orelse=ast.Constant(value=0.0))


def function(fname, params, body):
    """``def fname(params): body`` (no defaults, no decorators)."""
    return ast.FunctionDef(
        name=fname,
        args=ast.arguments(posonlyargs=[], args=[ast.arg(arg=p) for p in params],
                           vararg=None, kwonlyargs=[], kw_defaults=[], kwarg=None,
                           defaults=[]),
        body=body, decorator_list=[], returns=None)


#: Fields that never hold a node that needs a position (names, operators,
#: contexts, flags): the walk below skips them.
_LEAF_FIELDS = frozenset(("id", "ctx", "op", "attr", "arg", "name", "names", "kind",
                          "type_comment", "level", "module", "conversion", "is_async"))
_LEAVES = (ast.Name, ast.Constant)
_SHAPES = {}


def _shape(cls):
    """(has a position, the fields that may hold child nodes) of a node class."""
    shape = _SHAPES.get(cls)
    if shape is None:
        children = () if cls in _LEAVES or cls is ast.Global else \
            tuple(f for f in cls._fields if f not in _LEAF_FIELDS)
        shape = _SHAPES[cls] = ("lineno" in cls._attributes, children)
    return shape


def fix_locations(root):
    """Give every node without a position its parent's (iterative, for speed)."""
    AST = ast.AST
    shapes = _SHAPES
    stack = [(root, 1, 0)]
    pop, push = stack.pop, stack.append
    while stack:
        node, line, col = pop()
        cls = node.__class__
        positioned, children = shapes.get(cls) or _shape(cls)
        if positioned:
            d = node.__dict__
            if d.get("lineno") is None:
                node.lineno = node.end_lineno = line
                node.col_offset = col
                node.end_col_offset = col + 1
            else:
                line, col = d["lineno"], d["col_offset"]
                if d.get("end_lineno") is None:
                    node.end_lineno = line
                    node.end_col_offset = col + 1
        for field in children:
            value = getattr(node, field, None)
            if value.__class__ is list:
                for item in value:
                    if isinstance(item, AST):
                        push((item, line, col))
            elif isinstance(value, AST):
                push((value, line, col))
