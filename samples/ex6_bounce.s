/* ex6_bounce.s - example 6 of the thesis (section 3.4): a ball bouncing
 * inside a cubic space.
 *
 * The ball's trajectory is computed from an initial position and velocity by
 * accelerated-motion interpolation (accmotion), so gravity bends it. Before
 * each move a collision test looks for one of the six planes of the room in
 * the ball's way; at a hit, newtraj starts a new trajectory at the collision
 * point with the velocity reflected about the plane's normal. collision and
 * newtraj are user Python built-ins (script_builtins.py in this folder; the
 * thesis wrote them in C). The room and ball are data/room.obj and
 * data/ball.obj.
 *
 * Run:  python -m script_addon samples/ex6_bounce.s
 *
 * Differences from the thesis text, and why:
 * - Typos fixed (SPEC section 13): inittraj is a function (the thesis
 *   declares it as a script but calls it as a function); qr -> gr;
 *   xl/yl/zl -> x1/y1/z1; py.t -> py,t; the stray {} after the collision
 *   if; set( -> setobj(.
 * - bounce does not ldobj(env); ldobj(obj): the samples keep their data in
 *   data/, so a file name ("data/room") is no longer the object's name
 *   ("room"); the main program loads the two objects (in the thesis's demo
 *   these calls only found objects loadscene had already loaded).
 * - The thesis tests one collision per frame. Here the test is repeated on
 *   the rest of the step after a bounce (a while loop, at most 8 times), since
 *   near an edge or a corner of the cube that rest can cross a second plane;
 *   so the ball never enters a wall. dt is what is left of the frame, and t
 *   is set to it (the thesis's t = 1 - cp for the first hit).
 * - collision tests the straight chord of the step, as the thesis's cp
 *   suggests; newtraj then finds where the curved path itself touches the
 *   plane (see script_builtins.py) and returns the fraction of the step
 *   before that, which replaces cp in dt. Started from the chord's point the
 *   ball would lose height at every bounce, even perfectly elastic.
 * - newtraj takes the optional elasticity and resting speed that the demo
 *   uses; this example calls it without them: perfectly elastic, as in the
 *   thesis, so the ball bounces for ever.
 * - The main program (not in the thesis) loads the objects and plays a
 *   script room_show that starts bounce and stops after 240 frames.
 */

/* trajectory components in x, y, z */
track px, py, pz;

function inittraj(tkptr tx,ty,tz;
                  real x,y,z,vx,vy,vz;)
        real gr; /* gravitational constant */
{
        gr = -0.98;
        tkinsert(tx,0,x,vx,0.0);
        tkinsert(ty,0,y,vy,0.0);
        tkinsert(tz,0,z,vz,gr);
}

script bounce(string env,obj;
              real x,y,z, vx,vy,vz;)
/* parameters:
 *              environment,
 *              bouncing object,
 *              initial position, and velocity
 */
        real x0,y0,z0,  /* current center */
             x1,y1,z1,  /* new center */
             cp,        /* intersection param */
             dt, n;     /* rest of the step, collisions in this step */
{
                        /* initialization */
        if (t==0) {
                attachobj(env,obj);
                inittraj(px,py,pz,x,y,z,vx,vy,vz);
                x0 = accmotion(px,t);
                y0 = accmotion(py,t);
                z0 = accmotion(pz,t);
        }
                        /* calc new position */
        x1 = accmotion(px,t);
        y1 = accmotion(py,t);
        z1 = accmotion(pz,t);
                        /* collision test, again on the rest of the step */
        dt = 1; n = 0;
        while (n < 8 && (cp=collision(x0,y0,z0,x1,y1,z1)) < 1.1) {
                /* newtraj returns the part of the step before the bounce */
                dt = dt * (1 - newtraj(cp,px,py,pz,
                                       x0,y0,z0,x1,y1,z1,dt));
                t = dt;
                x0 = accmotion(px,0);   /* the contact point */
                y0 = accmotion(py,0);
                z0 = accmotion(pz,0);
                x1 = accmotion(px,t);
                y1 = accmotion(py,t);
                z1 = accmotion(pz,t);
                n++;
        }
                        /* move the object */
        setobj(obj, "pxyz", x1, y1, z1);
                        /* update curr position */
        x0 = x1; y0 = y1; z0 = z1;
}

/* not in the thesis: load the scene, bounce for 240 frames */
script room_show(real frames;)
{
        on (t == 0) start bounce("room", "ball", 0, 0, 0, 0.9, 0.5, 1.2);
        if (t == frames || intr()) stop;
}

ldobj("data/room");
ldobj("data/ball");
play room_show(240);
