"""Skeleton of ``docs/builtins.md`` from the built-in table.

    python -m script_addon.builtins.docgen                  # every built-in, by group
    python -m script_addon.builtins.docgen --missing FILE   # only those FILE lacks
    python -m script_addon.builtins.docgen --check FILE     # exit 1 if FILE is out of date

Each built-in gets the heading ``### `SYNOPSIS` `` (exactly what
``tests/test_manual.py`` looks for) followed by its one-line doc; write a
sentence or two of your own under it.
"""

from __future__ import annotations

import argparse
import re
import sys

from . import BUILTINS, GROUPS

TITLES = {
    "io": "Input and output",
    "math": "Mathematics",
    "vectors": "Vectors",
    "arrays": "Arrays",
    "strings": "Strings",
    "events": "Events",
    "messages": "Messages",
    "tracks": "Tracks and interpolation",
    "collision": "Collision",
    "objects": "Objects",
    "viewing": "Viewing",
    "display": "Display",
    "ui": "Interface controls",
    "interface": "Interface areas",
}
HEADING = re.compile(r"^### `([^`]+)`\s*$")


def heading(b) -> str:
    return f"### `{b.synopsis()}`"


def grouped(registry=BUILTINS):
    """``[(group, [Builtin, ...]), ...]`` in the order of builtins/__init__.GROUPS."""
    order = {"mathlib": "math"}
    known = [order.get(g, g) for g in GROUPS]
    known[known.index("vectors") + 1:known.index("vectors") + 1] = ["arrays"]
    groups = {}
    for b in registry:
        groups.setdefault(b.group, []).append(b)
    names = [g for g in known if g in groups] + sorted(g for g in groups if g not in known)
    return [(g, groups[g]) for g in names]


def skeleton(registry=BUILTINS, only=None) -> str:
    out = []
    for group, items in grouped(registry):
        items = [b for b in items if only is None or b.name in only]
        if not items:
            continue
        out.append(f"## {TITLES.get(group, group.capitalize())}\n")
        for b in items:
            out.append(heading(b) + "\n")
            out.append(b.doc + "\n")
    return "\n".join(out)


def documented(text: str) -> dict:
    """Synopses in a manual, by built-in name."""
    found = {}
    for line in text.splitlines():
        m = HEADING.match(line)
        if m:
            synopsis = m.group(1)
            found.setdefault(synopsis.split("(", 1)[0], []).append(synopsis)
    return found


def problems(text: str, registry=BUILTINS) -> list:
    """What is wrong with a manual: missing, unknown or mismatched headings."""
    docs = documented(text)
    out = []
    for b in registry:
        have = docs.get(b.name, [])
        if b.synopsis() not in have:
            what = f" (it has {', '.join(have)})" if have else ""
            out.append(f"missing heading: {heading(b)}{what}")
        elif len(have) > 1:
            out.append(f"documented {len(have)} times: {b.name}")
    for name, synopses in docs.items():
        b = registry.get(name)
        if b is None:
            out.append(f"not a registered built-in: {name}")
        else:
            out.extend(f"wrong synopsis: {s} (registered: {b.synopsis()})"
                       for s in synopses if s != b.synopsis())
    return out


def main(argv=None) -> int:
    p = argparse.ArgumentParser(prog="python -m script_addon.builtins.docgen",
                                description=__doc__.splitlines()[0])
    g = p.add_mutually_exclusive_group()
    g.add_argument("--missing", metavar="FILE",
                   help="print only the built-ins FILE does not document yet")
    g.add_argument("--check", metavar="FILE", help="list the problems of FILE; exit 1 if any")
    args = p.parse_args(argv)
    if args.check:
        with open(args.check, encoding="utf-8") as f:
            found = problems(f.read())
        for line in found:
            print(line)
        return 1 if found else 0
    only = None
    if args.missing:
        with open(args.missing, encoding="utf-8") as f:
            docs = documented(f.read())
        only = {b.name for b in BUILTINS if b.synopsis() not in docs.get(b.name, [])}
    sys.stdout.write(skeleton(only=only))
    return 0


if __name__ == "__main__":
    sys.exit(main())
