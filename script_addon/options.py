"""The terminal interpreter's option values, parsed: shared by ``cli`` and ``bridge.headless``.

Owns: reading ``--frames`` and ``--set`` and the run options both the terminal
and ``--render`` give a :class:`~script_addon.runtime.interp.Runtime`
(display, output, controls, data folders, memory and output limits), and
checking ``--budget``, ``--recursion``, ``--builtins``. Pure: imports nothing
of the package but ``errors`` and ``memory`` (sizes); it must not import ``cli`` (which builds the
command line and dispatches ``--render``) nor anything that touches ``bpy``.
"""

from __future__ import annotations

import os

from .devices import output_root
from .errors import ScriptRuntimeError, UsageError
from .memory import parse_size

#: ``--render`` without ``--frames``: cycles run ahead to find the end of a
#: program (its frames are rendered); past them it goes on, and the scene's
#: range (SCENE_RANGE in a new scene) is rendered instead.
RENDER_LOOKAHEAD = 10000
SCENE_RANGE = (1, 250)


def parse_frames(text):
    """``--frames``: ``N`` -> (None, N); ``A:B`` -> (A, B); None -> (None, None)."""
    if text is None:
        return None, None
    try:
        if ":" in text:
            a, b = text.split(":", 1)
            a, b = int(a), int(b)
            if b < a:
                raise ValueError
            return a, b
        n = int(text)
        if n < 0:
            raise ValueError
        return None, n
    except ValueError:
        raise UsageError(f"--frames takes N or A:B (whole numbers), not {text!r}") from None


def parse_sets(items):
    """``--set NAME=VALUE`` items -> {name: value string}."""
    out = {}
    for item in items:
        if "=" not in item:
            raise UsageError(f"--set takes NAME=VALUE, not {item!r}")
        name, value = item.split("=", 1)
        out[name.strip()] = value
    return out


MAX_BUDGET = 1e6            # seconds (setitimer and the deadline stay exact)
MAX_RECURSION = 1000000     # nested Script calls


def check_limits(args):
    """--budget, --recursion and --builtins values that cannot work are usage errors."""
    import math
    b = args.budget
    if b is not None and not (math.isfinite(b) and 0 <= b <= MAX_BUDGET):
        raise UsageError(f"--budget takes seconds from 0 (no guard) to {MAX_BUDGET:g}, "
                         f"not {b!r}")
    r = args.recursion
    if r is not None and not 1 <= r <= MAX_RECURSION:
        raise UsageError(f"--recursion takes a whole number from 1 to {MAX_RECURSION}, not {r}")
    for f in args.builtins:
        if not os.path.isfile(f):
            raise UsageError(f"--builtins: no such file: {f}")
        if not f.endswith(".py"):
            raise UsageError(f"--builtins takes a Python module (FILE.py), not {f}")


def size_options(args):
    """``{"memory": bytes, "output_limit": bytes}`` from --memory, --output-limit."""
    out = {}
    for key, flag in (("memory", "--memory"), ("output_limit", "--output-limit")):
        text = getattr(args, key, None)
        if text is None:
            continue
        try:
            out[key] = parse_size(text)
        except ValueError:
            raise UsageError(f"{flag} takes a size in bytes, or with K, M or G "
                             f"(1G, 512M; 0 is no limit), not {text!r}") from None
    return out


def run_options(args):
    """The ``Runtime`` options the terminal and ``--render`` share: the display
    device (``--display``, else ``$SCRIPT_DISPLAY``, else none), its
    ``--output`` (which the user names, so even an untrusted program may write
    it), the ``--set`` control values and the ``--path`` folders; an exhausted
    budget is raised with ``--budget`` (a command line, not the panel)."""
    opts = {
        "display": args.display or os.environ.get("SCRIPT_DISPLAY") or "none",
        "output": args.output,
        "output_granted": True,     # named by the user: an untrusted program may write it
        "mono": bool(getattr(args, "mono", False)),
        "set": parse_sets(args.set),
        "path": list(args.path),
        "budget_hint": "raise it with --budget",
        **size_options(args),
    }
    try:
        output_root(opts)               # a VS100 pattern that cannot name a frame
    except ScriptRuntimeError as e:
        raise UsageError(f"--output: {e.message}") from None
    return opts
