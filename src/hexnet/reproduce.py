"""``hexnet reproduce``: the paper's evidence regenerated on seeded Moore terrains, beside the paper's numbers.

Runs (each a :func:`hexnet.run.simulate` walk in the kinematic world):

(a) the blind wave-gait walk through rough terrain (paper, Figs. 8 and 9);
(b) gait switching, wave -> tetrapod -> tripod -> wave, with free-gait transitions (Figs. 7, 10);
(c) the same terrains walked without planning (the blind baseline: wave gait, default parameters)
    and with the planners on (step height, gait, posture; Fig. 12 and the speed result), one pair
    per seed;
(d) Dante II walking down a rocky slope (Fig. 4; 0.51 m/min average, 0.67 m/min sprint);
(e) the crawl (wave) and tetrapod gaits on flat ground (Fig. 6).

The terrain of (c) is a *patchy* Moore field (:func:`patchy_terrain`): stretches of the rough
preset's rock field alternating with clear stretches of fine gravel, as in the paper's Fig. 12
("in smooth terrain the step height is reduced and the gait changed to tripod"). Everything is
seeded: the same seeds give the same ``results.json`` byte for byte, except under ``timing``, whether the
walks run in this process, in ``workers`` local processes or on a Dask cluster (``scheduler``,
docs/scale-out.md).
"""

from __future__ import annotations

import contextlib
import dataclasses
import html
import json
import logging
import math
import os
import re
import signal
import statistics
import tempfile
import threading
import time
import uuid
from concurrent.futures import ProcessPoolExecutor
from dataclasses import dataclass
from pathlib import Path
from typing import Callable, Sequence

import numpy as np

from hexnet.errors import UsageError

__all__ = ["Job", "PAPER", "TARGETS", "patchy_terrain", "jobs_for", "run_job", "reproduce", "run_on_dask",
           "walk_on_worker", "write_report"]

PAPER = {"speed_without_planning_m_per_min": 0.23, "speed_with_planning_m_per_min": 0.47, "speed_ratio": 2.04,
         "dante_average_m_per_min": 0.51, "dante_sprint_m_per_min": 0.67}
"""The paper's figures (section 5)."""
TARGETS = {"speed_ratio": 2.0, "bump_reduction": 5.0}
"""Issue 6's targets: speed ratio with/without planning, and how many times fewer bumps per metre."""

ROUGH_LEN, CLEAR_LEN, FIRST_ROUGH = 2.0, 3.0, 1.0
"""Patchy terrain layout (m): rough stretches of 2 m from x = 1 m, then 3 m clear, repeating."""
GRAVEL_R_MAX = 0.06
"""Largest rock (radius, m) of the clear stretches: fine gravel at most 3 cm tall."""
CONNECT_TIMEOUT_S = 10.0
"""How long ``--scheduler ADDRESS`` waits for the scheduler before giving up (exit 2, not a hang)."""
DASK_INSTALL = "pip install 'hexnet[dask]'"


def patchy_terrain(seed: int, length: float, *, width: float = 3.0, rough_len: float = ROUGH_LEN,
                   clear_len: float = CLEAR_LEN, first: float = FIRST_ROUGH):
    """Moore's rock field (the ``rough`` preset) in stretches, fine gravel between them.

    Rocks of the rough field are kept where their centre lies in a rough stretch ``[first + k *
    (rough_len + clear_len), ... + rough_len)``; gravel (the same law, radius at most
    :data:`GRAVEL_R_MAX`) where it lies in a clear one. A boulder near the end of a rough stretch
    still reaches into the next clear one, as it would in the field.

    >>> t = patchy_terrain(3, 8.0)
    >>> t.name, max(r.height for r in t.rocks if not is_rough_x(r.x)) <= GRAVEL_R_MAX / 2
    ('patchy', True)
    """
    from hexnet.terrain import Terrain, _stamp, make_terrain

    rough = make_terrain("rough", seed=seed, size=(length, width))
    fine = make_terrain("rough", seed=seed + 100_003, size=(length, width), r_max=GRAVEL_R_MAX)
    period = rough_len + clear_len
    keep = [r for r in rough.rocks if is_rough_x(r.x, first, rough_len, period)]
    keep += [r for r in fine.rocks if not is_rough_x(r.x, first, rough_len, period)]
    layer = np.zeros_like(rough.elevation)
    if keep:
        arr = np.array([(r.x, r.y, r.radius, r.height) for r in keep], dtype=np.float64)
        _stamp(layer, rough.origin, rough.cell, arr[:, 0], arr[:, 1], arr[:, 2], arr[:, 3])
    params = (("clear_len", clear_len), ("first_rough", first), ("gravel_r_max", GRAVEL_R_MAX),
              ("rough_len", rough_len))
    return Terrain(layer, cell=rough.cell, origin=rough.origin, rocks=tuple(keep), name="patchy", seed=seed,
                   rock_model=rough.rock_model, params=params)


