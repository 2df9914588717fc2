/* ex7_arm.s - example 7 of the thesis (section 3.4), "l3.s": a manipulator
 * for a 3-joint robot arm.
 *
 * l3manipulator computes the joint angles (inverse kinematics, solved
 * geometrically for this linkage) from the link lengths l1, l2 and a goal in
 * world coordinates; movearm calls it and turns the arm's joints. The arm is
 * data/arm.obj: part0 turns about z (theta0), part1 (shoulder) and part2
 * (elbow) about y (-theta1, -theta2); links of length 10 and 11.
 *
 * Run:  python -m script_addon samples/ex7_arm.s
 *
 * Differences from the thesis text, and why:
 * - Typos fixed (SPEC section 13): 13manipulator -> l3manipulator,
 *   thetal -> theta1, the link lengths "1, 11, 12" -> l, l1, l2 (the OCR
 *   read the letter l as the digit 1), the misplaced } of the reach test,
 *   the missing { of both bodies.
 * - costheta2 is clamped to [-1, 1] before acos: the thesis guards only the
 *   goals beyond reach (d > l). A goal pulled back onto the reach sphere
 *   gives costheta2 = 1 up to rounding (acos(1.0000000000000002) is a domain
 *   error), and a goal nearer to the shoulder than l2 - l1 has no solution;
 *   clamped, the arm folds and points at it.
 * - The main program (not in the thesis, which shows only the two
 *   functions) loads the arm and plays reach: the goal spirals out from
 *   the shoulder, past the arm's reach, so the hand first touches each goal
 *   and then points at the goals it cannot reach.
 */

real theta0, theta1, theta2;    /* joint angles */
real l, l1, l2;                 /* link lengths */
real ax, ay, az;                /* arm position in world coord */

function l3manipulator(real x,y,z;)
         real costheta2, d;
{
/* translate to arm coordinate frame */
         x = x - ax; y = y - ay; z = z - az;
/* calculate t0 - rotation to plane x,z */
         if (x == 0 && y == 0)
                  theta0 = 0;
         else
                  theta0 = atan2(y,x);
/* test if outside reaching area */
         if ((d=sqrt(x*x + y*y + z*z)) > l) {
                  x = (x/d) * l;
                  y = (y/d) * l;
                  z = (z/d) * l;
         }
/* calculate t1, t2 - joint angles */
         x = sqrt(x*x + y*y);
         costheta2 = (x*x + z*z - l1*l1 - l2*l2)
                                    / (2 * l1 * l2);
         costheta2 = max(-1, min(1, costheta2));   /* not in the thesis */
         theta2 = -acos(costheta2);
         theta1 = atan2(z,x) -
            atan2(l2*sin(theta2),l1+l2*cos(theta2));
}

function movearm(real x,y,z;)
{
         l3manipulator(x,y,z);
         setobj("part0","rz",theta0);
         setobj("part1","ry",-theta1);
         setobj("part2","ry",-theta2);
}

/* ---- not in the thesis: a goal that spirals out past the arm's reach ---- */
real gx, gy, gz;                /* the goal of the current frame */

script reach(real frames;)
         real r, a;
{
         r = 0.5 + 0.25 * t;    /* distance from the arm's axis */
         a = 0.15 * t;          /* turning about it */
         gx = ax + r * cos(a);
         gy = ay + r * sin(a);
         gz = az + 4 * sin(0.1 * t);
         movearm(gx, gy, gz);
         if (t == frames - 1 || intr()) stop;
}

ldobj("data/arm");
ax = 2; ay = -3; az = 1;
setobj("arm", "pxyz", ax, ay, az);
l1 = 10; l2 = 11; l = l1 + l2;
play reach(120);
