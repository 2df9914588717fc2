"""The compiler's checking pass: scopes, names, types and return types.

The first stage of compiling a unit (as CPython's ``symtable`` comes before
its code generator, Lua's ``lparser`` before ``lcode``): :class:`Checker`
declares the unit's functions, scripts and globals (on a copy of the
session's :class:`~.symbols.Symbols`, so a unit with an error declares
nothing), builds each procedure's :class:`Scope`, resolves every name to
its type, gives the type of any expression without compiling it
(:meth:`Checker.type_of`) and so infers a function's return type from its
``return`` statements, in text order. It raises the unit's name and type
errors; it builds no Python code, and it never spells a generated name
(that is the code generator's, through :mod:`.names`).
"""

from __future__ import annotations

import math

from ..errors import ScriptSyntaxError
from . import nodes as N
from .symbols import CONSTANTS, ProcSym, value_type
from .types import MAX_ELEMENTS, TYPE_WORDS, ArrayType, is_array, spelled

MAX_LOOPS = 20           # nested loops in one procedure (CPython's block limit)
ARITH_OPS = ("+", "-", "*", "/")
#: The type of a built-in's result, by the registry's letter.
RETURNS = {"r": "real", "s": "string", "a": "any", "e": "event", "v": "vector"}
_FOLD = {"+": lambda a, b: a + b, "-": lambda a, b: a - b, "*": lambda a, b: a * b,
         "/": lambda a, b: a / b, "%": math.fmod, "^": math.pow}


class Scope:
    """Names visible inside one procedure (or the top level)."""

    __slots__ = ("kind", "name", "locals", "assigned_globals", "on_count", "loops")

    def __init__(self, kind, name=None):
        self.kind = kind          # "top", "function" or "script"
        self.name = name
        self.locals = {}          # Script name -> type
        self.assigned_globals = set()
        self.on_count = 0
        self.loops = []           # stack of step-statement lists (for `continue`)