def is_rough_x(x: float, first: float = FIRST_ROUGH, rough_len: float = ROUGH_LEN,
               period: float = ROUGH_LEN + CLEAR_LEN) -> bool:
    """True where :func:`patchy_terrain` lays the rock field."""
    return x >= first and (x - first) % period < rough_len


@dataclass(frozen=True, slots=True)
class Job:
    """One walk of the reproduction: which run, spec, terrain, gait and planners, and what to draw."""

    run: str  # a, b, c-blind, c-planned, d, e-wave, e-tetrapod
    spec: str
    seed: int
    minutes: float
    terrain: str  # rough, patchy, gravel, flat, dante-slope
    gait: str | None = None
    switches: tuple[tuple[float, str], ...] = ()
    planners: bool = False
    plots: str | None = None  # directory (relative to the output) for this walk's figures
    length: float = 0.0
    layout: tuple[float, float] = (ROUGH_LEN, CLEAR_LEN)  # patchy terrain: rough and clear stretch lengths


def jobs_for(seeds: Sequence[int], *, quick: bool, spec: str, dante: str) -> list[Job]:
    """The walks of (a)-(e): one pair per seed for (c), one walk each for the others."""
    mc = 3.0 if quick else 10.0  # (c): minutes per walk
    mo = 2.0 if quick else 8.0  # the other runs
    first = seeds[0]
    jobs = [Job("a", spec, first, mo, "rough", gait="wave", plots="a_blind", length=3 + 1.2 * mo)]
    third = mo / 3
    jobs.append(Job("b", spec, first, mo, "gravel", gait="wave",
                    switches=((third, "tetrapod"), (2 * third, "tripod")), plots="b_switching",
                    length=3 + 2.0 * mo))
    # The quick walks are short: shorter stretches, so that they still cross rocks and clear ground.
    layout = (1.5, 2.0) if quick else (ROUGH_LEN, CLEAR_LEN)
    for s in seeds:
        length = 3 + 4.0 * mc
        jobs.append(Job("c-blind", spec, s, mc, "patchy", gait="wave", plots="c_blind" if s == first else None,
                        length=length, layout=layout))
        jobs.append(Job("c-planned", spec, s, mc, "patchy", gait="wave", planners=True,
                        plots="c_planned" if s == first else None, length=length, layout=layout))
    jobs.append(Job("d", dante, first, 4.0 if quick else 20.0, "dante-slope", plots="d_dante", length=30.0))
    jobs.append(Job("e-wave", spec, first, 1.0 if quick else 3.0, "flat", gait="wave", plots="e_wave",
                    length=8.0))
    jobs.append(Job("e-tetrapod", spec, first, 1.0 if quick else 3.0, "flat", gait="tetrapod",
                    plots="e_tetrapod", length=8.0))
    return jobs


def _terrain(job: Job):
    from hexnet.terrain import make_terrain

    if job.terrain == "patchy":
        return patchy_terrain(job.seed, job.length, rough_len=job.layout[0], clear_len=job.layout[1])
    if job.terrain == "gravel":
        return make_terrain("rough", seed=job.seed, size=(job.length, 3.0), r_max=GRAVEL_R_MAX)
    if job.terrain == "dante-slope":  # down a 10 degree slope strewn with rocks (Mount Spurr's crater wall)
        return make_terrain("rough-slope", seed=job.seed, size=(job.length, 8.0), slope_deg=-10.0, slope_start=3.0,
                            density=1.0)
    return make_terrain(job.terrain, seed=job.seed, size=(job.length, 3.0))


