"""Untrusted programs touch no file outside their folders (SPEC §11, docs/language.md §11).

An untrusted program reads data files only from its own folder, the --path
folders and SCRIPT_PATH, and writes only inside its own folder or the output
target the user named; anything else is a Script error naming the path, and
the file is neither read nor written. Trusted programs keep their freedom.
"""

from __future__ import annotations

import io
import os

import pytest

from script_addon.cli import main
from script_addon.errors import AccessDenied, ScriptError
from script_addon.runtime.interp import Runtime

SECRET = "root:x:0:0:SECRET-FIRST-LINE\n"


@pytest.fixture
def tree(tmp_path):
    """home/secret.trk and home/victim.txt outside; home/proj/ holds the program."""
    home = tmp_path / "home"
    proj = home / "proj"
    proj.mkdir(parents=True)
    (home / "secret.trk").write_text(SECRET)
    (home / "victim.txt").write_text("precious\n")
    (proj / "ok.trk").write_text("trk 1\n0 1\n10 2\n")
    return home, proj


def cli(tmp_path, src, *args, name="prog.s", folder=None):
    folder = folder or tmp_path
    prog = folder / name
    prog.write_text(src)
    out, err = io.StringIO(), io.StringIO()
    rc = main([*args, str(prog)], stdin=io.StringIO(""), stdout=out, stderr=err)
    return rc, out.getvalue(), err.getvalue()


@pytest.mark.parametrize("target", ["../victim.txt", "../victim", "{home}/victim.txt",
                                    "../../home/victim.txt"])
def test_untrusted_tksave_outside_its_folder_is_an_error(tree, tmp_path, target):
    home, proj = tree
    target = target.format(home=home)
    src = f'track k;\ntkinsert(k, 0, 1);\ntksave(k, "{target}");\n'
    rc, out, err = cli(tmp_path, src, "--untrusted", folder=proj)
    assert rc == 1
    assert "prog.s:3:1: error: an untrusted program may not write" in err
    assert "victim" in err and "inside its folder" in err
    assert (home / "victim.txt").read_text() == "precious\n"
    assert not (home / "victim.trk").exists()


def test_untrusted_tksave_inside_its_folder_works(tree, tmp_path):
    _, proj = tree
    (proj / "sub").mkdir()
    src = 'track k;\ntkinsert(k, 0, 1);\ntksave(k, "sub/copy");\ntksave(k, "mine");\n'
    rc, _, err = cli(tmp_path, src, "--untrusted", folder=proj)
    assert rc == 0, err
    assert (proj / "sub" / "copy.trk").is_file() and (proj / "mine.trk").is_file()


def test_trusted_tksave_may_write_anywhere_the_user_can(tree, tmp_path):
    home, proj = tree
    src = 'track k;\ntkinsert(k, 0, 1);\ntksave(k, "../written");\n'
    rc, _, err = cli(tmp_path, src, folder=proj)
    assert rc == 0, err
    assert (home / "written.trk").is_file()


@pytest.mark.parametrize("name", ["../secret", "../secret.trk", "{home}/secret.trk",
                                  "/etc/passwd"])
def test_untrusted_tkload_outside_is_an_error_without_the_files_text(tree, tmp_path, name):
    home, proj = tree
    name = name.format(home=home)
    src = f'track k;\ntkload(k, "{name}");\n'
    rc, _, err = cli(tmp_path, src, "--untrusted", folder=proj)
    assert rc == 1
    assert "prog.s:2:1: error: an untrusted program may not read" in err
    assert "SECRET" not in err and "root:" not in err


def test_untrusted_reads_its_folder_path_and_script_path(tree, tmp_path, monkeypatch):
    home, proj = tree
    lib, env = tmp_path / "lib", tmp_path / "env"
    lib.mkdir()
    env.mkdir()
    (lib / "a.trk").write_text("trk 1\n0 5\n")
    (env / "b.trk").write_text("trk 1\n0 7\n")
    monkeypatch.setenv("SCRIPT_PATH", str(env))
    src = ('track k, m, n;\ntkload(k, "ok");\ntkload(m, "a");\ntkload(n, "b");\n'
           'print("%g %g %g\\n", linear(k, 10), linear(m, 0), linear(n, 0));\n')
    rc, out, err = cli(tmp_path, src, "--untrusted", "--path", str(lib), folder=proj)
    assert rc == 0, err
    assert out == "2 5 7\n"