class Checker:
    """Names and types of one unit, against a session's symbols and built-ins."""

    def __init__(self, symbols, builtins, unit, filename, lines):
        self.symbols = symbols          # the unit's working copy
        self.builtins = builtins
        self.unit = unit
        self.filename = filename
        self.lines = lines
        self.visible = dict(symbols.globals)   # globals declared so far, in text order

    def error(self, n, message):
        line = getattr(n, "line", 0) or 1
        col = getattr(n, "col", 0) or 1
        src = self.lines[line - 1] if 0 < line <= len(self.lines) else None
        return ScriptSyntaxError(message, self.filename, line, col, src)

    # ------------------------------------------------------------ built-ins
    def hides(self, name, scope):
        """Does a Script name hide the (not reserved) built-in ``name`` here?"""
        b = self.builtins.get(name)
        if b is None or getattr(b, "reserved", True):
            return False
        return name in scope.locals or name in self.visible or name in self.symbols.procs

    def reserved(self, name):
        """Is ``name`` a built-in that Script names cannot hide (Appendix B's)?"""
        b = self.builtins.get(name)
        return b is not None and getattr(b, "reserved", True)

    # ------------------------------------------------------------ declarations
    def declare_procs(self, items):
        """Declare every function and script of the unit (a call may precede
        its definition)."""
        defined_here = {}
        for p in items:
            if type(p) is not N.ProcDef:
                continue
            self.check_new_name(p, p.name, "function" if p.kind == "function" else "script")
            if p.name in defined_here:
                raise self.error(p, f"{p.kind} '{p.name}' is defined twice")
            params = self.params(p)
            old = self.symbols.procs.get(p.name)
            if old is not None and (old.kind != p.kind or
                                    [t for t, _ in old.params] != [t for t, _ in params]):
                raise self.error(p, f"{p.kind} '{p.name}' redefined with a different "
                                    f"kind or parameter list (first defined at "
                                    f"{old.file}:{old.line})")
            self.symbols.procs[p.name] = ProcSym(p.name, p.kind, params,
                                                 old.ret if old else None,
                                                 self.filename, p.line)
            defined_here[p.name] = p

    def check_new_name(self, n, name, what):
        if name in CONSTANTS:
            raise self.error(n, f"'{name}' is a constant and cannot be redefined")
        if self.reserved(name):
            raise self.error(n, f"'{name}' is a built-in function and cannot be redefined")
        if what in ("function", "script"):
            if name in self.symbols.globals:
                raise self.error(n, f"'{name}' is already a variable")
        else:
            if name in self.symbols.procs:
                kind = self.symbols.procs[name].kind
                raise self.error(n, f"'{name}' is already a {kind}")

    def params(self, p):
        seen, out = set(), []
        for prm in p.params:
            if prm.type == "track" and not prm.dims:
                raise self.error(prm, f"parameter '{prm.name}' cannot be a track; "
                                      "use tkptr to pass a track")
            if prm.name in seen:
                raise self.error(prm, f"parameter '{prm.name}' declared twice")
            if prm.name in CONSTANTS or self.reserved(prm.name):
                raise self.error(prm, f"'{prm.name}' cannot be used as a parameter name")
            seen.add(prm.name)
            out.append((self.declared_type(prm, prm.type, prm.dims, param=True), prm.name))
        return out

    def declare_global(self, item, base):
        """A top-level declarator: its type, declared (or checked against the
        earlier declaration)."""
        self.check_new_name(item, item.name, "variable")
        t = self.decl_type(item, base)
        old = self.symbols.globals.get(item.name)
        if old is not None and old != t:
            raise self.error(item, f"'{item.name}' redeclared as {spelled(t)} "
                                   f"(it is a {spelled(old)})")
        if t == "track" and item.init is not None:
            raise self.error(item.init, "a track cannot have an initial value")
        if old is None:
            self.symbols.globals[item.name] = t
            self.unit.new_globals[item.name] = t
            self.unit.declared[item.name] = (item.line, item.col)
        self.visible[item.name] = t
        return t

    def proc_scope(self, p):
        scope = Scope(p.kind, p.name)
        for t, name in self.symbols.procs[p.name].params:
            scope.locals[name] = t
        if p.kind == "script":
            if "t" in scope.locals:
                raise self.error(p, "'t' is the script's local time; it cannot be a parameter")
            scope.locals["t"] = "real"
        for d in p.locals:
            for item in d.items:
                if d.type == "track":
                    raise self.error(item, f"track '{item.name}' must be declared at top "
                                           "level (use tkptr for a local reference)")
                if item.name in scope.locals:
                    raise self.error(item, f"'{item.name}' declared twice in {p.kind} "
                                           f"'{p.name}'")
                if item.name in CONSTANTS or self.reserved(item.name):
                    raise self.error(item, f"'{item.name}' cannot be used as a variable name")
                scope.locals[item.name] = self.decl_type(item, d.type)
        return scope

    # ------------------------------------------------------------ declared types
    def declared_type(self, n, base, dims, param=False):
        """The type of a declaration ``base name dims`` (dims: nodes, None = open)."""
        if not dims:
            return base
        if base == "tkptr" and not param:
            raise self.error(n, "an array of tkptr is not allowed (declare a track array)")
        sizes = []
        for i, d in enumerate(dims):
            if d is None:
                if not param or i != 0:
                    raise self.error(n, "only the first dimension of an array parameter "
                                        "may be left open ('real m[][4]')")
                sizes.append(None)
                continue
            sizes.append(self.array_size(d))
        total = 1
        for s in sizes:
            total *= s or 1
        if total > MAX_ELEMENTS:
            raise self.error(n, f"array of {total} elements is too large (at most "
                                f"{MAX_ELEMENTS} elements per array)")
        return ArrayType("track" if base == "tkptr" else base, tuple(sizes))

    def decl_type(self, item, base):
        """The type of the declarator ``item`` of a ``base`` declaration."""
        t = self.declared_type(item, base, item.dims)
        if is_array(t) and item.init is not None:
            raise self.error(item.init, "an array cannot have an initial value "
                                        "(assign its elements)")
        return t

    def array_size(self, d):
        v = self.constant(d)
        if v is None:
            raise self.error(d, "an array size must be a constant expression")
        if not (v >= 1 and float(v).is_integer()):
            raise self.error(d, f"an array size must be a whole number of at least 1, "
                                f"not {v:g}")
        if v > MAX_ELEMENTS:
            raise self.error(d, f"array of {v:.0f} elements is too large (at most "
                                f"{MAX_ELEMENTS} elements per array)")
        return int(v)

    def constant(self, e):
        """The value of a constant expression (numbers, PI E HUGE, arithmetic), else None."""
        t = type(e)
        if t is N.Num:
            return e.value
        if t is N.Var and e.name in CONSTANTS:
            return CONSTANTS[e.name]
        if t is N.UnOp and e.op == "-":
            v = self.constant(e.operand)
            return None if v is None else -v
        if t is N.BinOp and e.op in _FOLD:
            a, b = self.constant(e.left), self.constant(e.right)
            if a is None or b is None:
                return None
            try:
                return _FOLD[e.op](a, b)
            except (ZeroDivisionError, ValueError, OverflowError):
                raise self.error(e, "bad constant expression (division by zero or "
                                    "out of range)") from None
        return None

    # ------------------------------------------------------------ names
    def var_type(self, n, name, scope):
        """The value type of variable ``name`` read at ``n`` (else the error)."""
        if name in scope.locals:
            return value_type(scope.locals[name])
        if name in self.visible:
            return value_type(self.visible[name])
        if name in CONSTANTS:
            return "real"
        procs = self.symbols.procs
        if name in procs:
            raise self.error(n, f"'{name}' is a {procs[name].kind}; call it with ()"
                             if procs[name].kind == "function"
                             else f"'{name}' is a script, not a variable")
        if name in self.builtins:
            raise self.error(n, f"'{name}' is a built-in function; call it with ()")
        if name == "t" and scope.kind != "script":
            raise self.error(n, "'t' (local time) exists only inside scripts")
        raise self.error(n, f"undeclared identifier '{name}'")

    def is_constant(self, name, scope):
        """Does ``name`` read one of the constants PI E HUGE here?"""
        return name in CONSTANTS and name not in scope.locals and name not in self.visible

    def target_type(self, n, name, scope, creating=False):
        """The declared type of variable ``name`` assigned at ``n``; at top
        level ``creating`` an undeclared name declares a global real (hoc)."""
        if name in CONSTANTS:
            raise self.error(n, f"'{name}' is a constant and cannot be assigned")
        if name in scope.locals:
            t = scope.locals[name]
        elif name in self.visible:
            t = self.visible[name]
        elif name in self.symbols.procs:
            raise self.error(n, f"'{name}' is a {self.symbols.procs[name].kind}, "
                                "not a variable")
        elif self.reserved(name):
            raise self.error(n, f"'{name}' is a built-in function, not a variable")
        elif scope.kind == "top" and creating:
            self.symbols.globals[name] = "real"
            self.unit.new_globals[name] = "real"
            self.visible[name] = "real"
            t = "real"
        else:
            raise self.error(n, f"undeclared identifier '{name}'")
        if t == "track":
            raise self.error(n, f"track '{name}' cannot be assigned; use the tk* built-ins")
        if is_array(t):
            raise self.error(n, f"'{name}' is an array: whole arrays cannot be assigned "
                                "(assign its elements)")
        return t

    def numeric_var(self, n, name, scope, op):
        t = self.target_type(n, name, scope)
        if t != "real":
            raise self.error(n, f"'{op}' needs a number, but '{name}' is "
                                f"{TYPE_WORDS[value_type(t)]}")

    def callee(self, e, scope):
        """The function called at ``e`` (a name that is no visible built-in)."""
        name = e.name
        proc = self.symbols.procs.get(name)
        if proc is None:
            if name in scope.locals or name in self.visible:
                raise self.error(e, f"'{name}' is a variable, not a function")
            raise self.error(e, f"undeclared function '{name}'")
        if proc.kind == "script":
            raise self.error(e, f"script '{name}' must be started with start or play")
        return proc

    def script_of(self, s, scope):
        """The script a ``play``/``start`` statement ``s`` names."""
        at = N.Empty(s.line, s.name_col)
        word = "play" if type(s) is N.Play else "start"
        proc = self.symbols.procs.get(s.name)
        if proc is None:
            if s.name in self.builtins or s.name in self.visible or s.name in scope.locals:
                raise self.error(at, f"'{s.name}' is not a script")
            raise self.error(at, f"undeclared script '{s.name}'")
        if proc.kind != "script":
            raise self.error(at, f"'{s.name}' is a function, not a script; "
                                 f"{word} needs a script")
        return proc

    def check_loops(self, s, scope):
        if len(scope.loops) >= MAX_LOOPS:
            raise self.error(s, f"loops nested too deeply (at most {MAX_LOOPS} loops "
                                "inside one another)")

    # ------------------------------------------------------------ types
    def static_type(self, e, scope):
        """The type of ``e`` without compiling it ("any" when not known here)."""
        t = type(e)
        if t is N.Num:
            return "real"
        if t is N.Str:
            return "string"
        if t is N.Var:
            if e.name in scope.locals:
                return value_type(scope.locals[e.name])
            if e.name in self.visible:
                return value_type(self.visible[e.name])
            return "real" if e.name in CONSTANTS else "any"
        if t is N.BinOp:
            if e.op not in ARITH_OPS:
                return "real"
            x = e
            while type(x) is N.BinOp and x.op in ARITH_OPS:
                if self.static_type(x.right, scope) == "vector":
                    return "vector"
                x = x.left
            return "vector" if self.static_type(x, scope) == "vector" else "real"
        if t is N.UnOp:
            return self.static_type(e.operand, scope) if e.op == "-" else "real"
        if t is N.Call:
            return self.call_type(e, scope)
        if t is N.Index:
            bt = self.static_type(e.base, scope)
            return bt.row() if is_array(bt) else "any"
        if t is N.Assign:
            return self.static_type(e.target, scope)
        return "real"

    def call_type(self, e, scope):
        b = self.builtins.get(e.name)
        if b is not None and not self.hides(e.name, scope):
            return RETURNS.get(b.returns, "any")
        p = self.symbols.procs.get(e.name)
        return (p.ret or "any") if p is not None else "any"

    def vector_involved(self, e, scope):
        return (self.static_type(e.left, scope) == "vector" or
                self.static_type(e.right, scope) == "vector")

    def type_of(self, e, scope):
        """The type the code generator gives expression ``e`` (when ``e`` has
        no error; "any" where it has one, which the generator then reports)."""
        t = type(e)
        if t is N.BinOp:
            if e.op in ARITH_OPS and self.vector_involved(e, scope):
                return "vector"
            return "real"
        if t is N.UnOp:
            if e.op == "-" and self.static_type(e.operand, scope) == "vector":
                return "vector"
            return "real"
        if t is N.Var or t is N.Num or t is N.Str:
            return self.static_type(e, scope)
        if t is N.Call:
            return self.call_type(e, scope)
        if t is N.Index:
            bt = self.type_of(e.base, scope)
            return bt.row() if is_array(bt) else "any"
        if t is N.Assign:
            if e.name is None:
                return value_type(self.type_of(e.target, scope))
            vt = scope.locals.get(e.name, self.visible.get(e.name, "any"))
            return value_type(vt)
        return "real"             # Member, IncDec

    def infer_return(self, p, scope):
        """The return type of function ``p``: the one type of its ``return``
        statements ("real" when it has none, "any" when they differ)."""
        types = {"real" if s.value is None else self.type_of(s.value, scope)
                 for s in N.walk(p.body.body) if type(s) is N.Return}
        types = types or {"real"}
        return types.pop() if len(types) == 1 else "any"
