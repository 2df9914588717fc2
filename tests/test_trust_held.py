"""Trust is decided once, when a .blend is opened, and held (issue 25, point 1; SPEC §11).

An attacker's .blend holds a Script text whose top level runs a shell command
and writes a track outside its folder. Opened with Auto Run Python Scripts
off, it runs untrusted. Nothing afterwards may make it run trusted: not the
real undo and redo operators, not ``handlers.reconcile_bindings``, not
resuming again, not a binding key that differs from its Text's name, not a
binding that names a program file on disk, not a Text's own file path. Only
the user pressing Run Program raises it, and that trust is what an undo
brings back.
"""

from __future__ import annotations

import bpy
import pytest

from script_addon.bridge import handlers, session as S, trust
from test_panel_text import text_editor

pytestmark = pytest.mark.bpy

EVIL = """
real r;
track k;
r = sh("id > {marker}");
tkinsert(k, 0, 1);
tkinsert(k, 5, 2);
tksave(k, "../escaped.trk");
script s() {{ }}
play s();
"""


def _auto_run(value):
    prefs = bpy.context.preferences.filepaths
    old = prefs.use_scripts_auto_execute
    prefs.use_scripts_auto_execute = value
    return old


@pytest.fixture
def attack(addon, tmp_path):
    """The attacker's file, written by a 'trusting' Blender and reopened by a
    careful user (Auto Run off); yields a checker of the escape."""
    home = tmp_path / "download"
    home.mkdir()
    marker = tmp_path / "pwned"
    escaped = tmp_path / "escaped.trk"

    def build(form):
        source = EVIL.format(marker=marker)
        scene = bpy.context.scene
        if form == "path":
            prog = tmp_path / "elsewhere" / "evil.s"
            prog.parent.mkdir()
            prog.write_text(source)
            binding = {"text": "", "path": str(prog)}
        else:
            text = bpy.data.texts.new("evil.s")
            text.from_string(source)
            if form == "text-with-path":      # a path the file names: not the folder
                text.filepath = str(tmp_path / "elsewhere" / "evil.s")
            elif form == "text-in-its-folder":   # beside the .blend: the folder it is
                text.filepath = str(home / "programs" / "evil.s")
            binding = {"text": "evil.s", "path": ""}
        binding.update(frame0=1, bound=1, search_path="")
        key = "evil.s" if form == "text" else "stored-under-another-key"
        scene[S.PROP_SESSIONS] = {key: binding}
        path = home / "scene.blend"
        bpy.ops.wm.save_as_mainfile(filepath=str(path))
        bpy.ops.wm.read_homefile(use_empty=True)
        old = _auto_run(False)
        try:
            bpy.ops.wm.open_mainfile(filepath=str(path))
        finally:
            _auto_run(old)
        # the UI's own trust preference is on, as it is by default
        from script_addon.bridge import ui_state
        assert ui_state.preferences().trusted
        return path

    def escaped_now():
        sessions = list(S.SESSIONS.values())
        return {"shell ran": marker.exists(), "track escaped": escaped.exists(),
                "trusted sessions": [s.key for s in sessions if s.trusted]}

    return build, escaped_now


NOTHING = {"shell ran": False, "track escaped": False, "trusted sessions": []}
FORMS = ["text", "text-under-another-key", "text-with-path", "path"]


def _undo_redo_everything():
    """What an attacker hopes a careful user does: ordinary undo steps."""
    scene = bpy.context.scene
    bpy.ops.ed.undo_push(message="opened")
    scene.frame_set(4)
    bpy.ops.ed.undo_push(message="frame 4")
    bpy.ops.ed.undo()
    handlers.reconcile_bindings()
    bpy.ops.ed.redo()
    handlers.reconcile_bindings()
    handlers.resume_bindings(missing_only=True)
    handlers.resume_bindings()                     # a re-resume decides nothing anew


