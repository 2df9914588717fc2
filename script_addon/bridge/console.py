"""Script as a language of Blender's Python Console.

Blender's Console editor runs a *language module*: ``console.execute``,
``console.autocomplete`` and ``console.banner`` import ``console_<language>``
(Blender 4.x) or ``_console_<language>`` (Blender 5.x) and call its
``execute(context, is_interactive)``, ``autocomplete(context)`` and
``banner(context)``; the header's *Console > Languages* menu lists the
modules named ``console_*`` that have ``execute``. :func:`register` puts
this module into ``sys.modules`` under both names, so the menu offers
"Script".

The console runs one statement at a time (lines are collected until the
statement is complete, with a ``...>`` prompt) in the *same session* as the
Text Editor panel: the session of a text shown in a Text Editor of the
window, when that text has been run in this scene; else a session of its own,
``<console>``. Errors are shown and the session goes on; definitions
accumulate.

The timeline decides the state (SPEC §6), so a console statement is added to
the program's top level: the session goes back to its top-level state (cycle
0), runs the statement there, takes that as the new starting point, and
computes the timeline up to the current frame again. A console entry is a
top level of its own (runtime/timeline.py) that runs alongside the
program's: a ``play`` typed in the console starts at ``frame_start`` like
the first one in the text, and a second ``play`` in the same entry waits
for the first one's tree to stop, as in a program. Scrubbing keeps it.
Output of frames that were already shown is not printed again, except for
what the entry itself does.

Owns the Console language module and its pending lines; the state is the
session's (it still calls private Session methods for its checkpoint: the
session takes that over in issue 17's second step).
"""

from __future__ import annotations

import sys

import bpy

from ..builtins.registry import BUILTINS
from ..errors import ScriptError
from ..lang.parser import Incomplete, parse
from . import camera as _camera
from . import session as S
from . import ui_state

language_id = "script"
CONSOLE_KEY = "<console>"
FILENAME = "<console>"
PROMPT = "script> "
MORE = "...> "
KEYWORDS = ("real", "string", "track", "tkptr", "event", "function", "script", "if",
            "else", "for", "while", "break", "continue", "return", "play", "start",
            "stop", "on")
MODULE_NAMES = ("console_script", "_console_script")

_buffers: dict = {}            # console space pointer -> lines of an unfinished statement


# ------------------------------------------------------------ sessions
def _text_session(context, scene):
    window = getattr(context, "window", None)
    screen = window.screen if window is not None else getattr(context, "screen", None)
    if screen is None:
        return None
    for area in screen.areas:
        if area.type != "TEXT_EDITOR":
            continue
        text = getattr(area.spaces.active, "text", None)
        sess = S.SESSIONS.get(text.name) if text is not None else None
        if sess is not None and sess.rt is not None and sess.scene_name == scene.name:
            return sess
    return None


def console_session(scene, settings=None):
    """The console's own session for ``scene`` (created on first use)."""
    sess = S.SESSIONS.get(CONSOLE_KEY)
    if sess is not None and sess.rt is not None and sess.scene_name == scene.name:
        return sess
    if sess is not None:
        sess.detach()
    settings = settings or ui_state.run_settings(scene)
    sess = S.Session(CONSOLE_KEY, scene, "", filename=FILENAME, **settings)
    S.SESSIONS[CONSOLE_KEY] = sess
    sess.run()
    sess._forget_binding()       # typed statements are not saved with the .blend
    return sess


def target_session(context):
    """The session console statements run in (see the module doc)."""
    scene = context.scene
    return _text_session(context, scene) or console_session(scene)


def current_session(context):
    """The session the console would use, without creating one (or None)."""
    scene = context.scene
    sess = _text_session(context, scene)
    if sess is None:
        sess = S.SESSIONS.get(CONSOLE_KEY)
        if sess is not None and (sess.rt is None or sess.scene_name != scene.name):
            sess = None
    return sess


# ------------------------------------------------------------ running
def _lines_of(sess):
    lines = getattr(sess, "_console_lines", None)
    if lines is None:
        lines = sess._console_lines = []
    return lines


def run_statement(sess, text):
    """Run console input ``text`` in ``sess``.

    Returns ``(status, output)``: status is ``"more"`` (the statement is not
    complete yet; nothing ran), ``"ok"`` or ``"error"``; output is a list of
    ``(kind, line)`` with kind ``"OUTPUT"`` or ``"ERROR"``.
    """
    lines = _lines_of(sess)
    offset = len(lines)
    try:
        parse(text, FILENAME, offset)
    except Incomplete:
        return "more", []
    except ScriptError as e:
        return "error", [("ERROR", line) for line in e.format().split("\n")]

    rt = sess.rt
    out = []
    old_out, old_err = rt._out, rt._err

    def tee(kind, write):
        def w(s):
            if not sess._muted:
                out.append((kind, s))
            write(s)
        return w

    rt._out, rt._err = tee("OUTPUT", old_out), tee("ERROR", old_err)
    status = "ok"
    try:
        # back to the top-level state, where the statement belongs
        if sess.done and 0 in sess.checkpoints:
            sess.back_to(0)
        before = list(rt.tops)
        try:
            rt.run_source(text, FILENAME, offset)
        except ScriptError as e:
            status = "error"
            sess._write_err(e.format())
            out.append(("ERROR", e.format() + "\n"))
        lines.extend(text.split("\n"))
        rt.sources[FILENAME] = "\n".join(lines)   # carets for errors in old statements
        fresh = [k for k in rt.tops if all(k is not b for b in before)]
        sess.length = None if rt.tops else 0      # the program changed
        sess.checkpoints.clear()
        sess._keys = []
        sess._checkpoint()
        sess.error, sess.error_reported, sess.paused = None, False, False
        scene = sess.scene
        if scene is not None:
            sess.replay(sess.cycles_for(scene.frame_current), fresh)
            if sess.mirror is not None:
                sess.mirror.sync(sess.world, full=True)
                sess._needs_full = False
                _camera.sync_camera(sess)
            if sess.key != CONSOLE_KEY and rt.roots:
                sess._save_binding()
        if sess.error is not None:
            status = "error"
            out.append(("ERROR", sess.error.format() + "\n"))
    finally:
        rt._out, rt._err = old_out, old_err
    ui_state.tag_redraw()
    return status, _split(out)


