"""Measure the budget a seeded-bug campaign needs: for each seed, the first example that finds the bug.

Usage: python bench/fuzz_budget.py [--seeds 0:20] [--examples 200] [--max-faults N] [SPEC ...]

Runs the campaign of tests/integration/test_fuzz.py (crumbling footholds, walks of 5 to 15 s,
wave, tetrapod and free gaits) on each mutant for each seed without shrinking, and prints as
JSON the 1-based index of the first violating example per seed (null: none within --examples),
the properties it violated, and the largest index over the seeds: the budget the test must give
to find the bug for every one of those seeds. The figures are a function of the seeds
(hexnet.testing.sampling), so they hold in any process.
"""

from __future__ import annotations

import argparse
import json
import os
import sys
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
MUTANTS = ("tests/specs/mutants/no_support.yaml", "tests/specs/mutants/late_support.yaml")
GAITS = ("wave", "tetrapod", "free")


def measure(spec: str, seeds: range, examples: int, max_faults: int) -> dict:
    import hexnet
    from hexnet.testing.campaign import fuzz
    from hexnet.testing.sampling import draw_scenario

    graph = hexnet.compile(hexnet.load(os.path.join(ROOT, spec)))

    def sampler(c):
        return draw_scenario(c, graph, faults=("crumble",), seconds=(5.0, 15.0), gaits=GAITS,
                             max_faults=max_faults)

    found, names = {}, {}
    t0 = time.perf_counter()
    for seed in seeds:
        report = fuzz(graph, examples=examples, seed=seed, sampler=sampler, shrink_budget=0)
        index = report.first_failure_index
        found[seed] = None if index is None else index + 1
        names[seed] = report.failure_outcome.names if report.failure_outcome else []
    hits = [v for v in found.values() if v is not None]
    return {"spec": spec, "seeds": [seeds.start, seeds.stop], "examples": examples, "max_faults": max_faults,
            "first_failing_example": found, "violated": names,
            "budget_for_every_seed": max(hits) if len(hits) == len(found) else None,
            "timing": {"wall_s": round(time.perf_counter() - t0, 1)}}


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("specs", nargs="*", default=list(MUTANTS), metavar="SPEC")
    ap.add_argument("--seeds", default="0:20", metavar="A:B", help="seeds A to B-1 (default 0:20)")
    ap.add_argument("--examples", type=int, default=200, metavar="N", help="examples per seed at most (default 200)")
    ap.add_argument("--max-faults", type=int, default=8, metavar="N", help="faults a walk holds at most (default 8)")
    args = ap.parse_args()
    a, _, b = args.seeds.partition(":")
    seeds = range(int(a), int(b))
    for spec in args.specs:
        print(json.dumps(measure(spec, seeds, args.examples, args.max_faults), sort_keys=True), flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
