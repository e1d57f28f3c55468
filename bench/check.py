"""Benchmark the model checker: states, states/s and memory per state, native beside SPIN (JSON on stdout).

Every spec runs on both backends when spin and gcc are installed; SPIN's time is split into export, compile
and search, and ``backends_agree`` says per spec whether every property's verdict is the same.

Deterministic figures (states, transitions, depth, verdicts) are top-level; wall-clock figures and
memory (which depend on the machine) are under each entry's ``timing`` key. On a shared machine the wall
clock mostly measures the neighbours: ``states_per_cpu_s`` divides by the CPU time of the search's own
process instead (native: this process; SPIN: pan's, from the children's resource usage in verify.spin).
``native_over_tenth_of_spin_cpu`` is the target's ratio for the whole native check (model, search, stability);
``native_search_over_tenth_of_spin_cpu`` the same for native's search alone, as pan's figure is its search alone.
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
    t0, c0 = time.perf_counter(), time.process_time()
    v = check(graph, Options(properties=SAFETY, budget=Budget(timeout=600)))
    wall, cpu = time.perf_counter() - t0, time.process_time() - c0
    timing = {"seconds": round(wall, 3), "states_per_s": round(v.states / wall) if wall else None,
              "cpu_seconds": round(cpu, 3), "states_per_cpu_s": round(v.states / cpu) if cpu else None,
              "stored_bytes_per_state": v.coverage.get("stored_bytes_per_state")}
    # The search alone, like pan's search for SPIN (whose compile is not counted): the same model built, then
    # explored, each timed apart (check above also derives stability and counterexamples).
    from verify.model import Model
    from verify.search import explore

    c0 = time.process_time()
    model = Model(graph)
    c1 = time.process_time()
    alone = explore(model, Budget(timeout=600))
    c2 = time.process_time()
    timing["model_cpu_seconds"] = round(c1 - c0, 3)
    timing["search_cpu_seconds"] = round(c2 - c1, 3)
    timing["search_states_per_cpu_s"] = round(alone.states / (c2 - c1)) if c2 > c1 else None
    symmetry = v.coverage.get("symmetry") or {}
    if symmetry.get("used"):
        # The states SPIN explores (it has no symmetry reduction): the same search without it, like for like.
        c1 = time.process_time()
        plain = explore(Model(graph, symmetry=False), Budget(timeout=600))
        cpu1 = time.process_time() - c1
        timing["without_symmetry"] = {"states": plain.states, "cpu_seconds": round(cpu1, 3),
                                      "states_per_cpu_s": round(plain.states / cpu1) if cpu1 else None}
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
    search, search_cpu = ph["search_s"], ph.get("search_cpu_s")
    timing = {"seconds": round(v.seconds, 3), **ph,
              "states_per_s": round(v.states / search) if search else None,
              "states_per_cpu_s": round(v.states / search_cpu) if search_cpu else None,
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
    ratios = {}  # native states per CPU second over a tenth of SPIN's (the target: at least 1)
    search_ratios = {}  # the same for native's search alone (pan's figure is its search alone too)
    for spec in by_spec:
        native = next((r for r in results if r["spec"] == spec and r["backend"] == "native" and "timing" in r), None)
        spin = next((r for r in results if r["spec"] == spec and r["backend"] == "spin" and "timing" in r), None)
        pan = spin["timing"].get("states_per_cpu_s") if spin else None
        if native and pan and native["timing"].get("states_per_cpu_s"):
            ratios[spec] = round(10 * native["timing"]["states_per_cpu_s"] / pan, 2)
        if native and pan and native["timing"].get("search_states_per_cpu_s"):
            search_ratios[spec] = round(10 * native["timing"]["search_states_per_cpu_s"] / pan, 2)
    json.dump({"benchmark": "check", "properties": list(SAFETY), "results": results,
               "backends_agree": agreement, "native_over_tenth_of_spin_cpu": ratios,
               "native_search_over_tenth_of_spin_cpu": search_ratios}, sys.stdout, indent=2)
    sys.stdout.write("\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
