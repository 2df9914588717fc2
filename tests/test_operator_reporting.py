"""operators/reporting.py: the one way an operator reports a failure, seen
through a real registered operator and ``bpy.ops`` (which raises the
reported ERROR as a RuntimeError in the bpy module)."""

from __future__ import annotations

import bpy
import pytest

from script_addon.errors import ScriptRuntimeError

pytestmark = pytest.mark.bpy


class _Refused(Exception):
    """An operator's own kind of user error."""


def _operator(attempt, work, **kw):
    class SCRIPT_ANIM_OT_reporting_probe(bpy.types.Operator):
        bl_idname = "script_anim.reporting_probe"
        bl_label = "Probe"
        done = []

        def execute(self, context):
            ok, value = attempt(self, work, 3, **kw)
            if not ok:
                return {"CANCELLED"}
            self.done.append(value)
            return {"FINISHED"}
    return SCRIPT_ANIM_OT_reporting_probe


@pytest.fixture
def probe(addon):
    registered = []

    def make(work, **kw):
        cls = _operator(addon.operators.reporting.attempt, work, **kw)
        bpy.utils.register_class(cls)
        registered.append(cls)
        return cls
    yield make
    for cls in registered:
        bpy.utils.unregister_class(cls)


def test_a_result_comes_back(probe):
    cls = probe(lambda n: n * 2)
    assert bpy.ops.script_anim.reporting_probe() == {"FINISHED"}
    assert cls.done == [6]


def test_a_script_error_is_reported_in_its_located_form(probe):
    def work(n):
        raise ScriptRuntimeError("bad value", "prog.s", 4, 2, "x = 1;")
    probe(work)
    with pytest.raises(RuntimeError, match=r"prog\.s:4:2: error: bad value") as e:
        bpy.ops.script_anim.reporting_probe()
    assert "internal error" not in str(e.value)


def test_an_operators_own_user_error_is_reported_as_is(probe):
    def work(n):
        raise _Refused("select two marks first")
    probe(work, user_errors=(_Refused,))
    with pytest.raises(RuntimeError, match="select two marks first") as e:
        bpy.ops.script_anim.reporting_probe()
    assert "internal error" not in str(e.value)


def test_anything_else_is_an_internal_error_and_nothing_is_done(probe):
    cls = probe(lambda n: n / 0)
    with pytest.raises(RuntimeError, match="Probe: internal error: ZeroDivisionError"):
        bpy.ops.script_anim.reporting_probe()
    assert cls.done == []


def test_an_undeclared_error_type_is_a_bug_of_ours(probe):
    def work(n):
        raise _Refused("no")
    cls = probe(work)                  # _Refused not declared as a user error
    with pytest.raises(RuntimeError, match="Probe: internal error: _Refused: no"):
        bpy.ops.script_anim.reporting_probe()
    assert cls.done == []
