"""``hexnet run``: walk a network through a terrain in a world, record the trace, metrics and plots.

Everything is seeded; wall-clock figures appear only under the ``timing`` key of
``metrics.json``, so the rest of the outputs compare byte for byte.
"""

from __future__ import annotations

import gc
import json
import os
import random
import sys
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import Callable

from hexnet.errors import UsageError
from hexnet.graph import NetGraph
from hexnet.runtime import Executor, MonitorRecord
from hexnet.semantics import Mode, RaiseMemory
from hexnet.trace import Tick, Trace
from hexnet.vocabulary import FREE_GAIT, Phase
from hexnet.world import fast_record

_tick = fast_record(Tick, ("t", "body", "pitch", "roll", "feet", "phase", "contact", "margin", "gait", "events",
                           "bumps"))

__all__ = ["RunResult", "simulate", "make_world", "write_outputs", "WORLDS"]

WORLDS = ("kinematic", "sim2d")


@dataclass(slots=True)
class RunResult:
    trace: Trace
    metrics: dict
    records: list[MonitorRecord] = field(default_factory=list)


class _Timed:
    """Wraps a world to measure the time spent inside it (reported under ``timing`` only)."""

    def __init__(self, world):
        self.world, self.seconds = world, 0.0

    @property
    def legs(self) -> int:
        return self.world.legs

    def sense(self):
        return self.world.sense()

    def command(self, cmd) -> None:
        self.world.command(cmd)

    def step(self, dt: float):
        t0 = time.perf_counter()
        try:
            return self.world.step(dt)
        finally:
            self.seconds += time.perf_counter() - t0


def make_world(kind: str, graph: NetGraph, terrain, **kw):
    """The world named ``kind`` for this robot on ``terrain``."""
    if kind == "kinematic":
        from hexnet.kinematics import KinematicWorld

        return KinematicWorld(graph.spec.robot.geometry, terrain, **kw)
    if kind == "sim2d":
        try:
            from sim2d.world import Sim2dWorld  # type: ignore[import-not-found]
        except ImportError:
            raise UsageError("the sim2d world is not available yet (it lands with the sim2d milestone); "
                             "use --world kinematic") from None
        return Sim2dWorld(graph.spec.robot.geometry, terrain, **kw)
    raise UsageError(f"unknown world {kind!r}; choose one of {', '.join(WORLDS)}")


def _gait_of(ex: Executor) -> str:
    """The gait being walked: a spontaneous free step that unweaves a leg keeps the gait's name."""
    if ex.resume_gait is not None:
        return ex.resume_gait
    for k in ex.sem.raisers:
        m = ex.state.mem[k]
        assert isinstance(m, RaiseMemory)
        return m.pending_gait or m.gait
    return FREE_GAIT


