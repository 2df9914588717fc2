"""Saving and reopening a .blend (issue 4, point 6), under the real bpy.

The program text (a Text data-block), the timeline binding
(scene["script_sessions"], with its frame0), the objects and the tracks come
back and the binding resumes, trusted only when Auto Run Python Scripts
allows the file (untrusted: sh() does nothing and returns -1).
"""

from __future__ import annotations

import re

import bpy
import pytest

from script_addon.bridge import session as S
from script_addon.bridge.mirror import PROP_NAME
from test_bridge_util import DATA, run_program, scene_dump, script_state

pytestmark = pytest.mark.bpy

PROGRAM = """
track trk;
real seen;
tkinsert(trk, 0, 0);
tkinsert(trk, 10, 5);
ldobj("ball");
script s()
{
    setobj("ball", "px", linear(trk, t));
    on (t == 6) tkinsert(trk, 20, 25);
    seen = t;
}
play s();
"""


def _open(path):
    bpy.ops.wm.open_mainfile(filepath=str(path))
    return bpy.context.scene


def test_save_and_reopen_resumes_the_binding(addon, tmp_path, monkeypatch):
    # reopened untrusted (Auto Run is off): the data come from SCRIPT_PATH, the
    # user's own setting, not from the folder saved in the file (SPEC §11)
    monkeypatch.setenv("SCRIPT_PATH", str(DATA))
    scene = bpy.context.scene
    scene.frame_start = scene.frame_current = 3
    sess = run_program(PROGRAM)
    assert sess.frame0 == 3
    scene.frame_start = 1                      # the binding keeps its frame0
    scene.frame_set(12)                        # t == 9 ran; the track got a mark at t == 6
    state = script_state(sess)
    assert bpy.data.objects["ball"].location.x == 4.5
    binding = dict(scene[S.PROP_SESSIONS])["prog.s"]
    assert binding["text"] == "prog.s" and binding["frame0"] == 3
    dump = scene_dump()
    path = tmp_path / "saved.blend"
    bpy.ops.wm.save_as_mainfile(filepath=str(path))

    bpy.ops.wm.read_homefile(use_empty=True)   # something else in between
    assert S.SESSIONS == {} and bpy.data.objects.get("ball") is None

    scene = _open(path)
    (resumed,) = S.sessions_of(scene)
    assert resumed.key == "prog.s" and resumed.frame0 == 3 and resumed.bound
    assert bpy.data.texts["prog.s"].as_string() == PROGRAM
    assert script_state(resumed) == state      # objects, globals, tracks, instances
    assert [m for m in resumed.rt.globals["trk"].marks()] == \
        [(0.0, (0.0,)), (10.0, (5.0,)), (20.0, (25.0,))]
    assert scene_dump() == dump                # the same objects, nothing duplicated
    assert not any(re.search(r"\.\d{3}$", o.name) for o in bpy.data.objects)
    ball = bpy.data.objects["ball"]
    assert ball[PROP_NAME] == "ball" and resumed.mirror.objects[
        resumed.world.get("ball").id] == ball
    scene.frame_set(13)                        # t == 10: linear(trk, 10) == 5
    assert ball.location.x == 5.0
    scene.frame_set(18)                        # between the marks 10 and 20
    assert ball.location.x == 5.0 + 20.0 * 5 / 10
    assert resumed.rt.globals["seen"] == 15.0


def test_a_file_program_resumes_from_its_path(addon, tmp_path):
    prog = tmp_path / "mover.s"
    prog.write_text('ldobj("ball");\nscript s() { setobj("ball", "pz", t); }\nplay s();\n')
    scene = bpy.context.scene
    sess = S.run_file(str(prog), scene, options={"path": [str(DATA)]})
    assert sess.error is None, sess.error
    scene.frame_set(5)
    path = tmp_path / "file.blend"
    bpy.ops.wm.save_as_mainfile(filepath=str(path))
    prefs = bpy.context.preferences.filepaths
    old = prefs.use_scripts_auto_execute
    prefs.use_scripts_auto_execute = True     # trusted: the saved data folder is searched
    try:
        scene = _open(path)
    finally:
        prefs.use_scripts_auto_execute = old
    (resumed,) = S.sessions_of(scene)
    assert resumed.trusted
    assert resumed.path == str(prog) and resumed.error is None
    assert resumed.options["path"][0] == str(DATA)   # the binding's data search path
    assert bpy.data.objects["ball"].location.z == 4.0
    scene.frame_set(9)
    assert bpy.data.objects["ball"].location.z == 8.0
    assert len([o for o in bpy.data.objects if o.name.startswith("ball")]) == 2


