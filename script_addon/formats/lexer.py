"""A small tokenizer for the object data files, with 1-based positions.

The three object formats (.shp, .prm, .obj) are whitespace separated words and
numbers, with ``#`` starting a comment to the end of the line. A format may
name punctuation characters that are tokens on their own (the ``.obj``
structure uses ``: ( ) [ ] @ $``). In ``.obj`` files ``#`` is also the
translation marker; :func:`tokenize` with ``hash_marks=True`` reads a ``#`` as
a marker when it follows another token on the same line and is followed by a
number, and as a comment everywhere else.

Owns tokens and their positions; it builds no objects (the readers do).
"""

from __future__ import annotations

import math
import re
from dataclasses import dataclass

from .. import errors

_NUMBER = re.compile(r"[-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?\Z")
_INTEGER = re.compile(r"[-+]?\d+\Z")
_NUMBER_AHEAD = re.compile(r"[ \t]*[-+]?(?:\d|\.\d)")


@dataclass(frozen=True)
class Token:
    """One token: ``kind`` is ``"word"``, ``"number"`` or the punctuation
    character itself; ``line`` and ``col`` are 1-based."""

    kind: str
    text: str
    line: int
    col: int

    @property
    def value(self) -> float:
        return float(self.text)


def is_number(text: str) -> bool:
    return bool(_NUMBER.match(text))


def is_integer(text: str) -> bool:
    return bool(_INTEGER.match(text))


def tokenize(text: str, punct: str = "", hash_marks: bool = False,
             quotes: bool = False) -> list:
    """Split ``text`` into :class:`Token` objects, dropping comments. With
    ``quotes``, ``"a quoted string"`` (on one line, ``#`` inside it is not a
    comment) is one token of kind ``"string"`` whose text is the string
    without its quotes; a string left open at the end of its line is a token
    of kind ``"unclosed"``."""
    tokens = []
    for lineno, line in enumerate(text.splitlines(), start=1):
        i, n = 0, len(line)
        first_on_line = True
        while i < n:
            c = line[i]
            if c.isspace():
                i += 1
                continue
            if c == "#":
                if (hash_marks and not first_on_line
                        and _NUMBER_AHEAD.match(line, i + 1)):
                    tokens.append(Token("#", "#", lineno, i + 1))
                    first_on_line = False
                    i += 1
                    continue
                break  # comment to end of line
            if c in punct:
                tokens.append(Token(c, c, lineno, i + 1))
                i += 1
            elif quotes and c == '"':
                j = line.find('"', i + 1)
                if j < 0:
                    tokens.append(Token("unclosed", line[i + 1:], lineno, i + 1))
                    break
                tokens.append(Token("string", line[i + 1:j], lineno, i + 1))
                i = j + 1
            else:
                j = i
                while j < n and not line[j].isspace() and line[j] not in punct \
                        and line[j] != "#":
                    j += 1
                word = line[i:j]
                kind = "number" if is_number(word) else "word"
                tokens.append(Token(kind, word, lineno, i + 1))
                i = j
            first_on_line = False
    return tokens


def token_lines(tokens: list) -> list:
    """Group tokens into lists, one per source line that has any."""
    out = []
    for tok in tokens:
        if out and out[-1][0].line == tok.line:
            out[-1].append(tok)
        else:
            out.append([tok])
    return out


def end_position(text: str) -> tuple:
    """The (line, col) just past the last character of ``text``."""
    lines = text.splitlines()
    if not lines:
        return 1, 1
    if text.endswith(("\n", "\r")):
        return len(lines) + 1, 1
    return len(lines), len(lines[-1]) + 1


class Reader:
    """Error helper bound to one file: ``err(tok_or_pos, msg)`` builds the
    :class:`~script_addon.errors.DataFileError` at a token or position."""

    def __init__(self, path, text):
        self.path = str(path)
        self.text = text

    def error(self, where, message) -> errors.DataFileError:
        if isinstance(where, Token):
            line, col = where.line, where.col
        elif where is None:
            line, col = end_position(self.text)
        else:
            line, col = where
        return errors.data_error(self.path, self.text, line, col, message)

    def number(self, tok, what) -> float:
        if tok.kind != "number":
            raise self.error(tok, f"expected a number for {what}, found '{tok.text}'")
        value = tok.value
        if not math.isfinite(value):
            raise self.error(tok, f"the number '{tok.text}' for {what} is too large")
        return value

    def integer(self, tok, what, minimum=None) -> int:
        if tok.kind != "number" or not is_integer(tok.text):
            raise self.error(tok, f"expected a whole number for {what}, "
                                  f"found '{tok.text}'")
        value = int(tok.text)
        if minimum is not None and value < minimum:
            raise self.error(tok, f"{what} must be at least {minimum}, found {value}")
        return value
