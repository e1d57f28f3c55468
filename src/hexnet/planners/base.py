"""The planner seam: what a planner sees, what it may do, and the host that keeps walking safe.

A planner (paper, section 5 and Fig. 11) is narrowly focused: it reads the elevation grid ahead of
the robot (within a sensing range) and the robot's state, and predicts values of behavior
parameters. It never drives servos or sends messages: the :class:`PlannerHost` applies its
answer through :meth:`hexnet.runtime.Executor.set_param`, the same seam the operator uses.

"If the planner fails or is too late, the robot still walks robustly": the host asks each planner
every ``period_s`` of simulated time and

* a planner that **raises** is retired for the rest of the walk;
* a planner that **stalls** (no answer within ``stall_s`` seconds of wall-clock time) is retired,
  and its thread is left behind (a daemon);
* an answer that is **late** (its simulated ``latency_s`` exceeds the planner's deadline) is
  dropped;

and in every case the parameters that planner had set go back to the behaviors' defaults (the
values they had before the planner first changed them). Every change and every failure is logged
as a :class:`Decision`. Wall-clock time decides only whether a planner stalled; a planner that
answers within ``stall_s`` leaves no trace of wall-clock time in the results.
"""

from __future__ import annotations

import math
import queue
import threading
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any, Protocol, Sequence, runtime_checkable

import numpy as np

from hexnet.errors import UsageError
from hexnet.vocabulary import Phase

if TYPE_CHECKING:
    from hexnet.runtime import Executor
    from hexnet.world import BodySensors, LegSensors

__all__ = ["Setting", "Answer", "Observation", "LocalMap", "Planner", "PlannerHost", "Decision",
           "OperatorSchedule", "SENSING_RANGE"]

SENSING_RANGE = 1.5
"""Default sensing range (m ahead of the body centre) of the elevation grid planners may read."""
BEHIND = 1.0
"""How far behind the body centre (m) the local map still reaches (the rear feet stand there)."""


@dataclass(frozen=True, slots=True)
class Setting:
    """Set ``param`` of ``target`` (a behavior, ``free_leg``, or an instance, ``free_leg[2]``) to ``value``."""

    target: str
    param: str
    value: object
    why: str = ""
    """A few words for the log and the plots (``"rock 0.21 m ahead"``); empty: not drawn on plots."""


@dataclass(frozen=True, slots=True)
class Answer:
    """A planner's answer and how long (simulated seconds) it took to compute it."""

    settings: tuple[Setting, ...]
    latency_s: float = 0.0


@dataclass(frozen=True, slots=True)
class Decision:
    """One logged entry: a parameter change, or a planner's failure (``param`` is then ``"failure"``)."""

    t: float
    planner: str
    target: str
    param: str
    value: object
    why: str = ""

    def as_list(self) -> list:
        return [round(self.t, 3), self.planner, self.target, self.param, self.value, self.why]


class LocalMap:
    """The elevation grid as far as the robot senses: ``[x_min, x_max]`` along the walk.

    Heights outside the window are unknown (``nan``): a planner cannot see past its sensing range.

    >>> from hexnet.terrain import make_terrain
    >>> m = LocalMap(make_terrain("step", size=(4.0, 1.0)), 0.0, 3.5)
    >>> m.height(3.2, 0.0), math.isnan(m.height(3.8, 0.0))
    (0.08, True)
    >>> m.max_height(2.0, 3.2, -0.1, 0.1)
    0.08
    """

    def __init__(self, terrain: Any, x_min: float, x_max: float):
        self.terrain, self.x_min, self.x_max = terrain, float(x_min), float(x_max)
        self._grid = hasattr(terrain, "elevation") and hasattr(terrain, "cell")

    def height(self, x: float, y: float) -> float:
        """Terrain height at ``(x, y)``, or ``nan`` beyond the sensing window."""
        if not self.x_min <= x <= self.x_max:
            return math.nan
        return float(self.terrain.height(x, y))

    def window(self, x0: float, x1: float, y0: float, y1: float) -> np.ndarray:
        """Grid heights in the rectangle, clipped to the sensing window (an empty array if none)."""
        x0, x1 = max(x0, self.x_min), min(x1, self.x_max)
        if x1 < x0 or y1 < y0:
            return np.empty(0)
        if not self._grid:  # any height field: sample it every 2 cm
            xs = np.arange(x0, x1 + 1e-9, 0.02)
            ys = np.arange(y0, y1 + 1e-9, 0.02)
            return np.array([[self.terrain.height(x, y) for x in xs] for y in ys])
        t = self.terrain
        ox, oy = t.origin
        ny, nx = t.elevation.shape
        i0, i1 = max(0, math.ceil((x0 - ox) / t.cell - 1e-9)), min(nx - 1, math.floor((x1 - ox) / t.cell + 1e-9))
        j0, j1 = max(0, math.ceil((y0 - oy) / t.cell - 1e-9)), min(ny - 1, math.floor((y1 - oy) / t.cell + 1e-9))
        if i1 < i0 or j1 < j0:  # narrower than a cell: the interpolated heights at the corners
            return np.array([self.terrain.height(x, y) for x in (x0, x1) for y in (y0, y1)])
        return t.elevation[j0:j1 + 1, i0:i1 + 1]

    def max_height(self, x0: float, x1: float, y0: float, y1: float) -> float:
        """Highest point in the rectangle within the window; ``nan`` if none of it is sensed."""
        w = self.window(x0, x1, y0, y1)
        return float(w.max()) if w.size else math.nan

    def beyond(self, x: float) -> bool:
        """True if ``x`` is past the sensing range (the planner cannot know what is there)."""
        return x > self.x_max


