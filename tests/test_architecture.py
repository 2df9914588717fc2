"""The package's layout, read with ``ast`` (no module is imported): the import
graph has no cycle, imports sit at the top of modules, modules stay small,
each opens with a docstring, and the contracts of docs/architecture.md hold
(application handlers in one module, one error helper for operators, bpy
tests marked as such).

The lists ``STEP_TWO_*`` are what issue 17 leaves for its second step (after
the top-level/play rewrite lands): each test checks that they are exactly
what is left, so a fix must shorten them and nothing new can join them.
"""

from __future__ import annotations

import ast
import re
from pathlib import Path

from conftest import ROOT

PACKAGES = ("script_addon", "operators", "panels")
ROOT_MODULE = "__init__"            # the extension's root __init__.py

#: No cycle is left (step two split fcurve_tracks and broke the last one).
STEP_TWO_CYCLES = []
#: Imports of the package's own modules inside functions: (module, imported).
#: Allowed for good: the terminal reaches the bpy-only headless renderer only
#: with ``--render`` (bpy is an optional heavy dependency).
LATE_IMPORTS_ALLOWED = {("script_addon.cli", "script_addon.bridge.headless"),
                        # the farm: bake and the worker's render and movie need bpy
                        ("script_addon.farm.entry", "script_addon.bridge.farm_bake"),
                        ("script_addon.farm.worker", "script_addon.bridge.headless"),
                        ("script_addon.farm.worker", "script_addon.bridge.movie")}
#: Left for step two: none (the session and the runtime import at their tops).
STEP_TWO_LATE_IMPORTS = set()
MAX_LINES = 600
STEP_TWO_LONG = set()


# ---------------------------------------------------------------------------
# The import graph


def package_modules(root: Path) -> dict[str, Path]:
    """Dotted name -> file of every module of ``PACKAGES`` under ``root``, and
    the root ``__init__.py`` as :data:`ROOT_MODULE`."""
    mods = {}
    for top in PACKAGES:
        for path in sorted((root / top).rglob("*.py")):
            parts = list(path.relative_to(root).with_suffix("").parts)
            if parts[-1] == "__init__":
                parts.pop()
            mods[".".join(parts)] = path
    if (root / "__init__.py").is_file():
        mods[ROOT_MODULE] = root / "__init__.py"
    return mods


def _package_of(name: str, path: Path) -> str:
    if name == ROOT_MODULE:
        return ""
    return name if path.name == "__init__.py" else name.rpartition(".")[0]


def imported(name: str, path: Path, node, mods) -> set[str]:
    """The package's modules an import statement of module ``name`` loads."""
    if isinstance(node, ast.Import):
        out = [alias.name for alias in node.names]
    else:
        base = ""
        if node.level:
            base = _package_of(name, path)
            for _ in range(node.level - 1):
                base = base.rpartition(".")[0]
        target = ".".join(p for p in (base, node.module or "") if p)
        out = [target] + [".".join(p for p in (target, a.name) if p) for a in node.names]
    return {o for o in out if o in mods and o != name}


def _registered_modules(name: str, tree) -> set[str]:
    """A package's ``MODULES = ("a", "b")``: modules it loads with importlib."""
    out = set()
    for node in tree.body:
        if isinstance(node, (ast.Assign, ast.AnnAssign)):
            targets = node.targets if isinstance(node, ast.Assign) else [node.target]
            if any(isinstance(t, ast.Name) and t.id == "MODULES" for t in targets) and \
                    isinstance(node.value, ast.Tuple):
                out.update(f"{name}.{e.value}" for e in node.value.elts
                           if isinstance(e, ast.Constant))
    return out


def import_graph(root: Path):
    """``(graph, late)``: module -> modules it imports (at any depth of the
    file; an import of a module's own parent package does not count: the
    parent is always initialised first), and the set of (module, imported)
    pairs whose import statement sits inside a function."""
    mods = package_modules(root)
    graph = {m: set() for m in mods}
    late = set()
    for name, path in mods.items():
        tree = ast.parse(path.read_text(encoding="utf-8"), filename=str(path))
        graph[name] |= {m for m in _registered_modules(name, tree) if m in mods}
        functions = [n for n in ast.walk(tree)
                     if isinstance(n, (ast.FunctionDef, ast.AsyncFunctionDef))]
        inner = {id(n) for f in functions for n in ast.walk(f)}
        for node in ast.walk(tree):
            if not isinstance(node, (ast.Import, ast.ImportFrom)):
                continue
            targets = {t for t in imported(name, path, node, mods)
                       if not name.startswith(t + ".")}
            graph[name] |= targets
            if id(node) in inner:
                late |= {(name, t) for t in targets}
    return graph, late


