"""Every UI string of operators/ and panels/ goes through Blender's translation API
(script_addon/bridge/i18n.py): an ast scan of the sources (pure, no bpy).

The rules (docs/ui.md, "Translation"):

* a constant ``text=`` (or ``title=``) is translated by Blender itself when it
  is drawn, as are ``bl_label``, ``bl_description``, property names,
  descriptions and enum items written as constants;
* any other ``text=`` is either translated by us (``_t("... %s") % x``) or is
  data (a name from the program, a number), and then comes with
  ``translate=False`` so that Blender does not look it up;
* an operator's report goes through ``rpt`` (reports are not drawn text);
* no f-string, ``%`` or ``.format`` builds UI text from a literal: the
  literal would never be looked up. Strings that are not UI text (data-block
  names, keys) are listed in :data:`NOT_UI`, exactly.
"""

from __future__ import annotations

import ast
import re

from conftest import ROOT

TRANSLATORS = {"rpt", "iface", "tip", "_t", "_tip"}
WORDS = re.compile(r"[A-Za-z]{2,}")
#: (file, the source line, stripped): literal-built strings that are not UI text
NOT_UI = {
    ("operators/io_import.py", 'mirror = Mirror(f"import:{uuid.uuid4().hex}", scene, '
                               'collection_name=name)'),
    ("operators/run.py", 'name = f"{sess.key} log"'),
    ("operators/tracks.py", 'axes = [(tools.track_by_id(scene, getattr(self, a)), '
                            'getattr(self, a + "_index"))'),
}
SCRIPT_ERRORS = {"ScriptError", "ScriptRuntimeError"}


def _files():
    for folder in ("operators", "panels"):
        yield from sorted((ROOT / folder).glob("*.py"))


def _has_words(node):
    """A str constant with words in it (not only formats, blanks, punctuation)."""
    return isinstance(node, ast.Constant) and isinstance(node.value, str) \
        and WORDS.search(re.sub(r"%[-+ #0-9.]*[a-zA-Z]", "", node.value)) is not None


def _name(func):
    return func.id if isinstance(func, ast.Name) else \
        func.attr if isinstance(func, ast.Attribute) else None


def _translated(node):
    """``_t("...")``, ``_t("...") % x``, or a choice of translated texts."""
    if isinstance(node, ast.Call) and _name(node.func) in TRANSLATORS:
        return True
    if isinstance(node, ast.BinOp) and isinstance(node.op, ast.Mod):
        return _translated(node.left)
    if isinstance(node, ast.IfExp):
        return _translated(node.body) and _translated(node.orelse)
    return False


def _constant(node):
    """A constant, or a choice of constants (Blender translates each when drawn)."""
    if isinstance(node, ast.IfExp):
        return _constant(node.body) and _constant(node.orelse)
    return isinstance(node, ast.Constant) and isinstance(node.value, str)


def _literal_text(node):
    """Does ``node`` build text out of a literal with words (outside a translator)?"""
    if isinstance(node, ast.Call) and _name(node.func) in TRANSLATORS:
        return False
    if isinstance(node, ast.JoinedStr):
        return any(_has_words(v) for v in node.values) or \
            any(_literal_text(v) for v in node.values)
    if isinstance(node, ast.BinOp):
        return _has_words(node.left) or _has_words(node.right) or \
            _literal_text(node.left) or _literal_text(node.right)
    if isinstance(node, ast.Call) and isinstance(node.func, ast.Attribute) \
            and node.func.attr in ("format", "join") and _has_words(node.func.value):
        return True
    return any(_literal_text(c) for c in ast.iter_child_nodes(node))


def scan(rel, src):
    """The problems of the source ``src`` of file ``rel``."""
    found = []
    lines = src.splitlines()
    tree = ast.parse(src)
    inside_error = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.Call) and _name(node.func) in SCRIPT_ERRORS:
            inside_error.update(id(n) for n in ast.walk(node))   # the language's errors

    def bad(node, why):
        found.append(f"{rel}:{node.lineno}: {why}: {lines[node.lineno - 1].strip()}")

    for node in ast.walk(tree):
        if isinstance(node, ast.Call):
            kw = {k.arg: k.value for k in node.keywords}
            for key in ("text", "title"):
                v = kw.get(key)
                if v is None or _constant(v):
                    continue
                off = kw.get("translate")
                if not (isinstance(off, ast.Constant) and off.value is False):
                    bad(node, f"{key}= neither constant nor translate=False")
            for key in ("name", "description"):
                v = kw.get(key)
                if v is not None and _literal_text(v):
                    bad(node, f"{key}= built from a literal")
            if _name(node.func) in ("report", "report_info") and node.args:
                msg = node.args[-1]
                if _constant(msg):
                    bad(node, "a report not through rpt")
        built = isinstance(node, (ast.JoinedStr, ast.BinOp)) or (
            isinstance(node, ast.Call) and isinstance(node.func, ast.Attribute)
            and node.func.attr in ("format", "join") and _has_words(node.func.value))
        if built and id(node) not in inside_error and _literal_text(node) \
                and not _translated(node):
            if (rel, lines[node.lineno - 1].strip()) not in NOT_UI:
                bad(node, "text built from an untranslated literal")
    return found


def problems():
    found = []
    for path in _files():
        found += scan(path.relative_to(ROOT).as_posix(), path.read_text())
    return sorted(set(found))


def test_every_ui_string_goes_through_the_translation_api():
    assert problems() == []


def test_the_scan_finds_what_it_must():
    """The rules catch each kind of bare UI string (the scan itself can fail)."""
    cases = {
        'row.label(text=f"{n} marks")': True,
        'row.label(text=name)': True,
        'row.label(text=name, translate=False)': False,
        'row.label(text="Marks")': False,
        'row.label(text=_t("%d marks") % n, translate=False)': False,
        'row.label(text="%d marks" % n, translate=False)': True,
        'self.report({"INFO"}, "Done")': True,
        'self.report({"INFO"}, rpt("Wrote %d frames") % n)': False,
        'x = "Wrote {} frames".format(n)': True,
        'x = f"{a}: {b:.3g}"': False,
    }
    for code, flagged in cases.items():
        assert bool(scan("x.py", code)) is flagged, code