def run_job(job: Job, out: str | None = None) -> dict:
    """Walk ``job``; its metrics (without ``timing``), planner findings, and the figures it drew."""
    from hexnet.cli import _load_or_report
    from hexnet.run import make_world, simulate

    graph, _code = _load_or_report(job.spec)
    if graph is None:
        raise UsageError(f"cannot load {job.spec}")
    terrain = _terrain(job)
    world = make_world("kinematic", graph, terrain)
    host = None
    if job.planners:
        from hexnet.planners import PlannerHost, make_planner

        host = PlannerHost([make_planner(n) for n in ("step_height", "gait", "posture")], terrain)
    t0 = time.perf_counter()
    result = simulate(graph, world, minutes=job.minutes, gait=job.gait, switches=list(job.switches), seed=job.seed,
                      planners=host, meta={"run": job.run, "seed": job.seed, "terrain": job.terrain})
    wall = time.perf_counter() - t0
    m = dict(result.metrics)
    m.pop("timing", None)
    row = {"run": job.run, "seed": job.seed, "minutes": job.minutes, "terrain": job.terrain, "metrics": m,
           "wall_s": round(wall, 3), "layout": list(job.layout)}
    ticks = result.trace.ticks
    row["gait_share"] = {g: round(sum(1 for k in ticks if k.gait == g) / len(ticks), 4)
                         for g in sorted({k.gait for k in ticks})}
    if host is not None:
        row["lift"] = _lift_findings(result.trace.meta.get("planner_decisions", ()), terrain)
        row["tripod_clear_share"], row["tripod_rough_share"] = _tripod_where(ticks, job.layout)
    if job.plots and out is not None:
        from hexnet.plots import plot_all

        written = plot_all(result.trace, Path(out) / job.plots, terrain=terrain)
        row["figures"] = [str(Path(job.plots) / p.name) for p in written]
    return row


def _lift_findings(decisions, terrain) -> dict:
    """Mean lift height the step-height planner chose where the next stretch is rough vs clear."""
    rough, clear = [], []
    for t, planner, target, param, value, _why in decisions:
        if planner == "step_height" and param == "lift_height":
            (rough if value > 0.1 else clear).append(float(value))
    return {"high_steps": len(rough), "low_steps": len(clear),
            "mean_high_m": round(statistics.fmean(rough), 4) if rough else None,
            "mean_low_m": round(statistics.fmean(clear), 4) if clear else None}


def _tripod_where(ticks, layout: tuple[float, float]) -> tuple[float, float]:
    """Share of the ticks walked in tripod with the body over clear stretches, and over rough ones."""
    flags = [is_rough_x(k.body[0], FIRST_ROUGH, layout[0], layout[0] + layout[1]) for k in ticks]
    clear = [k for k, f in zip(ticks, flags) if not f]
    rough = [k for k, f in zip(ticks, flags) if f]
    share = (lambda ks: round(sum(1 for k in ks if k.gait == "tripod") / len(ks), 4) if ks else 0.0)
    return share(clear), share(rough)


def reproduce(out: str | os.PathLike, *, seeds: Sequence[int], quick: bool = False, workers: int = 1,
              spec: str | None = None, dante: str | None = None,
              progress: Callable[[float], None] | None = None, command: str = "",
              scheduler: str | None = None) -> dict:
    """Run (a)-(e), write ``results.json``, ``report.md`` and ``report.html`` into ``out``; the results.

    ``spec`` and ``dante`` default to the shipped specs (:func:`hexnet.shipped.shipped_spec`), found from
    any working directory. ``scheduler``: walk on the Dask cluster at this address, or on a new local one of ``workers``
    processes for ``"local"`` (:func:`run_on_dask`); ``None`` walks here or in a local process pool.
    """
    if not seeds:
        raise UsageError("reproduce needs at least one seed")
    if workers < 1:
        raise UsageError(f"--workers must be at least 1, not {workers}")
    from hexnet.shipped import shipped_spec

    spec = str(spec) if spec is not None else str(shipped_spec("hexapod.yaml"))
    dante = str(dante) if dante is not None else str(shipped_spec("dante2.yaml"))
    for p in (spec, dante):
        if not Path(p).is_file():
            raise UsageError(f"{p} not found (--spec and --dante name a hexapod and a Dante II spec)")
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    jobs = jobs_for(list(seeds), quick=quick, spec=spec, dante=dante)
    t0 = time.perf_counter()
    rows: list[dict] = []
    if progress:
        progress(0.0)
    where: dict = {"workers": workers}
    if scheduler is not None:
        rows, threads = run_on_dask(jobs, out, scheduler, workers=workers, progress=progress)
        where = {"workers": threads, "scheduler": scheduler}
    elif workers == 1:
        for k, j in enumerate(jobs):
            rows.append(run_job(j, str(out)))
            if progress:
                progress((k + 1) / len(jobs))
    else:
        with ProcessPoolExecutor(max_workers=workers) as pool:
            # Longest walks first so that the pool ends together; results kept in job order.
            order = sorted(range(len(jobs)), key=lambda i: -jobs[i].minutes)
            futures = {i: pool.submit(run_job, jobs[i], str(out)) for i in order}
            done = 0
            got: dict[int, dict] = {}
            for i in order:
                got[i] = futures[i].result()
                done += 1
                if progress:
                    progress(done / len(jobs))
            rows = [got[i] for i in range(len(jobs))]
    results = summarise(rows, seeds=list(seeds), quick=quick)
    results["command"] = command
    results["timing"] = {"wall_s": round(time.perf_counter() - t0, 2), **where,
                         "walk_wall_s": {f"{r['run']}:{r['seed']}": r["wall_s"] for r in rows}}
    for r in rows:
        r.pop("wall_s", None)
    with open(out / "results.json", "w", encoding="utf-8") as fh:
        json.dump(results, fh, indent=2, sort_keys=True)
        fh.write("\n")
    write_report(results, out)
    return results


