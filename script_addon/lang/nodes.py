"""Syntax tree of a Script program: small node classes with a source position.

Every node carries ``line`` and ``col`` (1-based) of the token that best names
it (the operator of a binary expression, the name of a call), so that compile
and runtime errors point into the ``.s`` source.
"""

from __future__ import annotations


class Node:
    __slots__ = ("line", "col")
    fields = ()

    def __init__(self, line, col, *values):
        self.line = line
        self.col = col
        for name, value in zip(self.fields, values):
            setattr(self, name, value)

    def __repr__(self):
        inner = ", ".join(f"{f}={getattr(self, f)!r}" for f in self.fields)
        return f"{type(self).__name__}({inner})"


def _node(name, *fields):
    """A node class with ``fields``; its ``__init__`` assigns them directly
    (the parser makes ~9 nodes per statement: the generic loop of
    :class:`Node` would cost a tenth of parsing)."""
    params = "".join(f", {f}=None" for f in fields)
    body = "".join(f"\n    self.{f} = {f}" for f in fields)
    ns = {}
    exec(f"def __init__(self, line, col{params}):\n    self.line = line"
         f"\n    self.col = col{body}\n", ns)
    return type(name, (Node,), {"__slots__": fields, "fields": fields,
                                "__init__": ns["__init__"]})


# expressions
Num = _node("Num", "value")
Str = _node("Str", "value")
Var = _node("Var", "name")
Call = _node("Call", "name", "args")
BinOp = _node("BinOp", "op", "left", "right")
UnOp = _node("UnOp", "op", "operand")
Index = _node("Index", "base", "index")                # base[index]
Member = _node("Member", "base", "comp")               # base.x: comp 0, 1 or 2
# ``name`` is the variable's name when the target is a plain variable, else
# None and ``target`` (an Index or Member node) says what is assigned
Assign = _node("Assign", "name", "op", "value", "target")   # op: "=", "+=", ...
IncDec = _node("IncDec", "name", "op", "prefix", "target")  # op: "++" / "--"

# statements
ExprStmt = _node("ExprStmt", "expr")
Empty = _node("Empty")
Block = _node("Block", "body")
If = _node("If", "cond", "then", "orelse")
For = _node("For", "init", "cond", "step", "body")
While = _node("While", "cond", "body")
Break = _node("Break")
Continue = _node("Continue")
Return = _node("Return", "value")
Play = _node("Play", "name", "args", "name_col")
Start = _node("Start", "target", "name", "args", "name_col")
Stop = _node("Stop", "event")
On = _node("On", "cond", "body")

# declarations and definitions
Declarator = _node("Declarator", "name", "init", "dims")  # dims: [expr] of an array
Decl = _node("Decl", "type", "items")                  # items: [Declarator]
Param = _node("Param", "type", "name", "dims")      # dims: [expr or None] of an array
ProcDef = _node("ProcDef", "kind", "name", "params", "locals", "body")

EXPRESSIONS = (Num, Str, Var, Call, BinOp, UnOp, Assign, IncDec, Index, Member)


#: the statements with a body besides blocks and ``if``
BODIES = (While, For, On)


def walk(statements, into=BODIES):
    """Every statement of ``statements`` and, at any depth, of its blocks, its
    ``if`` branches and the bodies of the statement types ``into`` (blocks
    themselves too; in no particular order, without recursion)."""
    stack = list(statements)
    while stack:
        s = stack.pop()
        yield s
        t = type(s)
        if t is Block:
            stack.extend(s.body)
        elif t is If:
            stack.append(s.then)
            if s.orelse is not None:
                stack.append(s.orelse)
        elif t in into:
            stack.append(s.body)


def count_statements(items) -> int:
    """Statements and declarations of a parsed unit (``parser.parse``'s items;
    blocks are not counted): the unit of the compiler's memory figure."""
    n = 0
    for s in walk(items, BODIES + (ProcDef,)):
        t = type(s)
        if t is ProcDef:
            n += len(s.locals)
        elif t is not Block:
            n += 1
    return n
