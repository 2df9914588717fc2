"""User Python built-ins of the samples: ``collision`` and ``newtraj``.

The thesis wrote these two for its bouncing ball (example 6 and the demo
``dm.s``) in C, "for efficiency reasons": the third level of the system, below
Script programs and scripts. Here they are Python, loaded because this file is
``script_builtins.py`` in the programs' folder (trusted runs only; see
``script_addon/runtime/userlib.py`` for the convention).

The space is the room of ``data/room.obj``: the six inner planes of the cube
``-20 < x < 20``, ``-20 < y < 20``, ``-10 < z < 10`` (:data:`PLANES`, normals
pointing into the room), and the ball of ``data/ball.obj`` has radius 1
(:data:`RADIUS`). Positions are room coordinates (the bounce script attaches
the ball to the room, which sits at the origin).

``collision(x0, y0, z0, x1, y1, z1)``
    The ball moves in a straight line from centre 0 to centre 1 during one
    step. Returns the smallest fraction in [0, 1] of the step at which it
    touches one of the six planes (the pure ``pscollision`` geometry,
    ``script_addon.scene.collision``), or 1.1 if it touches none. A ball that
    does not move does not collide (a ball at rest on the floor stays there).

``newtraj(cp, tx, ty, tz, x0, y0, z0, x1, y1, z1 [, dt [, e [, vrest]]])``
    Re-seeds the three accmotion tracks (marks ``key x0 v0 a``) for the new
    trajectory that starts where the ball touches the plane ``collision``
    found at fraction ``cp``. The step took ``dt`` frames (default 1) and is
    a piece of parabola (the constant acceleration ``a`` of the tracks' last
    marks) from centre 0 to centre 1; ``collision`` tests the chord, newtraj
    finds the time at which the parabola itself touches the plane, so the
    contact point and the velocity there are exact and a perfectly elastic
    ball keeps its energy. Each track gets the single mark ``0  c  v'  a``:
    ``c`` the contact point, ``v'`` the velocity there reflected about the
    normal of the plane(s) touched and multiplied by the elasticity ``e``
    (default 1). When the plane is a floor (its normal points against the
    acceleration) and the speed off it after the bounce is below ``vrest``
    (default 0: never), the ball comes to rest: velocity and acceleration 0,
    so it stays on the floor. Returns the fraction of the step's time before
    the contact: what is left of the step is ``dt * (1 - result)``.
"""

import importlib
import math

#: The room's six inner planes ``(a, b, c, d)``, ``ax + by + cz + d = 0``,
#: normals into the room (the list in the header of data/room.obj).
PLANES = (
    (0.0, 0.0, 1.0, 10.0),      # floor   z = -10
    (0.0, 0.0, -1.0, 10.0),     # top     z =  10
    (-1.0, 0.0, 0.0, 20.0),     # wall    x =  20
    (1.0, 0.0, 0.0, 20.0),      # wall    x = -20
    (0.0, -1.0, 0.0, 20.0),     # wall    y =  20
    (0.0, 1.0, 0.0, 20.0),      # wall    y = -20
)

#: Radius of the ball (data/ball.obj: the unit sphere).
RADIUS = 1.0

#: ``collision``'s answer when no plane is touched (the thesis's value).
NO_HIT = 1.1

#: Two fractions closer than this hit "at the same time" (an edge or corner).
SAME_HIT = 1e-9


def _runtime_module(rt, name):
    """The module ``name`` (e.g. ``"scene.collision"``) of the runtime calling us.

    The runtime is the package ``script_addon`` in the terminal, but a
    subpackage of the extension inside Blender; take the one ``rt`` comes from.
    """
    base = "script_addon"
    for cls in type(rt).__mro__:
        if cls.__module__.endswith(".runtime.interp"):
            base = cls.__module__[: -len(".runtime.interp")]
            break
    return importlib.import_module(base + "." + name)


def _contact_fn(rt):
    return _runtime_module(rt, "scene.collision").sphere_plane_contact


def _error(rt, message):
    """A Script runtime error (reported at the Script call, with its position)."""
    return _runtime_module(rt, "errors").ScriptRuntimeError(message)


def _hits(rt, p0, p1):
    """``[(fraction, plane), ...]`` of every plane the ball touches in the step."""
    contact = _contact_fn(rt)
    out = []
    for plane in PLANES:
        f = contact(plane, p0, p1, RADIUS)
        if f is not None:
            out.append((f, plane))
    return out


