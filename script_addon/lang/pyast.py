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
    c = n.col - 1
    if c < 0:
        c = 0
    d = py.__dict__                # (a node's attributes live there: twice as fast)
    d["lineno"] = d["end_lineno"] = n.line
    d["col_offset"] = c
    d["end_col_offset"] = c + 1
    return py


# (nodes are built with positional arguments: faster than keywords)
def name(ident, ctx=None):
    return ast.Name(ident, ctx or LOAD)


def store(ident):
    return ast.Name(ident, STORE)


def const(v):
    return ast.Constant(v)


def call(fn, args, n=None):
    if n is None:
        return ast.Call(ast.Name(fn, LOAD), args, [])
    return at(ast.Call(at(ast.Name(fn, LOAD), n), args, []), n)


def spread(py, n):
    """``py`` at ``n``, and every node below it that has no position yet
    (for small nodes built here, not for whole statements)."""
    at(py, n)
    fix_locations(py)
    return py


def place(py, line, col_offset):
    """``py`` at a Python position (line, 0-based column)."""
    d = py.__dict__
    d["lineno"] = d["end_lineno"] = line
    d["col_offset"] = col_offset
    d["end_col_offset"] = col_offset + 1
    return py


def sub(value, index, n=None):
    """``value[index]`` (``index`` a node or a constant)."""
    if n is None:
        return ast.Subscript(value, index if isinstance(index, ast.AST)
                             else ast.Constant(index), LOAD)
    return at(ast.Subscript(value, index if isinstance(index, ast.AST)
                            else at(ast.Constant(index), n), LOAD), n)


def bool_to_real(test, n):
    """``1.0 if test else 0.0`` at ``n``."""
    return at(ast.IfExp(test, at(ast.Constant(1.0), n), at(ast.Constant(0.0), n)), n)


def function(fname, params, body, n=None):
    """``def fname(params): body`` (no defaults, no decorators), at ``n``."""
    args = [ast.arg(p) for p in params]
    # (positional: posonlyargs, args, vararg, kwonlyargs, kw_defaults, kwarg,
    # defaults; then name, args, body, decorator_list, returns)
    fn = ast.FunctionDef(fname, ast.arguments([], args, None, [], [], None, []),
                         body, [], None)
    if n is not None:
        for a in args:
            at(a, n)
        at(fn, n)
    return fn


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
