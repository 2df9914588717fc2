"""Conformance programs for SPEC §15 (time instant and rate) and §16
(send/receive with time stamps): one program per rule, with the exact output
the rule prescribes. ``tests/test_lang_time.py`` runs them in the terminal
interpreter, ``tests/test_time_blender.py`` inside Blender (forward and in
random seek orders). Not a test module itself.
"""

from __future__ import annotations

import textwrap


def _d(s):
    return textwrap.dedent(s).lstrip("\n")


# name -> (program, expected output)
RATES = {
    # §15: every instance has rate 1 when created; rate() returns its own rate,
    # setrate returns 1 (0 for an unset or stopped event)
    "rate_starts_at_one": (_d('''
        event e, none;
        script kid() { if (t >= 1) stop; }
        script top() {
            if (t == 0) {
                e = start kid();
                print("rate %g %g\\n", rate(self()), rate(e));
                print("set %g %g\\n", setrate(e, 2), setrate(none, 3));
                print("now %g\\n", rate(e));
            }
            if (t == 3) { print("stopped kid: set %g rate %g\\n", setrate(e, 5), rate(e)); stop; }
        }
        play top();
    '''), _d('''
        rate 1 1
        set 1 0
        now 2
        stopped kid: set 0 rate 2
    ''')),
    # effective rates multiply down the tree; t advances by the effective rate
    "effective_rates_multiply": (_d('''
        script leaf() { print("    leaf t=%g dt=%g\\n", t, dt()); }
        script mid() {
            on (t == 0) { start leaf(); setrate(self(), 0.5); }
            print("  mid t=%g dt=%g\\n", t, dt());
        }
        script top() {
            on (t == 0) { start mid(); setrate(self(), 0.5); }
            print("top t=%g dt=%g\\n", t, dt());
            if (frame() == 2) stop;
        }
        play top();
    '''), _d('''
        top t=0 dt=0.5
          mid t=0 dt=0.25
            leaf t=0 dt=0.25
        top t=0.5 dt=0.5
          mid t=0.25 dt=0.25
            leaf t=0.25 dt=0.25
        top t=1 dt=0.5
    ''')),
    # fractional, zero and negative rates; the rate at the end of the
    # activation is the one t advances by
    "fractional_zero_negative": (_d('''
        script s() {
            print("f=%g t=%g\\n", frame(), t);
            if (frame() == 1) setrate(self(), 0.25);
            if (frame() == 3) setrate(self(), 0);
            if (frame() == 5) setrate(self(), -1);
            if (frame() == 8) stop;
        }
        play s();
    '''), _d('''
        f=0 t=0
        f=1 t=1
        f=2 t=1.25
        f=3 t=1.5
        f=4 t=1.5
        f=5 t=1.5
        f=6 t=0.5
        f=7 t=-0.5
        f=8 t=-1.5
    ''')),
    # a time modifier: a parent whose rate slows its whole subtree; a child
    # may change its parent's rate, which its later siblings see in this cycle
    "time_modifier_and_siblings": (_d('''
        script a() {
            print("  a t=%g\\n", t);
            if (frame() == 1) setrate(parent(), 2);
        }
        script b() { print("  b t=%g dt=%g\\n", t, dt()); }
        script mod() {
            on (t == 0) { start a(); start b(); }
            print("mod t=%g\\n", t);
            if (frame() == 3) stop;
        }
        play mod();
    '''), _d('''
        mod t=0
          a t=0
          b t=0 dt=1
        mod t=1
          a t=1
          b t=1 dt=2
        mod t=2
          a t=3
          b t=3 dt=2
        mod t=4
    ''')),
    # an assigned t continues from the assigned value plus the rate
    "assigned_t_plus_rate": (_d('''
        script s() {
            on (t == 0) setrate(self(), 0.5);
            print("t=%g\\n", t);
            if (t == 1) t = 10;
            if (t > 10.6) stop;
        }
        play s();
    '''), _d('''
        t=0
        t=0.5
        t=1
        t=10.5
        t=11
    ''')),
    # self, parent, dt and frame outside a script; frame() counts cycles over
    # all plays and the statements between them, whatever the rates
    "frame_over_plays": (_d('''
        script s(real n) {
            on (t == 0) setrate(self(), 0.5);
            print("%g: frame %g t=%g\\n", n, frame(), t);
            if (t >= 0.5) stop;
        }
        print("top: frame %g dt %g self %g parent %g\\n", frame(), dt(), stopped(self()),
              stopped(parent()));
        play s(1);
        print("between: frame %g\\n", frame());
        play s(2);
        print("after: frame %g\\n", frame());
    '''), _d('''
        top: frame 0 dt 1 self 1 parent 1
        1: frame 0 t=0
        1: frame 1 t=0.5
        between: frame 2
        2: frame 2 t=0
        2: frame 3 t=0.5
        after: frame 4
    ''')),
    # fractional t samples every interpolant between keys
    "fractional_sampling": (_d('''
        track lin, spl, acc;
        tkinsert(lin, 0, 0); tkinsert(lin, 1, 10);
        tkinsert(spl, 0, 0); tkinsert(spl, 1, 1); tkinsert(spl, 2, 0);
        tkinsert(acc, 0, 0, 0, 2);
        script s() {
            on (t == 0) setrate(self(), 0.25);
            print("t=%g lin=%g spl=%.4f acc=%g dlin=%g\\n", t, linear(lin, t),
                  spline(spl, t), accmotion(acc, t), dlinear(lin, t));
            if (t >= 1) stop;
        }
        play s();
    '''), _d('''
        t=0 lin=0 spl=0.0000 acc=0 dlin=10
        t=0.25 lin=2.5 spl=0.2266 acc=0.0625 dlin=10
        t=0.5 lin=5 spl=0.5625 acc=0.25 dlin=10
        t=0.75 lin=7.5 spl=0.8672 acc=0.5625 dlin=10
        t=1 lin=10 spl=1.0000 acc=1 dlin=10
    ''')),
    # the names are not reserved: a local hides the built-in
    "names_can_be_hidden": (_d('''
        script s() real rate, dt; {
            rate = 3; dt = 4;
            print("%g %g %g\\n", rate, dt, frame());
            stop;
        }
        play s();
    '''), _d('''
        3 4 0
    ''')),
}

