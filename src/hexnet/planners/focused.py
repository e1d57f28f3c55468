"""The three narrowly focused planners of the paper (section 5): step height, gait, pitch and clearance.

Each reads only the :class:`~hexnet.planners.base.LocalMap` (the elevation grid within the
sensing range) and the robot's state in an :class:`~hexnet.planners.base.Observation`, and answers
with :class:`~hexnet.planners.base.Setting` values; none of them touches the executor.
"""

from __future__ import annotations

import math

import numpy as np

from hexnet.errors import UsageError
from hexnet.planners.base import Observation, Setting
from hexnet.vocabulary import Phase

__all__ = ["StepHeightPlanner", "GaitPlanner", "PosturePlanner", "PLANNERS", "make_planner"]


class StepHeightPlanner:
    """free_leg lift height per leg, from the rocks ahead of its next foothold (paper, Fig. 12).

    For each supporting leg (its next swing is still to come), the corridor its foot will sweep
    runs from where the foot stands to its next foothold (the front of its stride, plus the body's
    advance in one step), ``corridor`` metres either side of the foot's track. The lift height is
    the highest point of that corridor above the foot's ground, plus ``margin``, rounded up to a
    centimetre and kept within ``[low, high]``: high over rocks, ``low`` ("legs raise only
    slightly") in clear terrain. A corridor that reaches past the sensing range gets ``high``.

    It also sets the leg's bump threshold (``free_leg.bump_force``), as a multiple of the spec's
    value: ``sensitive`` where the corridor holds an obstacle taller than ``clear_rise`` (a touch
    there is a rock the map put elsewhere or a side it did not show: react before the foot
    presses hard), ``tolerant`` in clear terrain (a low step grazing gravel is not worth
    stopping the body for), the spec's own value where the corridor is unseen.
    """

    name = "step_height"

    def __init__(self, *, low: float = 0.03, high: float = 0.26, margin: float = 0.04, corridor: float = 0.05,
                 sensitive: float = 0.75, tolerant: float = 1.5, clear_rise: float = 0.03, period_s: float = 0.25):
        if not 0 <= low <= high:
            raise UsageError(f"step height needs 0 <= low <= high, not low={low}, high={high}")
        if not 0 < sensitive <= tolerant:
            raise UsageError(f"bump thresholds need 0 < sensitive <= tolerant, not {sensitive}, {tolerant}")
        self.low, self.high, self.margin, self.corridor, self.period_s = low, high, margin, corridor, period_s
        self.sensitive, self.tolerant, self.clear_rise = sensitive, tolerant, clear_rise

    def bump_force_for(self, obs: Observation, leg: int, rise: float) -> float:
        """``leg``'s bump threshold (N) for a swing over an obstacle ``rise`` metres tall (NaN: unseen)."""
        spec = obs.bump_forces[leg] if leg < len(obs.bump_forces) else math.nan
        if math.isnan(rise):
            return spec
        return spec * (self.tolerant if rise <= self.clear_rise else self.sensitive)

    def lift_for(self, obs: Observation, leg: int) -> tuple[float, float]:
        """(lift height, obstacle height above the foot's ground) for ``leg``'s next swing."""
        L = obs.legs[leg]
        bx = obs.body.position[0]
        fx, fy, fz = L.foot_world
        ground = fz - L.clearance if not L.contact else fz
        land = bx + obs.fronts[leg] + obs.step_advance + 0.03
        if obs.map.beyond(land):
            return self.high, math.nan
        peak = obs.map.max_height(fx - 0.02, land, fy - self.corridor, fy + self.corridor)
        if math.isnan(peak):
            return self.high, math.nan
        rise = max(0.0, peak - ground)
        lift = math.ceil((rise + self.margin) * 100 - 1e-6) / 100
        return min(self.high, max(self.low, lift)), rise

    def plan(self, obs: Observation) -> list[Setting]:
        out = []
        for leg, phase in enumerate(obs.phases):
            if phase is not Phase.SUPPORT:
                continue
            lift, rise = self.lift_for(obs, leg)
            why = f"leg {leg} step {lift:.2f}" if lift > self.low + 0.1 else ""
            out.append(Setting(f"free_leg[{leg}]", "lift_height", lift, why))
            bump = self.bump_force_for(obs, leg, rise)
            if not math.isnan(bump):
                out.append(Setting(f"free_leg[{leg}]", "bump_force", round(bump, 3)))
        return out


