"""User Python built-ins: the thesis's third level (SPEC §11).

A user module is a plain Python file. Its public functions (or, if it defines
``SCRIPT_BUILTINS``, the functions named there) become Script built-ins. The
Script signature comes from the Python one: a parameter annotated ``str`` is a
string, one annotated ``"track"`` (or ``"tkptr"``) a track reference,
``"event"`` an event, anything else a real; a default value makes it optional;
``*args`` takes any number of reals. A first parameter named ``rt`` receives
the running interpreter. Return values are converted to a real (or kept as a
string); ``None`` and ``True``/``False`` become 0 and 1.

Only trusted sessions load user modules: the caller checks the trust rules.
"""

from __future__ import annotations

import importlib.util
import inspect
import itertools
import re
from pathlib import Path

from ..builtins.registry import Builtin, parse_sig
from ..errors import ScriptError, ScriptRuntimeError

USER_BUILTINS = "script_builtins.py"   # auto-loaded from SCRIPT_PATH and program folders
_count = itertools.count()
_KINDS = {str: "s", "str": "s", "string": "s", "track": "k", "tkptr": "k", "event": "e"}


def _kind(annotation):
    if annotation is inspect.Parameter.empty:
        return "r"
    if isinstance(annotation, str):  # "from __future__ import annotations" quotes them
        annotation = annotation.strip().strip("'\"")
    return _KINDS.get(annotation, "r")


MAX_STRING = 1 << 24      # characters in a string a user built-in returns


def _wrap(fn, name):
    def call(*args):
        try:
            value = fn(*args)
        except ScriptError:
            raise
        except Exception as e:  # a bug in user code is reported at the Script call
            raise ScriptRuntimeError(f"Python built-in '{name}' failed: "
                                     f"{type(e).__name__}: {e}") from e
        if value is None:
            return 0.0
        if isinstance(value, str):
            if len(value) > MAX_STRING:      # the only way a Script string grows
                raise ScriptRuntimeError(f"Python built-in '{name}' returned a string of "
                                         f"{len(value)} characters (at most {MAX_STRING})")
            return value
        try:
            return float(value)
        except (TypeError, ValueError):
            raise ScriptRuntimeError(f"Python built-in '{name}' returned "
                                     f"{type(value).__name__}, not a number") from None
    call.__name__ = name
    return call


_NAME = re.compile(r"[A-Za-z_][A-Za-z0-9_]*\Z")


def _iter(names):
    try:
        return list(names)
    except TypeError:
        return [None]


def load_user_builtins(path):
    """Import the module at ``path``; return its functions as :class:`Builtin`."""
    path = Path(path)
    if not path.is_file():
        raise ScriptError(f"built-ins file {path} not found", str(path))
    mod_name = f"script_user_builtins_{next(_count)}"
    spec = importlib.util.spec_from_file_location(mod_name, path)
    if spec is None or spec.loader is None:
        raise ScriptError(f"built-ins file {path} is not a Python module (.py)", str(path))
    module = importlib.util.module_from_spec(spec)
    try:
        spec.loader.exec_module(module)
    except SyntaxError as e:
        raise ScriptError(f"Python syntax error in built-ins: {e.msg}", str(path),
                          e.lineno, e.offset, (e.text or "").rstrip("\n")) from None
    except Exception as e:
        raise ScriptError(f"loading built-ins failed: {type(e).__name__}: {e}",
                          str(path)) from None
    names = getattr(module, "SCRIPT_BUILTINS", None)
    if names is None:
        names = [n for n, v in vars(module).items()
                 if inspect.isfunction(v) and not n.startswith("_")
                 and v.__module__ == mod_name]
    if isinstance(names, str) or not all(isinstance(n, str) for n in _iter(names)):
        raise ScriptError("SCRIPT_BUILTINS must be a list of function names", str(path))
    out = []
    for name in names:
        fn = getattr(module, name, None)
        if not inspect.isfunction(fn) or not _NAME.match(name):
            raise ScriptError(f"SCRIPT_BUILTINS names '{name}', which is not a function "
                              f"of the module with a Script name", str(path))
        sig = inspect.signature(fn)
        params = list(sig.parameters.values())
        wants_rt = bool(params) and params[0].name == "rt"
        if wants_rt:
            params = params[1:]
        words = []
        for p in params:
            if p.kind == p.VAR_POSITIONAL:
                words.append("r*")
            elif p.default is not p.empty:
                words.append(_kind(p.annotation) + "?")
            else:
                words.append(_kind(p.annotation))
        sig_text = " ".join(words)
        doc = (inspect.getdoc(fn) or f"User built-in from {path.name}.").splitlines()[0]
        wrapped = _wrap(fn, name)   # with rt, the session passes itself first
        out.append(Builtin(name, sig_text, doc, wrapped, "user", "a", wants_rt,
                           parse_sig(sig_text)))
    return out
