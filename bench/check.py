"""Benchmark the model checker: states, states/s and memory per state, native beside SPIN (JSON on stdout).

Every spec runs on both backends when spin and gcc are installed; SPIN's time is split into export, compile
and search, and ``backends_agree`` says per spec whether every property's verdict is the same.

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
    if backend == "spin":
        return run_spin(path, graph)
    t0 = time.perf_counter()
    v = check(graph, Options(properties=SAFETY, budget=Budget(timeout=600)))
    wall = time.perf_counter() - t0
    timing = {"seconds": round(wall, 3), "states_per_s": round(v.states / wall) if wall else None,
              "stored_bytes_per_state": v.coverage.get("stored_bytes_per_state")}
    if path.startswith("spec/"):  # peak memory needs tracemalloc, which slows the search: a second run
        traced = check(graph, Options(properties=SAFETY, budget=Budget(max_memory=8 * 10**9, timeout=600)))
        timing["peak_bytes_per_state"] = traced.coverage.get("bytes_per_state")
    return {"spec": path, "backend": backend, "verdict": v.verdict, "states": v.states,
            "transitions": v.transitions, "depth": v.depth,
            "properties": {p.name: p.holds for p in v.properties}, "timing": timing}


def run_spin(path: str, graph) -> dict:
    """SPIN on the same properties: wall time split into export, compile (spin -a, gcc) and search (pan).

    ``states_per_s`` is pan's stored states over the search's wall time (pan's process, its 32 MB hash
    table and its DFS stack included); ``states_per_s_wall`` over the whole run, compile included.
    SPIN explores the model without symmetry reduction, so its states can exceed the native count.
    """
    from verify.spin import check_spin

    v = check_spin(graph, Options(properties=SAFETY, budget=Budget(timeout=600)))
    ph = v.phases  # type: ignore[attr-defined]
    search = ph["search_s"]
    timing = {"seconds": round(v.seconds, 3), **ph,
              "states_per_s": round(v.states / search) if search else None,
              "states_per_s_wall": round(v.states / v.seconds) if v.seconds else None}
    return {"spec": path, "backend": "spin", "verdict": v.verdict, "states": v.states,
            "transitions": v.transitions, "depth": v.depth,
            "properties": {p.name: p.holds for p in v.properties},
            "state_vector_bytes": v.coverage.get("bytes_per_state"), "timing": timing}


def main() -> int:
    specs = ["spec/hexapod.yaml", "spec/dante2.yaml"] + sorted(str(p) for p in pathlib.Path(
        "tests/specs/mutants").glob("*.yaml"))
    backends = ["native"] + (["spin"] if shutil.which("spin") and shutil.which("gcc") else [])
    results = []
    for path in specs:
        for backend in backends:
            try:
                results.append(run(path, backend))
            except Exception as exc:  # a backend that cannot run a spec is reported, not fatal
                results.append({"spec": path, "backend": backend, "error": f"{type(exc).__name__}: {exc}"})
    by_spec: dict[str, dict] = {}
    for r in results:
        by_spec.setdefault(r["spec"], {})[r["backend"]] = r.get("properties")
    agreement = {spec: (b["native"] == b["spin"] and b["native"] is not None) for spec, b in by_spec.items()
                 if "spin" in b}
    json.dump({"benchmark": "check", "properties": list(SAFETY), "results": results,
               "backends_agree": agreement}, sys.stdout, indent=2)
    sys.stdout.write("\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
