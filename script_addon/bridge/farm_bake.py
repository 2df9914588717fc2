"""``script FILE.s --blend FILE.blend --bake [--frames A:B] [--chunk N]``.

A .blend for the render farms Blender studios already run (Flamenco, a
generic queue): the program runs in the bpy module as for ``--render``
(factory empty scene, the same render settings, the same made camera when
the program sets none, framed over the same frames), its frames A..B are
baked to ordinary keyframes (:mod:`.bake`), and the scene is saved with
frame range A..B and output ``//frames/frame_####``. The file holds no
binding to the program, so it renders the same with or without the add-on:
``blender -b FILE.blend -s A -e B -a`` gives the frames ``--render`` gives.
With ``--chunk N`` the command line of every chunk is printed
(:func:`..farm.chunks.blender_commands`), one a line, ready for a queue.
Exit status: 0, 1 (a Script error), 2 (usage).
"""

from __future__ import annotations

import os

import bpy

from .. import bridge
from ..errors import ScriptError, UsageError
from ..options import run_options
from ..farm import chunks as _chunks
from . import headless as H
from . import session as S
from .bake import BakeError, bake_session

OUTPUT = "//frames/frame_####"


def bake_main(args, stdout, stderr):
    """Run, bake and save; returns the exit status."""
    if len(args.files) != 1 or args.files[0] == "-":
        raise UsageError("--bake takes exactly one program file")
    path = os.path.abspath(args.files[0])
    if not os.path.isfile(path):
        raise UsageError(f"no such file: {args.files[0]}")
    blend = os.path.abspath(args.blend)
    if args.chunk is not None and args.chunk < 1:
        raise UsageError(f"--chunk takes a number of frames >= 1, not {args.chunk}")
    # the factory startup file, as --render: factory settings would reset the
    # preferences, whose extension repositories hold this add-on
    bpy.ops.wm.read_homefile(use_empty=True, use_factory_startup=True)
    scene = bpy.context.scene
    H.setup_scene(scene, args.engine or H.DEFAULT_ENGINE)
    a, b = H.frame_range(args, scene)
    options = {**run_options(args), "builtins": list(args.builtins)}
    bridge.register()
    try:
        sess = S.run_file(path, scene, trusted=not args.untrusted, options=options,
                          budget=args.budget)
        if sess.error is not None:
            return H._script_error(sess, stderr, None)
        if scene.camera is None:       # the camera --render makes, over the same frames
            bounds = H.scene_bounds(sess, scene.frame_start, max(scene.frame_end, b))
            if sess.error is not None:
                return H._script_error(sess, stderr, None)
            H.framing_camera(scene, bounds)
        try:
            bake_session(sess, a, b)
        except BakeError as e:
            stderr.write((e.error.format() if e.error is not None
                          else f"script: bake failed: {e}") + "\n")
            return 1
        scene.frame_start, scene.frame_end = a, b
        scene.frame_set(a)
        scene.render.filepath = OUTPUT
        os.makedirs(os.path.dirname(blend) or ".", exist_ok=True)
        bpy.ops.wm.save_as_mainfile(filepath=blend)
        stdout.write(f"script: baked frames {a}..{b} of {os.path.basename(path)} "
                     f"into {blend}\n")
        size = args.chunk or (b - a + 1)
        for line in _chunks.blender_commands(blend, _chunks.split(a, b, size)):
            stdout.write(line + "\n")
        return 0
    except ScriptError as e:
        stderr.write(e.format() + "\n")
        return 1
    finally:
        bridge.unregister()
