"""The bridge between the Script runtime and Blender.

This subpackage is the only part of ``script_addon`` that imports ``bpy``.
Everything else in ``script_addon`` (the language, the interpreter, tracks,
file formats, the pure object world, viewing and display devices) runs in a
plain Python without Blender. ``script_addon/__init__.py`` must never import
this subpackage: the extension's root ``__init__.py`` imports it explicitly,
and the Blender UI (``operators/``, ``panels/``) builds on it.

Registration protocol, shared with ``operators/`` and ``panels/``:

- A *family module* (for example ``bridge/handlers.py`` or
  ``operators/run.py``) may define

  ``classes``
      a tuple of ``bpy.types`` subclasses, registered in that order and
      unregistered in reverse;
  ``register()`` / ``unregister()``
      optional hooks for everything else (handlers, menu entries, properties
      on ``bpy.types.Scene``, key maps). ``register()`` runs after the classes
      are registered, ``unregister()`` before they are unregistered.

- Each package keeps a ``MODULES`` tuple of family module names; adding a
  family is one line there.

- :func:`register_modules` is all or nothing: if anything fails, what was
  already registered is undone before the error propagates, so a failed
  ``register()`` leaves Blender as it was.

- Application handlers live in ``bridge/handlers.py`` alone and go through
  :func:`add_handler` / :func:`remove_handler`, which never add the same
  function twice and never fail when removing a handler that is already gone. A handler that must survive loading a .blend file
  (e.g. the frame-change handler) must be decorated with
  ``bpy.app.handlers.persistent``.
"""

from __future__ import annotations

import importlib

import bpy

from ..runtime.watchdog import restore_signal

#: Names of the bridge's family modules (``script_addon/bridge/NAME.py``),
#: registered in this order by :func:`register`. Add one line per module.
#: Application handlers are all in ``handlers`` (their order is written there).
MODULES: tuple[str, ...] = ("handlers", "ui_state", "console", "cli_command", "overlay")


def _load(names, package):
    return [importlib.import_module("." + name, package) for name in names]


# --------------------------------------------------------------------------
# Classes


def register_classes(classes) -> None:
    """Register ``classes`` in order; on failure unregister the ones done."""
    done = []
    try:
        for cls in classes:
            bpy.utils.register_class(cls)
            done.append(cls)
    except BaseException:
        unregister_classes(done)
        raise


def unregister_classes(classes) -> None:
    """Unregister ``classes`` in reverse order, skipping unregistered ones."""
    for cls in reversed(tuple(classes)):
        if getattr(cls, "is_registered", False):
            bpy.utils.unregister_class(cls)


# --------------------------------------------------------------------------
# Family modules


def register_modules(modules) -> None:
    """Register each module's ``classes`` then call its ``register()``.

    All or nothing: if a module fails, the modules already registered (and
    the failing module's own classes) are unregistered before re-raising.
    """
    done = []
    try:
        for module in modules:
            register_classes(getattr(module, "classes", ()))
            try:
                hook = getattr(module, "register", None)
                if hook is not None:
                    hook()
            except BaseException:
                unregister_classes(getattr(module, "classes", ()))
                raise
            done.append(module)
    except BaseException:
        unregister_modules(done)
        raise


def unregister_modules(modules) -> None:
    """Undo :func:`register_modules`, last module first.

    Every module is unregistered even if an earlier one raises; the first
    error is re-raised at the end.
    """
    error = None
    for module in reversed(list(modules)):
        try:
            hook = getattr(module, "unregister", None)
            if hook is not None:
                hook()
        except BaseException as exc:  # keep going, report the first
            error = error or exc
        try:
            unregister_classes(getattr(module, "classes", ()))
        except BaseException as exc:
            error = error or exc
    if error is not None:
        raise error


# --------------------------------------------------------------------------
# Application handlers


def add_handler(kind: str, function) -> None:
    """Append ``function`` to ``bpy.app.handlers.<kind>`` unless present."""
    handlers = getattr(bpy.app.handlers, kind)
    if function not in handlers:
        handlers.append(function)


def remove_handler(kind: str, function) -> None:
    """Remove every occurrence of ``function`` from ``bpy.app.handlers.<kind>``."""
    handlers = getattr(bpy.app.handlers, kind)
    while function in handlers:
        handlers.remove(function)


# --------------------------------------------------------------------------
# The bridge's own registration (called first by the extension's register())

_modules = _load(MODULES, __name__)


_state = {"registered": False}


def register() -> None:
    register_modules(_modules)
    _state["registered"] = True


def unregister() -> None:
    _state["registered"] = False
    unregister_modules(_modules)
    restore_signal()                # SIGALRM is again what it was before us


def is_registered() -> bool:
    """Is the bridge registered (by the extension, or by ``--render``)?"""
    return _state["registered"]
