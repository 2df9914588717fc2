/* flock.s - a flock of balls in the room, written with the features the
 * thesis asks for in its chapter 4.2: vectors and arrays.
 *
 * Sixteen balls fly as a flock (Reynolds's boids: each one steers towards
 * the centre of its neighbours, matches their velocity, and keeps clear of
 * the ones too close), inside the room of the bouncing-ball examples, whose
 * walls turn them back. Positions and velocities are vector arrays; the
 * steering function receives them by reference (vector p[], v[]) and returns
 * a vector; the script keeps its own array of accelerations in its private
 * memory; the balls are copies of data/ball.obj named with sprintf and kept
 * in a string array.
 *
 * Run:  python -m script_addon samples/flock.s
 *
 * Differences from the thesis text, and why:
 * - Not in the thesis: its chapter 4.2 lists vectors and arrays as the
 *   language's next features, and this is the kind of program they are for
 *   (with only reals, each ball would need six variables and the steering
 *   loop could not be written at all). Written for this project.
 */

vector pos[16], vel[16];
string bird[16];
real MAXSPEED = 0.6, SEE = 8, CLOSE = 2.5;

/* the flock starts on a ring, flying round it */
function init()
    real i, a;
{
    for (i = 0; i < len(pos); i++) {
        a = 2 * PI * i / len(pos);
        pos[i] = vec(12 * cos(a), 12 * sin(a), 4 * sin(3 * a));
        vel[i] = vec(-sin(a), cos(a), 0.2 * cos(2 * a) + 0.02 * i) * 0.4;
        bird[i] = sprintf("bird%02d", i);
        cpyobj("ball", bird[i]);
        setobj(bird[i], "sxyz", vec(0.6, 0.6, 0.6));
        setobj(bird[i], "pxyz", pos[i]);
    }
}

/* the acceleration of ball i: cohesion, alignment, separation */
function steer(vector p[], v[]; real i)
    real j, n, d;
    vector centre, align, avoid, to;
{
    n = 0;
    for (j = 0; j < len(p); j++) {
        if (j == i)
            continue;
        to = p[j] - p[i];
        d = norm(to);
        if (d < SEE) {
            centre += p[j];
            align += v[j];
            n++;
            if (d < CLOSE)
                avoid -= to / (d * d + 0.01);
        }
    }
    if (n == 0)
        return -p[i] * 0.002;          /* alone: drift back to the middle */
    return (centre / n - p[i]) * 0.004 + (align / n - v[i]) * 0.05 + avoid * 0.08;
}

/* the walls of the room turn a ball back (inside: |x|, |y| < 20, |z| < 10) */
function keepin(real i)
    vector p, v;
{
    p = pos[i];
    v = vel[i];
    if (fabs(p.x) > 18) { v.x = -v.x; p.x = max(-18, min(18, p.x)); }
    if (fabs(p.y) > 18) { v.y = -v.y; p.y = max(-18, min(18, p.y)); }
    if (fabs(p.z) > 8)  { v.z = -v.z; p.z = max(-8, min(8, p.z)); }
    pos[i] = p;
    vel[i] = v;
}

function centre(vector p[])
    real i;
    vector c;
{
    for (i = 0; i < len(p); i++)
        c += p[i];
    return c / len(p);
}

function spread(vector p[])
    real i, s;
    vector c;
{
    c = centre(p);
    for (i = 0; i < len(p); i++)
        s = max(s, dist(p[i], c));
    return s;
}

script flock(real frames;)
    vector acc[16];
    real i;
{
    for (i = 0; i < len(pos); i++)
        acc[i] = steer(pos, vel, i);
    for (i = 0; i < len(pos); i++) {
        vel[i] += acc[i];
        if (norm(vel[i]) > MAXSPEED)
            vel[i] = unit(vel[i]) * MAXSPEED;
        pos[i] += vel[i];
        keepin(i);
        setobj(bird[i], "pxyz", pos[i]);
    }
    if (t % 40 == 0)
        print("t=%3g centre %.3v spread %.3g\n", t, centre(pos), spread(pos));
    if (t == frames || intr())
        stop;
}

ldobj("data/room");
ldobj("data/ball");
init();
setobj("ball", "visible", 0);          /* the model the birds were copied from */
play flock(240);
