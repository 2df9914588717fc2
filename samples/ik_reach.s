/* ik_reach.s - a rig with motion constraints driven by ikchain (SPEC
 * section 17, the thesis's section 4.2: "inverse kinematics of n-link
 * manipulators using pseudo-inverse Jacobian methods").
 *
 * The arm of examples 7 and 8 as a rig (data/arm_ik.obj): its file bounds the
 * joints, so that only the base's z axis and the shoulder's and elbow's y
 * axes turn, the elbow one way only. A small ball, the target, flies round
 * the arm on a Lissajous path that now and then leaves the arm's reach; each
 * frame ikchain turns the free axes (damped least squares, within the
 * bounds) so that the hand reaches the target, or, when it is out of reach,
 * points at it. The distance left is kept in 'miss'. Not in the thesis,
 * which names the method only.
 *
 * Run:  python -m script_addon samples/ik_reach.s
 *
 * Differences from the thesis text, and why: the thesis has no such example
 * (its section 4.2 announces the method as being developed); the program is
 * new, written with the built-in ikchain of SPEC section 17. The arm is the
 * thesis's, the bounds and the hand joint are arm_ik.obj's.
 */

real miss;                      /* what ikchain left, in the last frame */
real worst;                     /* the largest miss of a reachable target */
real reach = 21;                /* link1 + link2 */

function setview()
{
         initdisplay();
         initview();
         lookat(40,-30,20,0,-9,-4,0);
         perspective(0.785398, 1.33333333, 1, 1e5);
}

script follow()
         real x,y,z, d;
{
         x = 14*cos(t*0.041);
         y = -9 + 16*sin(t*0.053);
         z = -3 + 9*sin(t*0.097);
         setobj("ball", "pxyz", x, y, z);
         miss = ikchain("part0", "hand", x, y, z, 50);
         d = sqrt(x*x + (y+9)*(y+9) + (z+10)*(z+10));   /* from the shoulder */
         if (d < reach - 1e-3 && miss > worst)
                  worst = miss;
         cleardisplay();
         displayobj("arm_ik");
         displayobj("ball");
         flushdisplay();
         on (t == 480) stop;
}

ldobj("data/arm_ik");
setobj("arm_ik", "pxyz", 0, -9, -10);
ldobj("data/ball");
setobj("ball", "sxyz", 0.5, 0.5, 0.5);
setview();
play follow();
