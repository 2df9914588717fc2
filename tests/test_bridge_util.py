"""Helpers shared by the tests of the Blender bridge (tests/test_bridge_*.py).

No tests here: ``scene_dump`` (everything a test compares to say "the scene
is exactly as it was"), ``script_state`` / ``blender_state`` (the state of a
session in the pure world and in Blender), ``run_program`` and
``run_blender`` (a fresh Python that imports bpy, optionally with the add-on
registered).
"""

from __future__ import annotations

import json
import subprocess
import sys
import textwrap

from conftest import ROOT

DATA = ROOT / "samples" / "data"

#: Code run first in a fresh Python: imports bpy and, with ``ADDON``, registers
#: the add-on (the same way the ``addon`` fixture does).
PREAMBLE = """
import json, sys
sys.path.insert(0, {tests!r})
sys.path.insert(0, {root!r})
import bpy
if {addon!r}:
    import conftest
    ADDON = conftest._import_addon()
    ADDON.register()
"""


def run_blender(code, addon=True, timeout=120, env=None):
    """Run ``code`` in a fresh Python with bpy; returns its stdout. The code
    reports results by printing ``RESULT <json>`` lines: returns the list of
    decoded results."""
    src = PREAMBLE.format(tests=str(ROOT / "tests"), root=str(ROOT), addon=addon)
    src += textwrap.dedent(code)
    proc = subprocess.run([sys.executable, "-c", src], cwd=str(ROOT), capture_output=True,
                          text=True, timeout=timeout, env=env)
    if proc.returncode != 0:
        raise AssertionError(f"subprocess failed ({proc.returncode}):\n"
                             f"{proc.stdout[-3000:]}\n{proc.stderr[-3000:]}")
    return [json.loads(line[7:]) for line in proc.stdout.splitlines()
            if line.startswith("RESULT ")]


def run_program(source, scene=None, name="prog.s", **kw):
    """Run ``source`` as the Text ``name`` in ``scene``; returns the Session."""
    import bpy

    from script_addon.bridge import session as S

    text = bpy.data.texts.get(name) or bpy.data.texts.new(name)
    text.from_string(source)
    kw.setdefault("options", {"path": [str(DATA)]})
    return S.run_text(text, scene or bpy.context.scene, **kw)


def _round(values, nd=6):
    return tuple(round(float(v), nd) + 0.0 for v in values)


def _matrix(m, nd=6):
    return tuple(_round(row, nd) for row in m)


def scene_dump():
    """Everything about the scene a Script operation could change."""
    import bpy

    from script_addon.bridge import compat

    objects = {}
    for o in bpy.data.objects:
        ad = o.animation_data
        action = ad.action if ad is not None else None
        curves = ()
        if action is not None:
            curves = tuple(sorted((fc.data_path, fc.array_index,
                                   tuple(_round(k.co) for k in fc.keyframe_points))
                                  for fc in compat.all_fcurves(action)))
        objects[o.name] = {
            "type": o.type,
            "data": o.data.name if o.data is not None else None,
            "parent": o.parent.name if o.parent is not None else None,
            "matrix_world": _matrix(o.matrix_world),
            "matrix_parent_inverse": _matrix(o.matrix_parent_inverse),
            "location": _round(o.location), "rotation_mode": o.rotation_mode,
            "rotation_euler": _round(o.rotation_euler),
            "rotation_quaternion": _round(o.rotation_quaternion),
            "scale": _round(o.scale), "color": _round(o.color),
            "hide_viewport": o.hide_viewport, "hide_render": o.hide_render,
            "props": tuple(sorted(o.keys())),
            "collections": tuple(sorted(c.name for c in o.users_collection)),
            "action": action.name if action is not None else None,
            "curves": curves,
        }
    scene = bpy.context.scene
    ad = scene.animation_data
    scene_curves = ()
    if ad is not None and ad.action is not None:      # F-curve tracks live here
        scene_curves = tuple(sorted((fc.data_path, fc.array_index,
                                     tuple(_round(k.co) for k in fc.keyframe_points))
                                    for fc in compat.all_fcurves(ad.action)))
    scene_props = {k: repr(v.to_dict() if hasattr(v, "to_dict") else v)
                   for k, v in scene.items()}
    return {
        "scene_curves": scene_curves,
        "scene_props": scene_props,
        "objects": objects,
        "collections": sorted((c.name, tuple(sorted(o.name for o in c.objects)))
                              for c in bpy.data.collections),
        "meshes": sorted(m.name for m in bpy.data.meshes),
        "materials": sorted(m.name for m in bpy.data.materials),
        "actions": sorted(a.name for a in bpy.data.actions),
        "cameras": sorted(c.name for c in bpy.data.cameras),
        "frame": bpy.context.scene.frame_current,
    }


def script_state(sess):
    """The pure state of a session: objects, globals (tracks as marks), the
    t and memory of every live instance, cycles done."""
    from script_addon.runtime.events import Instance, walk

    nodes = sorted((n.name, n.kind, n.parent.name if n.parent is not None else None,
                    n.loc, n.rot, n.scale, n.visible, n.color)
                   for n in sess.world.nodes())
    glob = {}
    for name, v in sess.rt.globals.items():
        if isinstance(v, (float, str)):
            glob[name] = v
        elif v is None:
            glob[name] = None
        elif isinstance(v, Instance):
            glob[name] = ("event", v.script.name, v.dead, v.t)
        else:
            glob[name] = ("track", tuple((k, tuple(vals)) for k, vals in v.marks()))
    insts = []
    for root in sess.rt.roots:
        for inst, depth in walk(root):
            mem = tuple(v for _, v in inst.variables() if isinstance(v, (float, str)))
            insts.append((depth, inst.script.name, inst.t, mem))
    return nodes, glob, insts, sess.done


def blender_state(sess):
    """Each Script object as Blender shows it, by Script name."""
    from script_addon.bridge.mirror import PROP_NAME

    out = []
    for node in sess.world.nodes():
        o = sess.mirror.objects[node.id]
        out.append((o[PROP_NAME], o.parent[PROP_NAME] if o.parent is not None else None,
                    _round(o.location), _round(o.rotation_euler), _round(o.scale),
                    o.hide_viewport, o.hide_render,
                    _round(o.color) if o.type == "MESH" else None))
    return sorted(out, key=lambda r: r[0])
