/* ex1_bounce_rotate.s - example 1 of the thesis (section 3.4): a ball rotates
 * while it bounces up and down.
 *
 * Two tracks, made with the track editor (here the files ex1_height.trk and
 * ex1_spin.trk), give the ball's height and its rotation; each drives one
 * script that sets the parameter to the track's linearly interpolated value
 * every frame (setobj changes the named parameter of the named object to
 * the value given). The main script groups the two movements: it starts them
 * together, so they run in step on the same clock, and ends when both have
 * ended.
 *
 * Run:  python -m script_addon samples/ex1_bounce_rotate.s
 *
 * Differences from the thesis text, and why:
 * - The thesis describes this example in words only (its code was lost in
 *   the copy); this is a program written to that description.
 * - The rotation is about y, the axis the demo camera and Blender's front
 *   view see best, and a floor (data/floor.prm, not in the description)
 *   gives the bounce something to bounce on.
 */

track height, spin;     /* the ball's height (pz) and rotation (ry, radians) */

script follow(string obj, param; tkptr trk;)
{
        setobj(obj, param, linear(trk, t));
        if (t >= tklast(trk)) stop;
}

script ballet()
        event up, turn;
{
        on (t == 0) {
                up = start follow("ball", "pz", height);
                turn = start follow("ball", "ry", spin);
        }
        if (t > 0 && stopped(up) && stopped(turn)) stop;
}

tkload(height, "ex1_height");
tkload(spin, "ex1_spin");
ldobj("data/floor");                    /* a unit cube: a 16 x 16 slab, top at z = 0 */
setobj("floor", "sxyz", 16, 16, 1);
setobj("floor", "pz", -0.5);
ldobj("data/ball");
play ballet();
