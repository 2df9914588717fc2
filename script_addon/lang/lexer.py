"""The lexer of the parser (:mod:`.parser`): Script source to tokens.

A token is a tuple ``(type, value, line, column)`` (1-based), ``type`` a
terminal name of ``script.lark`` (the parser's tables map the operators and
keywords to theirs). :func:`lines` yields them a list at a time: a line
without a block comment is cut in one ``findall`` (the blanks before each
token give its column); a line with ``/*``, and a line with a character no
token starts with (an unterminated string too), is lexed token by token from
its start (:func:`_exact`), which also raises the errors. Both give the same tokens. Blanks and comments are
skipped; the last token is ``$END``. It knows nothing of the grammar's rules.
"""

from __future__ import annotations

import re
import string
from sys import intern

from ..errors import ScriptSyntaxError

OPERATORS = ["||", "&&", "==", "!=", ">=", "<=", "++", "--", "+=", "-=", "*=", "/=",
             "%=", "^=", ">", "<", "+", "-", "*", "/", "%", "^", "!", "=", ",", ";",
             "(", ")", "{", "}", "[", "]", "."]
BLANK = " \t\f\r"
_NUMBER = r"(?:\d+\.\d*|\.\d+|\d+)(?:[eE][-+]?\d+)?"
_NAME = r"[A-Za-z_][A-Za-z0-9_]*"
_STRING = r'"(?:[^"\\\n]|\\.)*"'
_OPS = "|".join(re.escape(o) for o in OPERATORS)
# the blanks before a token are part of its match (one match per token)
_BLANKS = re.compile(r"[ \t\f\r]*")
_TOKEN_RE = re.compile(r"""[ \t\f\r]*(?:
    (?P<nl>\n)
  | (?P<comment>/\*)
  | (?P<line_comment>//[^\n]*)
  | (?P<NUMBER>""" + _NUMBER + r""")
  | (?P<NAME>""" + _NAME + r""")
  | (?P<STRING>""" + _STRING + r""")
  | (?P<op>""" + _OPS + r""")
)""", re.VERBOSE)
# one line without "/*", up to its last non-blank: (blanks, token) pairs, the
# alternatives in the order above, and last any other character (so that the
# matches follow each other: a line is cut in linear time, however long)
_PAIRS = re.compile(r"([ \t\f\r]*)(//.*|" + _NUMBER + "|" + _NAME + "|" + _STRING + "|"
                    + _OPS + r"|[^ \t\f\r])")
#: a token by its first character (an operator is looked up first); any
#: other first character is one no token starts with
_FIRST = dict.fromkeys("0123456789.", "NUMBER")
_FIRST.update(dict.fromkeys(string.ascii_letters + "_", "NAME"))
_FIRST['"'] = "STRING"
_FIRST["/"] = "//"


class Incomplete(ScriptSyntaxError):
    """The input ended before the statement did."""


def lines(text, keywords, ops, err):
    """Yield the tokens of ``text`` as lists (a line's, or a few lines');
    ``keywords`` and ``ops`` map a keyword or an operator to its terminal."""
    source = text.split("\n")
    count = len(source)
    findall = _PAIRS.findall
    first = _FIRST
    i, offset = 0, 0                     # the line (0-based) and where it starts
    while i < count:
        line = source[i]
        lineno = i + 1
        if "/*" not in line:
            toks = []
            col = 1
            for blanks, value in findall(line, 0, len(line.rstrip(BLANK))):
                col += len(blanks)
                t = ops.get(value)
                if t is None:
                    t = first.get(value[0])
                    if t == "NAME":
                        value = intern(value)     # one string per name, not per use
                        t = keywords.get(value, "NAME")
                    elif t == "//":               # a line comment: the last match
                        continue
                    elif t is None or t == "STRING" and len(value) == 1:
                        break                     # no token: the exact path says why
                toks.append((t, value, lineno, col))
                col += len(value)
            else:
                yield toks
                offset += len(line) + 1
                i += 1
                continue
        toks, offset, i = _exact(text, offset, lineno, keywords, ops, err)
        yield toks
    yield [("$END", "", count, len(source[-1]) + 1)]


def _exact(text, pos, line, keywords, ops, err):
    """The tokens from ``pos`` (the start of line ``line``) to the end of a
    line outside a comment, one match at a time: (tokens, where the next
    line starts, its index)."""
    match = _TOKEN_RE.match
    n = len(text)
    line_start = pos
    out = []
    while pos < n:
        m = match(text, pos)
        if m is None:
            pos = _BLANKS.match(text, pos).end()
            if pos == n:
                break
            col = pos - line_start + 1
            if text[pos] == '"':
                raise err("unterminated string", line, col)
            raise err(f"unexpected character {text[pos]!r}", line, col)
        kind = m.lastgroup
        end = m.end()
        if kind == "op":
            value = m[kind]
            out.append((ops[value], value, line, end - len(value) - line_start + 1))
        elif kind == "NAME":
            value = intern(m[kind])
            out.append((keywords.get(value, "NAME"), value, line,
                        end - len(value) - line_start + 1))
        elif kind == "nl":
            return out, end, line
        elif kind == "NUMBER" or kind == "STRING":
            value = m[kind]
            out.append((kind, value, line, end - len(value) - line_start + 1))
        elif kind == "comment":
            start = m.start(kind)
            close = text.find("*/", end)
            if close < 0:
                raise err("unterminated comment", line, start - line_start + 1, Incomplete)
            end = close + 2
            nls = text.count("\n", start, end)
            if nls:
                line += nls
                line_start = text.rfind("\n", start, end) + 1
        pos = end                         # (a line comment: nothing to do)
    return out, n + 1, line