def _trust_case(tmp_path, auto_run):
    marker = tmp_path / f"ran-{auto_run}"
    src = f'real r;\nr = sh("touch {marker}");\nscript s() {{ }}\nplay s();\n'
    sess = run_program(src, name="trust.s")       # run from the UI: trusted
    assert sess.trusted and sess.rt.globals["r"] == 0.0 and marker.exists()
    marker.unlink()
    path = tmp_path / f"trust-{auto_run}.blend"
    bpy.ops.wm.save_as_mainfile(filepath=str(path))
    prefs = bpy.context.preferences.filepaths
    old = prefs.use_scripts_auto_execute
    prefs.use_scripts_auto_execute = auto_run
    try:
        scene = _open(path)
    finally:
        prefs.use_scripts_auto_execute = old
    (resumed,) = S.sessions_of(scene)
    return resumed, marker


def test_reopened_untrusted_when_auto_run_is_off(addon, tmp_path):
    resumed, marker = _trust_case(tmp_path, False)
    assert not resumed.trusted
    assert resumed.rt.globals["r"] == -1.0 and not marker.exists()
    assert any("sh" in line and "untrusted" in line for line in resumed.log), list(resumed.log)


def test_reopened_trusted_when_auto_run_is_on(addon, tmp_path):
    resumed, marker = _trust_case(tmp_path, True)
    assert resumed.trusted
    assert resumed.rt.globals["r"] == 0.0 and marker.exists()


def test_a_missing_program_does_not_break_loading(addon, tmp_path, capsys):
    sess = run_program(PROGRAM, name="gone.s")
    bpy.context.scene.frame_set(4)
    bpy.data.texts.remove(bpy.data.texts["gone.s"])
    path = tmp_path / "gone.blend"
    bpy.ops.wm.save_as_mainfile(filepath=str(path))
    scene = _open(path)                           # must not raise
    assert S.sessions_of(scene) == []
    assert "cannot resume 'gone.s'" in capsys.readouterr().out
    assert bpy.data.objects["ball"].location.x == 1.5    # the objects stay as saved
    del sess


def _reopen_untrusted(path):
    prefs = bpy.context.preferences.filepaths
    old = prefs.use_scripts_auto_execute
    prefs.use_scripts_auto_execute = False
    try:
        scene = _open(path)
    finally:
        prefs.use_scripts_auto_execute = old
    (resumed,) = S.sessions_of(scene)
    assert not resumed.trusted
    return scene, resumed


def test_untrusted_file_cannot_overwrite_or_read_the_users_files(addon, tmp_path):
    """SPEC §11: a .blend opened with Auto Run off cannot write or read outside its
    folder, not with tksave, not through the display output stored in the scene, not
    through a data search path stored in the binding."""
    proj = tmp_path / "proj"
    proj.mkdir()
    victim = tmp_path / "victim.txt"
    victim.write_text("precious\n")
    secret = tmp_path / "secret.trk"
    secret.write_text("trk 1\n0 424242.125\n")      # a value no temporary path holds
    cases = {
        "save.s": f'track k;\ntkinsert(k, 0, 1);\nscript s() {{\n  on (t == 1) tksave(k, "{victim}");\n}}\n'
                  'play s();\n',
        "load.s": f'track k;\nscript s() {{\n  on (t == 1) tkload(k, "{secret}");\n}}\nplay s();\n',
        "find.s": 'track k;\nscript s() {\n  on (t == 1) tkload(k, "secret");\n}\nplay s();\n',
        "show.s": 'script s() {\n  on (t == 1) initdisplay();\n}\nplay s();\n',
    }
    for name, src in cases.items():
        scene = bpy.context.scene
        scene.script_anim.display = "REGIS" if name == "show.s" else "NONE"
        scene.script_anim.output = str(victim) if name == "show.s" else ""
        sess = run_program(src, name=name, trusted=False,
                           options={"path": [str(tmp_path)]})  # saved: outside the .blend's folder
        scene.frame_set(scene.frame_start + 3)
        if name == "save.s":   # (the run's own --path lets it read; the scene's display
            #                    settings apply when the file is reopened)
            assert "untrusted program may not write" in sess.error.message, sess.error
        path = proj / f"{name}.blend"
        bpy.ops.wm.save_as_mainfile(filepath=str(path))
        scene, resumed = _reopen_untrusted(path)
        assert str(tmp_path) not in (resumed.options.get("path") or [])
        # ... but the binding keeps it, for when the user trusts the file
        assert dict(scene[S.PROP_SESSIONS])[name]["search_path"] == str(tmp_path)
        err = resumed.error
        assert err is not None, (name, list(resumed.log))
        line = 1 + src.split("\n").index(next(x for x in src.split("\n") if "on (t" in x))
        assert err.file == name and err.line == line, (name, err.format())
        assert ("not found" if name == "find.s" else "untrusted program may not") in \
            err.message, (name, err.format())
        assert "424242" not in err.format()
        assert victim.read_text() == "precious\n"
        bpy.ops.wm.read_homefile(use_empty=True)
