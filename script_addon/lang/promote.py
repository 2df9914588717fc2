"""Top-level loops run on Python locals: the globals they use, held in registers.

Top-level variables are globals of the program's namespace (SPEC §6: they
are what a snapshot saves), so a top-level loop such as

    for (i = 0; i < 3e6; i++) s = s + i*0.5 - s/3;

would run on ``LOAD_GLOBAL``/``STORE_GLOBAL``, dictionary operations, where a
loop in a Python function runs on fast locals. A compiler keeps such
variables in registers while nothing else can see them; so does this one.
For a loop of the top level whose generated Python calls nothing but
built-ins that are plain functions of their arguments (registered with
``rt=False``: ``sin``, ``strlen``, ``dot`` ...) and the compiler's own
checking helpers, no other code can run while it runs: no Script
function, no script, no host, so no code that could read or write a
global. Such a loop is rewritten as::

    _S_r_i = v_i; _S_r_s = v_s          # every global it uses
    try:
        _S_r_ = None                    # (see _promoted)
        while _S_r_i < 3000000.0: ...   # on the locals
    finally:
        v_i = _S_r_i; v_s = _S_r_s      # every global it assigns
        del _S_r_, _S_r_i, _S_r_s

The ``finally`` stores the values back however the loop ends (its end, a
``break``, a Script error, the runaway guard), so after the loop, and in
an error's aftermath, the globals hold exactly what they would have held.
A loop that calls anything else is left as it is. Pure AST work: it knows
the generated names (:mod:`.names`), not Script's syntax.
"""

from __future__ import annotations

import ast

from . import names
from .pyast import LOAD, STORE

#: The compiler's helpers that are plain functions of their arguments
#: (type checks, ``%``, ``^``, vector components, array stores).
PURE_HELPERS = frozenset(names.helper(h) for h in (
    "num", "str", "event", "track", "fmod", "pow", "vec", "setix", "badix", "with"))

_NOT_PLAIN = (ast.Yield, ast.YieldFrom, ast.Await, ast.Lambda, ast.FunctionDef,
              ast.Return, ast.Global, ast.Nonlocal, ast.Delete)


def loops(stmts, pure):
    """``stmts`` with each outermost ``while`` that qualifies rewritten;
    ``pure(python_name)`` says whether a ``b_NAME`` built-in qualifies."""
    out = []
    for s in stmts:
        t = type(s)
        if t is ast.While:
            out.extend(_promoted(s, pure) or [s])
        elif t is ast.If:
            s.body = loops(s.body, pure)
            s.orelse = loops(s.orelse, pure)
            out.append(s)
        else:
            out.append(s)
    return out


def _promoted(loop, pure):
    """The statements that replace ``loop``, or None if it does not qualify."""
    used, stored = set(), set()
    for node in ast.walk(loop):
        t = type(node)
        if t is ast.Name:
            if node.id.startswith(names.VAR):
                used.add(node.id)
                if node.ctx.__class__ is ast.Store:
                    stored.add(node.id)
        elif t is ast.Call:
            fn = node.func
            if type(fn) is not ast.Name or not (fn.id in PURE_HELPERS or pure(fn.id)):
                return None
        elif isinstance(node, _NOT_PLAIN):
            return None
    if not used:
        return None
    local = {g: names.register(g) for g in sorted(used)}
    _Rename(local).visit(loop)
    line, col = loop.lineno, loop.col_offset

    def at(node):
        node.lineno = node.end_lineno = line
        node.col_offset, node.end_col_offset = col, col + 1
        return node

    def copy(src, dst):
        return at(ast.Assign([at(ast.Name(dst, STORE))], at(ast.Name(src, LOAD))))

    head = [copy(g, r) for g, r in local.items()]
    # CPython 3.11 looks up the handler of an exception raised on a loop's
    # backward jump (where the runaway guard's signal lands) at the
    # instruction *before* the loop's first one: the ``try`` must hold one
    # (an exception here, before the loop, leaves nothing to store back)
    mark = at(ast.Assign([at(ast.Name(names.REGISTER, STORE))], at(ast.Constant(None))))
    back = [copy(local[g], g) for g in sorted(stored)]
    back.append(at(ast.Delete([at(ast.Name(r, ast.Del()))
                               for r in (names.REGISTER, *local.values())])))
    return head + [at(ast.Try([mark, loop], [], [], back))]


class _Rename(ast.NodeTransformer):
    """Every ``v_NAME`` of the loop becomes its register (new nodes: the
    generator may share a node between places)."""

    def __init__(self, local):
        self.local = local

    def visit_Name(self, node):
        r = self.local.get(node.id)
        if r is None:
            return node
        return ast.copy_location(ast.Name(r, node.ctx), node)