@dataclass(frozen=True, slots=True)
class Observation:
    """What a planner is given: the time, the robot's state and the local map."""

    t: float
    body: BodySensors
    legs: tuple[LegSensors, ...]
    phases: tuple[Phase, ...]
    gait: str
    fronts: tuple[float, ...]
    """Body-frame x of each leg's foothold at the front of its stride (where a recovered foot lands)."""
    homes: tuple[tuple[float, float, float], ...]
    """Nominal body-frame foot positions."""
    stride: float
    groups: int
    """Groups in the current gait's cycle (6 for wave): the body advances ``stride / groups`` per step."""
    body_length: float
    tread: float
    map: LocalMap
    defaults: dict[tuple[str, str], object] = field(default_factory=dict)
    """Parameter values before any planner changed them, by (behavior instance, parameter)."""
    bump_forces: tuple[float, ...] = ()
    """Each leg's free_leg ``bump_force`` before any planner changed it (N; NaN: the leg has no free_leg)."""

    @property
    def step_advance(self) -> float:
        """How far the body moves in one step of the current gait (m)."""
        return self.stride / max(1, self.groups)


@runtime_checkable
class Planner(Protocol):
    """A narrowly focused planner: a name, how often to ask it, and its answer to an observation."""

    name: str
    period_s: float

    def plan(self, obs: Observation) -> Sequence[Setting] | Answer:
        """The parameters to set now (an :class:`Answer` to also state the computing time)."""
        ...


class OperatorSchedule:
    """Operator guidance (paper, Fig. 11): set parameters at given simulated minutes.

    ``schedule`` holds ``(minute, behavior, param, value)``; each applies once, at the first
    planning period at or after its minute, through the same seam as a planner.
    """

    name = "operator"
    period_s = 0.05

    def __init__(self, schedule: Sequence[tuple[float, str, str, object]]):
        for m, *_ in schedule:
            if not (isinstance(m, (int, float)) and m >= 0 and math.isfinite(m)):
                raise UsageError(f"--set-at minute must be a non-negative number, not {m!r}")
        self._todo = sorted(schedule, key=lambda s: s[0])

    def plan(self, obs: Observation) -> list[Setting]:
        out = []
        while self._todo and self._todo[0][0] * 60 <= obs.t + 1e-9:
            m, target, param, value = self._todo.pop(0)
            out.append(Setting(target, param, value, f"operator {param}={value:g}" if isinstance(value, float)
                               else f"operator {param}={value}"))
        return out


class _Stalled(Exception):
    pass


class _Worker:
    """A daemon thread that runs one planner's calls, so a planner that hangs cannot stop the walk."""

    def __init__(self, planner: Planner):
        self.planner = planner
        self.requests: queue.Queue = queue.Queue()
        self.replies: queue.Queue = queue.Queue()
        self.thread = threading.Thread(target=self._serve, name=f"planner-{planner.name}", daemon=True)
        self.thread.start()

    def _serve(self) -> None:
        while True:
            obs = self.requests.get()
            if obs is None:
                return
            try:
                self.replies.put((True, self.planner.plan(obs)))
            except BaseException as exc:  # noqa: BLE001 - any failure of a planner is the host's to handle
                self.replies.put((False, exc))

    def call(self, obs: Observation, timeout: float):
        self.requests.put(obs)
        try:
            ok, value = self.replies.get(timeout=timeout)
        except queue.Empty:
            raise _Stalled() from None
        if not ok:
            raise value
        return value

    def close(self) -> None:
        self.requests.put(None)