# -- the walks on a Dask cluster --------------------------------------------------------------------

_WALK_LOCK = threading.Lock()
"""One walk at a time per worker process: a walk is pure-Python CPU work (threads only share the GIL)
and figures are drawn under ``matplotlib.rc_context``, which sets process-wide rcParams."""


def walk_on_worker(job: Job, spec_text: str) -> tuple[dict, dict[str, bytes]]:
    """:func:`run_job` on a Dask worker that shares no files with the client.

    The spec comes as text and is written to a scratch directory; the figures are drawn there and go
    back as bytes (``{path relative to the report: PNG}``), so the client writes them beside its report.
    """
    with _WALK_LOCK, tempfile.TemporaryDirectory(prefix="hexnet-walk-") as tmp:
        spec = Path(tmp) / Path(job.spec).name  # the same file name, so any diagnostic reads the same
        spec.write_text(spec_text, encoding="utf-8")
        figs = Path(tmp) / "out"
        row = run_job(dataclasses.replace(job, spec=str(spec)), str(figs))
        return row, {f: (figs / f).read_bytes() for f in row.get("figures", ())}


def run_on_dask(jobs: Sequence[Job], out: Path, scheduler: str, *, workers: int = 1,
                progress: Callable[[float], None] | None = None) -> tuple[list[dict], int]:
    """Walk ``jobs`` on the Dask cluster at ``scheduler`` (``"local"``: a new LocalCluster of ``workers``
    single-threaded processes); their rows in job order, whatever order they finish in, and the cluster's
    thread count. Figures are written under ``out``.
    """
    try:
        from distributed import Client, LocalCluster, as_completed
        from distributed.comm import resolve_address
    except ImportError:
        raise UsageError(f"--scheduler needs Dask: {DASK_INSTALL}") from None
    if scheduler != "local":
        try:  # before Client(): one built on a malformed address stalls 20 s at exit and prints a traceback
            resolve_address(scheduler)
        except (OSError, ValueError) as exc:
            raise UsageError(f"--scheduler {scheduler}: not a Dask scheduler address (tcp://host:8786 or local): "
                             f"{exc}") from None
    texts = {p: Path(p).read_text(encoding="utf-8") for p in sorted({j.spec for j in jobs})}
    with contextlib.ExitStack() as stack:
        target: object = scheduler
        if scheduler == "local":
            # No dashboard; the scheduler's HTTP server on a free loopback port (its default, 8787, warns
            # when another cluster holds it); errors logged, not the warnings of workers closed mid-walk.
            with _workers_ignore_ctrl_c():
                target = stack.enter_context(LocalCluster(n_workers=workers, threads_per_worker=1, processes=True,
                                                          dashboard_address=None, silence_logs=logging.ERROR,
                                                          scheduler_kwargs={"dashboard_address": "127.0.0.1:0"}))
        try:
            client = stack.enter_context(Client(target, timeout=CONNECT_TIMEOUT_S, set_as_default=False))
        except (OSError, ValueError) as exc:  # refused, timed out, or not an address
            reason = (str(exc).splitlines() or [type(exc).__name__])[0]
            raise UsageError(f"cannot connect to the Dask scheduler at {scheduler}: {reason}") from None
        _same_versions(client)
        threads = sum(client.nthreads().values())
        tag = uuid.uuid4().hex[:8]  # this sweep's keys, apart from another sweep's on a shared cluster
        # Each spec goes to the cluster once, not inside each of thousands of tasks.
        sent = {p: client.scatter([t], hash=False)[0] for p, t in texts.items()}
        # Longest walks first (higher priority runs first) so that the workers end together.
        index = {client.submit(walk_on_worker, j, sent[j.spec], key=f"hexnet-walk-{j.run}-{j.seed}-{tag}",
                               priority=round(60 * j.minutes), pure=False): i for i, j in enumerate(jobs)}
        rows: list[dict | None] = [None] * len(jobs)
        for done, fut in enumerate(as_completed(index, loop=client.loop), 1):
            i = index.pop(fut)  # the cluster forgets a walk's result once it is here
            row, figures = fut.result()
            for rel, data in figures.items():
                path = out / rel
                path.parent.mkdir(parents=True, exist_ok=True)
                path.write_bytes(data)
            rows[i] = row  # by job index: results.json does not depend on who finished first
            if progress:
                progress(done / len(jobs))
    return [r for r in rows if r is not None], threads


