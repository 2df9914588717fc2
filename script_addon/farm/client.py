"""``script FILE.s --render DIR --farm ADDRESS [--chunk N]``: the Dask side.

ADDRESS is a running ``dask.distributed`` scheduler (``tcp://host:8786``,
its workers started with ``--nthreads 1``: bpy holds one scene per process)
or ``local:K``, a local cluster of K worker processes of one thread each,
bound to 127.0.0.1, no dashboard. The frame range (``--frames A:B`` or
``N``) is split into chunks (:mod:`.chunks`), each a task running
:func:`.worker.render_chunk` with the program's :mod:`.payload`; frames
arrive in DIR as their chunks finish, then ``motion.json`` (the chunks'
merged) and ``DIR/PROGRAM.mp4`` (encoded by a worker: the client needs no
bpy).

A chunk that fails for another reason than the program is run again
(:data:`RETRIES` times); a worker that dies mid-chunk is replaced and its
chunk rescheduled by the scheduler (up to its ``allowed-failures``, 3 by
default). Then a chunk that still failed is reported with its frames; a
Script error once, with its frame (:func:`.chunks.report`). Exit status: 0,
1 (a Script error or a failed chunk: the frames that did render are in DIR),
2 (usage).
"""

from __future__ import annotations

import json
import logging
import os
import re
import uuid

from ..errors import ScriptSyntaxError, UsageError
from ..options import parse_frames
from . import chunks as _chunks
from . import payload as _payload
from .worker import encode_movie, render_chunk

RETRIES = 2
#: How long to wait for a scheduler given by address.
CONNECT_TIMEOUT = "10s"
INSTALL_HINT = ("--farm needs dask.distributed, which is not installed: "
                "pip install '.[farm]' in this project (or pip install 'dask[distributed]')")
_LOCAL = re.compile(r"local:(\d+)$")


def import_distributed():
    """The ``distributed`` module, or a UsageError saying how to install it."""
    try:
        import distributed
    except ImportError:
        raise UsageError(INSTALL_HINT) from None
    return distributed


def check_args(args):
    """(program path, first, last) of a --farm render; raises UsageError."""
    if not args.render:
        raise UsageError("--farm needs --render DIR (where the frames arrive)")
    for flag, given in (("--output", args.output), ("--blend", args.blend),
                        ("--bake", args.bake)):
        if given:
            raise UsageError(f"{flag} does not go with --farm (docs/farm.md)")
    if len(args.files) != 1 or args.files[0] == "-":
        raise UsageError("--render takes exactly one program file")
    path = os.path.abspath(args.files[0])
    if not os.path.isfile(path):
        raise UsageError(f"no such file: {args.files[0]}")
    first, last = parse_frames(args.frames)
    if last is None:
        raise UsageError("--farm needs --frames A:B (or N for 1..N): the frames to share out")
    if first is None:
        if last < 1:
            raise UsageError("--frames N needs N >= 1 with --render")
        first = 1
    if args.chunk is not None and args.chunk < 1:
        raise UsageError(f"--chunk takes a number of frames >= 1, not {args.chunk}")
    return path, first, last


def connect(distributed, address):
    """(client, cluster or None, workers) for ``address``."""
    m = _LOCAL.match(address)
    if m:
        k = int(m.group(1))
        if k < 1:
            raise UsageError("--farm local:K needs K >= 1 workers")
        cluster = distributed.LocalCluster(
            n_workers=k, threads_per_worker=1, processes=True, host="127.0.0.1",
            dashboard_address=None, silence_logs=logging.ERROR)
        return distributed.Client(cluster), cluster, k
    if address.startswith("local"):
        raise UsageError(f"--farm takes local:K or a scheduler address, not {address!r}")
    client = distributed.Client(address, timeout=CONNECT_TIMEOUT)
    workers = len(client.scheduler_info().get("workers", {}))
    return client, None, max(1, workers)


