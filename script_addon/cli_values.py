"""The values of the interpreter's command-line options: frame ranges
(``--frames N`` or ``A:B``) and ``--set NAME=VALUE`` pairs.

Kept apart from :mod:`.cli` (which re-exports them) so that the modes it
hands over to (headless rendering, the farm) read them without importing
the command itself.
"""

from __future__ import annotations

from .errors import UsageError


def parse_frames(text):
    """``N`` -> (None, N); ``A:B`` -> (A, B)."""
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
    out = {}
    for item in items:
        if "=" not in item:
            raise UsageError(f"--set takes NAME=VALUE, not {item!r}")
        name, value = item.split("=", 1)
        out[name.strip()] = value
    return out
