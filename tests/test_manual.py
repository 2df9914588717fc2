"""The manuals stay true: docs/builtins.md against the built-in table, and
docs/language.md against the interpreter (its examples run, its limits and
options are the real ones)."""

from __future__ import annotations

import io
import re
from contextlib import redirect_stdout
from pathlib import Path

import pytest

import script_addon.builtins  # noqa: F401  (registers every group)
from script_addon.builtins import docgen
from script_addon.builtins.registry import BUILTINS
from script_addon.cli import build_parser
from script_addon.lang import compiler, parser
from script_addon.runtime import interp
from script_addon.runtime.interp import Runtime

DOCS = Path(__file__).resolve().parent.parent / "docs"
BUILTINS_MD = (DOCS / "builtins.md").read_text(encoding="utf-8")
LANGUAGE_MD = (DOCS / "language.md").read_text(encoding="utf-8")
HEADING = re.compile(r"^### `([^`]+)`\s*$", re.M)
SYNOPSIS = re.compile(r"^([A-Za-z_][A-Za-z0-9_]*)\((.*)\)$")


def _headings():
    return HEADING.findall(BUILTINS_MD)


def _sections():
    """name -> text under its heading, up to the next heading."""
    parts = re.split(r"^(###? .*)$", BUILTINS_MD, flags=re.M)
    out = {}
    for head, body in zip(parts[1::2], parts[2::2]):
        m = HEADING.match(head)
        if m:
            out[m.group(1).split("(", 1)[0]] = body
    return out


# --------------------------------------------------------------- builtins.md

@pytest.mark.parametrize("b", list(BUILTINS), ids=lambda b: b.name)
def test_every_registered_builtin_has_its_exact_heading(b):
    assert f"### `{b.synopsis()}`" in BUILTINS_MD.splitlines(), \
        f"docs/builtins.md lacks the heading ### `{b.synopsis()}` " \
        "(python -m script_addon.builtins.docgen --missing docs/builtins.md)"


def test_every_documented_builtin_is_registered_with_that_synopsis():
    problems = []
    for synopsis in _headings():
        m = SYNOPSIS.match(synopsis)
        if not m:
            problems.append(f"not a synopsis: {synopsis}")
            continue
        b = BUILTINS.get(m.group(1))
        if b is None:
            problems.append(f"documented but not registered: {m.group(1)}")
        elif b.synopsis() != synopsis:
            problems.append(f"{synopsis} is registered as {b.synopsis()} (arity or types differ)")
    assert problems == []


def test_each_builtin_is_documented_once():
    names = [s.split("(", 1)[0] for s in _headings()]
    assert sorted(n for n in set(names) if names.count(n) > 1) == []


@pytest.mark.parametrize("b", list(BUILTINS), ids=lambda b: b.name)
def test_each_entry_gives_the_doc_line(b):
    body = " ".join(_sections().get(b.name, "").split())
    assert " ".join(b.doc.split()) in body


def test_builtins_md_names_the_generator_at_the_top():
    assert "python -m script_addon.builtins.docgen" in "\n".join(BUILTINS_MD.splitlines()[:30])


def test_every_group_has_a_section_in_registry_order():
    titles = re.findall(r"^## (.*)$", BUILTINS_MD, flags=re.M)
    for group, items in docgen.grouped():
        title = docgen.TITLES.get(group, group.capitalize())
        assert title in titles, f"no section '## {title}' for group {group}"
        start = BUILTINS_MD.index(f"## {title}\n")
        end = min([BUILTINS_MD.index(f"## {t}\n") for t in titles
                   if BUILTINS_MD.index(f"## {t}\n") > start] + [len(BUILTINS_MD)])
        for b in items:
            assert f"### `{b.synopsis()}`" in BUILTINS_MD[start:end], \
                f"{b.name} is not in the section of its group '{title}'"


# ------------------------------------------------------------------ docgen

