"""Headless rendering: ``python -m script_addon FILE.s --render DIR``.

Runs the program in Blender's ``bpy`` module on the scene's timeline (SPEC
§6: cycle n is frame 1 + n) and renders frames A..B (``--frames A:B``;
``--frames N`` is 1..N; by default the program's frames, from 1 to the frame
where its last play ends, or the scene range, 1..250, when the program is
still running after RENDER_LOOKAHEAD cycles) to ``DIR/frame_0001.png`` ... with
``--engine`` (default ``BLENDER_WORKBENCH``, object colours shown) at
640 x 480 (unless the program's Script camera sets the render size), and
writes ``DIR/motion.json``. ``--blend FILE`` also saves the scene, with the
program as a Text data-block and its binding, so the .blend resumes it when
opened with the add-on (or renders as is once baked).

The scene is Blender's factory empty scene; data files are searched for in
the program's folder, the ``--path`` folders and ``SCRIPT_PATH``. Cycle 0 is
always at the scene's ``frame_start`` (1), whatever range is rendered, so
rendering 1-5 and 6-10 in two processes gives the frames 1-10 in one gives
(render-farm chunks). If the program set no camera, one is made that frames
the bounding box of every visible primitive over the scene's whole frame
range (so every chunk gets the same camera), looking from the +x, -y, +z
side.

``motion.json``::

    {"format": "script-motion", "version": 1,
     "program": "/abs/path/prog.s", "fps": 24,
     "frame_start": A, "frame_end": B,
     "frames": [{"frame": A,
                 "objects": {"SCRIPT NAME": [[m00, m01, m02, m03], ...4 rows],
                             ...},
                 "hidden": ["SCRIPT NAME", ...],
                 "camera": [[...4 rows]] or null},
                ...]}

Matrices are ``matrix_world`` rows (world = M @ local column vector), keyed
by Script name (not the Blender name), for every object of the program that
exists at that frame, computed by the Script world (the values Blender's
matrix_world has, in double precision, and right for hidden objects too,
which Blender does not evaluate); ``hidden`` lists the objects not rendered.
``camera`` is the scene camera's matrix_world.

The program's printed output and warnings appear on the terminal as they do
without ``--render``: once each, in order (frames computed again for the
render print nothing again); a Script error is printed once. The statements
after the last play run when the program is run to its end (before the
frames are rendered, when the range is the program's own), so a display
file written with ``--display regis --output F`` equals the terminal's.

Exit status as the terminal interpreter: 0 success, 1 Script error (or a
failed render), 2 usage error.

Owns the ``--render`` mode only. It reads the option values through
:mod:`script_addon.options` and must not import ``cli`` (cli dispatches here).
"""

from __future__ import annotations

import json
import math
import os

import bpy
import numpy as np
from mathutils import Vector

from .. import bridge
from ..errors import ScriptError, UsageError
from .. import options as _options
from ..options import check_limits, parse_frames, run_options
from ..runtime.progress import TerminalBar
from . import session as S
from .handlers import on_frames_written
from .mirror import PROP_NAME

DEFAULT_ENGINE = "BLENDER_WORKBENCH"
RESOLUTION = (640, 480)
CAMERA_NAME = "Script Render Camera"


def frame_range(args, scene, sess=None):
    """(A, B) from ``--frames``, else the program's frames (``sess`` run
    ahead to its end), else the scene range; raises UsageError."""
    first, last = parse_frames(args.frames)
    if first is None and last is None:
        length = sess.run_ahead(_options.RENDER_LOOKAHEAD) if sess is not None else None
        if length is None:
            return scene.frame_start, scene.frame_end
        a = sess.frame0
        b = a + max(length, 1) - 1
        sess.invalidate(sess.cycles_for(b))    # keep no checkpoints past the render
        return a, b
    if first is None:
        if last < 1:
            raise UsageError("--frames N needs N >= 1 with --render")
        return 1, last
    return first, last


def setup_scene(scene, engine):
    """Render settings: engine, 640x480 PNG, workbench object colours."""
    r = scene.render
    try:
        r.engine = engine
    except TypeError as e:    # the message lists the engines there are
        known = str(e).split(" in ", 1)[-1]
        raise UsageError(f"unknown render engine {engine!r} (known: {known})") from None
    r.resolution_x, r.resolution_y = RESOLUTION
    r.resolution_percentage = 100
    r.image_settings.file_format = "PNG"
    r.use_file_extension = True
    shading = scene.display.shading
    shading.light = "STUDIO"
    shading.color_type = "OBJECT"


