"""Rendering beyond one machine: chunked renders on an existing engine.

``script FILE.s --render DIR --farm ADDRESS [--chunk N]`` hands the frame
range to a Dask distributed scheduler as chunk tasks (docs/farm.md). The
parts, none of which imports bpy itself:

- :mod:`.chunks`  the pure scheduling: chunk ranges, merging the chunks'
  ``motion.json``, one report per Script error, farm command lines;
- :mod:`.payload` the program, its data files and options, packed so that
  a worker needs no shared disk, and unpacked on the worker;
- :mod:`.worker`  the task a worker runs: the existing headless renderer
  (:mod:`..bridge.headless`) for one chunk, in the worker's bpy module;
- :mod:`.client`  ``--farm``: the cluster, the tasks, retries, the results
  written into DIR.

``dask.distributed`` is an optional dependency (``pip install .[farm]``),
imported only by :mod:`.client` when ``--farm`` is given.
"""