def cycles(graph) -> list[list[str]]:
    """The strongly connected components of more than one module (Tarjan)."""
    index, low, stack, on_stack, found = {}, {}, [], set(), []

    def visit(v):
        index[v] = low[v] = len(index)
        stack.append(v)
        on_stack.add(v)
        for w in sorted(graph[v]):
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in on_stack:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            comp = []
            while True:
                w = stack.pop()
                on_stack.discard(w)
                comp.append(w)
                if w == v:
                    break
            if len(comp) > 1:
                found.append(sorted(comp))

    for v in sorted(graph):
        if v not in index:
            visit(v)
    return sorted(found)


def test_the_graph_finds_a_cycle_and_a_late_import(tmp_path):
    # the checker itself: a two-module cycle through a late import is found
    pkg = tmp_path / "script_addon"
    (pkg / "sub").mkdir(parents=True)
    (pkg / "__init__.py").write_text('"""p"""\n')
    (pkg / "sub" / "__init__.py").write_text('"""s"""\nMODULES = ("c",)\n')
    (pkg / "a.py").write_text('"""a"""\nfrom .sub import b\n')
    (pkg / "sub" / "b.py").write_text('"""b"""\ndef f():\n    from .. import a\n')
    (pkg / "sub" / "c.py").write_text('"""c"""\nfrom . import b\nfrom .. import sub\n')
    (tmp_path / "__init__.py").write_text("from .script_addon import a\n")
    graph, late = import_graph(tmp_path)
    assert graph["script_addon.a"] == {"script_addon.sub", "script_addon.sub.b"}
    assert graph["script_addon.sub"] == {"script_addon.sub.c"}      # MODULES
    assert graph["script_addon.sub.c"] == {"script_addon.sub.b"}    # not its parent
    assert graph[ROOT_MODULE] == {"script_addon", "script_addon.a"}
    assert late == {("script_addon.sub.b", "script_addon.a")}
    # a -> sub (which loads c) -> c -> b -> a: the MODULES edge closes it
    assert cycles(graph) == [["script_addon.a", "script_addon.sub", "script_addon.sub.b",
                              "script_addon.sub.c"]]


def test_no_import_cycles():
    graph, _ = import_graph(ROOT)
    assert "script_addon.bridge.headless" in graph["script_addon.cli"]
    assert cycles(graph) == STEP_TWO_CYCLES


def test_imports_sit_at_the_top_of_modules():
    _, late = import_graph(ROOT)
    assert late - LATE_IMPORTS_ALLOWED == STEP_TWO_LATE_IMPORTS


def test_modules_stay_small():
    long = {}
    for path in package_modules(ROOT).values():
        n = path.read_text(encoding="utf-8").count("\n")
        if n > MAX_LINES:
            long[path.relative_to(ROOT).as_posix()] = n
    assert set(long) == STEP_TWO_LONG, long


def test_every_module_opens_with_a_docstring():
    missing = [path.relative_to(ROOT).as_posix() for path in package_modules(ROOT).values()
               if ast.get_docstring(ast.parse(path.read_text(encoding="utf-8"))) is None
               and path.stat().st_size > 0]
    assert not missing, missing


# ---------------------------------------------------------------------------
# Contracts of docs/architecture.md


def _calls(path: Path, func: str):
    return _calls_in(ast.parse(path.read_text(encoding="utf-8")), func)


def _calls_in(tree, func: str):
    for node in ast.walk(tree):
        if isinstance(node, ast.Call):
            f = node.func
            name = f.id if isinstance(f, ast.Name) else getattr(f, "attr", None)
            if name == func:
                yield node


def test_application_handlers_are_added_in_one_module():
    users = {path.relative_to(ROOT).as_posix()
             for path in package_modules(ROOT).values() if any(_calls(path, "add_handler"))}
    assert users == {"script_addon/bridge/handlers.py"}
    # nor appended to bpy.app.handlers by hand anywhere else (bridge/__init__
    # defines add_handler and remove_handler)
    own = {ROOT / "script_addon" / "bridge" / n for n in ("handlers.py", "__init__.py")}
    for path in package_modules(ROOT).values():
        if path not in own:
            assert "app.handlers." not in path.read_text(encoding="utf-8"), path


