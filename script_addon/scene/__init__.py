"""The pure object world (no bpy): hierarchy, transforms and, in
``collision.py``, collision tests."""

from .model import (JOINT, PARAMS, PRIM, Geometry, Node, World, WorldEvent,
                    WorldSnapshot)
from .transforms import euler_xyz, local_matrix, transform_points

__all__ = ["JOINT", "PARAMS", "PRIM", "Geometry", "Node", "World", "WorldEvent",
           "WorldSnapshot", "euler_xyz", "local_matrix", "transform_points"]
