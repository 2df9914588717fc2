"""Inverse kinematics of n-link manipulators (SPEC §17, the thesis's §4.2:
"pseudo-inverse Jacobian methods"), behind the ``ikchain`` built-in.

The chain is the joints from ``root`` down to the parent of ``effector`` (a
node inside ``root``'s structure). Its unknowns are the rotation components
(``rx ry rz``, Euler XYZ) of those joints that are not locked by their
bounds. Each step is damped least squares (Levenberg-Marquardt):

    dtheta = J^T (J J^T + lambda^2 I)^-1 e

with ``e`` the effector's origin's distance vector to the goal (world
coordinates) and ``J`` the exact Jacobian of that origin with respect to the
free angles; the angles are then clamped into their bounds. A step that does
not bring the effector closer is undone and retried with more damping; one
that does lowers the damping, so near a solution the method becomes
Gauss-Newton and converges quadratically, and towards an unreachable goal the
damping keeps the stretched chain stable, pointing at the goal. Deterministic:
the same world and goal give the same angles, bit for bit.

Pure (numpy); the angles are written with ``World.set_node``, so the world's
dirty set and the Blender mirror see them like any ``setobj``.
"""

from __future__ import annotations

import math

import numpy as np

from ..errors import ScriptRuntimeError
from .bounds import is_locked, limits
from .transforms import euler_xyz, local_matrix

_AXES = np.eye(3)


def chain_of(world, root, effector):
    """The joints from ``root`` down to ``effector``'s parent, root first."""
    top, eff = world.lookup(root), world.lookup(effector)
    path = []
    node = eff.parent
    while node is not None and node is not top:
        path.append(node)
        node = node.parent
    if node is not top:
        raise ScriptRuntimeError(f"ikchain: '{effector}' is not inside the "
                                 f"structure of '{root}'")
    path.append(top)
    return [n for n in reversed(path) if n.kind == "joint"], eff


def _free(chain):
    return [(j, k) for j, node in enumerate(chain) for k in range(3)
            if not is_locked(node.bounds, "rot", k)]


def _rot_derivatives(rot, v):
    """d(Rz Ry Rx v)/d(rx, ry, rz) as three columns."""
    rx, ry, rz = rot
    rxm = euler_xyz(rx, 0.0, 0.0)
    rym = euler_xyz(0.0, ry, 0.0)
    rzm = euler_xyz(0.0, 0.0, rz)
    a = rxm @ v
    b = rym @ a
    return (rzm @ (rym @ np.cross(_AXES[0], a)),
            rzm @ np.cross(_AXES[1], b),
            np.cross(_AXES[2], rzm @ b))


class _Chain:
    def __init__(self, world, chain, eff):
        self.chain = chain
        self.eff = eff
        top = chain[0]
        self.base = world.world_matrix(top.parent) if top.parent is not None \
            else np.eye(4)
        # the effector's origin in its parent's frame: fixed during a solve
        below = []
        node = eff
        while node is not chain[-1]:
            below.append(node)
            node = node.parent
        # nodes between chain joints that are not joints do not exist (a
        # primitive has no children), so the chain is contiguous
        self.tip = np.array([0.0, 0.0, 0.0, 1.0])
        for n in below:
            self.tip = n.local_matrix() @ self.tip

    def solve_state(self, rots):
        """(effector position, Jacobian columns for all 3 axes of every joint)."""
        mats = [self.base]
        for node, rot in zip(self.chain, rots):
            mats.append(mats[-1] @ local_matrix(node.loc, rot, node.scale))
        pos = (mats[-1] @ self.tip)[:3]
        cols = []
        h = self.tip
        hs = [None] * len(self.chain)
        for j in range(len(self.chain) - 1, -1, -1):
            hs[j] = h
            node = self.chain[j]
            h = local_matrix(node.loc, rots[j], node.scale) @ h
        for j, node in enumerate(self.chain):
            v = np.asarray(node.scale) * hs[j][:3]
            lin = mats[j][:3, :3]
            cols.append([lin @ c for c in _rot_derivatives(rots[j], v)])
        return pos, cols