class GaitPlanner:
    """Tripod when the path ahead is clear, back to a careful gait when it is rough (paper, section 5).

    The path is the strip the feet will cross (the tread plus ``corridor`` either side) from the
    rear feet to ``lookahead`` metres ahead of the body centre. It is *clear* when nothing in it
    stands more than ``clear_height`` above the strip's ground (5th percentile across it), and rough otherwise (or
    when part of it is beyond the sensing range). A switch to ``fast`` needs the path clear;
    the switch back to ``rough`` happens as soon as it is not. The planner also sets the pace that
    goes with each gait (``move_body.body_speed``) while the path ahead is seen: ``speeds`` gives
    it per gait (default: tripod at 0.06 m/s on clear ground, wave at 0.05 m/s among rocks);
    gaits not in it, and any gait while the path is unseen, keep the default pace. Walking blind,
    the default pace (0.02 m/s) is cautious, so that the bump reflex stops the body before a leg is
    driven hard into a rock it could not know of; with the path ahead mapped, and the step-height
    planner lifting each foot over the rocks between it and its next foothold, few bumps are
    expected and that caution is not needed (the bump reflex still inhibits move_body on one).
    """

    name = "gait"

    def __init__(self, *, fast: str = "tripod", rough: str = "wave", clear_height: float = 0.05,
                 lookahead: float = 0.6, corridor: float = 0.1, speeds: dict[str, float] | None = None,
                 period_s: float = 0.5):
        self.fast, self.rough, self.clear_height = fast, rough, clear_height
        self.lookahead, self.corridor, self.period_s = lookahead, corridor, period_s
        self.speeds = {"tripod": 0.06, "wave": 0.05} if speeds is None else dict(speeds)

    def roughness(self, obs: Observation) -> float:
        """Height of the tallest obstacle over the ground of the path ahead (inf if unseen)."""
        bx, by = obs.body.position[0], obs.body.position[1]
        x0 = bx + min(h[0] for h in obs.homes) - obs.stride / 2
        x1 = bx + self.lookahead
        if obs.map.beyond(x1):
            return math.inf
        half = obs.tread / 2 + self.corridor
        w = obs.map.window(x0, x1, by - half, by + half)
        if not w.size:
            return math.inf
        # Ground level per column (x), so that a slope is not mistaken for a rock: the 5th
        # percentile across the strip, the ground between the rocks (a median sits on the rock
        # tops of a dense field and takes it for clear ground).
        base = np.percentile(w, 5, axis=0) if w.ndim == 2 else np.percentile(w, 5)
        return float(np.max(w - base))

    def plan(self, obs: Observation) -> list[Setting]:
        rough = self.roughness(obs)
        gait = self.fast if rough <= self.clear_height else self.rough
        why = ""
        if gait != obs.gait:
            why = f"{gait}: path {'clear' if gait == self.fast else 'rough'} ({rough:.2f} m)" \
                if math.isfinite(rough) else f"{gait}: path unseen"
        out = [Setting("raise_legs", "gait", gait, why)]
        speed = self.speeds.get(gait) if math.isfinite(rough) else None
        default = obs.defaults.get(("move_body", "body_speed"))  # known once this planner changed it
        if speed is not None:
            out.append(Setting("move_body", "body_speed", speed))
        elif default is not None:
            out.append(Setting("move_body", "body_speed", default))
        return out


