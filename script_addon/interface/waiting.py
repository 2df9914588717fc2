"""The signal of a wait that has no answer yet (inside Blender).

In the terminal a wait (``wait_selection``, ``wait_button``, ...) reads its
answer from standard input at once. Inside Blender the answer comes later,
from a click: the UI raises :class:`WaitForInput` in the cycle that waits;
the session (script_addon/bridge/session.py) goes back to the end of the
cycle before and holds the timeline there until the user answers, then runs
the cycle again, in which the wait returns the answer.
"""

from __future__ import annotations

from ..errors import ScriptRuntimeError


class WaitForInput(ScriptRuntimeError):
    """Cycle ``cycle`` waits for input ``how`` (pick, press, value, text, point)
    of the control ``name``. Not an error: the session holds, nothing is logged."""

    def __init__(self, name, how, cycle):
        # the message shows only where no session holds (the console's top
        # level): there a wait cannot pause anything
        super().__init__(f"cannot wait for '{name}' here: a wait must be in a script "
                         "(it holds the timeline)")
        self.name = name
        self.how = how
        self.cycle = cycle
