"""Planners: what they decide from the map ahead, and walking on when they fail (paper, section 5)."""

from __future__ import annotations

import json
import time
from pathlib import Path

import pytest

import hexnet
from hexnet.cli import main
from hexnet.errors import UsageError
from hexnet.kinematics import KinematicWorld
from hexnet.planners import (Answer, GaitPlanner, OperatorSchedule, PlannerHost, PosturePlanner, Setting,
                             StepHeightPlanner)
from hexnet.runtime import Executor
from hexnet.run import simulate
from hexnet.terrain import make_terrain

ROOT = Path(__file__).resolve().parents[2]


@pytest.fixture(scope="module")
def hexapod():
    return hexnet.compile(hexnet.load(ROOT / "spec" / "hexapod.yaml"))


def _observe(graph, terrain):
    ex = Executor(graph, KinematicWorld(graph.spec.robot.geometry, terrain), seed=0, gait="wave")
    host = PlannerHost([], terrain)
    return host.observe(ex)


def test_step_height_high_before_a_rise_low_on_clear_ground(hexapod):
    """A leg whose next foothold is beyond a 12 cm step lifts high; on flat ground it lifts only slightly."""
    flat = _observe(hexapod, make_terrain("flat", size=(4.0, 2.0)))
    step = _observe(hexapod, make_terrain("step", size=(4.0, 2.0), step_at=0.9, step_height=0.12))
    p = StepHeightPlanner()
    low = [p.lift_for(flat, leg)[0] for leg in range(6)]
    high = [p.lift_for(step, leg)[0] for leg in (0, 3)]  # front legs reach over the step
    assert low == [max(p.low, p.margin)] * 6 and low[0] < 0.10  # below the blind default
    assert all(h >= 0.12 + p.margin - 1e-9 for h in high)


def test_step_height_cautious_beyond_the_sensing_range(hexapod):
    """A foothold the robot cannot see yet gets the high step."""
    terrain = make_terrain("flat", size=(4.0, 2.0))
    ex = Executor(hexapod, KinematicWorld(hexapod.spec.robot.geometry, terrain), seed=0)
    obs = PlannerHost([], terrain, sensing_range=0.2).observe(ex)
    assert StepHeightPlanner().lift_for(obs, 0)[0] == StepHeightPlanner().high


def test_gait_planner_tripod_when_clear_wave_when_rough(hexapod):
    """The gait planner picks tripod on flat ground and the careful gait among rocks."""
    clear = GaitPlanner().plan(_observe(hexapod, make_terrain("flat", size=(4.0, 3.0))))
    rough = GaitPlanner().plan(_observe(hexapod, make_terrain("rough", seed=3, size=(4.0, 3.0))))
    assert clear[0] == Setting("raise_legs", "gait", "tripod", clear[0].why)
    assert rough[0].value == "wave"


def test_posture_planner_spreads_the_pitch_change_before_the_slope(hexapod):
    """Pitch starts changing before the body reaches a slope, in small increments, not at once."""
    terrain = make_terrain("slope", size=(8.0, 3.0), slope_deg=12.0, slope_start=2.0)
    host = PlannerHost([PosturePlanner()], terrain, stall_s=None)
    world = KinematicWorld(hexapod.spec.robot.geometry, terrain)
    result = simulate(hexapod, world, minutes=2.0, gait="wave", seed=0, planners=host)
    pitch = [d for d in host.decisions if d.param == "desired_pitch"]
    assert pitch, "the planner never adjusted the pitch"
    xs = {round(t.t, 3): t.body[0] for t in result.trace.ticks}
    first = pitch[0]
    assert xs[min(xs, key=lambda t: abs(t - first.t))] < 2.0 - 0.3  # began well before the slope
    values = [0.0] + [float(d.value) for d in pitch]
    biggest = max(abs(b - a) for a, b in zip(values, values[1:]))
    assert biggest < 0.5 * max(abs(v) for v in values)  # spread over several steps


class _Bad:
    """A planner that sets a high step, then fails in the way it is told to."""

    period_s = 0.5

    def __init__(self, how: str):
        self.name, self.how, self.calls = f"bad_{how}", how, 0

    def plan(self, obs):
        self.calls += 1
        if self.calls <= 2:
            return [Setting("free_leg", "lift_height", 0.2, "high")]
        if self.how == "raises":
            raise RuntimeError("planner bug")
        if self.how == "stalls":
            time.sleep(5)
        return Answer((Setting("free_leg", "lift_height", 0.3),), latency_s=3.0)  # late


