"""``blender -c script FILE.s``: the command registered with
bpy.utils.register_cli_command (bridge/cli_command.py). The bpy module has no
command line of its own, so the tests call the registered function and check
Blender's command table through its duplicate-id warning."""

from __future__ import annotations

import bpy
import pytest

from conftest import ROOT
from script_addon.bridge import cli_command

pytestmark = pytest.mark.bpy


def test_runs_a_program_like_the_terminal_interpreter(addon, capsys):
    code = cli_command.execute([str(ROOT / "samples" / "hello.s")])
    out = capsys.readouterr()
    assert code == 0, out.err
    assert out.out.splitlines()[0] == "Script says hello; counting to 5"
    assert "t=4  t^2=16" in out.out and out.out.rstrip().endswith("done")


def test_options_and_exit_codes(addon, capsys, tmp_path):
    prog = tmp_path / "p.s"
    prog.write_text('print("%g\\n", slider("speed", 0, 10, 1));\n')
    assert cli_command.execute(["--set", "speed=3", str(prog)]) == 0
    assert capsys.readouterr().out == "3\n"
    bad = tmp_path / "bad.s"
    bad.write_text("real x;\nx = = 2;\n")
    assert cli_command.execute([str(bad)]) == 1
    err = capsys.readouterr().err
    assert f"{bad}:2:5: error:" in err and "Traceback" not in err
    assert cli_command.execute([str(tmp_path / "missing.s")]) == 2
    assert "no such file" in capsys.readouterr().err
    assert cli_command.execute(["--frames", "x", str(prog)]) == 2
    assert cli_command.execute(["--help"]) == 0
    assert "usage: script" in capsys.readouterr().out


def _registered_elsewhere(capfd):
    """Is "script" in Blender's command table? Registering it again warns then."""
    capfd.readouterr()
    handle = bpy.utils.register_cli_command(cli_command.COMMAND, lambda argv: 0)
    bpy.utils.unregister_cli_command(handle)
    out = capfd.readouterr()
    return "duplicate command" in out.out + out.err


def test_command_is_registered_while_the_addon_is(addon_module, empty_scene, capfd):
    assert not cli_command.registered()
    assert not _registered_elsewhere(capfd)
    addon_module.register()
    try:
        assert cli_command.registered()
        assert _registered_elsewhere(capfd)
    finally:
        addon_module.unregister()
    assert not cli_command.registered()
    assert not _registered_elsewhere(capfd)
