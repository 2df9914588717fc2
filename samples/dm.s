/* dm.s - demo script, bouncing ball & arm: the animation of the thesis's
 * Figure 3-1 (section 3.4, "the last example").
 *
 * The robot arm grasps the ball, lifts it up and throws it against one of the
 * room's walls. The ball hits the wall and bounces back, again and again,
 * until it comes to rest on the floor; then the demo stops by itself. The
 * script launch guides the picking and throwing: the arm's hand and the held
 * ball follow one three-dimensional spline track (lx, ly, lz: lx.trk, ly.trk,
 * lz.trk in this folder), so editing that path changes the whole action
 * consistently. Its last marks also give the throw: the ball leaves the hand
 * at the release mark with the velocity of the step from the mark before it.
 * The ball's elasticity, the gravity and when the ball is at rest are the
 * globals below. Every frame the scene is drawn through the Script camera:
 * run with --display regis --output out/dm.rgs (a VT125 ReGIS file) or
 * --display vs100 --output out/vs100/ (XBM frames).
 *
 * Run:  python -m script_addon samples/dm.s [--display regis --output out/dm.rgs]
 *
 * Script has no include, so this file holds the three pieces the thesis
 * combines: the arm manipulator of example 7 (ex7_arm.s), the bouncing ball
 * of example 6 (ex6_bounce.s) and the demo proper. The user Python built-ins
 * collision and newtraj are script_builtins.py in this folder.
 *
 * Differences from the thesis text, and why:
 * - Typos fixed (SPEC section 13): tksld -> tkload; the unclosed
 *   tkprev(lx,tklast(lx) condition of launch; "launch() script" -> script
 *   launch(); the missing { of the bodies and } of demo's second on; and in
 *   the copied pieces those of ex6_bounce.s and ex7_arm.s (see there).
 * - The objects are loaded as "data/room", "data/arm", "data/ball" (the
 *   samples' data folder; the objects are still named room, arm, ball), and
 *   bounce does not ldobj them again (see ex6_bounce.s).
 * - loadscene hides the room's two near walls (x = 20 and y = 20), which
 *   stand between the camera and the scene: a cut-away view. They still
 *   stop the ball.
 * - Gravity, elasticity and rest are explicit globals with initialisers
 *   (an extension). inittraj takes the gravity from the global instead of
 *   its own constant -0.98: at Blender's 24 frames per second the thesis's
 *   value (units per frame squared) lets the ball fall across the 20-unit
 *   room in 6 frames, too fast to follow, so the demo uses -0.17 (earth's
 *   gravity if a unit is 10 cm); set gravity = -0.98 for the thesis's value.
 * - The thesis's ball "stops by itself"; how is not shown. Here newtraj
 *   multiplies the velocity by the elasticity at each bounce, and when the
 *   ball leaves the floor slower than restspeed it comes to rest there.
 *   demo then stops once the ball has not moved for restframes frames, so a
 *   play ends without a frame limit.
 * - bounce repeats its collision test on the rest of a step after a bounce,
 *   and takes the rest of the step from newtraj, which finds where the
 *   ball's curved path touches the wall (see ex6_bounce.s); l3manipulator
 *   clamps costheta2 (see ex7_arm.s).
 */

real elasticity = 0.8;  /* speed kept at a bounce */
real gravity = -0.17;   /* units per frame squared (the thesis: -0.98) */
real restspeed = 0.1;   /* slower off the floor than this: the ball rests */
real restframes = 24;   /* frames at rest before the demo stops */

/* ---- l3.s - 3 link arm manipulating function (example 7) ---------------- */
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
         costheta2 = max(-1, min(1, costheta2));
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

/* ---- the bouncing ball (example 6) -------------------------------------- */
/* trajectory components in x, y, z */
track px, py, pz;

function inittraj(tkptr tx,ty,tz;
                  real x,y,z,vx,vy,vz;)
{
        tkinsert(tx,0,x,vx,0.0);
        tkinsert(ty,0,y,vy,0.0);
        tkinsert(tz,0,z,vz,gravity);
}

