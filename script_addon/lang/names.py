"""The names compiled Script code uses in its Python namespace: the one owner of their prefixes.

A compiled program runs as Python code in one dict of globals
(``Runtime.G``), so every Script name is given a prefix that keeps the kinds
apart and away from Python's own names:

=============  ==========================================================
``v_NAME``     a Script variable: global, parameter, local, and ``t``
``f_NAME``     a Script function
``s_NAME``     a script's definition (an ``events.ScriptDef``)
``b_NAME``     a built-in function, bound to its session
``_S_NAME``    the runtime's helpers (``_S_num``, ``_S_play`` ...) and the
               compiler's own names: ``_S_act_NAME`` / ``_S_new_NAME`` (a
               script's activation and creation), ``_S_unit`` (the top
               level; ``_S_topN``: its parts, nested in it), ``_S_onN`` (an
               ``on`` flag), ``_S_cN`` (a temporary of a long chain),
               ``_S_tN`` (an operand of vector arithmetic or an array
               store, evaluated once), ``_S_r_NAME`` (the top-level variable
               ``NAME`` held in a Python local while a loop runs,
               :mod:`.promote`)
``_I``         the running instance, inside an activation (``_S_m``: its
               memory list, unpacked into locals and stored back in place)
=============  ==========================================================

Owns these spellings and nothing else: pure string functions, no import of
the package. Everything that builds or reads such a name goes through here
(tests/test_architecture.py lists the modules that still spell a prefix
themselves, to be moved here).
"""

from __future__ import annotations

VAR = "v_"
FUNC = "f_"
SCRIPT = "s_"
BUILTIN = "b_"
HELPER = "_S_"
ACTIVATE = HELPER + "act_"
NEW = HELPER + "new_"
UNIT = HELPER + "unit"
REGISTER = HELPER + "r_"
INSTANCE = "_I"
#: Every prefix a generated name starts with.
PREFIXES = (VAR, FUNC, SCRIPT, BUILTIN, HELPER)


def var(name: str) -> str:
    """The Python name of the Script variable ``name``."""
    return VAR + name


def func(name: str) -> str:
    """The Python name of the Script function ``name``."""
    return FUNC + name


def script(name: str) -> str:
    """The Python name of the definition of the script ``name``."""
    return SCRIPT + name


def builtin(name: str) -> str:
    """The Python name of the built-in ``name``."""
    return BUILTIN + name


def helper(name: str) -> str:
    """The Python name of the runtime helper or compiler temporary ``name``."""
    return HELPER + name


def register(generated: str) -> str:
    """The Python local that holds the variable ``generated`` (``v_NAME``)
    while a top-level loop runs (lang/promote.py)."""
    return REGISTER + generated[len(VAR):]


def activation(script_name: str) -> str:
    """The name of the function that runs one activation of a script."""
    return ACTIVATE + script_name


def creation(script_name: str) -> str:
    """The name of the function that makes a new instance of a script."""
    return NEW + script_name


def script_of_activation(code_name: str) -> str | None:
    """The script whose activation function is ``code_name``, else None."""
    return code_name[len(ACTIVATE):] if code_name.startswith(ACTIVATE) else None


def variables(namespace) -> dict:
    """The Script variables of a compiled program's ``namespace``, by Script name."""
    n = len(VAR)
    return {k[n:]: v for k, v in namespace.items() if k.startswith(VAR)}


def variables_of(namespace) -> dict:
    """The Script variables of ``namespace`` under their generated names (a
    snapshot keeps them so, to put them back in one ``update``)."""
    return {k: v for k, v in namespace.items() if k.startswith(VAR)}
