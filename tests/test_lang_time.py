"""Time instant and rate (SPEC §15) and send/receive (SPEC §16) in the
terminal interpreter: the conformance programs of ``time_programs.py`` with
their exact output, the errors, the memory budget, property tests of rates,
and snapshots taken and restored with rates and messages in flight (the way
Blender seeks, driven here without bpy)."""

from __future__ import annotations

import random
import textwrap

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from script_addon.errors import ScriptError
from script_addon.runtime import events, timeline
from script_addon.runtime.interp import Runtime
from time_programs import ALL, IN_FLIGHT


def run(src, **kw):
    out = []
    rt = Runtime(out=out.append, budget=5.0, **kw)
    rt.run_source(textwrap.dedent(src), "t.s")
    return "".join(out), rt


def error_of(src, **kw):
    with pytest.raises(ScriptError) as e:
        run(src, **kw)
    return e.value.format()


@pytest.mark.parametrize("name", sorted(ALL))
def test_conformance_program(name):
    src, expected = ALL[name]
    assert run(src)[0] == expected


# ------------------------------------------------------------------ errors
@pytest.mark.parametrize("call, message", [
    ("setrate(self(), HUGE * 10)", "setrate: a rate must be a finite number, got inf"),
    ("rate(none)", "rate() of an unset event"),
    ("sendafter(self(), 0, \"x\")", "sendafter: the delay must be a whole number of cycles "
                                    ">= 1, got 0"),
    ("sendafter(self(), 1.5, \"x\")", "sendafter: the delay must be a whole number"),
    ("msgval(0)", "msgval(0): there is no current message"),
    ("send(self(), \"x\", 1,2,3,4,5,6,7,8,9,10,11,12,13,14,15,16,17)",
     "a message holds at most 16 values, got 17"),
])
def test_errors_are_script_errors_with_position(call, message):
    text = error_of(f"""
        event none;
        script s() {{
            {call};
            stop;
        }}
        play s();
    """)
    first, src, caret = text.split("\n")[:3]
    assert first.startswith("t.s:4:5: error: ") and message in first and "in script s, t=0" in first
    assert src.strip().startswith(call.split("(")[0]) and caret.strip() == "^"


def test_msgval_past_the_count_names_the_message():
    text = error_of("""
        script s() {
            on (t == 0) send(self(), "two", 1, 2);
            if (receive("two")) print("%g\\n", msgval(2));
            if (t == 3) stop;
        }
        play s();
    """)
    assert "msgval(2): the current message 'two' has 2 values" in text


def test_receive_only_inside_a_script():
    text = error_of('receive("x");\n')
    assert text.startswith("t.s:1:1: error: receive() can only be used inside a script")


def test_queue_bound_names_the_receiver():
    out, _ = run("""
        real i;
        script sink() { if (t == 2) stop; }
        script s() event k; {
            k = start sink();
            for (i = 0; i < 10000; i++) send(k, "m");
            print("%g sent\\n", i);
            stop;
        }
        play s();
    """)
    assert out == "10000 sent\n"
    text = error_of("""
        real i;
        script sink() { if (t == 2) stop; }
        script s() event k; {
            k = start sink();
            for (i = 0; i <= 10000; i++) sendafter(k, 5, "m");
            stop;
        }
        play s();
    """)
    assert "too many messages waiting for script sink (at most 10,000)" in text


def test_messages_are_counted_and_freed():
    src = """
        real i;
        script sink() {
            if (frame() == 2) while (receive("")) i = i + 1;
            if (frame() == 3) stop;
        }
        script s() event k; {
            on (t == 0) { k = start sink(); for (i = 0; i < 100; i++) send(k, "m", i, i); }
            if (t == 4) stop;
        }
        play s();
    """
    seen = []

    def after(rt, root, count):
        seen.append(rt.memory.events)

    _, rt = run(src, options={"after_cycle": after})
    one = seen[0] - seen[2]          # 100 messages waiting after cycle 0, none after 2
    assert one == 100 * (128 + 16 + 1)
    assert seen[1] == seen[0] and rt.memory.events == 0
    # a budget too small for the messages stops the program at the send
    text = error_of(src.replace("i < 100", "i < 9000"), options={"memory": 1_000_000})
    assert "memory budget of" in text and "a message to script sink" in text


def test_messages_die_with_their_receiver():
    src = """
        script sink() { if (t == 1) stop; }
        script s() event k; {
            on (t == 0) { k = start sink(); send(k, "a"); sendafter(k, 9, "b", 1, 2); }
            if (t == 3) { print("%g\\n", send(k, "late")); stop; }
        }
        play s();
    """
    seen = []
    out, rt = run(src, options={"after_cycle": lambda rt, root, n: seen.append(
        (rt.memory.events, events.held_bytes(root)))})
    assert out == "0\n"
    assert seen[0][0] == seen[0][1] and seen[1][0] == seen[1][1] < seen[0][0]


