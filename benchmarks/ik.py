"""Benchmark of ikchain: run ``python benchmarks/ik.py`` from the repo root.

Times one solve of a 10-link chain (every joint free about y and z within
bounds, 20 unknowns) to a reachable goal from the straight pose, and prints
the steps' count budget, the remaining distance and, for scale, the time of
one forward-kinematics evaluation (the world matrix of the tip) measured in
the same run.
"""

import os
import sys
import tempfile

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, ROOT)

from timing import best  # noqa: E402  (benchmarks/timing.py)
from script_addon.scene import World  # noqa: E402
from script_addon.scene.ik import ikchain  # noqa: E402

LINKS = 10


def chain_text(n):
    lines = ["chain:"]
    for i in range(n):
        lines.append(f"j{i}: # {0 if i == 0 else 1} 0 0 {{ rx 0 0 ry -120 120 rz -90 90 }}")
    lines.append("tip: # 1 0 0")
    inner = "[tip]"
    for i in reversed(range(n)):
        inner = f"[j{i} {inner}]"
    lines.append(f"[chain {inner}]")
    return "\n".join(lines) + "\n"


def main():
    with tempfile.TemporaryDirectory() as folder:
        path = os.path.join(folder, "chain.obj")
        with open(path, "w") as f:
            f.write(chain_text(LINKS))
        result = {}

        def solve():
            w = World()
            w.ldobj(path)
            result["d"] = ikchain(w, "j0", "tip", (3.0, 5.0, 4.0))
            result["w"] = w

        t_solve = best(solve, 5)
        w = result["w"]
        t_fk = best(lambda: w.world_matrix("tip"), 5)
    print(f"ikchain, {LINKS}-link chain ({2 * LINKS} free axes): one solve "
          f"{t_solve * 1e3:.1f} ms (loading the chain included), remaining distance "
          f"{result['d']:.2e}; one forward evaluation {t_fk * 1e6:.1f} us "
          f"({t_solve / t_fk:.0f}x)")
    return 0 if result["d"] < 1e-6 else 1


if __name__ == "__main__":
    sys.exit(main())
