"""Benchmark: real-time factor of the whole `hexnet run --no-plots` process, as JSON.

Usage: python bench/run.py [--minutes 30] [--terrain rough] [--gait wave] [--runs 3].
Reports the process wall time, the simulated time, their ratio, whether the C kernel
(hexnet._kinematics; HEXNET_PURE_PYTHON=1 times the Python definitions) was used, and the executor versus
world shares the run itself measures (metrics.json, under "timing"). On a machine shared with
other work the wall time says more about the neighbours than about hexnet, so the process's CPU
time (user + system, from getrusage) and the ratio it gives are reported beside it, and
``target.met_cpu`` says whether that ratio reaches the target (``_best``: the fastest run's, the
least disturbed by the neighbours). A run that exits with anything
but 0 or 1 (findings) stops the benchmark with its stderr: it did not run, and timing it would
report nonsense.
"""

from __future__ import annotations

import argparse
import json
import os
import resource
import statistics
import subprocess
import sys
import tempfile
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--minutes", type=float, default=30.0)
    ap.add_argument("--terrain", default="rough")
    ap.add_argument("--gait", default="wave")
    ap.add_argument("--runs", type=int, default=3)
    ap.add_argument("--spec", default="spec/hexapod.yaml")
    args = ap.parse_args()
    # Timed as installed: the bytecode compiled (an editable checkout's may be stale or, where
    # PYTHONDONTWRITEBYTECODE is set, never written) and the C kernel's presence reported.
    subprocess.run([sys.executable, "-m", "compileall", "-q", os.path.join(ROOT, "src")], check=True)
    native = subprocess.run([sys.executable, "-c", "import hexnet.kinematics as K; print(K._native is not None)"],
                            cwd=ROOT, capture_output=True, text=True, check=True).stdout.strip() == "True"
    walls, cpus, inner = [], [], []
    with tempfile.TemporaryDirectory() as out:
        for _ in range(args.runs):
            cmd = [sys.executable, "-m", "hexnet", "run", args.spec, "--terrain", args.terrain, "--gait", args.gait,
                   "--minutes", str(args.minutes), "--no-plots", "--out", out]
            before = resource.getrusage(resource.RUSAGE_CHILDREN)
            start = time.perf_counter()
            done = subprocess.run(cmd, cwd=ROOT, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True, check=False)
            walls.append(time.perf_counter() - start)
            # Exit 1 means findings (violations, a tip-over): still a run. Anything else did not run,
            # and its metrics.json would be an earlier run's (a failed run once halved the median).
            if done.returncode not in (0, 1):
                print(f"bench/run.py: {' '.join(cmd)} exited {done.returncode}:\n{done.stderr}", file=sys.stderr)
                return 2
            os.replace(os.path.join(out, "metrics.json"), os.path.join(out, "metrics.read.json"))
            after = resource.getrusage(resource.RUSAGE_CHILDREN)
            cpus.append(after.ru_utime - before.ru_utime + after.ru_stime - before.ru_stime)
            with open(os.path.join(out, "metrics.read.json"), encoding="utf-8") as fh:
                inner.append(json.load(fh))
    wall = statistics.median(walls)
    cpu = statistics.median(cpus)
    sim_s = args.minutes * 60
    last = inner[-1]
    print(json.dumps({
        "benchmark": "run", "spec": args.spec, "terrain": args.terrain, "gait": args.gait,
        "sim_minutes": args.minutes, "runs": args.runs, "ticks": last["ticks"], "distance_m": last["distance_m"],
        "native_kernel": native,
        "timing": {"process_wall_s_median": round(wall, 3), "real_time_factor": round(sim_s / wall, 1),
                   "process_wall_s_best": round(min(walls), 3), "real_time_factor_best": round(sim_s / min(walls), 1),
                   "process_cpu_s_median": round(cpu, 3), "real_time_factor_cpu": round(sim_s / cpu, 1),
                   "process_cpu_s_best": round(min(cpus), 3), "real_time_factor_cpu_best": round(sim_s / min(cpus), 1),
                   "us_per_tick": round(wall / last["ticks"] * 1e6, 1),
                   "executor_share": last["timing"]["executor_share"], "world_share": last["timing"]["world_share"]},
        "target": {"real_time_factor": 500, "met": sim_s / wall >= 500, "met_cpu": sim_s / cpu >= 500,
                   "met_cpu_best": sim_s / min(cpus) >= 500},
    }, indent=2, sort_keys=True))
    return 0


if __name__ == "__main__":
    sys.exit(main())