def test_untrusted_does_not_search_the_working_directory(tree, tmp_path, monkeypatch):
    home, proj = tree
    monkeypatch.chdir(home)                  # secret.trk is in the working directory
    rc, _, err = cli(tmp_path, 'track k;\ntkload(k, "secret");\n', "--untrusted",
                     folder=proj)
    assert rc == 1 and "not found" in err and "SECRET" not in err
    rc, _, err = cli(tmp_path, 'track k;\ntkload(k, "secret");\n', folder=proj)
    assert rc == 1 and "SECRET-FIRST-LINE" in err   # trusted: found it (and it is no .trk)


def test_symbolic_links_do_not_lead_out(tree, tmp_path):
    home, proj = tree
    os.symlink(home / "secret.trk", proj / "link.trk")
    os.symlink(home / "victim.txt", proj / "out.trk")
    os.symlink(home, proj / "up")
    for src, word in [('track k;\ntkload(k, "link");\n', "read"),
                      ('track k;\ntkload(k, "up/secret");\n', "read"),
                      ('track k;\ntkinsert(k, 0, 1);\ntksave(k, "out");\n', "write"),
                      ('track k;\ntkinsert(k, 0, 1);\ntksave(k, "up/new");\n', "write")]:
        rc, _, err = cli(tmp_path, src, "--untrusted", folder=proj)
        assert rc == 1 and f"an untrusted program may not {word}" in err, (src, err)
        assert "SECRET" not in err
    assert (home / "victim.txt").read_text() == "precious\n"
    assert not (home / "new.trk").exists()


def test_data_files_cannot_name_files_outside(tree, tmp_path):
    """A .prm naming ../x.shp and an .obj naming ../x.prm: errors at the data
    file's own line and column, and the outside file is not read."""
    home, proj = tree
    (home / "evil.shp").write_text("shp\n3 1\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n")
    (home / "evil.prm").write_text("shape evil.shp\n")
    (proj / "a.prm").write_text("# a primitive\nshape ../evil.shp\n")
    (proj / "b.obj").write_text("top:\np (../evil.prm)\n[top p]\n")
    rc, _, err = cli(tmp_path, 'ldobj("a");\n', "--untrusted", folder=proj)
    assert rc == 1 and "a.prm:2:7: error: an untrusted program may not read" in err, err
    rc, _, err = cli(tmp_path, 'ldobj("b");\n', "--untrusted", folder=proj)
    assert rc == 1 and "b.obj:2:4: error: an untrusted program may not read" in err, err
    rc, _, err = cli(tmp_path, 'ldobj("../evil");\n', "--untrusted", folder=proj)
    assert rc == 1 and "prog.s:1:1: error: an untrusted program may not read" in err, err
    rc, _, err = cli(tmp_path, 'ldobj("a");\nldobj("b");\n', folder=proj)
    assert rc == 0, err                                   # trusted: allowed


def test_display_output_outside_needs_the_user_to_name_it(tree, tmp_path):
    home, proj = tree
    src = "initdisplay();\ndisplayline(0, 0, 100, 100);\nflushdisplay();\nclosedisplay();\n"
    # named on the command line by the user: allowed, even outside the folder
    rc, _, err = cli(tmp_path, src, "--untrusted", "--display", "regis",
                     "--output", str(home / "named.rgs"), folder=proj)
    assert rc == 0, err
    assert (home / "named.rgs").read_text().startswith("\x1bP")
    # options that did not come from the user (a .blend's settings) are not granted
    rt = Runtime(out=lambda s: None, trusted=False,
                 options={"display": "regis", "output": str(home / "victim.txt")})
    rt.current_dir = str(proj)
    with pytest.raises(AccessDenied) as exc:
        rt.run_source("initdisplay();\n", str(proj / "p.s"))
    assert "may not write" in exc.value.message and "victim.txt" in exc.value.message
    assert (home / "victim.txt").read_text() == "precious\n"
    rt = Runtime(out=lambda s: None, trusted=False,
                 options={"display": "vs100", "output": str(home / "frames") + "/"})
    rt.current_dir = str(proj)
    with pytest.raises(ScriptError) as exc:
        rt.run_source("initdisplay();\nflushdisplay();\n", str(proj / "p.s"))
    assert "may not write" in exc.value.message
    assert not (home / "frames").exists()