class PlannerHost:
    """Asks planners for parameters as the robot walks, and applies their answers in time or not at all.

    ``terrain`` is what the planners' :class:`LocalMap` reads; ``sensing_range`` (m ahead of the body
    centre) bounds it. ``deadline_s`` (default: each planner's own period) is the simulated time an
    answer may take; ``stall_s`` the wall-clock seconds a call may take before the planner counts
    as stalled (``None``: call planners directly, in this thread, with no stall guard).

    :func:`hexnet.run.simulate` calls :meth:`start` once and :meth:`tick` before every control period.
    """

    def __init__(self, planners: Sequence[Planner], terrain: Any, *, sensing_range: float = SENSING_RANGE,
                 deadline_s: float | None = None, stall_s: float | None = 2.0):
        if sensing_range <= 0:
            raise UsageError(f"the sensing range must be positive, not {sensing_range!r}")
        names = [p.name for p in planners]
        if len(set(names)) != len(names):
            raise UsageError(f"planner names must be unique: {names}")
        self.planners = list(planners)
        self.terrain, self.sensing_range = terrain, float(sensing_range)
        self.deadline_s, self.stall_s = deadline_s, stall_s
        self.decisions: list[Decision] = []
        self.retired: dict[str, str] = {}
        self.late: dict[str, int] = {p.name: 0 for p in self.planners}
        self.calls: dict[str, int] = {p.name: 0 for p in self.planners}
        self._next: dict[str, float] = {p.name: 0.0 for p in self.planners}
        self._queued: list[tuple[float, str, tuple[Setting, ...]]] = []  # (apply at, planner, settings)
        self._defaults: dict[tuple[str, str], object] = {}
        self._current: dict[tuple[str, str], object] = {}
        self._owned: dict[str, set[tuple[str, str]]] = {p.name: set() for p in self.planners}
        self._workers: dict[str, _Worker] = {}
        self._deferred_gait: list[tuple[str, Setting]] = []
        self._ex: Executor | None = None
        self._spec_bumps: tuple[float, ...] | None = None

    # -- wiring -------------------------------------------------------------------------------------
    def start(self, ex: Executor) -> None:
        self._ex = ex
        if self.stall_s is not None:
            self._workers = {p.name: _Worker(p) for p in self.planners}

    def close(self) -> None:
        for w in self._workers.values():
            w.close()
        self._workers = {}

    # -- one control period -------------------------------------------------------------------------
    def tick(self, ex: Executor) -> None:
        if self._ex is None:
            self.start(ex)
        now = ex.time
        if self._deferred_gait and ex.resume_gait is None:
            waiting, self._deferred_gait = self._deferred_gait, []
            for name, s in waiting:
                if name not in self.retired:
                    self._set(ex, name, s)
        if self._queued:
            due = [q for q in self._queued if q[0] <= now + 1e-9]
            if due:
                self._queued = [q for q in self._queued if q[0] > now + 1e-9]
                for _at, name, settings in due:
                    if name not in self.retired:
                        for s in settings:
                            self._set(ex, name, s)
        obs = None
        for p in self.planners:
            name = p.name
            if name in self.retired or self._next[name] > now + 1e-9:
                continue
            self._next[name] = now + p.period_s
            if obs is None:
                obs = self.observe(ex)
            self.calls[name] += 1
            try:
                answer = self._ask(p, obs)
            except _Stalled:
                self._fail(ex, name, "stalled", f"no answer within {self.stall_s:g} s")
                continue
            except Exception as exc:  # noqa: BLE001 - a planner's bug must not stop the walk
                self._fail(ex, name, "raised", f"{type(exc).__name__}: {exc}")
                continue
            if isinstance(answer, Answer):
                settings, latency = tuple(answer.settings), float(answer.latency_s)
            else:
                settings, latency = tuple(answer or ()), 0.0
            deadline = self.deadline_s if self.deadline_s is not None else p.period_s
            if not latency <= deadline:
                self.late[name] += 1
                self._fail(ex, name, "late", f"answered in {latency:g} s, deadline {deadline:g} s", retire=False)
                continue
            bad = [s for s in settings if not isinstance(s, Setting)]
            if bad:
                self._fail(ex, name, "raised", f"answered {bad[0]!r}, not a Setting")
                continue
            if latency <= 0:
                for s in settings:
                    self._set(ex, name, s)
            elif settings:
                self._queued.append((now + latency, name, settings))

    def _ask(self, p: Planner, obs: Observation):
        w = self._workers.get(p.name)
        if w is None:
            return p.plan(obs)
        return w.call(obs, self.stall_s)  # type: ignore[arg-type]

    def observe(self, ex: Executor) -> Observation:
        """The observation planners get now (a snapshot: sensors and phases are immutable values)."""
        from hexnet.run import _gait_of

        s = ex.sensors
        geo = ex.geometry
        gait = _gait_of(ex)
        groups = len(ex.sem.gait_groups.get(gait, ())) or ex.sem.legs
        homes = tuple(tuple(geo.foot(leg)) for leg in range(ex.sem.legs))
        fronts = tuple(h[0] + geo.stride / 2 for h in homes)
        x = s.body.position[0]
        local = LocalMap(self.terrain, x - BEHIND, x + self.sensing_range)
        return Observation(ex.time, s.body, s.legs, tuple(ex.state.phase), gait, fronts, homes,  # type: ignore[arg-type]
                           geo.stride, groups, geo.body_length, geo.tread, local, dict(self._defaults),
                           self._bump_forces(ex))

    def _bump_forces(self, ex: Executor) -> tuple[float, ...]:
        """Per leg, its free_leg's bump_force as the spec sets it (remembered: planners change it)."""
        if self._spec_bumps is None:
            by_leg = {n.leg: ex.param(k, "bump_force") for k, n in enumerate(ex.graph.nodes)
                      if n.name == "free_leg" and n.leg is not None}
            self._spec_bumps = tuple(float(by_leg.get(leg, math.nan)) for leg in range(ex.sem.legs))
        return self._spec_bumps

    # -- applying and undoing -----------------------------------------------------------------------
    def _instances(self, ex: Executor, target: str) -> list[str]:
        ids = [n.id for n in ex.graph.nodes if n.id == target or n.name == target]
        if not ids:
            raise UsageError(f"no behavior {target!r} in the network")
        return ids

    def _set(self, ex: Executor, name: str, s: Setting) -> None:
        try:
            ids = self._instances(ex, s.target)
        except UsageError as exc:
            self._fail(ex, name, "raised", str(exc))
            return
        if s.param == "gait" and ex.resume_gait is not None:
            # A spontaneous free-gait step is unweaving a leg; the executor resumes its gait
            # afterwards, so a gait chosen now is applied when that step is over.
            self._deferred_gait = [(n, d) for n, d in self._deferred_gait if n != name] + [(name, s)]
            return
        changed = False
        for node_id in ids:
            key = (node_id, s.param)
            if key not in self._defaults:
                k = next(i for i, n in enumerate(ex.graph.nodes) if n.id == node_id)
                self._defaults[key] = ex.param(k, s.param)
            old = self._current.get(key, self._defaults[key])
            if _same(old, s.value):
                continue
            ex.set_param(node_id, s.param, s.value)
            self._current[key] = s.value
            if name in self._owned:
                self._owned[name].add(key)
            changed = True
        if changed:
            self.decisions.append(Decision(round(ex.time, 3), name, s.target, s.param, s.value, s.why))

    def _fail(self, ex: Executor, name: str, kind: str, text: str, *, retire: bool = True) -> None:
        self.decisions.append(Decision(round(ex.time, 3), name, "-", "failure", kind, text))
        if retire:
            self.retired[name] = f"{kind}: {text}"
        self._queued = [q for q in self._queued if q[1] != name]
        self._deferred_gait = [(n, s) for n, s in self._deferred_gait if n != name]
        for key in sorted(self._owned.get(name, ())):
            default = self._defaults[key]
            if not _same(self._current.get(key, default), default):
                ex.set_param(key[0], key[1], default)
                self._current[key] = default
        self._owned[name] = set()

    # -- results ------------------------------------------------------------------------------------
    def events(self) -> list[tuple[float, str]]:
        """``(t, text)`` of the decisions worth drawing on plots (those with a ``why``, and failures)."""
        out = []
        for d in self.decisions:
            if d.param == "failure":
                out.append((d.t, f"{d.planner} {d.value}"))
            elif d.why:
                out.append((d.t, d.why))
        return out

    def summary(self) -> dict:
        per: dict[str, dict] = {}
        for p in self.planners:
            n = p.name
            mine = [d for d in self.decisions if d.planner == n and d.param != "failure"]
            per[n] = {"calls": self.calls[n], "decisions": len(mine), "late_answers": self.late[n],
                      "retired": self.retired.get(n)}
        return {"planners": per, "sensing_range_m": self.sensing_range,
                "failures": [d.as_list() for d in self.decisions if d.param == "failure"]}


def _same(a: object, b: object) -> bool:
    if isinstance(a, (int, float)) and isinstance(b, (int, float)) and not isinstance(a, bool):
        return abs(float(a) - float(b)) <= 1e-9
    return a == b
