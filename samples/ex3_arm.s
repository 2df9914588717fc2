/* ex3_arm.s - example 3 of the thesis (section 3.4): a two-section
 * articulated arm performs a simple joint rotation; the parameter s controls
 * the bending speed.
 *
 * The arm is data/arm2.obj: the section "upper" stands on the base joint,
 * the joint "elbow" at its top carries the section "lower". The script bend
 * turns the elbow about y by s radians a frame until it has bent by limit.
 *
 * Run:  python -m script_addon samples/ex3_arm.s
 *
 * Differences from the thesis text, and why:
 * - The thesis describes this example in words only (its code was lost in
 *   the copy); this is a program written to that description.
 */

real s = 0.05;          /* bending speed, radians per frame */
real limit = 1.5;       /* how far the elbow bends, radians */

script bend(string joint; real s, limit;)
{
        setobj(joint, "ry", s * t);
        if (s * t >= limit) stop;
}

ldobj("data/arm2");
play bend("elbow", s, limit);