@contextlib.contextmanager
def _workers_ignore_ctrl_c():
    """SIGINT ignored while the local workers start, so that they inherit that (Python keeps an inherited
    SIG_IGN): Ctrl-C interrupts the client alone, which closes them, instead of every worker printing
    its own traceback."""
    if threading.current_thread() is not threading.main_thread():
        yield
        return
    previous = signal.signal(signal.SIGINT, signal.SIG_IGN)
    try:
        yield
    finally:
        signal.signal(signal.SIGINT, previous)


SAME_ON_WORKERS = ("python", "hexnet", "numpy", "matplotlib")
"""What a worker must have as the client has it for its walks (and figures) to be the local path's."""


def _same_versions(client) -> None:
    """A :class:`UsageError` naming the first worker without hexnet, or with another version of
    :data:`SAME_ON_WORKERS` than this client's (workers that join later are not checked)."""
    versions = client.get_versions(packages=[p for p in SAME_ON_WORKERS if p != "python"])
    ours = versions["client"]["packages"]
    for addr, worker in sorted(versions["workers"].items()):
        theirs = worker["packages"]
        if theirs.get("hexnet") is None:
            raise UsageError(f"the Dask worker {addr} cannot import hexnet: install it there ({DASK_INSTALL})")
        for pkg in SAME_ON_WORKERS:
            if theirs.get(pkg) != ours.get(pkg):
                raise UsageError(f"the Dask worker {addr} has {pkg} {theirs.get(pkg)}, this client {ours.get(pkg)}: "
                                 "its walks could differ from the local path's; install the same versions there")


def _stats(values: list[float]) -> dict:
    return {"mean": round(statistics.fmean(values), 4), "min": round(min(values), 4), "max": round(max(values), 4),
            "stdev": round(statistics.stdev(values), 4) if len(values) > 1 else 0.0}


