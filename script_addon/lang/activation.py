"""The shape of a script's activation function around its compiled body.

One activation (``_S_act_NAME(_I)``, lang/codegen.py) unpacks the running
instance's memory list into Python locals, runs the body, and stores back, in
place, only the slots the body assigns and ``t`` advanced by one::

    _S_m = _I.m
    v_k, v_x, v_t = _S_m
    ...                      # the body
    _S_m[1] = v_x
    _S_m[2] = v_t + 1.0

No new list per activation and no store of a slot that cannot have changed:
this is the hot path of a program with thousands of instances. A body that
ends early (``stop``) or raises stores nothing, as before.
"""

from __future__ import annotations

import ast

from . import names

_MEMORY = names.helper("m")


def activation_frame(slots, t_index, body):
    """The statements before and after ``body`` (Python statements): the
    unpacking of memory ``slots`` (their Python names, ``t`` at ``t_index``)
    and the packing of what ``body`` can have changed."""
    assigned = {n.id for s in body for n in ast.walk(s)
                if n.__class__ is ast.Name and n.ctx.__class__ is ast.Store}
    memory = ast.Assign(targets=[ast.Name(id=_MEMORY, ctx=ast.Store())],
                        value=ast.Attribute(value=ast.Name(id=names.INSTANCE, ctx=ast.Load()),
                                            attr="m", ctx=ast.Load()))
    unpack = ast.Assign(
        targets=[ast.Tuple(elts=[ast.Name(id=s, ctx=ast.Store()) for s in slots],
                           ctx=ast.Store())],
        value=ast.Name(id=_MEMORY, ctx=ast.Load()))
    pack = []
    for i, s in enumerate(slots):
        if i == t_index:
            value = ast.BinOp(left=ast.Name(id=s, ctx=ast.Load()), op=ast.Add(),
                              right=ast.Constant(value=1.0))
        elif s in assigned:
            value = ast.Name(id=s, ctx=ast.Load())
        else:
            continue
        target = ast.Subscript(value=ast.Name(id=_MEMORY, ctx=ast.Load()),
                               slice=ast.Constant(value=i), ctx=ast.Store())
        pack.append(ast.Assign(targets=[target], value=value))
    return [memory, unpack], pack
