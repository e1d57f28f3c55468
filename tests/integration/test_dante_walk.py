"""Dante II (spec/dante2.yaml) walks in the kinematic world as a frame walker (issue 6, item 3)."""

from __future__ import annotations

import math
from pathlib import Path

import pytest

import hexnet
from hexnet.kinematics import KinematicWorld
from hexnet.run import simulate
from hexnet.terrain import make_terrain
from hexnet.vocabulary import Phase

ROOT = Path(__file__).resolve().parents[2]
INNER, OUTER = (0, 1, 2, 3), (4, 5, 6, 7)


@pytest.fixture(scope="module")
def dante():
    return hexnet.compile(hexnet.load(ROOT / "spec" / "dante2.yaml"))


def _walk(graph, terrain, minutes):
    world = KinematicWorld(graph.spec.robot.geometry, terrain)
    return simulate(graph, world, minutes=minutes, seed=1)


def _lifts(ticks, leg):
    """How many times ``leg`` left support."""
    return sum(1 for a, b in zip(ticks, ticks[1:]) if a.phase[leg] == Phase.SUPPORT.value != b.phase[leg])


@pytest.fixture(scope="module")
def down_the_crater_wall(dante):
    """Reproduce's run (d): 8 minutes down a 10 degree slope strewn with rocks."""
    terrain = make_terrain("rough-slope", seed=1, size=(30.0, 8.0), slope_deg=-10.0, slope_start=3.0, density=1.0)
    return _walk(dante, terrain, 8.0)


def test_dante_walks_by_frames_at_about_the_papers_pace(down_the_crater_wall):
    """The paper: 0.51 m/min on average, 0.67 m/min at a sprint (the spec's body_speed)."""
    m = down_the_crater_wall.metrics
    assert 0.4 <= m["speed_m_per_min"] <= 0.67, m["speed_m_per_min"]
    assert not m["tipped_over"] and m["violations"] == []
    ticks = down_the_crater_wall.trace.ticks
    for tick in ticks:  # a frame leaves support whole, or not at all, and never both frames at once
        up = {leg for leg, p in enumerate(tick.phase) if p != Phase.SUPPORT.value}
        assert up in (set(), set(INNER), set(OUTER)) or up < set(INNER) or up < set(OUTER), (tick.t, up)
    assert min(_lifts(ticks, leg) for leg in range(8)) >= 3
    assert m["spontaneous_free_steps"] == 0  # a lone leg of a frame cannot step: no free gait


def test_dante_pitches_with_the_slope(down_the_crater_wall):
    """Pitch follows the plane of the supporting feet: nose down on the descent, level before it."""
    ticks = down_the_crater_wall.trace.ticks

    def pitch_deg(x0, x1):
        ps = [k.pitch for k in ticks if x0 <= k.body[0] <= x1]
        return math.degrees(sum(ps) / len(ps))
    assert abs(pitch_deg(0.5, 1.5)) < 1.0
    assert 5.0 < pitch_deg(4.5, 5.5) < 12.0


def test_dante_reacts_to_a_ledge_and_climbs_it(dante):
    """A 0.4 m ledge is taller than the 0.3 m lift: the swinging feet bump, rise and get on top."""
    result = _walk(dante, make_terrain("step", size=(12.0, 6.0), step_height=0.4, step_at=2.6), 8.0)
    m = result.metrics
    assert m["bumps"] > 0 and m["max_bump_reaction_s"] <= 0.5
    assert not m["tipped_over"] and m["violations"] == []
    assert all(abs(foot[2] - 0.4) < 0.02 for foot in result.trace.ticks[-1].feet[:4])  # the inner frame is up
