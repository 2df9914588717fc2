"""What SPEC §17 puts on a mirrored Blender object besides its transform:

- the free attributes of a primitive's ``.prm`` file as custom properties
  of its object (Object properties > Custom Properties): a single number
  as a float, several numbers as a float array, anything else as the
  attribute's text. ``shape`` and ``color`` have their own meaning and are
  not copied; a name starting with ``script_`` (the add-on's own
  properties) is stored as ``prm_NAME``. They are ordinary ID properties:
  saved with the .blend, kept by baking.
- each motion bound as a Limit Location / Limit Rotation / Limit Scale
  constraint in local space (``Script Limit Location`` ...), so that a baked
  or hand-posed rig obeys it (``use_transform_limit``: the transform tools
  stop at the bounds too). A constraint of a bound that is gone is removed.

Touches bpy only through the object it is given.
"""

from __future__ import annotations

from ..formats.lexer import is_number

FIXED = ("shape", "color")
PROP_ATTRS = "script_attrs"          # the names this module wrote, to update them
KINDS = {"loc": ("LIMIT_LOCATION", "Script Limit Location"),
         "rot": ("LIMIT_ROTATION", "Script Limit Rotation"),
         "scale": ("LIMIT_SCALE", "Script Limit Scale")}


def prop_name(attr: str) -> str:
    return "prm_" + attr if attr.startswith("script_") else attr


def prop_value(values: tuple):
    if values and all(is_number(v) for v in values):
        nums = [float(v) for v in values]
        return nums[0] if len(nums) == 1 else nums
    return " ".join(values)


def apply_attributes(obj, attrs: dict):
    """Custom properties of ``obj`` for the free attributes ``attrs``."""
    wanted = {prop_name(k): prop_value(v) for k, v in attrs.items() if k not in FIXED}
    for old in list(obj.get(PROP_ATTRS, ())):
        if old not in wanted and old in obj:
            del obj[old]
    for name, value in wanted.items():
        cur = obj.get(name)
        same = (list(cur) == value) if isinstance(value, list) and cur is not None \
            and hasattr(cur, "__len__") else cur == value
        if not same:
            obj[name] = value
    if wanted or PROP_ATTRS in obj:
        obj[PROP_ATTRS] = sorted(wanted)


def apply_bounds(obj, bounds):
    """Limit constraints of ``obj`` for a node's ``bounds`` (None: none)."""
    for attr, (ctype, cname) in KINDS.items():
        lims = bounds.get(attr) if bounds else None
        con = obj.constraints.get(cname)
        if lims is None or all(lo == -float("inf") and hi == float("inf")
                               for lo, hi in lims):
            if con is not None:
                obj.constraints.remove(con)
            continue
        if con is None or con.type != ctype:
            if con is not None:
                obj.constraints.remove(con)
            con = obj.constraints.new(ctype)
            con.name = cname
        con.owner_space = "LOCAL"
        con.use_transform_limit = True
        for axis, (lo, hi) in zip("xyz", lims):
            if attr == "rot":
                on = lo != -float("inf") or hi != float("inf")
                setattr(con, f"use_limit_{axis}", on)
                if on:
                    setattr(con, f"min_{axis}", max(lo, -1e6))
                    setattr(con, f"max_{axis}", min(hi, 1e6))
                continue
            use_min, use_max = lo != -float("inf"), hi != float("inf")
            setattr(con, f"use_min_{axis}", use_min)
            setattr(con, f"use_max_{axis}", use_max)
            if use_min:
                setattr(con, f"min_{axis}", lo)
            if use_max:
                setattr(con, f"max_{axis}", hi)


def apply_node(obj, node):
    """Attributes and bounds of a World node on its Blender object."""
    apply_attributes(obj, node.attrs)
    apply_bounds(obj, node.bounds)
