/* dm.s - demo script, bouncing ball & arm: the animation of the thesis's
 * Figure 3-1 (section 3.4, "the last example").
 *
 * "The arm grasps the ball, lifts it up, and throws it against one of the
 * room's walls. The ball hits the wall and bounces back successively until it
 * stops by itself." The arm's hand closes on the ball's surface, lifts it and
 * throws it against the far wall (x = -20, in the camera's view); the ball
 * bounces back, and on the floor again and again, until it comes to rest;
 * then the demo stops by itself. The script launch guides the picking and
 * throwing: the held ball's centre follows one three-dimensional spline track
 * (lx, ly, lz: lx.trk, ly.trk, lz.trk in this folder), the hand one radius
 * before it, so editing that path changes the whole action consistently. Its
 * last marks also give the throw: the ball leaves the hand at the release
 * mark with the velocity of the step from the mark before it. The ball's
 * elasticity, the floor's friction, the gravity and when the ball is at rest
 * are the globals below. Every frame the scene is drawn through the Script camera:
 * run with --display regis --output out/dm.rgs (a VT125 ReGIS file) or
 * --display vs100 --output out/vs100/ (XBM frames).
 *
 * Run:  python -m script_addon samples/dm.s [--display regis --output out/dm.rgs]
 *
 * Script has no include, so this file holds the three pieces the thesis
 * combines: the arm manipulator of example 7 (ex7_arm.s), the bouncing ball
 * of example 6 (ex6_bounce.s) and the demo proper. Unlike ex6_bounce.s it
 * needs no user Python built-ins: the ball's collisions with the room are
 * objcollision against the room object itself (its walls' and floor's
 * polygons), and the bounce is computed here in Script. So dm.s runs
 * untrusted, and a saved .blend resumes it without Auto Run.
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
 * - Gravity, elasticity, friction and rest are explicit globals with
 *   initialisers (an extension). inittraj takes the gravity from the global
 *   instead of its own constant -0.98: at Blender's 24 frames per second the
 *   thesis's value (units per time unit squared, a time unit being a frame)
 *   lets the ball fall across the 20-unit room in 6 frames, too fast to
 *   follow, so the demo uses -0.17 (earth's gravity if a unit is 10 cm); set
 *   gravity = -0.98 for the thesis's value. The thesis's value could be kept
 *   by playing bounce at a slower rate (SPEC section 15, time instant and
 *   rate), which this version of the language does not have yet.
 * - The hand closes on the ball's surface, not on its centre (grasp): the
 *   arm reaches the ball's centre with link2 longer by the radius, which the
 *   ball's .prm gives as its free attribute 'radius' (objattr).
 * - bounce does not attachobj(env, obj): objcollision tests every polygon
 *   under env, and the ball's own would be among them. The ball stays in the
 *   scene group, whose coordinates are the room's.
 * - The thesis's ball "stops by itself"; how is not shown. Here bounce
 *   multiplies the velocity by the elasticity at each bounce, and at a floor
 *   bounce the speed along the floor by the friction; when the ball leaves
 *   the floor slower than restspeed it comes to rest there. demo then stops
 *   once the ball has not moved for restframes frames, so a play ends
 *   without a frame limit. The friction also keeps the ball from rolling
 *   back as far as the cut-away walls: every wall it hits is in view.
 * - bounce repeats its collision test on the rest of a step after a bounce,
 *   and finds where the ball's curved path touches the wall (touchtime: the
 *   step is a piece of parabola, objcollision tests its chord), so the
 *   contact point and the velocity there are exact and the ball does not
 *   lose height at every bounce (see ex6_bounce.s); l3manipulator clamps
 *   costheta2 (see ex7_arm.s).
 */

real elasticity = 0.8;  /* speed kept at a bounce */
real gravity = -0.17;   /* units per frame squared (the thesis: -0.98) */
real restspeed = 0.1;   /* slower off the floor than this: the ball rests */
real friction = 0.7;    /* speed along the floor kept at a floor bounce */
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

/* the hand on the surface of a ball of the given radius centred at (x,y,z),
 * facing its centre: the arm reaches the centre with link2 made longer by
 * the radius (not in the thesis, whose hand holds the ball by its centre) */
function grasp(real x,y,z, r;)
{
         l2 = l2 + r; l = l1 + l2;
         movearm(x,y,z);
         l2 = l2 - r; l = l1 + l2;
}

/* ---- the bouncing ball (example 6), in Script ---------------------------- */
/* trajectory components in x, y, z: accmotion tracks, marks "key x0 v0 a" */
track px, py, pz;
real radius;                    /* the ball's: its .prm's attribute 'radius' */

function inittraj(tkptr tx,ty,tz;
                  real x,y,z,vx,vy,vz;)
{
        tkinsert(tx,0,x,vx,0.0);
        tkinsert(ty,0,y,vy,0.0);
        tkinsert(tz,0,z,vz,gravity);
}

