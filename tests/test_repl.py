"""The interactive interpreter, driven through a pseudo-terminal."""

from __future__ import annotations

import io
import os
import pty
import select
import sys
import time
from pathlib import Path

import pytest

from script_addon.cli import repl
from script_addon.runtime.interp import Runtime

REPO = Path(__file__).resolve().parent.parent
PROMPT = b"script> "
MORE = b"...> "


class Session:
    """``python -m script_addon`` on a pty: the REPL, since stdin is a terminal."""

    def __init__(self, *args):
        pid, fd = pty.fork()
        if pid == 0:  # pragma: no cover - the child
            os.chdir(REPO)
            os.environ["PYTHONPATH"] = str(REPO)
            os.environ.pop("SCRIPT_PATH", None)
            os.execv(sys.executable, [sys.executable, "-m", "script_addon", *args])
        self.pid, self.fd = pid, fd
        self.log = b""

    def read_until(self, token, timeout=30.0):
        buf = b""
        end = time.monotonic() + timeout
        while token not in buf:
            left = end - time.monotonic()
            if left <= 0:
                raise AssertionError(f"no {token!r} in {buf!r}")
            ready, _, _ = select.select([self.fd], [], [], left)
            if not ready:
                continue
            try:
                chunk = os.read(self.fd, 4096)
            except OSError:          # the child closed the terminal
                break
            if not chunk:
                break
            buf += chunk
        self.log += buf
        return buf.replace(b"\r\n", b"\n")

    def send(self, line):
        os.write(self.fd, line.encode() + b"\n")

    def statement(self, line, until=PROMPT):
        self.send(line)
        text = self.read_until(until)
        echo = line.encode() + b"\n"
        assert text.startswith(echo), text
        return text[len(echo):]

    def close(self):
        os.write(self.fd, b"\x04")                 # Ctrl-D
        self.read_until(b"\n")
        end = time.monotonic() + 30
        while time.monotonic() < end:
            pid, status = os.waitpid(self.pid, os.WNOHANG)
            if pid:
                os.close(self.fd)
                return os.waitstatus_to_exitcode(status)
            time.sleep(0.05)
        os.kill(self.pid, 9)
        raise AssertionError("the interpreter did not exit on Ctrl-D")


@pytest.fixture
def session():
    s = Session()
    s.banner = s.read_until(PROMPT)
    yield s
    try:
        os.kill(s.pid, 0)
    except OSError:
        return
    try:
        os.kill(s.pid, 9)
        os.waitpid(s.pid, 0)
    except OSError:
        pass


def test_prompt_and_one_statement_at_a_time(session):
    assert session.banner.endswith(PROMPT)
    assert session.statement('print("hello %g\\n", 1 + 2);') == b"hello 3\n" + PROMPT
    assert session.statement("x = 6 * 7;") == PROMPT
    assert session.statement('print("%g\\n", x);') == b"42\n" + PROMPT
    assert session.close() == 0


def test_definitions_accumulate_and_multiline_definitions_continue(session):
    assert session.statement("function double(real x)", until=MORE) == MORE
    assert session.statement("{", until=MORE) == MORE
    assert session.statement("    return 2 * x;", until=MORE) == MORE
    assert session.statement("}") == PROMPT
    assert session.statement('print("%g\\n", double(21));') == b"42\n" + PROMPT
    assert session.statement("real total;") == PROMPT
    assert session.statement("script count(real n;) { total = total + t; "
                             "if (t == n) stop; }") == PROMPT
    assert session.statement("play count(4);") == PROMPT
    assert session.statement('print("%g %g\\n", total, double(total));') == b"10 20\n" + PROMPT
    assert session.close() == 0


def test_an_error_shows_the_message_and_the_session_continues(session):
    assert session.statement("real a;") == PROMPT
    assert session.statement("a = 5;") == PROMPT
    text = session.statement("a = a / 0;")
    assert text.startswith(b"<stdin>:3:7: error: division by zero\n")
    assert b"    a = a / 0;\n" in text and text.endswith(PROMPT)
    text = session.statement("b = undefined_name + 1;")
    assert b"error: undeclared identifier 'undefined_name'" in text
    assert session.statement('print("%g\\n", a);') == b"5\n" + PROMPT
    assert b"Traceback" not in session.log
    assert session.close() == 0


def test_syntax_error_then_recovery(session):
    text = session.statement("x = (1 + ;")
    assert b"error: syntax error: unexpected ';'" in text and text.endswith(PROMPT)
    assert session.statement('print("ok\\n");') == b"ok\n" + PROMPT
    assert session.close() == 0


def test_an_unfinished_comment_continues(session):
    assert session.statement("/* a comment", until=MORE) == MORE
    assert session.statement('   ends here */ print("after\\n");') == b"after\n" + PROMPT
    assert session.close() == 0


def test_ctrl_d_exits_0_at_once(session):
    assert session.close() == 0


def test_repl_function_with_a_plain_stream():
    # the same loop, without a terminal: prompts go to stdout
    stdin = io.StringIO('function f(real x)\n{ return x + 1; }\nprint("%g\\n", f(1));\n'
                        'x = 1 / 0;\nprint("%g\\n", f(2));\n')
    out, err = io.StringIO(), io.StringIO()
    rt = Runtime(out=out.write, err=err.write)
    assert repl(rt, stdin, out, err) == 0
    assert out.getvalue() == ("Script interpreter. Ctrl-D to quit.\n"
                              "script> ...> script> 2\nscript> script> 3\nscript> \n")
    assert err.getvalue().startswith("<stdin>:4:7: error: division by zero")
