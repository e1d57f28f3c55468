"""Benchmark the model checker: states, states/s and memory per state, native beside SPIN (JSON on stdout).

Deterministic figures (states, transitions, depth, verdicts) are top-level; wall-clock figures and
memory (which depend on the machine) are under each entry's ``timing`` key.
"""

from __future__ import annotations

import json
import pathlib
import shutil
import sys
import time

import hexnet
from verify.check import Options, check
from verify.search import Budget

SAFETY = ("adjacent-never-both-free", "free-contact-exclusive", "cog-in-support", "no-leg-recovered-twice",
          "no-deadlock", "bounded-fifo")


def run(path: str, backend: str) -> dict:
    graph = hexnet.compile(hexnet.load(path))
    options = Options(properties=SAFETY, budget=Budget(max_memory=8 * 10**9, timeout=600))
    t0 = time.perf_counter()
    if backend == "spin":
        from verify.spin import check_spin

        v = check_spin(graph, Options(properties=SAFETY, budget=Budget(timeout=600)))
    else:
        v = check(graph, options)
    wall = time.perf_counter() - t0
    timing = {"seconds": round(wall, 3), "states_per_s": round(v.states / wall) if wall else None}
    if backend == "native":
        timing["bytes_per_state"] = v.coverage.get("bytes_per_state")
    return {"spec": path, "backend": backend, "verdict": v.verdict, "states": v.states,
            "transitions": v.transitions, "depth": v.depth, "timing": timing}


def main() -> int:
    specs = ["spec/hexapod.yaml", "spec/dante2.yaml"] + sorted(str(p) for p in pathlib.Path(
        "tests/specs/mutants").glob("*.yaml"))[:6]
    backends = ["native"] + (["spin"] if shutil.which("spin") and shutil.which("gcc") else [])
    results = []
    for path in specs:
        for backend in backends:
            try:
                results.append(run(path, backend))
            except Exception as exc:  # a backend that cannot run a spec is reported, not fatal
                results.append({"spec": path, "backend": backend, "error": f"{type(exc).__name__}: {exc}"})
    json.dump({"benchmark": "check", "properties": list(SAFETY), "results": results}, sys.stdout, indent=2)
    sys.stdout.write("\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
