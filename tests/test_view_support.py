"""Shared fakes for the viewing and display tests (no tests here).

``FakeRuntime`` has the attributes the viewing and display built-ins use;
``FakeWorld`` has the one method they call, ``geometry(name)``.
"""

from __future__ import annotations

import numpy as np

from script_addon.errors import ScriptRuntimeError

CUBE_VERTS = np.array([[x, y, z] for z in (-1.0, 1.0) for y in (-1.0, 1.0)
                       for x in (-1.0, 1.0)])
# counter-clockwise seen from outside
CUBE_POLYS = [(0, 2, 3, 1), (4, 5, 7, 6), (0, 1, 5, 4), (2, 6, 7, 3), (0, 4, 6, 2),
              (1, 3, 7, 5)]


def cube(center=(0.0, 0.0, 0.0), size=1.0):
    return (CUBE_VERTS * size + np.asarray(center, float), list(CUBE_POLYS),
            (1.0, 1.0, 1.0))


class FakeWorld:
    def __init__(self, objects):
        self.objects = objects   # name -> list of (verts, polys, color)

    def geometry(self, name):
        if name not in self.objects:
            raise ScriptRuntimeError(f"no object named {name!r}")
        return iter(self.objects[name])


class FakeRuntime:
    def __init__(self, options=None, world=None):
        self.view = None
        self.display = None
        self.options = dict(options or {})
        self.world = world
        self.out = []

    def write(self, text):
        self.out.append(text)