def collision(rt, x0, y0, z0, x1, y1, z1):
    """Fraction of the step at which the ball first touches a wall of the room, or 1.1."""
    p0, p1 = (x0, y0, z0), (x1, y1, z1)
    if p0 == p1:
        return NO_HIT
    hits = _hits(rt, p0, p1)
    return min(f for f, _ in hits) if hits else NO_HIT


def _unit(plane):
    a, b, c, _ = plane
    n = math.sqrt(a * a + b * b + c * c)
    return (a / n, b / n, c / n)


def _dot(u, v):
    return u[0] * v[0] + u[1] * v[1] + u[2] * v[2]


def _accel(rt, trk):
    """The acceleration ``a`` of the last mark ``key x0 v0 a`` of ``trk``."""
    if trk is None:
        raise _error(rt, "newtraj: tkptr is not set")
    marks = trk.marks()
    if not marks:
        raise _error(rt, f"newtraj: track '{trk.name}' is empty")
    values = marks[-1][1]
    if len(values) != 3:
        raise _error(rt, f"newtraj: track '{trk.name}' needs marks 'key x0 v0 a' "
                         f"(its marks have {len(values)} values)")
    return values[2]


def _touch_time(plane, p0, v0, acc, dt, guess):
    """First time in [0, dt] at which the ball on the parabola
    ``p0 + v0*s + acc*s*s/2`` touches ``plane``; ``guess`` if rounding hides it.

    The parabola and the chord share their ends, so when the chord touches
    the plane within the step the parabola does too.
    """
    n = _unit(plane)
    d = plane[3] / math.sqrt(sum(c * c for c in plane[:3]))
    side = 1.0 if _dot(n, p0) + d >= 0.0 else -1.0
    qa = side * _dot(n, acc) / 2.0               # gap(s) = qa s^2 + qb s + qc
    qb = side * _dot(n, v0)
    qc = side * (_dot(n, p0) + d) - RADIUS
    if qc <= 0.0:
        return 0.0                                # touching at the start
    roots = []
    if abs(qa) < 1e-300:
        if qb < 0.0:
            roots = [-qc / qb]
    else:
        disc = qb * qb - 4.0 * qa * qc
        if disc >= 0.0:
            q = -0.5 * (qb + math.copysign(math.sqrt(disc), qb))
            roots = [q / qa] + ([qc / q] if q != 0.0 else [])
    roots = [s for s in roots if 0.0 <= s <= dt * (1.0 + 1e-9)]
    return min(min(roots), dt) if roots else guess


def newtraj(rt, cp, tx: "track", ty: "track", tz: "track",
            x0, y0, z0, x1, y1, z1, dt=1.0, e=1.0, vrest=0.0):
    """Start the trajectory after a bounce at fraction cp: reseed the accmotion
    tracks; returns the fraction of the step's time before the contact."""
    if not 0.0 <= cp <= 1.0:
        raise _error(rt, f"newtraj: collision fraction {cp:g} is not in [0, 1]")
    if not dt > 0.0:
        raise _error(rt, f"newtraj: step duration {dt:g} must be positive")
    tracks = (tx, ty, tz)
    acc = tuple(_accel(rt, k) for k in tracks)
    p0, p1 = (x0, y0, z0), (x1, y1, z1)
    planes = [pl for f, pl in _hits(rt, p0, p1) if abs(f - cp) <= SAME_HIT]
    if not planes:
        raise _error(rt, f"newtraj: the ball touches no wall at fraction {cp:g} "
                         f"of this step")
    # the step is a piece of parabola from p0 to p1 in dt frames
    v0 = [(p1[i] - p0[i]) / dt - acc[i] * dt / 2.0 for i in range(3)]
    times = [_touch_time(pl, p0, v0, acc, dt, cp * dt) for pl in planes]
    s = min(times)
    planes = [pl for pl, ts in zip(planes, times) if ts - s <= SAME_HIT * dt]
    point = [p0[i] + v0[i] * s + acc[i] * s * s / 2.0 for i in range(3)]
    vel = [v0[i] + acc[i] * s for i in range(3)]
    normals = [_unit(pl) for pl in planes]
    for n in normals:
        vn = _dot(vel, n)
        if vn < 0.0:                        # approaching: reflect about the normal
            vel = [vel[i] - 2.0 * vn * n[i] for i in range(3)]
    vel = [v * e for v in vel]
    floors = [n for n in normals if _dot(n, acc) < 0.0]   # floors for this gravity
    if floors and max(abs(_dot(vel, n)) for n in floors) < vrest:
        vel, acc = [0.0, 0.0, 0.0], (0.0, 0.0, 0.0)       # it rests on the floor
    for i, trk in enumerate(tracks):
        trk.replace_all([(0.0, (point[i], vel[i], acc[i]))], 3)
    return s / dt