def summarise(rows: list[dict], *, seeds: list[int], quick: bool) -> dict:
    """The numbers of results.json from the walks' rows."""
    by = {}
    for r in rows:
        by.setdefault(r["run"], []).append(r)
    blind, planned = by["c-blind"], by["c-planned"]
    per_seed = []
    for b, p in zip(blind, planned):
        bm, pm = b["metrics"], p["metrics"]
        per_seed.append({
            "seed": b["seed"],
            "speed_without_m_per_min": bm["speed_m_per_min"], "speed_with_m_per_min": pm["speed_m_per_min"],
            "speed_ratio": round(pm["speed_m_per_min"] / bm["speed_m_per_min"], 4) if bm["speed_m_per_min"] else None,
            "bumps_without": bm["bumps"], "bumps_with": pm["bumps"],
            "bumps_per_m_without": bm["bumps_per_m"], "bumps_per_m_with": pm["bumps_per_m"],
            "distance_without_m": bm["distance_m"], "distance_with_m": pm["distance_m"],
            "tripod_share_clear": p.get("tripod_clear_share"), "tripod_share_rough": p.get("tripod_rough_share"),
            "lift": p.get("lift"), "planner_failures": len(pm.get("planning", {}).get("failures", [])),
        })
    sw = [r["speed_without_m_per_min"] for r in per_seed]
    sp = [r["speed_with_m_per_min"] for r in per_seed]
    # Bumps per metre over all seeds: total bumps over total distance (a seed with few metres counts less).
    bw = sum(r["bumps_without"] for r in per_seed) / max(1e-9, sum(r["distance_without_m"] for r in per_seed))
    bp = sum(r["bumps_with"] for r in per_seed) / max(1e-9, sum(r["distance_with_m"] for r in per_seed))
    ratio = statistics.fmean(sp) / statistics.fmean(sw) if statistics.fmean(sw) > 0 else 0.0
    reduction = bw / bp if bp > 0 else (math.inf if bw > 0 else 1.0)
    violations = sum(len(r["metrics"]["violations"]) for r in rows)
    tips = sum(1 for r in rows if r["metrics"]["tipped_over"])
    d = by["d"][0]["metrics"]
    res = {
        "quick": quick, "seeds": seeds, "layout": list(blind[0].get("layout", (ROUGH_LEN, CLEAR_LEN))),
        "speed_without_planning_m_per_min": round(statistics.fmean(sw), 4),
        "speed_with_planning_m_per_min": round(statistics.fmean(sp), 4),
        "speed_ratio": round(ratio, 4),
        "bumps_per_m_without": round(bw, 4), "bumps_per_m_with": round(bp, 4),
        "bump_reduction": round(reduction, 4) if math.isfinite(reduction) else "inf",
        "violations": violations, "tip_overs": tips,
        "spread": {"speed_without": _stats(sw), "speed_with": _stats(sp),
                   "speed_ratio": _stats([r["speed_ratio"] or 0.0 for r in per_seed]),
                   "bumps_per_m_without": _stats([r["bumps_per_m_without"] for r in per_seed]),
                   "bumps_per_m_with": _stats([r["bumps_per_m_with"] for r in per_seed])},
        "per_seed": per_seed,
        "dante": {"speed_m_per_min": d["speed_m_per_min"], "distance_m": d["distance_m"], "bumps": d["bumps"],
                  "tipped_over": d["tipped_over"], "violations": len(d["violations"])},
        "paper": PAPER,
        "runs": rows,
    }
    res["targets"] = {
        "speed_ratio": {"target": TARGETS["speed_ratio"], "ours": res["speed_ratio"],
                        "met": ratio >= TARGETS["speed_ratio"]},
        "bump_reduction": {"target": TARGETS["bump_reduction"], "ours": res["bump_reduction"],
                           "met": reduction >= TARGETS["bump_reduction"]},
        "zero_violations": {"target": 0, "ours": violations, "met": violations == 0},
        "zero_tip_overs": {"target": 0, "ours": tips, "met": tips == 0},
        "seeds_at_least_10": {"target": 10, "ours": len(seeds), "met": len(seeds) >= 10},
    }
    return res


# -- the report ------------------------------------------------------------------------------------

def _fmt(v) -> str:
    if isinstance(v, float):
        return f"{v:.3f}"
    return str(v)


