"""4x4 modelling matrices with numpy, in Blender's conventions.

A node's local matrix is ``T @ R @ S`` where ``R = Rz @ Ry @ Rx`` (Euler
angles in radians, Blender's ``'XYZ'`` order: X is applied first). Points are
column vectors: ``p_world = M @ p_local``.
"""

from __future__ import annotations

import math

import numpy as np


def euler_xyz(rx: float, ry: float, rz: float) -> np.ndarray:
    """The 3x3 rotation ``Rz(rz) @ Ry(ry) @ Rx(rx)``."""
    cx, sx = math.cos(rx), math.sin(rx)
    cy, sy = math.cos(ry), math.sin(ry)
    cz, sz = math.cos(rz), math.sin(rz)
    return np.array([
        [cy * cz, sx * sy * cz - cx * sz, cx * sy * cz + sx * sz],
        [cy * sz, sx * sy * sz + cx * cz, cx * sy * sz - sx * cz],
        [-sy, sx * cy, cx * cy],
    ])


def local_matrix(loc, rot, scale) -> np.ndarray:
    """``T(loc) @ R(rot) @ S(scale)`` as a 4x4 array."""
    m = np.eye(4)
    m[:3, :3] = euler_xyz(*rot) * np.asarray(scale, dtype=float)  # R @ diag(S)
    m[:3, 3] = loc
    return m


def transform_points(matrix: np.ndarray, points: np.ndarray) -> np.ndarray:
    """Apply a 4x4 affine ``matrix`` to an (n, 3) array of points."""
    return points @ matrix[:3, :3].T + matrix[:3, 3]