def _split(chunks):
    result = []
    text_by_kind = []
    for kind, s in chunks:
        if text_by_kind and text_by_kind[-1][0] == kind:
            text_by_kind[-1][1] += s
        else:
            text_by_kind.append([kind, s])
    for kind, s in text_by_kind:
        for line in s.rstrip("\n").split("\n"):
            result.append((kind, line))
    return result


# ------------------------------------------------ the console language
def _scrollback(text, kind):
    for line in text.split("\n"):
        bpy.ops.console.scrollback_append(text=line.replace("\t", "    "), type=kind)


def execute(context, _is_interactive=True):
    """``console.execute``: run the line just entered (or keep collecting)."""
    sc = context.space_data
    try:
        line = sc.history[-1].body
    except (AttributeError, IndexError):
        return {"CANCELLED"}
    _scrollback((sc.prompt or PROMPT) + line, "INPUT")
    key = sc.as_pointer()
    buf = _buffers.setdefault(key, [])
    buf.append(line)
    text = "\n".join(buf)
    if not text.strip():
        buf.clear()
        status, output = "ok", []
    else:
        try:
            sess = target_session(context)
            status, output = run_statement(sess, text)
        except Exception as e:  # noqa: BLE001 - never raise into Blender
            status, output = "error", [("ERROR", f"Script: internal error: "
                                        f"{type(e).__name__}: {e}")]
        if status != "more":
            buf.clear()
    for kind, out_line in output:
        _scrollback(out_line, kind)
    sc.prompt = MORE if buf else PROMPT
    bpy.ops.console.history_append(text="", current_character=0, remove_duplicates=True)
    return {"FINISHED"}


def candidates(sess, prefix):
    """Names starting with ``prefix``: keywords, built-ins, the session's symbols."""
    names = set(KEYWORDS) | {"t", "PI", "E", "HUGE"}
    if sess is not None and sess.rt is not None:
        names |= set(sess.rt.builtins.names())
        names |= set(sess.rt.symbols.globals) | set(sess.rt.symbols.procs)
    else:
        names |= set(BUILTINS.names())
    return sorted(n for n in names if n.startswith(prefix))


def _word_before(body, pos):
    i = pos
    while i > 0 and (body[i - 1].isalnum() or body[i - 1] == "_"):
        i -= 1
    return i, body[i:pos]


def autocomplete(context):
    """``console.autocomplete``: complete the name before the cursor."""
    sc = context.space_data
    try:
        current = sc.history[-1]
    except (AttributeError, IndexError):
        return {"CANCELLED"}
    body, pos = current.body, current.current_character
    start, word = _word_before(body, pos)
    if not word:
        return {"CANCELLED"}
    names = candidates(current_session(context), word)
    if not names:
        return {"CANCELLED"}
    common = names[0]
    for n in names[1:]:
        while not n.startswith(common):
            common = common[:-1]
    if len(common) > len(word):
        current.body = body[:start] + common + body[pos:]
        current.current_character = start + len(common)
    if len(names) > 1:
        _scrollback((sc.prompt or PROMPT) + body, "INPUT")
        _scrollback("  ".join(names), "INFO")
    return {"FINISHED"}


def banner(context):
    """``console.banner``: say what the console is and which session it uses."""
    sc = context.space_data
    sess = _text_session(context, context.scene)
    where = (f"the program of text '{sess.key}'" if sess is not None
             else "a console session of its own")
    _scrollback("Script, the animation language of Luiz Velho (MIT 1985).\n"
                f"Statements run at the top level of {where}, one at a time;\n"
                "a play starts at frame_start. Type a statement and press Enter.", "OUTPUT")
    sc.prompt = PROMPT
    return {"FINISHED"}


# ------------------------------------------------------------ registering
def register():
    module = sys.modules[__name__]
    for name in MODULE_NAMES:
        sys.modules[name] = module


def _give_consoles_back():
    """Consoles left on Script would fail to import it: switch them to Python."""
    try:
        screens = list(bpy.data.screens)
    except AttributeError:        # restricted context (Blender is quitting)
        return
    for screen in screens:
        for area in screen.areas:
            for space in area.spaces:
                if space.type == "CONSOLE" and space.language == language_id:
                    space.language = "python"
                    space.prompt = ">>> "


def unregister():
    try:
        _give_consoles_back()
    except Exception as e:  # noqa: BLE001 - unregistering must go on
        print(f"Script: cannot switch consoles back to Python: {type(e).__name__}: {e}")
    module = sys.modules.get(__name__)
    for name in MODULE_NAMES:
        if sys.modules.get(name) is module:
            del sys.modules[name]
    _buffers.clear()
