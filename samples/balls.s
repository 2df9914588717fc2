/* balls.s - balls colliding with each other and with an irregular object
 * (SPEC section 17: general collision detection, sscollision and
 * objcollision; the thesis's section 4.2 asks for "collision detection
 * between objects" beyond its sphere-plane test).
 *
 * Two balls fly through the room of the demo under a weak gravity. Each
 * frame sscollision tests the two moving spheres against each other: at a
 * contact they exchange the components of their velocities along the line
 * between their centres (equal masses, perfectly elastic). Then each ball
 * moves, tested with objcollision against the room (walls and floor) and
 * against the rock, an irregular solid (data/rock.obj) on the floor: at a
 * contact its velocity is reflected about colnormal, the normal of the face,
 * edge or corner it touched, and it goes on with the rest of the step. No
 * user Python built-ins: it runs untrusted.
 *
 * Run:  python -m script_addon samples/balls.s
 *
 * Differences from the thesis text, and why: the thesis has no such example
 * (its section 4.2 lists general collision detection among the features to
 * come); the program is new. Without the language's vectors and arrays
 * (SPEC section 14) each ball is six reals, and one set of globals holds
 * the ball being moved.
 */

real g = -0.03;                 /* gravity, units per frame squared */
real r;                         /* the balls' radius (ball.prm's attribute) */
real ax, ay, az, au, av, aw;    /* ball a: centre, velocity */
real bx, by, bz, bu, bv, bw;    /* ball b */
real px, py, pz, vx, vy, vz;    /* the ball being moved */
real hits, rockhits, ballhits;  /* contacts so far: room, rock, each other */

/* the earliest contact of the current ball's step p -> q with the room or
 * the rock (the last objcollision called is the one that hit first, so that
 * colnormalc describes it); HUGE if none */
function firsthit(real qx, qy, qz;)
         real f, fr;
{
         f = objcollision("room", px,py,pz, qx,qy,qz, r);
         fr = objcollision("rock", px,py,pz, qx,qy,qz, r);
         if (fr <= 1 && fr <= f) {
                  rockhits++;
                  return fr;
         }
         if (f <= 1) {
                  hits++;
                  return objcollision("room", px,py,pz, qx,qy,qz, r);
         }
         return HUGE;
}

/* one frame of the current ball: gravity, then the step with its bounces */
function move(string obj;)
         real left, n, f, nx, ny, nz, vn;
{
         vz = vz + g;
         left = 1; n = 0;
         while (left > 0 && n < 8) {
                  f = firsthit(px + vx*left, py + vy*left, pz + vz*left);
                  if (f > 1)
                           f = 1;
                  px = px + vx*left*f; py = py + vy*left*f; pz = pz + vz*left*f;
                  if (f == 1) {
                           left = 0;
                  } else {
                           nx = colnormalc(0); ny = colnormalc(1); nz = colnormalc(2);
                           vn = vx*nx + vy*ny + vz*nz;
                           if (vn < 0) {
                                    vx = vx - 2*vn*nx;
                                    vy = vy - 2*vn*ny;
                                    vz = vz - 2*vn*nz;
                           }
                           left = left * (1 - f);
                           n++;
                  }
         }
         setobj(obj, "pxyz", px, py, pz);
}

/* the two balls meet during this frame: move both to the contact and
 * exchange their velocities along the line between the centres */
function meet()
         real f, nx, ny, nz, d, k;
{
         f = sscollision(ax,ay,az, ax+au,ay+av,az+aw, r,
                         bx,by,bz, bx+bu,by+bv,bz+bw, r);
         if (f > 1)
                  return 0;
         ax = ax + au*f; ay = ay + av*f; az = az + aw*f;
         bx = bx + bu*f; by = by + bv*f; bz = bz + bw*f;
         nx = bx - ax; ny = by - ay; nz = bz - az;
         d = sqrt(nx*nx + ny*ny + nz*nz);
         nx = nx/d; ny = ny/d; nz = nz/d;
         k = (au-bu)*nx + (av-bv)*ny + (aw-bw)*nz;   /* approaching speed */
         if (k > 0) {
                  au = au - k*nx; av = av - k*ny; aw = aw - k*nz;
                  bu = bu + k*nx; bv = bv + k*ny; bw = bw + k*nz;
                  ballhits++;
         }
         /* back to the start of the step, with the new velocities for the
          * rest of it folded into a whole step (exact at f = 0) */
         ax = ax - au*f; ay = ay - av*f; az = az - aw*f;
         bx = bx - bu*f; by = by - bv*f; bz = bz - bw*f;
}

function setview()
{
         initdisplay();
         initview();
         lookat(50,30,10,0,0,-4,0);
         perspective(0.785398, 1.33333333, 1, 1e5);
}

script balls()
{
         meet();
         px = ax; py = ay; pz = az; vx = au; vy = av; vz = aw;
         move("ball");
         ax = px; ay = py; az = pz; au = vx; av = vy; aw = vz;
         px = bx; py = by; pz = bz; vx = bu; vy = bv; vz = bw;
         move("ball2");
         bx = px; by = py; bz = pz; bu = vx; bv = vy; bw = vz;
         cleardisplay();
         displayobj("scene");
         flushdisplay();
         on (t == 600) stop;
}

ldobj("data/room");
ldobj("data/rock");
ldobj("data/ball");
cpyobj("ball", "ball2");
setobj("ball2", "color", 0.2, 0.4, 0.9);
groupobj("scene", "room", "rock", "ball", "ball2");
setobj("room_wall_xp", "visible", 0);   /* cut-away view */
setobj("room_wall_yp", "visible", 0);
r = objattr("ball_body", "radius");
ax = -12; ay = 0.6; az = 2;  au = 0.45; av = 0.02; aw = 0.1;
bx = 12;  by = -0.3; bz = 2; bu = -0.45; bv = 0.03; bw = 0.1;
setobj("ball", "pxyz", ax, ay, az);
setobj("ball2", "pxyz", bx, by, bz);
setview();
play balls();
