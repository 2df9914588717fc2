"""Shared by the benchmarks: the best of a few timed runs."""

import time


def best(fn, repeat=5, clock=time.perf_counter):
    """The shortest of ``repeat`` times of ``fn()`` on ``clock``, in seconds
    (wall-clock by default; ``time.process_time`` for this process's CPU)."""
    times = []
    for _ in range(repeat):
        t0 = clock()
        fn()
        times.append(clock() - t0)
    return min(times)