def _rows(m):
    return [[float(v) for v in row] for row in m]


def record_motion(sess, scene, a, b):
    """Per-frame matrices (see the module docstring); None on a Script error."""
    frames = []
    for f in range(a, b + 1):
        scene.frame_set(f)
        if sess.error is not None:
            return None
        objects, hidden = {}, []
        world = sess.world
        for node in world.nodes():
            obj = sess.mirror.objects.get(node.id)
            if obj is None:
                continue
            # the pure world's matrix: Blender does not evaluate hidden objects
            objects[obj.get(PROP_NAME, node.name)] = _rows(world.world_matrix(node))
            if not world.effective_visible(node):
                hidden.append(node.name)
        cam = scene.camera
        frames.append({"frame": f, "objects": objects, "hidden": sorted(hidden),
                       "camera": _rows(cam.matrix_world) if cam is not None else None})
    return frames


def scene_bounds(sess, a, b):
    """(min, max) corners of every visible primitive over frames a..b, from
    the pure world (nothing is written to Blender); None if there is none."""
    lo = [math.inf] * 3
    hi = [-math.inf] * 3
    world = sess.world
    for f in range(a, b + 1):
        if not sess.seek(f, sync=False):
            return None
        for root in world.roots():
            for node, m in world.primitives(root):
                v = node.shape.vertices
                if len(v) == 0:
                    continue
                vmin, vmax = v.min(axis=0), v.max(axis=0)
                corners = np.array([[x, y, z] for x in (vmin[0], vmax[0])
                                    for y in (vmin[1], vmax[1])
                                    for z in (vmin[2], vmax[2])])
                w = corners @ m[:3, :3].T + m[:3, 3]
                for k in range(3):
                    lo[k] = min(lo[k], float(w[:, k].min()))
                    hi[k] = max(hi[k], float(w[:, k].max()))
    if lo[0] == math.inf:
        return None
    return lo, hi


def framing_camera(scene, bounds):
    """A camera looking at ``bounds`` from the +x, -y, +z side, made the
    scene camera."""
    data = bpy.data.cameras.new(CAMERA_NAME)
    cam = bpy.data.objects.new(CAMERA_NAME, data)
    scene.collection.objects.link(cam)
    if bounds is None:
        lo, hi = (-1.0, -1.0, -1.0), (1.0, 1.0, 1.0)
    else:
        lo, hi = bounds
    center = Vector([(lo[k] + hi[k]) / 2 for k in range(3)])
    radius = max(0.5 * (Vector(hi) - Vector(lo)).length, 1e-3)
    data.sensor_fit = "HORIZONTAL"
    r = scene.render
    aspect = (r.resolution_x * r.pixel_aspect_x) / max(1.0, r.resolution_y * r.pixel_aspect_y)
    hfov = data.angle
    vfov = 2 * math.atan(math.tan(hfov / 2) / max(aspect, 1e-6))
    dist = radius / math.sin(min(hfov, vfov) / 2) * 1.05
    direction = Vector((1.0, -1.0, 1.0)).normalized()
    cam.location = center + direction * dist
    cam.rotation_mode = "QUATERNION"
    cam.rotation_quaternion = (-direction).to_track_quat("-Z", "Y")
    data.clip_start = max(1e-3, (dist - radius) * 0.5)
    data.clip_end = dist + 2 * radius
    scene.camera = cam
    return cam


def _save_program_text(sess, scene):
    """Keep the program in the .blend as a Text bound in its place."""
    text = bpy.data.texts.get(sess.key) or bpy.data.texts.new(sess.key)
    text.from_string(sess.source)
    text.filepath = sess.path
    data = dict(scene.get(S.PROP_SESSIONS, {}))
    info = dict(data.get(sess.key, {}))
    info["text"] = text.name
    data[sess.key] = info
    scene[S.PROP_SESSIONS] = data


def _script_error(sess, stderr, report):
    """Print the session's Script error to ``stderr``, unless the session
    printed it there itself (``--render`` runs it with ``echo_err``: the
    error appears once); with a ``report`` dict (a farm chunk,
    script_addon/farm/worker.py) also record its text and the frame whose
    cycle raised it (None: the program's top level). Returns 1."""
    if sess.echo_err is None:
        stderr.write(sess.error.format() + "\n")
    if report is not None:
        report.update(error=sess.error.format(), frame=sess.error_frame)
    return 1


