"""Core-style viewing pipeline: the synthetic camera, clipping, culling, wireframes.

- :mod:`.pipeline`   the viewing state (:class:`Viewing`) and its 4x4 matrices
- :mod:`.clip`       vectorised clipping of line segments (homogeneous and 2-D)
- :mod:`.wireframe`  object geometry -> deduplicated, culled, clipped display segments
- :mod:`.raster`     vectorised Bresenham lines for bitmap devices

No bpy, no mathutils: everything is numpy.
"""

from .pipeline import Viewing, view_of

__all__ = ["Viewing", "view_of"]
