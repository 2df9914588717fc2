"""Script errors: one exception type and the ``FILE:LINE:COL: error:`` format.

Every mistake in a Script program or a data file ends as a :class:`ScriptError`
(or a subclass). Its ``str()`` is the message a user sees: the location, the
message, the source line and a caret under the column. No Python traceback is
ever shown for such an error.
"""

from __future__ import annotations


class ScriptError(Exception):
    """A user-facing error in a Script program or data file.

    ``line`` and ``col`` are 1-based. ``source_line`` is the text of that line
    (without newline), shown under the message with a caret. ``context`` is an
    optional extra line such as ``in script bounce, t=37``.
    """

    kind = "error"

    def __init__(self, message, file=None, line=None, col=None, source_line=None,
                 context=None):
        super().__init__(message)
        self.message = message
        self.file = file
        self.line = line
        self.col = col
        self.source_line = source_line
        self.context = context

    def located(self, file, line, col, source_line=None):
        """Fill in a location if this error has none yet; returns self."""
        if self.line is None:
            self.file, self.line, self.col = file, line, col
            if self.source_line is None:
                self.source_line = source_line
        return self

    def format(self) -> str:
        head = ""
        if self.file is not None:
            head = f"{self.file}:"
            if self.line is not None:
                head += f"{self.line}:{self.col or 1}:"
            head += " "
        text = f"{head}{self.kind}: {self.message}"
        if self.context:
            text += f" ({self.context})"
        if self.source_line is not None and self.line is not None:
            src = self.source_line.rstrip("\n").expandtabs(1)
            col = max(1, self.col or 1)
            if len(src) > 200:  # keep huge lines readable around the column
                start = max(0, col - 100)
                src = src[start:start + 200]
                col -= start
            text += f"\n    {src}\n    {' ' * (col - 1)}^"
        return text

    def __str__(self) -> str:
        return self.format()


class ScriptSyntaxError(ScriptError):
    """A program that does not parse or does not pass the compile-time checks."""


class ScriptRuntimeError(ScriptError):
    """An error raised while a program runs (division by zero, bad argument...)."""


class AccessDenied(ScriptRuntimeError):
    """An untrusted program asked for a file outside the folders it may use."""


class ScriptTimeout(BaseException):
    """The runaway guard stopped code that ran past its time budget.

    Not a :class:`ScriptError` and not an ``Exception``: no built-in, data-file
    reader or user Python built-in can catch it by accident (``except
    ScriptRuntimeError`` / ``except Exception``); only the interpreter's guard
    turns it into the user's error."""


class ProgramInterrupted(KeyboardInterrupt):
    """A second SIGINT or SIGTERM while one is pending: the program ends at
    once; ``status`` is the exit status (128 + the signal number)."""

    def __init__(self, signum=2):
        super().__init__(signum)
        self.signum = signum
        self.status = 128 + int(signum)


class DataFileError(ScriptError):
    """A malformed data file (.trk, .shp, .prm, .obj)."""


class UsageError(Exception):
    """A bad command line (exit code 2)."""


def line_of(text: str, line: int) -> str | None:
    """The 1-based ``line`` of ``text``, or None if it has no such line."""
    if line is None or line < 1:
        return None
    lines = text.splitlines()
    if line <= len(lines):
        return lines[line - 1]
    return "" if line == len(lines) + 1 else None


def data_error(path, text, line, col, message) -> DataFileError:
    """Build the error for a data file at ``line``/``col`` of ``text``."""
    return DataFileError(message, str(path), line, col, line_of(text, line))