def write_report(res: dict, out: Path) -> list[Path]:
    """``report.md`` and ``report.html`` from the results."""
    rows = {(r["run"], r["seed"]): r for r in res["runs"]}
    first = res["seeds"][0]
    t = res["targets"]
    lines = ["# hexnet reproduce: Wettergreen & Thorpe, side by side", ""]
    if res["quick"]:
        lines += ["**Quick run** (few seeds, short walks): a smoke test of the directions of the effects, "
                  "not the paper's figures. Run without `--quick` for the targets.", ""]
    lines += [f"Command: `{res.get('command') or 'hexnet reproduce'}`; seeds {', '.join(map(str, res['seeds']))}.", "",
              "## Paper versus ours", "",
              "| quantity | paper | ours |", "|---|---|---|",
              f"| speed without planning (m/min) | 0.23 | {res['speed_without_planning_m_per_min']:.3f} "
              f"(per seed {res['spread']['speed_without']['min']:.3f} to {res['spread']['speed_without']['max']:.3f}) |",
              f"| speed with planning (m/min) | 0.47 | {res['speed_with_planning_m_per_min']:.3f} "
              f"(per seed {res['spread']['speed_with']['min']:.3f} to {res['spread']['speed_with']['max']:.3f}) |",
              f"| speed ratio | 2.04 | {res['speed_ratio']:.3f} |",
              f"| bumps per metre without / with planning | \"dramatic decrease\" | "
              f"{res['bumps_per_m_without']:.3f} / {res['bumps_per_m_with']:.3f} "
              f"({_fmt(res['bump_reduction'])}x fewer) |",
              f"| Dante II speed (m/min) | 0.51 average, 0.67 sprint | {res['dante']['speed_m_per_min']:.3f} |",
              f"| invariant violations, tip-overs (all runs) | none reported | {res['violations']}, {res['tip_overs']} |",
              "", "## Targets (issue 6)", "", "| target | wanted | ours | met |", "|---|---|---|---|"]
    wanted = {"speed_ratio": ">= 2.0", "bump_reduction": ">= 5x fewer", "zero_violations": "0",
              "zero_tip_overs": "0", "seeds_at_least_10": ">= 10 seeds"}
    for k, v in t.items():
        lines.append(f"| {k} | {wanted[k]} | {_fmt(v['ours'])} | {'yes' if v['met'] else '**NO, missed**'} |")
    missed = [k for k, v in t.items() if not v["met"]]
    lines += ["", ("Every target is met." if not missed else
                   f"**Missed: {', '.join(missed)}.** The numbers above are what this run measured; "
                   "nothing is adjusted to meet a target."), ""]
    from hexnet.planners import GaitPlanner

    gp = GaitPlanner()
    pace = ", ".join(f"{g} at {v:g} m/s" for g, v in sorted(gp.speeds.items()))
    lines += ["## (c) The same terrains with and without planning (Fig. 12 and the speed result)", "",
              f"Terrain: patchy Moore fields, {res['layout'][0]:g} m of the rough preset's rocks (five times Moore's law, "
              f"radius 2-50 cm) from x = {FIRST_ROUGH:g} m, then {res['layout'][1]:g} m of fine gravel (at most "
              f"{GRAVEL_R_MAX / 2 * 100:.0f} cm tall), repeating. Without planning: the wave gait, default "
              "parameters (lift 0.10 m, body speed 0.02 m/s). With planning: the same start with the step-height, "
              f"gait ({gp.fast} when the {gp.lookahead:g} m ahead is clear, {gp.rough} when it is rough; pace "
              f"{pace} while the path is seen) and posture planners on. Most of the speed gain is the pace: blind, "
              "the body creeps so that the bump reflex catches a rock it could not know of; with the rocks ahead "
              "mapped and each foot lifted over them it need not. The rest is the tripod on clear ground, so the "
              "gain grows with the share of clear ground.", "",
              "| seed | without (m/min) | with (m/min) | ratio | bumps without | bumps with | bumps/m without | "
              "bumps/m with | tripod share on clear ground | tripod share on rocks |",
              "|---|---|---|---|---|---|---|---|---|---|"]
    for r in res["per_seed"]:
        lines.append(f"| {r['seed']} | {r['speed_without_m_per_min']:.3f} | {r['speed_with_m_per_min']:.3f} | "
                     f"{_fmt(r['speed_ratio'])} | {r['bumps_without']} | {r['bumps_with']} | "
                     f"{r['bumps_per_m_without']:.3f} | {r['bumps_per_m_with']:.3f} | "
                     f"{_fmt(r['tripod_share_clear'])} | {_fmt(r['tripod_share_rough'])} |")
    sp = res["spread"]
    lines += ["", f"Spread (mean, stdev): without {sp['speed_without']['mean']:.3f} ± {sp['speed_without']['stdev']:.3f}"
              f" m/min; with {sp['speed_with']['mean']:.3f} ± {sp['speed_with']['stdev']:.3f} m/min; ratio per seed "
              f"{sp['speed_ratio']['min']:.2f} to {sp['speed_ratio']['max']:.2f}.", ""]
    lift = rows.get(("c-planned", first), {}).get("lift") or {}
    if lift:
        lines += [f"Step heights chosen (seed {first}): {lift['high_steps']} high steps (mean "
                  f"{_fmt(lift['mean_high_m'])} m) among rocks, {lift['low_steps']} low ones (mean "
                  f"{_fmt(lift['mean_low_m'])} m) in clear terrain.", ""]
    lines += _figs(rows.get(("c-blind", first)), "Without planning (seed %d)" % first)
    lines += _figs(rows.get(("c-planned", first)), "With planning (seed %d): planner decisions drawn as dotted lines"
                   % first)
    a = rows.get(("a", first))
    lines += ["## (a) Blind wave-gait walk through rough terrain (Figs. 8 and 9)", "", _walk_line(a), ""]
    lines += _figs(a, "Blind wave gait")
    b = rows.get(("b", first))
    lines += ["## (b) Gait switching with free-gait transitions (Figs. 7 and 10)", "",
              _walk_line(b) + f" Switches wave -> tetrapod -> tripod; {b['metrics']['spontaneous_free_steps']} "
              "spontaneous free-gait steps unwove legs at their limits.", ""]
    lines += _figs(b, "Gait switching")
    d = rows.get(("d", first))
    lines += ["## (d) Dante II down a rocky slope (Fig. 4)", "",
              _walk_line(d) + " Paper: 0.51 m/min average over up to 3 h, 0.67 m/min sprint.", ""]
    if d and d["metrics"]["speed_m_per_min"] < 0.2:
        lines += ["**Dante II falls far short of the paper's speed here**: in the kinematic world's frame-walker "
                  "mode its frame stroke stalls after a step or two (a known limitation, see the README).", ""]
    lines += _figs(d, "Dante II")
    lines += ["## (e) Crawl (wave) and tetrapod gaits (Fig. 6)", ""]
    for run in ("e-wave", "e-tetrapod"):
        lines += [_walk_line(rows.get((run, first))), ""]
        lines += _figs(rows.get((run, first)), run[2:])
    md = "\n".join(lines) + "\n"
    (out / "report.md").write_text(md, encoding="utf-8")
    (out / "report.html").write_text(_html(md), encoding="utf-8")
    return [out / "report.md", out / "report.html"]


