"""Script: the animation language of Velho (MIT, 1985) as a Python runtime.

This package is the language runtime. Everything here except the ``bridge``
subpackage is free of ``bpy`` and runs in a plain Python; ``bridge`` is the
only code that talks to Blender.
"""

__version__ = "0.1.0"
