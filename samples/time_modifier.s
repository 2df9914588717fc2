/* time_modifier.s - a time modifier: a parent that eases its children in
 * and out (thesis sections 2.2.1 and 4.2; SPEC section 15).
 *
 * Time modifiers "would be intermediate elements between event levels that
 * would alter the incoming time rates for the downstream levels" (thesis
 * section 2.2.1). The script
 * `modifier` is such an element: every frame it sets its own rate from a
 * spline track, `speed`, with setrate(self(), ...). Its rate multiplies the
 * rates of its children, so the two balls it starts, each of which only
 * knows its own clock t (one orbits the centre, the other bobs along a
 * linear track), start at rest, ease in to full speed, hold it, ease out
 * to a stop, then run backward for a while and ease to a stop again, all
 * without any change to their own code. Their t is a real: with the rate
 * below 1 they sample their motion between whole frames. Every 12 frames
 * the program prints the frame, the modifier's rate and t, and the t of
 * its children as they last ran (in the frame before).
 *
 * Run:  python -m script_addon samples/time_modifier.s
 *
 * Differences from the thesis text, and why: the thesis has no such example
 * (time modifiers are among the features its chapter 4.2 plans); the program
 * is new. The speed track's plateau keys have tension 1, so that the
 * Kochanek-Bartels spline eases into them without overshooting.
 */

track speed;            /* the modifier's rate over the frames: key, rate, tension */
track bob;              /* the second ball's height over its own time */
real ot, bt;            /* the children's clocks, as they last ran */

script orbit(string obj; real radius, w;)
{
        setobj(obj, "pxyz", radius * cos(w * t), radius * sin(w * t), 0);
        ot = t;
}

script bobbing(string obj;)
{
        setobj(obj, "pxyz", 0, 0, linear(bob, fmod(t, tklast(bob))));
        setobj(obj, "rz", t * 0.1);
        bt = t;
}

script modifier(real frames;)
{
        on (t == 0) {
                start orbit("ball", 8, 0.1);
                start bobbing("ball2");
        }
        setrate(self(), spline(speed, frame()));
        if (frame() % 12 == 0)
                print("frame %3g  rate %6.3f  t %7.3f  children's t %7.3f %7.3f\n",
                      frame(), rate(self()), t, ot, bt);
        if (frame() == frames) stop;
}

tkinsert(speed, 0, 0, 0);
tkinsert(speed, 24, 1, 1);      /* eased in */
tkinsert(speed, 60, 1, 1);      /* full speed */
tkinsert(speed, 84, 0, 1);      /* eased out to a stop */
tkinsert(speed, 100, -1, 1);    /* backward */
tkinsert(speed, 120, 0, 0);     /* and to rest again */
tkinsert(bob, 0, 0);
tkinsert(bob, 10, 4);
tkinsert(bob, 20, 0);

ldobj("data/ball");
cpyobj("ball", "ball2");
setobj("ball2", "color", 0.2, 0.4, 0.9);
play modifier(120);
print("the orbiting ball went %.3f turns\n", ot * 0.1 / (2 * PI));