def test_operators_report_errors_through_the_one_helper():
    # catching every exception (and not raising it again after a clean-up)
    # is operators/reporting.py's job alone
    offenders, users = [], set()
    for path in sorted((ROOT / "operators").glob("*.py")):
        if path.name == "reporting.py":
            continue
        tree = ast.parse(path.read_text(encoding="utf-8"))
        if any(_calls_in(tree, "attempt")):
            users.add(path.stem)
        for node in ast.walk(tree):
            if isinstance(node, ast.ExceptHandler) and node.type is not None:
                names = {n.id for n in ast.walk(node.type) if isinstance(n, ast.Name)}
                reraises = any(isinstance(n, ast.Raise) and n.exc is None
                               for n in ast.walk(node))
                if names & {"Exception", "BaseException"} and not reraises:
                    offenders.append(f"{path.name}:{node.lineno}")
    assert not offenders, offenders
    assert users >= {"run", "bake", "tracks", "io_trk", "io_import", "io_export"}


def _imports_bpy_at_top(tree) -> bool:
    blender = {"bpy", "mathutils", "bpy_extras"}
    for node in tree.body:
        if isinstance(node, ast.Import) and \
                any(a.name.split(".")[0] in blender for a in node.names):
            return True
        if isinstance(node, ast.ImportFrom) and node.level == 0 and \
                (node.module or "").split(".")[0] in blender:
            return True
    return False


def declares_bpy_marker(tree) -> bool:
    """A module-level ``pytestmark`` that is or contains ``pytest.mark.bpy``."""
    for node in tree.body:
        if isinstance(node, ast.Assign) and \
                any(isinstance(t, ast.Name) and t.id == "pytestmark" for t in node.targets):
            return any(isinstance(n, ast.Attribute) and n.attr == "bpy"
                       and isinstance(n.value, ast.Attribute) and n.value.attr == "mark"
                       for n in ast.walk(node.value))
    return False


def test_test_files_that_import_bpy_say_so_by_marker():
    unmarked, skipping = [], []
    for path in sorted((ROOT / "tests").glob("test_*.py")):
        tree = ast.parse(path.read_text(encoding="utf-8"))
        if _imports_bpy_at_top(tree) and not declares_bpy_marker(tree):
            unmarked.append(path.name)
        if any(_calls_in(tree, "importorskip")):
            skipping.append(path.name)
    assert not unmarked, f"import bpy at the top without pytestmark = pytest.mark.bpy: {unmarked}"
    assert not skipping, f"a missing module is a marker's business, not a skip: {skipping}"


def test_the_builtins_depend_downward_only():
    # the runtime and the language sit above the built-ins (they call them);
    # printf is the built-ins' own floor (builtins/printf.py)
    graph, _ = import_graph(ROOT)
    above = ("script_addon.runtime", "script_addon.lang", "script_addon.bridge",
             "script_addon.cli", "script_addon.options")
    upward = {(m, t) for m, targets in graph.items() if m.startswith("script_addon.builtins")
              for t in targets if t.startswith(above)}
    assert not upward, upward
    assert "script_addon.builtins.printf" in graph["script_addon.builtins.io"]


#: Modules that still spell a generated-name prefix themselves instead of
#: asking script_addon/lang/names.py (step two: issue 11 rewrites them now).
STEP_TWO_PREFIX_USERS: set = set()


def _spells_a_prefix(tree) -> bool:
    """A prefix as a string ("v_" + name, "_S_..."), or a whole generated name
    used as a key (G["b_setobj"], G.get("v_t"))."""
    exact = {"v_", "f_", "s_", "b_"}
    whole = re.compile(r"(v|f|s|b)_[A-Za-z]\w*\Z")
    keys = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.Subscript):
            keys.add(id(node.slice))
        elif isinstance(node, ast.Call) and getattr(node.func, "attr", None) == "get" \
                and node.args:
            keys.add(id(node.args[0]))
    for node in ast.walk(tree):
        if isinstance(node, ast.Constant) and isinstance(node.value, str):
            v = node.value
            if v in exact or v.startswith("_S_") or (id(node) in keys and whole.match(v)):
                return True
    return False


def test_generated_name_prefixes_are_spelled_in_one_module():
    users = {name for name, path in package_modules(ROOT).items()
             if name != "script_addon.lang.names"
             and _spells_a_prefix(ast.parse(path.read_text(encoding="utf-8")))}
    assert users == STEP_TWO_PREFIX_USERS
