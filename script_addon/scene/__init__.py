"""The pure object world (no bpy): nodes (``node.py``), the world
(``model.py``), transforms, motion bounds (``bounds.py``), free attributes
(``attributes.py``), collision tests (``collision.py`` for planes,
``meshcollision.py`` for objects and spheres) and n-link inverse kinematics
(``ik.py``)."""

from .model import PARAMS, World
from .node import JOINT, PRIM, Geometry, Node, WorldEvent, WorldSnapshot
from .transforms import euler_xyz, local_matrix, transform_points

__all__ = ["JOINT", "PARAMS", "PRIM", "Geometry", "Node", "World", "WorldEvent",
           "WorldSnapshot", "euler_xyz", "local_matrix", "transform_points"]