/* the track tr starts again at key 0: position x, velocity v, acceleration a */
function retrack(tkptr tr; real x, v, a;)
{
        tkdelete(tr, tklast(tr));
        tkinsert(tr, 0, x, v, a);
}

/* the first time s in [0, dt] at which the ball on the parabola
 * p + u s + a s^2/2 touches the plane through q with normal n (the tangent
 * plane at the contact objcollision found); guess if rounding hides it */
function touchtime(real x,y,z, ux,uy,uz, ax,ay,az, nx,ny,nz, qx,qy,qz, dt, guess;)
        real qa, qb, qc, disc, q, s, s2;
{
        qa = (nx*ax + ny*ay + nz*az) / 2;       /* gap(s) = qa s^2 + qb s + qc */
        qb = nx*ux + ny*uy + nz*uz;
        qc = nx*(x-qx) + ny*(y-qy) + nz*(z-qz) - radius;
        if (qc <= 0)
                return 0;                       /* touching at the start */
        s = HUGE;
        if (fabs(qa) < 1e-300) {
                if (qb < 0)
                        s = -qc/qb;
        } else {
                disc = qb*qb - 4*qa*qc;
                if (disc >= 0) {
                        if (qb >= 0)
                                q = -0.5 * (qb + sqrt(disc));
                        else
                                q = -0.5 * (qb - sqrt(disc));
                        s2 = q/qa;
                        if (s2 >= 0 && s2 <= dt*(1+1e-9))
                                s = s2;
                        if (q != 0) {
                                s2 = qc/q;
                                if (s2 >= 0 && s2 <= dt*(1+1e-9) && s2 < s)
                                        s = s2;
                        }
                }
        }
        if (s == HUGE)
                return guess;
        return min(s, dt);
}

script bounce(string env,obj;
              real x,y,z, vx,vy,vz;)
        real x0,y0,z0,  /* current center */
             x1,y1,z1,  /* new center */
             cp,        /* intersection param */
             dt, n,     /* rest of the step, collisions in this step */
             s, ux,uy,uz, ax,ay,az, nx,ny,nz, vn;
{
        if (t==0) {
                inittraj(px,py,pz,x,y,z,vx,vy,vz);
                x0 = accmotion(px,t);
                y0 = accmotion(py,t);
                z0 = accmotion(pz,t);
        }
        x1 = accmotion(px,t);
        y1 = accmotion(py,t);
        z1 = accmotion(pz,t);
        dt = 1; n = 0;
        while (n < 8 && (x0 != x1 || y0 != y1 || z0 != z1)
               && (cp = objcollision(env, x0,y0,z0, x1,y1,z1, radius)) <= 1) {
                /* the step is a piece of parabola from centre 0 to centre 1
                 * in dt frames: where and when does it touch the wall? */
                ax = tkget(px,0,2); ay = tkget(py,0,2); az = tkget(pz,0,2);
                ux = (x1-x0)/dt - ax*dt/2;
                uy = (y1-y0)/dt - ay*dt/2;
                uz = (z1-z0)/dt - az*dt/2;
                nx = colnormalc(0); ny = colnormalc(1); nz = colnormalc(2);
                s = touchtime(x0,y0,z0, ux,uy,uz, ax,ay,az, nx,ny,nz,
                              colpointc(0), colpointc(1), colpointc(2), dt, cp*dt);
                x0 = x0 + ux*s + ax*s*s/2;      /* the contact */
                y0 = y0 + uy*s + ay*s*s/2;
                z0 = z0 + uz*s + az*s*s/2;
                ux = ux + ax*s; uy = uy + ay*s; uz = uz + az*s;
                vn = ux*nx + uy*ny + uz*nz;
                if (vn < 0) {                   /* approaching: reflect */
                        ux = ux - 2*vn*nx;
                        uy = uy - 2*vn*ny;
                        uz = uz - 2*vn*nz;
                }
                ux = ux * elasticity; uy = uy * elasticity; uz = uz * elasticity;
                if (nx*ax + ny*ay + nz*az < 0) {  /* a floor, for this gravity */
                        vn = ux*nx + uy*ny + uz*nz;
                        /* the floor's friction slows the ball along it */
                        ux = vn*nx + friction * (ux - vn*nx);
                        uy = vn*ny + friction * (uy - vn*ny);
                        uz = vn*nz + friction * (uz - vn*nz);
                        if (fabs(vn) < restspeed) {   /* too slow to bounce: rest */
                                ux = 0; uy = 0; uz = 0;
                                ax = 0; ay = 0; az = 0;
                        }
                }
                retrack(px, x0, ux, ax);
                retrack(py, y0, uy, ay);
                retrack(pz, z0, uz, az);
                dt = dt - s;                    /* what is left of the step */
                t = dt;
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
         radius = objattr("ball_body", "radius");
         grasp(0, -9, 12, radius);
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
         grasp(x,y,z, radius);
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
