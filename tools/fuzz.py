"""Long fuzzing runs (issue 15, point 4): the cases of tests/fuzzing.py, as many as asked.

    python tools/fuzz.py --cases 200000 [--kind all|structured|samples|data|options|grammar]
                         [--seed N] [--report fuzz-report.json] [--hang 60]

Runs the cases in this process in batches of --batch (each batch a fresh
hypothesis run with its own seed), counts every outcome (0 success, 1 Script
error, 2 usage error) per kind of case, and writes each case that breaks the
invariant (tests/fuzzing.py ``check``) to the report with the reason. A case
that runs longer than --hang seconds (far past its 0.25 s time budget) is a
hang: the case is written to ``<report>.hang`` and the process exits with
status 3 (faulthandler prints where it was). Progress goes to standard error
every batch; the report is rewritten after each batch, so a run cut short
keeps its counts. Exit status: 0 when no case broke the invariant, 1 otherwise.
"""

from __future__ import annotations

import argparse
import collections
import faulthandler
import json
import os
import signal
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT / "tests"))
sys.path.insert(0, str(ROOT))

import fuzzing  # noqa: E402
import fuzzing_fast  # noqa: E402
from hypothesis import HealthCheck, Phase, given, settings  # noqa: E402
from hypothesis import strategies as st  # noqa: E402

KINDS = {
    "structured": fuzzing.structured_programs,
    "samples": fuzzing.mutated_samples,
    "data": fuzzing.mutated_data,
    "options": fuzzing.mutated_options,
    "grammar": fuzzing.grammar_programs,
}
#: share of each kind in an "all" run (the grammar's cases are slow to draw)
WEIGHTS = {"structured": 3, "samples": 3, "data": 3, "options": 2, "grammar": 1}


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("--cases", type=int, default=10000)
    p.add_argument("--kind", choices=["all"] + sorted(KINDS), default="all")
    p.add_argument("--batch", type=int, default=2000)
    p.add_argument("--seed", type=int, default=1)
    p.add_argument("--report", default="fuzz-report.json")
    p.add_argument("--hang", type=float, default=60.0)
    p.add_argument("--engine", choices=["hypothesis", "random"], default="hypothesis",
                   help="random: the same kinds of case drawn with Python's random "
                        "(no shrinking, about ten times faster; no grammar cases)")
    args = p.parse_args(argv)

    kinds = sorted(KINDS) if args.kind == "all" else [args.kind]
    strategies = {k: KINDS[k]() for k in kinds}
    counts = {k: collections.Counter() for k in kinds}
    failures = []
    folder = Path(tempfile.mkdtemp(prefix="script-fuzz-"))
    report = Path(args.report)
    hang_file = Path(str(report) + ".hang")
    started = time.monotonic()
    done = 0

    def run_one(kind, case):
        hang_file.write_text(json.dumps({"kind": kind, "program": case.program,
                                         "argv": case.argv}))
        faulthandler.dump_traceback_later(args.hang, exit=True)
        try:
            result = fuzzing.run_case(case, folder / "case")
        except BaseException as e:  # noqa: BLE001 - even a stray timeout is a finding
            if isinstance(e, KeyboardInterrupt) and not hasattr(e, "status"):
                raise
            result = ("crash", "", f"{type(e).__name__} after the program: {e}", [])
        finally:
            faulthandler.cancel_dump_traceback_later()
            signal.setitimer(signal.ITIMER_REAL, 0)
        problem = fuzzing.check(case, result)
        counts[kind][str(result[0])] += 1
        if problem is not None:
            counts[kind]["broken"] += 1
            failures.append({"kind": kind, "problem": problem, "program": case.program,
                             "argv": case.argv,
                             "files": {n: c for n, c in case.files.items()
                                       if isinstance(c, str)
                                       and c != fuzzing.data_files().get(n)}})

    def write_report():
        report.write_text(json.dumps({
            "cases": done, "seconds": round(time.monotonic() - started, 1),
            "counts": {k: dict(c) for k, c in counts.items()},
            "broken": len(failures), "failures": failures[:200]}, indent=1))

    if args.engine == "random":
        kinds = [k for k in kinds if k in fuzzing_fast.RandomCases.kinds]
        counts = {k: collections.Counter() for k in kinds}
        import random
        gen = fuzzing_fast.RandomCases(args.seed)
        pick = random.Random(args.seed + 1)
        weighted = [k for k in kinds for _ in range(WEIGHTS[k])]
        while done < args.cases:
            n = min(args.batch, args.cases - done)
            for _ in range(n):
                kind = pick.choice(weighted)
                run_one(kind, gen.case(kind))
            done += n
            write_report()
            rate = done / max(1e-9, time.monotonic() - started)
            sys.stderr.write(f"fuzz: {done} cases, {len(failures)} broken, {rate:.0f}/s\n")

    batch_no = 0
    while done < args.cases:
        n = min(args.batch, args.cases - done)
        if len(kinds) == 1:
            chooser = st.tuples(st.just(kinds[0]), strategies[kinds[0]])
        else:
            weighted = [k for k in kinds for _ in range(WEIGHTS[k])]
            chooser = st.sampled_from(weighted).flatmap(
                lambda k: st.tuples(st.just(k), strategies[k]))
        ran = [0]

        @settings(max_examples=n, deadline=None, database=None, phases=[Phase.generate],
                  suppress_health_check=list(HealthCheck))
        @given(item=chooser)
        def batch(item):
            run_one(*item)
            ran[0] += 1

        batch.hypothesis.inner_test  # noqa: B018  (the wrapped test exists)
        seed = args.seed * 1000003 + batch_no
        settings_seed = __import__("hypothesis").seed(seed)
        settings_seed(batch)()
        done += ran[0] or n
        batch_no += 1
        write_report()
        rate = done / max(1e-9, time.monotonic() - started)
        sys.stderr.write(f"fuzz: {done} cases, {len(failures)} broken, {rate:.0f}/s\n")
    hang_file.unlink(missing_ok=True)
    write_report()
    total = collections.Counter()
    for c in counts.values():
        total.update(c)
    sys.stderr.write(f"fuzz: done: {done} cases in {time.monotonic() - started:.0f} s; "
                     f"outcomes {dict(total)}; report {report}\n")
    return 1 if failures else 0


if __name__ == "__main__":
    os.environ.setdefault("PYTHONHASHSEED", "0")
    sys.exit(main())
