/* ball_paddle.s - two actors that coordinate by messages (thesis sections
 * 2.2.1 and 4.2, SPEC section 16: "a send/receive convention with time
 * stamps").
 *
 * A ball hops around the room of the demo; a paddle on the floor catches
 * it. Neither reads the other's variables: at every take-off the ball
 * decides where it will land and when, and tells the paddle with
 * send(paddle, "land", x, y, frame); it also posts itself an "impact"
 * notice for the paddle, delivered the frame it lands, with
 * sendafter(paddle, d, "impact", hop). The paddle handles its messages
 * with while (receive("")): on "land" it slides from where it is to the
 * landing point so that it arrives exactly in the landing frame (it learns
 * of the plan one frame after it was made: a message is delivered at the
 * start of the next cycle, and msgtime() says when it was sent); on
 * "impact" it flashes; on "done" it stops. The ball checks that the paddle
 * is under it when it lands (getobj), counts the catches, and after its
 * last hop sends "done".
 *
 * Run:  python -m script_addon samples/ball_paddle.s
 *
 * Differences from the thesis text, and why: the thesis has no such example
 * (send/receive is among the features its chapter 4.2 plans); the program
 * is new. The ball's flight is the exact parabola of its take-off (per-frame
 * units, as accmotion's), so the landing the ball announces is where it
 * lands.
 */

real g = -0.05;         /* gravity, units per frame squared */
real zland;             /* the ball's centre when it rests on the paddle */
real catches, misses;

script paddle()
        real x, y, tx, ty, due, flash;
{
        while (receive("")) {
                if (msgtag() == "land") {
                        tx = msgval(0); ty = msgval(1); due = msgval(2);
                        print("  paddle, frame %g: (%.2f, %.2f) at frame %g, sent at %g\n",
                              frame(), tx, ty, due, msgtime());
                }
                if (msgtag() == "impact") {
                        flash = frame() + 3;
                        setobj("paddle", "color", 1, 0.8, 0.2);
                }
                if (msgtag() == "done") {
                        print("  paddle, frame %g: done\n", frame());
                        stop;
                }
        }
        if (frame() <= due) {           /* the rest of the way, in equal steps */
                x = x + (tx - x) / (due - frame() + 1);
                y = y + (ty - y) / (due - frame() + 1);
        }
        if (frame() == flash)
                setobj("paddle", "color", 0.3, 0.3, 0.35);
        setobj("paddle", "pxyz", x, y, -9.75);
}

script ball(event pad; real hops;)
        real x0, y0, vx, vy, vz, l, d, k, s;
{
        s = frame() - l;                        /* time in the air */
        setobj("ball", "pxyz", x0 + vx * s, y0 + vy * s, zland + vz * s + g * s * s / 2);
        if (t == 0 || s == d) {                 /* on the ground: where next */
                if (t > 0) {
                        x0 = x0 + vx * d; y0 = y0 + vy * d;
                        if (fabs(getobj("paddle", "px") - x0) < 2.5 &&
                            fabs(getobj("paddle", "py") - y0) < 2.5)
                                catches++;
                        else
                                misses++;
                }
                if (k == hops) {
                        send(pad, "done");
                        stop;
                }
                k++;
                d = 20 + 10 * (k % 3);          /* frames in the air */
                vx = (14 * sin(k * 2.1) - x0) / d;
                vy = (12 * cos(k * 1.3) - y0) / d;
                vz = -g * d / 2;                /* back at zland after d frames */
                l = frame();
                send(pad, "land", x0 + vx * d, y0 + vy * d, l + d);
                sendafter(pad, d, "impact", k);
                print("ball, frame %g: hop %g, landing at (%.2f, %.2f) at frame %g\n",
                      frame(), k, x0 + vx * d, y0 + vy * d, l + d);
        }
}

script game()
        event p, b;
{
        on (t == 0) {
                p = start paddle();
                b = start ball(p, 8);
        }
        if (stopped(p) && stopped(b))
                stop;
}

ldobj("data/room");
setobj("room_wall_xp", "visible", 0);   /* cut-away view */
setobj("room_wall_yp", "visible", 0);
ldobj("data/ball");
ldobj("data/floor");
cpyobj("floor", "paddle");
delobj("floor");
setobj("paddle", "sxyz", 5, 5, 0.5);    /* its top is at z = -9.5 */
setobj("paddle", "color", 0.3, 0.3, 0.35);
setobj("paddle", "pxyz", 0, 0, -9.75);
zland = -9.5 + objattr("ball_body", "radius");
setobj("ball", "pxyz", 0, 0, zland);
play game();
print("%g catches, %g misses\n", catches, misses);