MESSAGES = {
    # delivered at the start of the next cycle, whether the receiver runs
    # before or after the sender; stamped with the sender's frame()
    "send_next_cycle_any_order": (_d('''
        script rx(string name) {
            while (receive("")) print("%s f=%g got %s %g from %g sent %g\\n", name, frame(),
                                      msgtag(), msgval(0), stopped(msgfrom()), msgtime());
        }
        event r1, r2;
        script tx() {
            print("tx f=%g\\n", frame());
            send(r1, "b", t); send(r2, "a", t * 10);
            if (t == 1) stop;
        }
        script main() {
            on (t == 0) { r1 = start rx("r1"); start tx(); r2 = start rx("r2"); }
            if (frame() == 3) stop;
        }
        play main();
    '''), _d('''
        tx f=0
        r1 f=1 got b 0 from 0 sent 0
        tx f=1
        r2 f=1 got a 0 from 1 sent 0
        r1 f=2 got b 1 from 1 sent 1
        r2 f=2 got a 10 from 1 sent 1
    ''')),
    # sendafter n cycles; order by delivery cycle, then by sending; tags
    "sendafter_order_and_tags": (_d('''
        script rx() {
            while (receive("x")) print("f=%g x %g (sent %g)\\n", frame(), msgval(0), msgtime());
            if (frame() == 4) while (receive("")) print("f=%g any %s %g\\n", frame(), msgtag(),
                                                      msgval(0));
            if (frame() == 4) stop;
        }
        script tx(event e) {
            on (t == 0) {
                sendafter(e, 3, "x", 1);
                sendafter(e, 2, "x", 2);
                send(e, "y", 3);
                sendafter(e, 2, "x", 4);
                send(e, "x", 5);
            }
            on (t == 1) sendafter(e, 1, "x", 6);
        }
        script main() event r; {
            on (t == 0) { r = start rx(); start tx(r); }
            if (stopped(r)) stop;
        }
        play main();
    '''), _d('''
        f=1 x 5 (sent 0)
        f=2 x 2 (sent 0)
        f=2 x 4 (sent 0)
        f=2 x 6 (sent 1)
        f=3 x 1 (sent 0)
        f=4 any y 3
    ''')),
    # sending to unset or stopped events; the top level sends (msgfrom unset);
    # the current message stays until the next receive; no message: defaults
    "top_level_and_stopped": (_d('''
        event r, none;
        script rx() {
            print("f=%g tag '%s' count %g time %g from %g\\n", frame(), msgtag(), msgcount(),
                  msgtime(), stopped(msgfrom()));
            if (receive("go")) print("  got %g values: %g %g\\n", msgcount(), msgval(0), msgval(1));
            if (frame() == 3) stop;
        }
        script main() {
            on (t == 0) r = start rx();
            if (stopped(r)) { print("send to stopped: %g\\n", send(r, "go")); stop; }
        }
        print("send to unset: %g\\n", send(none, "go"));
        play main();
    '''), _d('''
        send to unset: 0
        f=0 tag '' count 0 time -1 from 1
        f=1 tag '' count 0 time -1 from 1
        f=2 tag '' count 0 time -1 from 1
        f=3 tag '' count 0 time -1 from 1
        send to stopped: 0
    ''')),
}