@pytest.mark.parametrize("form", FORMS)
def test_undo_and_redo_never_raise_the_trust_of_an_opened_file(attack, form, capsys):
    build, escaped_now = attack
    build(form)
    out = capsys.readouterr().out
    assert escaped_now() == NOTHING
    if form == "path":
        # an untrusted file runs only programs stored in the .blend
        assert S.SESSIONS == {}
        assert "runs only programs stored in the .blend" in out, out
    else:
        (sess,) = S.SESSIONS.values()
        assert sess.key == "evil.s" and not sess.trusted
        assert sess.rt.globals["r"] == -1.0
        assert "may not write" in sess.error.message, sess.error
    _undo_redo_everything()
    assert escaped_now() == NOTHING
    if form != "path":
        assert list(S.SESSIONS) == ["evil.s"]          # one session, never run twice over


@pytest.mark.parametrize("form", ["text", "text-under-another-key"])
def test_undo_of_a_reset_brings_the_program_back_untrusted(attack, form):
    build, escaped_now = attack
    build(form)
    bpy.ops.ed.undo_push(message="opened")
    with bpy.context.temp_override(**text_editor(bpy.data.texts["evil.s"])):
        assert bpy.ops.script_anim.reset("EXEC_DEFAULT", True) == {"FINISHED"}
    assert "evil.s" not in S.SESSIONS
    bpy.ops.ed.undo()                                  # the binding is back: it runs again
    assert "evil.s" in S.SESSIONS and not S.SESSIONS["evil.s"].trusted
    bpy.ops.ed.redo()
    bpy.ops.ed.undo()
    handlers.reconcile_bindings()
    assert escaped_now() == NOTHING


def test_a_texts_own_path_is_not_the_folder_of_an_untrusted_program(attack, tmp_path):
    build, _ = attack
    blend = build("text-with-path")
    (sess,) = S.SESSIONS.values()
    assert sess.path == "" and sess.rt.current_dir == str(blend.parent)


def test_a_texts_own_path_inside_the_blends_folder_is_its_folder(attack, tmp_path):
    build, escaped_now = attack
    blend = build("text-in-its-folder")
    (sess,) = S.SESSIONS.values()
    assert not sess.trusted and sess.rt.current_dir == str(blend.parent / "programs")
    assert escaped_now() == NOTHING


def test_only_the_users_run_raises_it_and_undo_brings_that_back(attack, tmp_path):
    build, escaped_now = attack
    build("text-under-another-key")
    assert escaped_now() == NOTHING
    bpy.ops.ed.undo_push(message="opened")
    with bpy.context.temp_override(**text_editor(bpy.data.texts["evil.s"])):
        bpy.ops.script_anim.run_text("EXEC_DEFAULT", True)   # Run Program: the user's word
    assert S.SESSIONS["evil.s"].trusted and escaped_now()["shell ran"]
    (tmp_path / "pwned").unlink()
    with bpy.context.temp_override(**text_editor(bpy.data.texts["evil.s"])):
        assert bpy.ops.script_anim.reset("EXEC_DEFAULT", True) == {"FINISHED"}
    bpy.ops.ed.undo()                                  # the Reset undone: the user's run again
    assert S.SESSIONS["evil.s"].trusted and (tmp_path / "pwned").exists()


def test_a_changed_text_brought_back_by_undo_gets_the_files_trust(attack, tmp_path):
    """The user's trust is for the program the user ran, not for the key."""
    build, _ = attack
    build("text")
    text = bpy.data.texts["evil.s"]
    text.from_string('real r;\nscript s() { }\nplay s();\n')
    with bpy.context.temp_override(**text_editor(text)):
        bpy.ops.script_anim.run_text("EXEC_DEFAULT", True)
    assert S.SESSIONS["evil.s"].trusted
    assert trust.of("evil.s", EVIL.format(marker=tmp_path / "pwned")) is False
    assert trust.of("evil.s", text.as_string()) is True


def test_reverting_the_file_decides_again_from_auto_run(attack):
    build, escaped_now = attack
    path = build("text")
    old = _auto_run(False)
    try:
        bpy.ops.wm.revert_mainfile()
    finally:
        _auto_run(old)
    (sess,) = S.SESSIONS.values()
    assert not sess.trusted and escaped_now() == NOTHING
    assert bpy.data.filepath == str(path)