script bounce(string env,obj;
              real x,y,z, vx,vy,vz;)
        real x0,y0,z0,  /* current center */
             x1,y1,z1,  /* new center */
             cp,        /* intersection param */
             dt, n;     /* rest of the step, collisions in this step */
{
        if (t==0) {
                attachobj(env,obj);
                inittraj(px,py,pz,x,y,z,vx,vy,vz);
                x0 = accmotion(px,t);
                y0 = accmotion(py,t);
                z0 = accmotion(pz,t);
        }
        x1 = accmotion(px,t);
        y1 = accmotion(py,t);
        z1 = accmotion(pz,t);
        dt = 1; n = 0;
        while (n < 8 && (cp=collision(x0,y0,z0,x1,y1,z1)) < 1.1) {
                dt = dt * (1 - newtraj(cp,px,py,pz,
                                       x0,y0,z0,x1,y1,z1,
                                       dt, elasticity, restspeed));
                t = dt;
                x0 = accmotion(px,0);
                y0 = accmotion(py,0);
                z0 = accmotion(pz,0);
                x1 = accmotion(px,t);
                y1 = accmotion(py,t);
                z1 = accmotion(pz,t);
                n++;
        }
        setobj(obj, "pxyz", x1, y1, z1);
        x0 = x1; y0 = y1; z0 = z1;
}

/* ---- dm.s - demo script, bouncing ball & arm ----------------------------- */
track lx, ly, lz;

function loadscene()
{
         ldobj("data/room");
         ldobj("data/arm");
         ldobj("data/ball");
         groupobj("scene", "room", "arm", "ball");
         setobj("room_wall_xp", "visible", 0);  /* cut-away view */
         setobj("room_wall_yp", "visible", 0);
         setobj("arm", "pxyz", 0, -9, -10);
         ax = 0; ay = -9; az = -10;
         l1 = 10; l2 = 11; l = l1+l2;
         movearm(0, -9, 11);
         setobj("ball", "pxyz", 0, 0, -9);
}

function setview()
{
         initdisplay();
         initview();
         lookat(50,30,10,0,0,0,0);
         perspective(0.785398, 1.33333333, 1, 1e5);
}

function display(string obj;)
{
         cleardisplay();
         displayobj(obj);
         flushdisplay();
}

function loadtracks()
{
         tkload(lx,"lx");
         tkload(ly,"ly");
         tkload(lz,"lz");
         tkload(px,"px");
         tkload(py,"py");
         tkload(pz,"pz");
}

script launch()
         real x,y,z;
{
         x = spline(lx,t);
         y = spline(ly,t);
         z = spline(lz,t);
         movearm(x,y,z);
         if (t>tknext(lx,0) && t<tkprev(lx,tklast(lx)))
                  setobj("ball","pxyz",x,y,z);
         on (t == tklast(lx)) stop;
}

script demo()
         real x,y,z, vx,vy,vz,
              bx,by,bz, still;  /* the ball's last position, frames at rest */
{
         on (t == 0) {
                  setobj("ball", "pxyz", 0, 0, -9);
                  start launch();
         }
         on (t == tkprev(lx,tklast(lx))) {
                  x = tkget(lx,t,0);
                  y = tkget(ly,t,0);
                  z = tkget(lz,t,0);
                  vx = x - tkget(lx,tkprev(lx,t),0);
                  vy = y - tkget(ly,tkprev(ly,t),0);
                  vz = z - tkget(lz,tkprev(lz,t),0);
                  start bounce("room", "ball",
                               x,y,z,vx,vy,vz);
         }
         on (intr()) stop;
         display("scene");
         /* not in the thesis: stop when the ball has rested restframes frames */
         if (t > tkprev(lx,tklast(lx)) && getobj("ball","px") == bx
             && getobj("ball","py") == by && getobj("ball","pz") == bz)
                  still++;
         else
                  still = 0;
         bx = getobj("ball","px");
         by = getobj("ball","py");
         bz = getobj("ball","pz");
         if (still >= restframes) stop;
}

loadtracks();
loadscene();
setview();
play demo();