class Render:
    """One farm render's bookkeeping: what arrived, what failed."""

    def __init__(self, out_dir, chunk_list):
        self.out_dir = out_dir
        self.chunks = chunk_list
        self.frames = {}            # name -> PNG bytes
        self.motions = []
        self.failures = []
        self.usage = None

    def take(self, chunk, result):
        status = result["status"]
        if status == "ok":
            for name, data in result["frames"].items():
                with open(os.path.join(self.out_dir, name), "wb") as f:
                    f.write(data)
                self.frames[name] = data
            self.motions.append(result["motion"])
        elif status == "script-error":
            self.failures.append(_chunks.Failure(chunk, result["message"], result["frame"]))
        else:
            self.usage = result["message"]


def run_chunks(client, distributed, pay, chunk_list, span_end, render, stdout):
    """Submit every chunk, take the results as they come."""
    futures = {}
    run_id = uuid.uuid4().hex[:12]          # a scheduler may serve several renders
    for a, b in chunk_list:
        fut = client.submit(render_chunk, pay, a, b, span_end, retries=RETRIES, pure=False,
                            key=f"script-chunk-{a}-{b}-{run_id}")
        futures[fut] = (a, b)
    done = 0
    for fut in distributed.as_completed(futures):
        chunk = futures[fut]
        try:
            render.take(chunk, fut.result())
        except Exception as e:        # KilledWorker, ChunkFailed after the retries, ...
            message = f"{type(e).__name__}: {e}"
            render.failures.append(_chunks.Failure(chunk, message, script=False))
        done += 1
        stdout.write(f"script: farm: frames {chunk[0]}..{chunk[1]} "
                     f"({done}/{len(chunk_list)})\n")
        stdout.flush()


def farm_main(args, stdout, stderr):
    """The ``--farm`` mode; returns the exit status (raises UsageError)."""
    distributed = import_distributed()
    path, first, last = check_args(args)
    out_dir = os.path.abspath(args.render)
    try:
        pay, warnings = _payload.collect(path, args, last)
    except ScriptSyntaxError as e:
        stderr.write(e.format() + "\n")
        return 1
    for w in warnings:
        stderr.write(f"script: warning: {w}\n")
    os.makedirs(out_dir, exist_ok=True)
    try:
        client, cluster, workers = connect(distributed, args.farm)
    except (OSError, TimeoutError) as e:
        stderr.write(f"script: farm: cannot reach the scheduler at {args.farm}: {e}\n")
        return 1
    try:
        size = args.chunk or _chunks.default_size(first, last, workers)
        chunk_list = _chunks.split(first, last, size)
        stdout.write(f"script: farm: frames {first}..{last} of {os.path.basename(path)} "
                     f"in {len(chunk_list)} chunks of {size} on {workers} workers\n")
        render = Render(out_dir, chunk_list)
        run_chunks(client, distributed, pay, chunk_list, last, render, stdout)
        if render.usage:
            raise UsageError(render.usage)
        if render.motions:
            motion = _chunks.merge_motion(render.motions, path)
            with open(os.path.join(out_dir, "motion.json"), "w", encoding="utf-8") as f:
                json.dump(motion, f, indent=1)
        if render.failures:
            for line in _chunks.report(render.failures):
                stderr.write(line + "\n")
            return 1
        stdout.write(f"script: rendered frames {first}..{last} of {os.path.basename(path)} "
                     f"to {out_dir}\n")
        return write_movie(client, render, path, motion["fps"], out_dir, stdout, stderr)
    finally:
        client.close()
        if cluster is not None:
            cluster.close()


def write_movie(client, render, path, fps, out_dir, stdout, stderr):
    """DIR/PROGRAM.mp4, encoded on a worker; returns the exit status."""
    movie = os.path.join(out_dir, os.path.splitext(os.path.basename(path))[0] + ".mp4")
    try:
        data = client.submit(encode_movie, render.frames, fps, retries=RETRIES,
                             pure=False).result()
    except Exception as e:
        stderr.write(f"script: farm: the movie was not encoded: {type(e).__name__}: {e}\n")
        return 1
    with open(movie, "wb") as f:
        f.write(data)
    stdout.write(f"script: wrote {movie}\n")
    return 0
