"""Benchmark: the sim2d world's real-time factor with the whole network, as JSON.

Usage: python bench/sim2d.py [--minutes 3] [--terrain flat] [--gait wave] [--runs 3].
Walks the shipped hexapod in-process at the physics step of 1/240 s (12 substeps per 20 Hz
control tick) and reports the median real-time factor and how the wall time splits between
pymunk's own steps (``cpSpaceStep``), the rest of the world (servo references, IK, contact
sensing) and the executor. Also a bare 6-leg physics model (the same world, references held,
no network) for comparison. Wall-clock figures only; the target is at least 30x real time.
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import sys
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, os.path.join(ROOT, "src"))

import hexnet  # noqa: E402
from hexnet.run import simulate  # noqa: E402
from hexnet.terrain import make_terrain  # noqa: E402
from hexnet.world import Command  # noqa: E402
from sim2d.world import DT_INNER, Sim2dWorld  # noqa: E402


class _TimedSpace:
    """Counts the wall time spent inside ``space.step`` (pymunk) without changing what it does."""

    def __init__(self, space):
        self.space, self.seconds, self._step = space, 0.0, space.step

    def __call__(self, dt):
        t0 = time.perf_counter()
        self._step(dt)
        self.seconds += time.perf_counter() - t0


def walk(graph, args, seed):
    terrain = make_terrain(args.terrain, seed=seed, size=(4.0 + 1.5 * args.minutes, 3.0))
    world = Sim2dWorld(graph.spec.robot.geometry, terrain)
    timer = _TimedSpace(world.space)
    world.space.step = timer  # instance attribute shadows the method: the world calls it per substep
    t0 = time.perf_counter()
    m = simulate(graph, world, minutes=args.minutes, gait=args.gait, seed=seed).metrics
    wall = time.perf_counter() - t0
    world_s = m["timing"]["world_share"] * wall
    return {"rtf": args.minutes * 60 / wall, "pymunk": timer.seconds / wall,
            "world_python": (world_s - timer.seconds) / wall, "executor": 1 - world_s / wall,
            "distance_m": m["distance_m"], "tipped": m["tipped_over"]}


def bare(geometry, seconds=60.0):
    """The physics alone: the same six legs standing on servos, no network, references held."""
    world = Sim2dWorld(geometry, make_terrain("flat", size=(4.0, 2.0)))
    feet = [leg.foot for leg in world.sense().legs]
    t0 = time.perf_counter()
    for _ in range(int(seconds / 0.05)):
        world.command(Command(feet))
        world.step(0.05)
    return seconds / (time.perf_counter() - t0)


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--minutes", type=float, default=3.0)
    ap.add_argument("--terrain", default="flat")
    ap.add_argument("--gait", default="wave")
    ap.add_argument("--runs", type=int, default=3)
    args = ap.parse_args()
    graph = hexnet.compile(hexnet.load(os.path.join(ROOT, "spec", "hexapod.yaml")))
    runs = [walk(graph, args, seed) for seed in range(args.runs)]
    med = lambda key: round(statistics.median(r[key] for r in runs), 3)  # noqa: E731
    print(json.dumps({
        "benchmark": "sim2d", "dt_inner_s": round(DT_INNER, 6), "control_hz": 20, "terrain": args.terrain,
        "gait": args.gait, "sim_minutes": args.minutes, "runs": args.runs,
        "timing": {"real_time_factor": round(statistics.median(r["rtf"] for r in runs), 1),
                   "share_pymunk_step": med("pymunk"), "share_world_python": med("world_python"),
                   "share_executor": med("executor"),
                   "bare_physics_real_time_factor": round(bare(graph.spec.robot.geometry), 1)},
        "target_real_time_factor": 30,
        "distance_m": [r["distance_m"] for r in runs], "tipped": [r["tipped"] for r in runs],
    }, indent=2))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