class PosturePlanner:
    """Pitch and clearance, begun several steps before a change of slope and spread over them (section 5).

    Pitch: the pitch behavior levels the body to the plane of the supporting feet; at a change of
    slope that plane tilts within a step or two. This planner fits the ground's slope (the 5th
    percentile of the heights across the tread, per x: the ground between the rocks) over a body length centred ``steps`` steps ahead, and sets
    ``pitch.desired_pitch`` (an offset from the feet's plane) so that the body pitches towards
    that slope. It changes the offset by at most ``1/steps`` of the change per step walked, so the
    pitch change starts ``steps`` steps before the feet reach the new slope and is spread over them
    (over at least ``min_spread`` metres of travel: a wave gait's steps are short).

    Clearance: ``clearance.desired_clearance`` is raised so that the body's belly stays
    ``belly_margin`` above the tallest obstacle under the body's path ahead, never below the
    default, and changed as gradually as the pitch. Slope differences under ``deadband`` (rad) are
    left alone: the rocks of a flat field tilt the fitted ground by a few degrees.
    """

    name = "posture"

    def __init__(self, *, steps: int = 4, belly_margin: float = 0.06, max_clearance: float = 0.30,
                 deadband: float = 0.08, min_spread: float = 0.6, period_s: float = 0.25):
        if steps < 1:
            raise UsageError(f"the posture planner spreads a change over at least one step, not {steps}")
        self.steps, self.belly_margin, self.max_clearance, self.period_s = steps, belly_margin, max_clearance, period_s
        self.deadband, self.min_spread = deadband, min_spread
        self._pitch: float | None = None
        self._clear: float | None = None
        self._x: float | None = None
        self._target = 0.0

    def _slope(self, obs: Observation, centre: float) -> float:
        half = obs.body_length / 2
        by = obs.body.position[1]
        w = obs.map.window(centre - half, centre + half, by - obs.tread / 2, by + obs.tread / 2)
        if w.ndim != 2 or w.shape[1] < 2:
            return math.nan
        z = np.percentile(w, 5, axis=0)  # the ground between the rocks, not their tops
        xs = np.linspace(0.0, 1.0, z.size) * (min(centre + half, obs.map.x_max) - max(centre - half, obs.map.x_min))
        return float(np.polyfit(xs, z, 1)[0])

    def plan(self, obs: Observation) -> list[Setting]:
        x = obs.body.position[0]
        # "Several steps": at least a body length of travel, however short the gait's steps are.
        advance = max(obs.step_advance, self.min_spread / self.steps)
        ahead = self._slope(obs, x + self.steps * advance)
        here = self._slope(obs, x)
        d_pitch = ("pitch", "desired_pitch")
        d_clear = ("clearance", "desired_clearance")
        p0 = float(obs.defaults.get(d_pitch, 0.0))  # type: ignore[arg-type]
        c0 = float(obs.defaults.get(d_clear, 0.20))  # type: ignore[arg-type]
        if self._pitch is None:
            self._pitch, self._clear, self._x = p0, c0, x
        walked = max(0.0, x - self._x)  # type: ignore[operator]
        self._x = x
        out = []
        why = ""
        if not (math.isnan(ahead) or math.isnan(here)):
            # Body pitch (nose down positive) on a slope s is -atan(s); the offset from the feet's plane:
            target = p0 + math.atan(here) - math.atan(ahead)
            if abs(target - p0) < self.deadband:
                target = p0  # rocks tilt the fitted ground a little: no pitch change for that
            if abs(target - self._target) > 0.02:
                why = f"pitch to {math.degrees(math.atan(ahead)):+.0f} deg slope over {self.steps} steps"
                self._target = target
            rate = max(abs(target - self._pitch), 0.02) / self.steps  # per step walked
            step = rate * walked / advance
            self._pitch += max(-step, min(step, target - self._pitch))
        bx, by = obs.body.position[0], obs.body.position[1]
        half_l, half_w = obs.body_length / 2, obs.tread / 2 - 0.05
        ground = obs.map.window(bx - half_l, bx + half_l, by - half_w, by + half_w)
        top = obs.map.max_height(bx - half_l, bx + half_l + self.steps * advance, by - half_w, by + half_w)
        if ground.size and not math.isnan(top):
            need = top - float(np.median(ground)) + self.belly_margin
            target_c = min(self.max_clearance, max(c0, round(need, 2)))
            step_c = max(abs(target_c - self._clear), 0.01) / self.steps * walked / advance  # type: ignore[operator]
            self._clear += max(-step_c, min(step_c, target_c - self._clear))  # type: ignore[operator]
        out.append(Setting("pitch", "desired_pitch", round(self._pitch, 3), why))
        out.append(Setting("clearance", "desired_clearance", round(self._clear, 3)))  # type: ignore[arg-type]
        return out


PLANNERS = {"step_height": StepHeightPlanner, "gait": GaitPlanner, "posture": PosturePlanner}
"""The planners ``hexnet run --planner NAME`` knows, by name (``all``: every one)."""


def make_planner(name: str):
    """A fresh planner named ``name`` with its default settings."""
    try:
        return PLANNERS[name]()
    except KeyError:
        raise UsageError(f"unknown planner {name!r}; choose from {', '.join(PLANNERS)} or all") from None
