/* ex2_roll.s - example 2 of the thesis (section 3.4): a cylinder rolls in one
 * direction, its displacement calculated from its rotation.
 *
 * One track (ex2_roll.trk) controls the cylinder's rotation directly; its
 * position follows from the rotation and the radius: rolling without
 * slipping, px = x0 + radius * angle. The cylinder is data/cylinder.obj,
 * radius 1, lying along y, so a rotation ry rolls it along +x.
 *
 * Run:  python -m script_addon samples/ex2_roll.s
 *
 * Differences from the thesis text, and why:
 * - The thesis describes this example in words only (its code was lost in
 *   the copy); this is a program written to that description.
 * - A floor (data/floor.prm) is added for the cylinder to roll on.
 */

track roll;             /* the rotation about y, radians */
real radius = 1;        /* of data/cylinder.obj */
real x0 = -9;           /* where it starts */

script rolling(string obj; tkptr trk; real r;)
        real angle;
{
        angle = linear(trk, t);
        setobj(obj, "ry", angle);
        setobj(obj, "px", x0 + r * angle);
        if (t >= tklast(trk)) stop;
}

tkload(roll, "ex2_roll");
ldobj("data/floor");                    /* a 24 x 8 slab, top at z = 0 */
setobj("floor", "sxyz", 24, 8, 1);
setobj("floor", "pz", -0.5);
ldobj("data/cylinder");
setobj("cylinder", "pxyz", x0, 0, radius);
play rolling("cylinder", roll, radius);
