/* ex4_cycle.s - example 4 of the thesis (section 3.4): a cycle, the one-line
 * prototype script that uses the built-in stopped to ask whether its script
 * instance has finished, and starts it again when it has.
 *
 * The cycled script is one hop of the ball along the spline track
 * ex4_hop.trk; it stops itself at the track's last key. The cycle starts a
 * new hop in the frame after the last one stopped. show plays the cycle for
 * a few hops.
 *
 * Run:  python -m script_addon samples/ex4_cycle.s
 *
 * Differences from the thesis text, and why:
 * - The thesis describes this example in words only (its code was lost in
 *   the copy); this is a program written to that description: the one line
 *   is the script cycle. hop and show (not in the thesis) give it something
 *   to repeat and an end: 4 hops, or Ctrl-C.
 */

track path;             /* one hop: the ball's height */

script hop(string obj; tkptr trk;)
{
        setobj(obj, "pz", spline(trk, t));
        if (t >= tklast(trk)) stop;
}

script cycle() event e; { if (stopped(e)) e = start hop("ball", path); }

script show(real hops;)
{
        on (t == 0) start cycle();
        if (t == hops * (tklast(path) + 1) || intr()) stop;
}

tkload(path, "ex4_hop");
ldobj("data/floor");                    /* a 12 x 12 slab, top at z = 0 */
setobj("floor", "sxyz", 12, 12, 1);
setobj("floor", "pz", -0.5);
ldobj("data/ball");
play show(4);