def messages_between_plays():
    """A top-level send between two plays reaches an instance of the second
    play's tree only if it exists: the top level sends to a live root."""
    return _d('''
        event r;
        script rx() {
            on (t == 0) sendafter(self(), 2, "self", t);
            if (receive("")) print("f=%g got %s %g sent %g from %g\\n", frame(), msgtag(),
                                   msgval(0), msgtime(), stopped(msgfrom()));
            if (frame() >= 4) stop;
        }
        script later() { if (t == 0) send(r, "late", 1); if (t == 1) stop; }
        script main() { on (t == 0) { r = start rx(); start later(); } if (stopped(r)) stop; }
        play main();
    '''), _d('''
        f=1 got late 1 sent 0 from 0
        f=2 got self 0 sent 0 from 0
    ''')


ALL = dict(RATES)
ALL.update(MESSAGES)
ALL["messages_to_self"] = messages_between_plays()

#: Programs with rates and messages in flight at every cycle, for random
#: seeks inside Blender (no exact output: the terminal's is the reference).
IN_FLIGHT = _d('''
    real got;
    track ease;
    tkinsert(ease, 0, 1); tkinsert(ease, 4, 0.25); tkinsert(ease, 8, -0.5);
    tkinsert(ease, 12, 1);
    script walker(real k) {
        while (receive("")) {
            got = got + msgval(0);
            print("w%g f=%g t=%g got %s %g (%g)\\n", k, frame(), t, msgtag(), msgval(0), msgtime());
        }
        if (frame() % 3 == 0) sendafter(parent(), 1 + k, "tick", t);
        print("w%g t=%g dt=%g\\n", k, t, dt());
    }
    script modifier() event w1, w2; real n; {
        on (t == 0) { w1 = start walker(1); w2 = start walker(2); setrate(w2, -0.5); }
        setrate(self(), spline(ease, n));
        while (receive("tick")) {
            send(msgfrom(), "echo", msgval(0) * 2);
            sendafter(w1, 2, "far", frame());
        }
        n = n + 1;
        if (n == 15) stop;
    }
    play modifier();
    print("got %g\\n", got);
    play modifier();
''')