def _walk_line(r: dict | None) -> str:
    if r is None:
        return "(not run)"
    m = r["metrics"]
    return (f"Seed {r['seed']}, {r['minutes']:g} min on {r['terrain']} terrain: {m['distance_m']:.2f} m at "
            f"{m['speed_m_per_min']:.3f} m/min, {m['bumps']} bumps ({m['bumps_per_m']:.2f}/m), "
            f"min stability margin {m['min_stability_margin_m']:.3f} m, {len(m['violations'])} violations"
            f"{', tipped over' if m['tipped_over'] else ''}.")


def _figs(r: dict | None, caption: str) -> list[str]:
    if not r or not r.get("figures"):
        return []
    return [f"![{caption}: {Path(f).stem.replace('_', ' ')}]({f})" for f in r["figures"]] + [""]


def _html(md: str) -> str:
    """A small Markdown subset (headings, tables, images, bold, code, paragraphs) as a standalone page."""
    out, table = [], []

    def inline(s: str) -> str:
        s = html.escape(s)
        s = re.sub(r"!\[([^\]]*)\]\(([^)]*)\)", r'<figure><img src="\2" alt="\1" style="max-width:100%">'
                   r'<figcaption>\1</figcaption></figure>', s)
        s = re.sub(r"\*\*([^*]+)\*\*", r"<strong>\1</strong>", s)
        return re.sub(r"`([^`]+)`", r"<code>\1</code>", s)

    def flush() -> None:
        if table:
            cells = [[c.strip() for c in row.strip("|").split("|")] for row in table if not set(row) <= set("|-")]
            out.append("<table>" + "".join(
                "<tr>" + "".join(f"<{'th' if i == 0 else 'td'}>{inline(c)}</{'th' if i == 0 else 'td'}>" for c in row)
                + "</tr>" for i, row in enumerate(cells)) + "</table>")
            table.clear()
    for line in md.splitlines():
        if line.startswith("|"):
            table.append(line)
            continue
        flush()
        if line.startswith("#"):
            level = len(line) - len(line.lstrip("#"))
            out.append(f"<h{level}>{inline(line[level:].strip())}</h{level}>")
        elif line.strip():
            out.append(f"<p>{inline(line)}</p>")
    flush()
    return ("<!doctype html><html><head><meta charset=\"utf-8\"><title>hexnet reproduce</title><style>"
            "body{font-family:sans-serif;max-width:70em;margin:2em auto}table{border-collapse:collapse}"
            "td,th{border:1px solid #bbb;padding:2px 6px}</style></head><body>\n" + "\n".join(out) + "\n</body></html>\n")