def render_main(args, stdout, stderr, report=None):
    """The ``--render`` mode of the terminal interpreter; returns the exit
    status. A farm chunk passes ``report`` (see :func:`_script_error`) and
    sets ``args.span_end``, the last frame of the whole farm range, so that
    every chunk frames the same camera as one process would."""
    check_limits(args)
    if len(args.files) != 1 or args.files[0] == "-":
        raise UsageError("--render takes exactly one program file")
    path = os.path.abspath(args.files[0])
    if not os.path.isfile(path):
        raise UsageError(f"no such file: {args.files[0]}")
    out_dir = os.path.abspath(args.render)
    engine = args.engine or DEFAULT_ENGINE

    # the factory startup file, not factory settings: those would reset the
    # preferences, whose extension repositories hold this add-on
    bpy.ops.wm.read_homefile(use_empty=True, use_factory_startup=True)
    scene = bpy.context.scene
    setup_scene(scene, engine)
    frame_range(args, scene)              # usage errors before anything runs
    os.makedirs(out_dir, exist_ok=True)
    options = {**run_options(args), "builtins": list(args.builtins)}
    # inside Blender (``blender -b -c script FILE.s --render DIR``) the
    # extension has registered the bridge already
    own = not bridge.is_registered()
    if own:
        bridge.register()
    try:
        # the session prints the program's output and its one error itself
        sess = S.run_file(path, scene, trusted=not args.untrusted, options=options,
                          budget=args.budget, echo=stdout.write, echo_err=stderr.write)
        if sess.error is not None:
            return _script_error(sess, stderr, report)
        a, b = frame_range(args, scene, sess)
        if sess.error is not None:
            return _script_error(sess, stderr, report)
        stdout.flush()                    # the program's output before Blender's log
        if scene.camera is None:
            span = (scene.frame_start,
                    max(scene.frame_end, b, getattr(args, "span_end", None) or b))
            bounds = scene_bounds(sess, *span)
            if sess.error is not None:
                return _script_error(sess, stderr, report)
            framing_camera(scene, bounds)
        frames = record_motion(sess, scene, a, b)
        if frames is None:
            return _script_error(sess, stderr, report)
        if sess.waiting is not None:      # nobody can answer a wait here
            w = sess.waiting
            w.message = (f"the program waits for '{w.name}' at frame {sess.frame0 + w.cycle}, "
                         "which a render cannot answer (sample the control instead: "
                         "its value comes from --set)")
            stderr.write(w.format() + "\n")
            if report is not None:
                report.update(error=w.format(), frame=sess.frame0 + w.cycle)
            return 1
        motion = {"format": "script-motion", "version": 1, "program": path,
                  "fps": scene.render.fps, "frame_start": a, "frame_end": b,
                  "frames": frames}
        with open(os.path.join(out_dir, "motion.json"), "w", encoding="utf-8") as f:
            json.dump(motion, f, indent=1)
        saved_range = scene.frame_start, scene.frame_end
        scene.render.filepath = os.path.join(out_dir, "frame_####")
        scene.frame_start, scene.frame_end = a, b
        bar = TerminalBar("script: rendering", b - a + 1, stderr)
        done = []

        def rendered():
            done.append(1)
            bar.step(len(done))

        try:
            with on_frames_written(rendered):
                bpy.ops.render.render(animation=True)
        except RuntimeError as e:
            bar.end()
            stderr.write(f"script: render failed: {e}\n")
            return 1
        finally:
            bar.end()
            scene.frame_start, scene.frame_end = saved_range
        if sess.error is not None:
            return _script_error(sess, stderr, report)
        # a render of the whole program ends: the statements after its last
        # play have run (once); a display left open is closed, as at the end
        # of the terminal interpreter
        sess.rt.close()
        stdout.write(f"script: rendered frames {a}..{b} of {os.path.basename(path)} "
                     f"to {out_dir}\n")
        if args.blend:
            _save_program_text(sess, scene)
            blend = os.path.abspath(args.blend)
            bpy.ops.wm.save_as_mainfile(filepath=blend)
            stdout.write(f"script: saved {blend}\n")
        return 0
    except ScriptError as e:
        stderr.write(e.format() + "\n")
        if report is not None:
            report.update(error=e.format(), frame=None)
        return 1
    finally:
        if own:
            bridge.unregister()