# ------------------------------------------------------------- properties
def _subtree_t(r, n):
    """t of a time modifier played at rate r for n cycles, and of its grandchild."""
    _, rt = run(f"""
        event m, leafe;
        script leaf() {{ }}
        script mid() {{ on (t == 0) leafe = start leaf(); }}
        script mod(real r) {{
            on (t == 0) {{ setrate(self(), r); start mid(); }}
            if (frame() == {n}) stop;
        }}
        script starter(real r) {{ on (t == 0) m = start mod(r); if (stopped(m)) stop; }}
        play starter({r!r});
    """)
    return rt.G["v_m"].t, rt.G["v_leafe"].t


@settings(max_examples=30, deadline=None)
@given(st.integers(-3, 3), st.integers(1, 24))
def test_rate_r_for_n_cycles_is_rate_1_for_rn_cycles(k, m):
    r = 2.0 ** k
    n = m * (2 ** max(0, -k))         # so that r * n is a whole number of cycles
    # the modifier and its grandchild ran n activations at effective rate r:
    # they stand where r*n activations at rate 1 take them
    assert _subtree_t(r, n) == _subtree_t(1.0, int(r * n)) == (r * n, r * n)


# ---------------------------------------------- snapshots (Blender's seeks)
class Timeline:
    """The program on a timeline, the way bridge/session.py drives it: one
    cycle per frame, a snapshot every ``every`` cycles, seeks by restoring."""

    def __init__(self, src, every=3):
        self.out = []
        rt = self.rt = Runtime(out=self._write, budget=5.0)
        rt.suspend_plays = True
        self.muted = False
        rt.run_source(src, "prog.s")
        self.done, self.high, self.every = 0, 0, every
        self.snaps = {0: rt.snapshot()}

    def _write(self, text):
        if not self.muted:
            self.out.append(text)

    def seek(self, n):
        rt = self.rt
        if n < self.done:
            k = max(c for c in self.snaps if c <= n)
            rt.restore(self.snaps[k])
            self.done = k
        while self.done < n and not timeline.finished(rt.tops):
            self.muted = self.done < self.high
            rt.call_guarded(timeline.cycle, list(rt.tops), events.activate)
            rt.clock.frame += 1
            self.done += 1
            self.high = max(self.high, self.done)
            if self.done % self.every == 0:
                self.snaps.setdefault(self.done, rt.snapshot())
        self.muted = False
        return self.state()

    def state(self):
        rows = []
        for root in self.rt.roots:
            for inst, depth in events.walk(root):
                box = [(m.due, m.tag, m.vals, m.stamp) for m in inst.inbox or ()]
                cur = inst.msg and (inst.msg.tag, inst.msg.vals, inst.msg.stamp)
                rows.append((depth, inst.script.name, inst.t, inst.rate, inst.eff, box, cur))
        glob = {k: v.marks() if hasattr(v, "marks") else v for k, v in self.rt.globals.items()}
        return self.rt.clock.frame, self.rt.clock.rate, rows, glob


def test_top_level_send_to_a_running_instance_is_delivered_next_cycle():
    tl = Timeline("""
        event r;
        script rx() {
            if (receive("go")) print("f=%g got %g %g sent %g from %g\\n", frame(), msgval(0),
                                     msgval(1), msgtime(), stopped(msgfrom()));
            if (frame() == 4) stop;
        }
        script main() { on (t == 0) r = start rx(); if (stopped(r)) stop; }
        play main();
    """)
    tl.seek(2)
    # a statement run while the play runs (Blender's console): stamped frame() = 2
    tl.rt.run_source('print("sent %g\\n", send(r, "go", 7, 8));', "console.s")
    tl.seek(6)
    assert "".join(tl.out) == "sent 1\nf=3 got 7 8 sent 2 from 1\n"


@pytest.mark.parametrize("every", [1, 3, 5])
def test_random_seeks_with_rates_and_messages_match_a_straight_play(every):
    straight = Timeline(IN_FLIGHT, every=1000)
    states = [straight.state()]
    for n in range(1, 40):
        states.append(straight.seek(n))
    output = "".join(straight.out)
    assert "got far" in output and "got echo" in output and "dt=-0.5" in output
    tl = Timeline(IN_FLIGHT, every=every)
    rng = random.Random(every)
    for _ in range(60):
        n = rng.randrange(0, 40)
        assert tl.seek(n) == states[n], n
    tl.seek(39)
    assert "".join(tl.out) == output             # each cycle printed once, in order


def test_program_rate_multiplies_every_root():
    tl = Timeline("""
        script s(real k) {
            print("%g t=%g dt=%g\\n", k, t, dt());
            if (t >= 2) stop;
        }
        play s(1);
        play s(2);
    """)
    tl.seek(1)
    tl.rt.clock.set_program_rate(0.5, tl.rt.roots)
    tl.seek(20)
    assert "".join(tl.out) == textwrap.dedent("""\
        1 t=0 dt=1
        1 t=1 dt=0.5
        1 t=1.5 dt=0.5
        1 t=2 dt=0.5
        2 t=0 dt=0.5
        2 t=0.5 dt=0.5
        2 t=1 dt=0.5
        2 t=1.5 dt=0.5
        2 t=2 dt=0.5
    """)
    # the program rate is part of the snapshot: a seek back restores it
    tl.seek(0)
    assert tl.rt.clock.rate == 1.0