def test_docgen_prints_every_heading_grouped():
    buf = io.StringIO()
    with redirect_stdout(buf):
        assert docgen.main([]) == 0
    text = buf.getvalue()
    for b in BUILTINS:
        assert f"### `{b.synopsis()}`\n\n{b.doc}\n" in text
    groups = re.findall(r"^## (.*)$", text, flags=re.M)
    assert len(groups) == len(set(groups)) == len(docgen.grouped())


def test_docgen_missing_and_check(tmp_path):
    partial = tmp_path / "partial.md"
    partial.write_text("### `sin(real)`\n\n### `nosuch(real)`\n\n### `cos(real, real)`\n")
    buf = io.StringIO()
    with redirect_stdout(buf):
        docgen.main(["--missing", str(partial)])
    text = buf.getvalue()
    assert "### `sin(real)`" not in text and "### `cos(real)`" in text
    assert "### `sqrt(real)`" in text
    buf = io.StringIO()
    with redirect_stdout(buf):
        assert docgen.main(["--check", str(partial)]) == 1
    report = buf.getvalue()
    assert "not a registered built-in: nosuch" in report
    assert "wrong synopsis: cos(real, real) (registered: cos(real))" in report
    assert "missing heading: ### `tan(real)`" in report
    with redirect_stdout(io.StringIO()):
        assert docgen.main(["--check", str(DOCS / "builtins.md")]) == 0


# --------------------------------------------------------------- language.md

EXAMPLE = re.compile(r"```script\n(.*?)```\s*```output\n(.*?)```", re.S)


def test_language_md_has_runnable_examples():
    assert len(EXAMPLE.findall(LANGUAGE_MD)) >= 8
    assert LANGUAGE_MD.count("```script\n") == len(EXAMPLE.findall(LANGUAGE_MD))


@pytest.mark.parametrize("src, want", EXAMPLE.findall(LANGUAGE_MD),
                         ids=lambda x: x.strip().splitlines()[0][:40])
def test_language_md_examples_print_what_the_manual_says(src, want):
    out = []
    Runtime(out=out.append, budget=5.0).run_source(src, "example.s")
    assert "".join(out) == want


def test_language_md_lists_the_reserved_words():
    words = set(parser._tables().keywords)
    block = re.search(r"reserved words cannot be identifiers:\n\n(.*?)\n\n", LANGUAGE_MD, re.S)
    assert block is not None
    assert set(block.group(1).split()) == words


def test_language_md_documents_every_command_line_option():
    options = {o for a in build_parser()._actions for o in a.option_strings}
    missing = sorted(o for o in options if f"`{o}" not in LANGUAGE_MD)
    assert missing == []


def test_language_md_states_the_real_limits():
    for value in (parser.MAX_SOURCE, compiler.MAX_DEPTH, compiler.MAX_LOOPS,
                  interp.DEFAULT_RECURSION):
        assert str(value) in LANGUAGE_MD, value
    assert f"default {interp.DEFAULT_BUDGET:g}" in LANGUAGE_MD


def test_language_md_precedence_table_matches_the_grammar():
    rows = re.findall(r"^\| (postfix|power|unary|multiplicative|additive|relational|"
                      r"equality|logical and|logical or|assignment) \|", LANGUAGE_MD, re.M)
    assert rows == ["postfix", "power", "unary", "multiplicative", "additive", "relational",
                    "equality", "logical and", "logical or", "assignment"]
    grammar = Path(parser.GRAMMAR_FILE).read_text()
    # the grammar's expression rules, lowest precedence first, in the same order
    order = [grammar.index(f"?{r}:") for r in ("assign", "or_expr", "and_expr", "eq_expr",
                                                 "rel_expr", "add_expr", "mul_expr", "unary",
                                                 "power", "postfix")]
    assert order == sorted(order)


def test_language_md_mentions_exit_codes_and_error_format():
    assert "FILE:LINE:COL: error: MESSAGE" in LANGUAGE_MD
    for code in ("0 when", "1 after a Script error", "2 for a"):
        assert code in LANGUAGE_MD