def _descend(evaluate, theta, lo, hi, goal, iterations, scale):
    """Projected damped least squares from ``theta``: (theta, distance).
    ``evaluate(theta)`` is (effector position, 3 x n Jacobian)."""
    free_n = len(theta)
    pos, cols = evaluate(theta)
    err = goal - pos
    dist = float(np.linalg.norm(err))
    lam = 0.1 * scale
    for _ in range(iterations):
        if dist <= 1e-13 * scale:
            break
        jac = cols
        active = np.ones(free_n, dtype=bool)
        for _pass in range(2):   # drop the axes a bound stops (active set)
            sub = jac[:, active]
            step = np.zeros(free_n)
            step[active] = sub.T @ np.linalg.solve(sub @ sub.T + lam * lam * np.eye(3),
                                                   err)
            blocked = ((theta <= lo) & (step < 0.0)) | ((theta >= hi) & (step > 0.0))
            if not (blocked & active).any():
                break
            active &= ~blocked
        trial = np.clip(theta + step, lo, hi)
        t_pos, t_cols = evaluate(trial)
        t_err = goal - t_pos
        t_dist = float(np.linalg.norm(t_err))
        if t_dist < dist:
            moved = float(np.max(np.abs(trial - theta)))
            theta, cols, err, dist = trial, t_cols, t_err, t_dist
            lam = max(lam / 4.0, 1e-12 * scale)
            if moved < 1e-15:
                break
        else:
            lam *= 4.0
            if lam > 1e12 * scale:
                break
    return theta, dist


#: deterministic restarts tried when a solve ends farther than this from
#: the goal (relative to the chain's size): bounds make local minima
RESTARTS, RESTART_TOL = 8, 1e-9


def ikchain(world, root, effector, goal, iterations=100) -> float:
    """Turn the free axes of the chain so that the effector's origin
    approaches ``goal``; returns the remaining distance."""
    if not float(iterations).is_integer() or iterations < 0:
        raise ScriptRuntimeError(f"ikchain: iterations must be a whole number >= 0, "
                                 f"got {iterations:g}")
    goal = np.asarray(goal, dtype=float)
    if not np.all(np.isfinite(goal)):
        raise ScriptRuntimeError("ikchain: the goal must be finite")
    chain, eff = chain_of(world, root, effector)
    free = _free(chain)
    ch = _Chain(world, chain, eff)
    rots = [list(n.rot) for n in chain]
    lo = np.array([limits(chain[j].bounds, "rot", k)[0] for j, k in free])
    hi = np.array([limits(chain[j].bounds, "rot", k)[1] for j, k in free])

    def state(theta):
        rs = [list(r) for r in rots]
        for (j, k), v in zip(free, theta):
            rs[j][k] = float(v)
        return rs

    def evaluate(theta):
        pos, cols = ch.solve_state(state(theta))
        return pos, np.column_stack([cols[j][k] for j, k in free])

    if not free:
        return float(np.linalg.norm(goal - ch.solve_state(rots)[0]))
    theta = np.clip(np.array([rots[j][k] for j, k in free]), lo, hi)
    scale = max(1.0, float(np.linalg.norm(goal - ch.base[:3, 3])),
                sum(float(np.linalg.norm(n.loc)) for n in chain) + float(
                    np.linalg.norm(ch.tip[:3])))
    best, best_dist = _descend(evaluate, theta, lo, hi, goal, int(iterations), scale)
    # restarts: uniform over the bounds, a full turn where a side is open
    low = np.where(np.isfinite(lo), lo, np.minimum(-math.pi, hi))
    high = np.where(np.isfinite(hi), hi, np.maximum(math.pi, lo))
    rng = np.random.default_rng(0)
    for _ in range(RESTARTS if iterations else 0):
        if best_dist <= RESTART_TOL * scale:
            break
        cand, dist = _descend(evaluate, rng.uniform(low, high), lo, hi, goal,
                              int(iterations), scale)
        if dist < best_dist - 1e-12 * scale:
            best, best_dist = cand, dist
    for node, rot in zip(chain, state(best)):
        if tuple(rot) != node.rot:
            world.set_node(node, "rxyz", tuple(float(v) for v in rot))
    return best_dist