def simulate(graph: NetGraph, world, *, minutes: float, gait: str | None = None,
             switches: list[tuple[float, str]] = (), control_hz: float = 20.0, seed: int = 0,
             mode: Mode = Mode.ASYNC, delay: tuple[float, float] = (0.0, 0.05), sets: list[tuple[str, str, object]] = (),
             progress: Callable[[float], None] | None = None, meta: dict | None = None,
             crumble_rate: float = 0.0, planners=None) -> RunResult:
    """Run for ``minutes`` of simulated time; ``switches`` are (minute, gait) pairs applied in order.

    ``crumble_rate`` injects crumbling footholds: the expected number per supporting leg per
    minute, drawn from a seeded RNG. The environment is fair in the sense of DESIGN section 6, under
    the checker's assumption (``verify`` explores slips "guarded" so): footholds are lost one at a
    time, and only under a leg whose neighbours all support, none of them selected for lifting or
    exhibited free (else no network could help).

    ``planners`` is a :class:`hexnet.planners.PlannerHost` (or anything with ``start(ex)``,
    ``tick(ex)``, ``close()``, ``summary()``, ``events()`` and ``decisions``): it is asked before every
    control period and acts only through ``Executor.set_param``; its summary lands in
    ``metrics["planning"]`` and its decisions in the trace's meta (drawn on the leg-height plot).
    """
    if minutes <= 0:
        raise UsageError("--minutes must be positive")
    names = {g.name for g in graph.gaits} | {FREE_GAIT}
    for _m, g in list(switches) + ([(0.0, gait)] if gait else []):
        if g not in names:
            raise UsageError(f"unknown gait {g!r}; this spec declares: {', '.join(sorted(names))}")
    if crumble_rate < 0:
        raise UsageError("the crumble rate must not be negative")
    if crumble_rate and not hasattr(world, "crumble"):
        raise UsageError("this world cannot inject crumbling footholds")
    faults = random.Random(seed * 7919 + 1)
    crumbles = 0
    timed = _Timed(world)
    ex = Executor(graph, timed, mode=mode, control_hz=control_hz, seed=seed, delay=delay, gait=gait)
    for target, name, value in sets:
        ex.set_param(target, name, value)
    pending = sorted(switches)
    if planners is not None:
        planners.start(ex)
    robot = graph.spec.robot
    left = tuple(leg for leg in range(robot.legs) if robot.geometry.hips[leg][1] > 0)
    right = tuple(leg for leg in range(robot.legs) if robot.geometry.hips[leg][1] <= 0)
    trace = Trace(robot.legs, left, right, ex.dt, meta=dict(meta or {}))
    n_ticks = int(round(minutes * 60 * control_hz))
    start = ex.sensors.body.position[0]
    bumps = 0
    pending_bumps: list[tuple[float, int, float]] = []
    reactions: list[float] = []
    rises: list[float] = []
    min_margin = ex.sensors.body.margin
    tipped = False
    # A body counts as stopped when it advances less than this in a tick: exactly still in the
    # kinematic world; a physics world's body sways (and a leg against a rock pushes it back),
    # and the world says how slow counts as stopped.
    still_step = max(1e-7, float(getattr(world, "still_speed", 0.0)) * ex.dt)
    wall0 = time.perf_counter()
    last_x = start
    texts: dict = {}  # Event -> its description (events are values that recur)
    last_phase, phase_ints = None, ()
    contacts: dict[tuple[bool, ...], tuple[bool, ...]] = {}  # one tuple per contact pattern, shared by the ticks

    def describe(e) -> str:
        text = texts.get(e)
        if text is None:
            text = texts[e] = e.describe(graph)
        return text
    # The cyclic garbage collector is paused while walking: a tick makes no cycles (a 30-minute walk
    # leaves a few hundred cyclic objects), but the collector would scan the growing trace again and again.
    collecting = gc.isenabled()
    gc.disable()
    try:
        for n in range(n_ticks):
            while pending and pending[0][0] * 60 <= ex.time + 1e-9:
                _m, g = pending.pop(0)
                for k in ex.sem.raisers:
                    ex.set_param(ex.sem.node_ids[k], "gait", g)
            if crumble_rate:
                p = crumble_rate * ex.dt / 60.0
                gone = False  # a foothold crumbled in this tick: the network has not sensed it yet
                for leg in range(robot.legs):
                    if ex.state.phase[leg] is Phase.SUPPORT and faults.random() < p and not gone \
                            and ex.foothold_may_give_way(leg):
                        if world.crumble(leg):
                            crumbles += 1
                            gone = True
                            ex.sensors = world.sense()
            if planners is not None:
                planners.tick(ex)
            s = ex.tick()
            x = s.body.position[0]
            bumps += len(ex.bumps_now)
            # Reflex timing (paper, section 2.2): from the bump until the body has stopped and the
            # leg's reference has started to rise (the controller's reaction), and until the foot
            # itself has risen (which a leg at the top of its reach may not manage at once). A bump
            # the swing clears by itself (the network senses the foot free again first) needed no
            # reflex: it counts as handled when it cleared.
            for leg in ex.bumps_now:
                pending_bumps.append((ex.time, leg, ex.feet[leg][2], s.legs[leg].foot_world[2], False))
            still = []
            bumped = ex.state.bump
            for tb, leg, ref0, z0, reacted in pending_bumps:
                stopped = x - last_x < still_step
                cleared = not bumped[leg]
                if not reacted and (stopped and ex.feet[leg][2] > ref0 + 1e-4 or cleared):
                    reactions.append(ex.time - tb)
                    reacted = True
                if stopped and s.legs[leg].foot_world[2] > z0 + 1e-4 or cleared or ex.time - tb >= 10.0:
                    rises.append(ex.time - tb)
                    if not reacted:
                        reactions.append(ex.time - tb)  # never reacted within 10 s: counted as such
                else:
                    still.append((tb, leg, ref0, z0, reacted))
            pending_bumps = still
            last_x = x
            min_margin = min(min_margin, s.body.margin)
            phase = ex.state.phase
            if phase is not last_phase:
                last_phase, phase_ints = phase, tuple([int(p) for p in phase])
            legs = s.legs
            contact = tuple([leg.contact for leg in legs])
            contact = contacts.setdefault(contact, contact)
            body = s.body
            trace.append(_tick(ex.time, body.position, body.pitch, body.roll, tuple([leg.foot_world for leg in legs]),
                               phase_ints, contact, body.margin, _gait_of(ex),
                               tuple([describe(e) for e in ex.events]) if ex.events else (), tuple(ex.bumps_now)))
            if progress is not None and n % 200 == 0:
                progress((n + 1) / n_ticks)
            if s.body.tipped:
                tipped = True
                break
    finally:
        if collecting:
            gc.enable()
        if planners is not None:
            planners.close()
    wall = time.perf_counter() - wall0
    if progress is not None:
        progress(1.0)
    distance = ex.sensors.body.position[0] - start
    sim_minutes = ex.time / 60
    metrics = {
        "distance_m": round(distance, 4),
        "sim_minutes": round(sim_minutes, 4),
        "speed_m_per_min": round(distance / sim_minutes, 4) if sim_minutes > 0 else 0.0,
        "bumps": bumps,
        "bumps_per_m": round(bumps / distance, 4) if distance > 1e-6 else 0.0,
        "min_stability_margin_m": round(min_margin, 4),
        "max_bump_reaction_s": round(max(reactions), 3) if reactions else None,
        "max_bump_rise_s": round(max(rises), 3) if rises else None,
        "violations": [{"t": r.t, "name": r.name, "instance": r.text, "legs": list(r.legs),
                        "margin_m": round(r.margin, 4)} for r in ex.records],
        "tipped_over": tipped,
        "spontaneous_free_steps": ex.free_steps,
        "faults": {"crumbled_footholds": crumbles, "recovered_before_sensed": ex.recovered_unsensed},
        "gait_final": _gait_of(ex),
        "ticks": len(trace.ticks),
        "timing": {"wall_s": round(wall, 3), "real_time_factor": round(ex.time / wall, 1) if wall > 0 else None,
                   "world_share": round(timed.seconds / wall, 3) if wall > 0 else None,
                   "executor_share": round(1 - timed.seconds / wall, 3) if wall > 0 else None},
    }
    if planners is not None:
        metrics["planning"] = planners.summary()
        trace.meta["planner_events"] = [[t, text] for t, text in planners.events()]
        trace.meta["planner_decisions"] = [d.as_list() for d in planners.decisions]
    return RunResult(trace, metrics, ex.records)


def write_outputs(result: RunResult, out: str | os.PathLike, *, terrain=None, plots: bool = True) -> list[Path]:
    """Write ``trace.jsonl``, ``metrics.json`` and (unless ``plots`` is False) the three PNG plots."""
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    written = []
    with open(out / "trace.jsonl", "w", encoding="utf-8") as fh:
        result.trace.write(fh)
    written.append(out / "trace.jsonl")
    with open(out / "metrics.json", "w", encoding="utf-8") as fh:
        json.dump(result.metrics, fh, indent=2, sort_keys=True)
        fh.write("\n")
    written.append(out / "metrics.json")
    if plots:
        from hexnet.plots import plot_all

        written += plot_all(result.trace, out, terrain=terrain)
    return written


def progress_bar(stream=sys.stderr) -> Callable[[float], None]:
    """A one-line progress bar on ``stream`` (only when it is a terminal)."""
    if not getattr(stream, "isatty", lambda: False)():
        return lambda _f: None

    def show(frac: float) -> None:
        n = int(frac * 30)
        stream.write(f"\r[{'#' * n}{' ' * (30 - n)}] {frac * 100:5.1f}%")
        if frac >= 1.0:
            stream.write("\n")
        stream.flush()
    return show