@pytest.mark.parametrize("how,kind", [("raises", "raised"), ("stalls", "stalled"), ("late", "late")])
def test_failed_planner_leaves_defaults_and_walking_continues(hexapod, how, kind):
    """A planner that raises, stalls or answers late: its parameters go back to the defaults, the walk goes on."""
    terrain = make_terrain("flat", size=(6.0, 3.0))
    host = PlannerHost([_Bad(how)], terrain, stall_s=0.3)
    world = KinematicWorld(hexapod.spec.robot.geometry, terrain)
    result = simulate(hexapod, world, minutes=1.0, gait="wave", seed=0, planners=host)
    m = result.metrics
    failures = m["planning"]["failures"]
    assert failures and failures[0][4] == kind
    assert m["distance_m"] > 0.5 and not m["tipped_over"] and not m["violations"]
    restored = [d for d in host.decisions if d.param == "failure"]
    assert restored
    assert host._current[("free_leg[0]", "lift_height")] == pytest.approx(0.10)  # the spec's default


def test_cli_run_with_planners_and_operator_guidance(hexapod, tmp_path, capsys):
    """`hexnet run --planner all --set-at` walks, logs decisions and draws them on the leg-height plot."""
    out = tmp_path / "run"
    code = main(["run", str(ROOT / "spec" / "hexapod.yaml"), "--terrain", "flat", "--minutes", "0.5",
                 "--planner", "all", "--set-at", "0.1:move_body.body_speed=0.03", "--out", str(out)])
    assert code == 0
    m = json.loads((out / "metrics.json").read_text())
    assert set(m["planning"]["planners"]) == {"operator", "step_height", "gait", "posture"}
    header = json.loads((out / "trace.jsonl").read_text().splitlines()[0])
    decisions = header["header"]["meta"]["planner_decisions"]
    assert any(d[1] == "operator" and d[3] == "body_speed" and d[4] == 0.03 for d in decisions)
    assert any(d[1] == "gait" and d[4] == "tripod" for d in decisions)
    assert (out / "leg_heights.png").exists()
    assert "planner gait" in capsys.readouterr().out


def test_cli_rejects_bad_set_at_and_planner(tmp_path):
    """Malformed --set-at is a usage error (2); an unknown planner name too."""
    spec = str(ROOT / "spec" / "hexapod.yaml")
    assert main(["run", spec, "--set-at", "free_leg.lift_height=0.2", "--out", str(tmp_path)]) == 2
    assert main(["run", spec, "--planner", "nope", "--minutes", "0.1", "--out", str(tmp_path)]) == 2


def test_operator_schedule_rejects_negative_minutes():
    """--set-at minutes must be non-negative."""
    with pytest.raises(ValueError):
        OperatorSchedule([(-1.0, "free_leg", "lift_height", 0.2)])


def test_step_height_sets_a_tolerant_bump_threshold_on_clear_ground_a_sensitive_one_among_rocks(hexapod):
    """bump_force per leg, as a multiple of the spec's 40 N: higher on flat ground, lower before a rise."""
    flat = _observe(hexapod, make_terrain("flat", size=(4.0, 2.0)))
    step = _observe(hexapod, make_terrain("step", size=(4.0, 2.0), step_at=0.9, step_height=0.12))
    p = StepHeightPlanner()
    assert flat.bump_forces == (40.0,) * 6
    clear = {s.target: s.value for s in p.plan(flat) if s.param == "bump_force"}
    assert clear == {f"free_leg[{leg}]": 40.0 * p.tolerant for leg in range(6)}
    before_the_rise = {s.target: s.value for s in p.plan(step) if s.param == "bump_force"}
    assert before_the_rise["free_leg[0]"] == before_the_rise["free_leg[3]"] == 40.0 * p.sensitive


def test_step_height_leaves_the_bump_threshold_alone_where_it_cannot_see(hexapod):
    terrain = make_terrain("flat", size=(4.0, 2.0))
    ex = Executor(hexapod, KinematicWorld(hexapod.spec.robot.geometry, terrain), seed=0)
    obs = PlannerHost([], terrain, sensing_range=0.2).observe(ex)
    assert StepHeightPlanner().bump_force_for(obs, 0, StepHeightPlanner().lift_for(obs, 0)[1]) == 40.0
    with pytest.raises(UsageError):
        StepHeightPlanner(sensitive=2.0, tolerant=1.0)
