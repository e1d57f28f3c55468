"""Per-leg bump thresholds: free_leg's bump_force reaches the worlds through each command."""

from __future__ import annotations

from pathlib import Path

import pytest

import hexnet
from hexnet.errors import UsageError
from hexnet.kinematics import CONTACT_STIFFNESS, KinematicWorld
from hexnet.runtime import Executor
from hexnet.terrain import make_terrain
from hexnet.world import Command

ROOT = Path(__file__).resolve().parents[2]


@pytest.fixture(scope="module")
def hexapod():
    return hexnet.compile(hexnet.load(ROOT / "spec" / "hexapod.yaml"))


def _press(world, legs, depth, thresholds):
    """Lift ``legs`` 3 cm, then drive them ``depth`` below the ground in one step; the bump flags."""
    s = world.sense()
    feet = [list(L.foot) for L in s.legs]
    for leg in legs:
        feet[leg][2] += 0.03
    world.command(Command([tuple(f) for f in feet], 0.0, [1.0] * world.legs, thresholds))
    world.step(0.1)
    for leg in legs:
        feet[leg][2] -= 0.03 + depth
    world.command(Command([tuple(f) for f in feet], 0.0, [1.0] * world.legs, thresholds))
    return [L.bump for L in world.step(0.05).legs]


def test_each_leg_bumps_at_its_own_threshold(hexapod):
    """The same 60 N press: a bump on the leg whose threshold is 40 N, none on the one at 90 N."""
    geo = hexapod.spec.robot.geometry
    depth = 60.0 / CONTACT_STIFFNESS
    bumps = _press(KinematicWorld(geo, make_terrain("flat")), [0, 3], depth, [40.0, 40, 40, 90, 40, 40])
    assert bumps[0] and not bumps[3]
    same = _press(KinematicWorld(geo, make_terrain("flat")), [0, 3], depth, [])  # the world's 40 N
    assert same[0] and same[3]


def test_a_command_with_the_wrong_number_of_thresholds_is_refused(hexapod):
    world = KinematicWorld(hexapod.spec.robot.geometry, make_terrain("flat"))
    feet = [L.foot for L in world.sense().legs]
    with pytest.raises(UsageError, match="bump thresholds"):
        world.command(Command(feet, 0.0, [], [40.0] * 5))


class _Recorder:
    """A world that records what the executor commands (and otherwise is the kinematic one)."""

    def __init__(self, world):
        self.world, self.commands = world, []

    def __getattr__(self, name):
        return getattr(self.world, name)

    def command(self, command):
        self.commands.append(command)
        self.world.command(command)


def test_set_param_bump_force_reaches_the_world(hexapod):
    world = _Recorder(KinematicWorld(hexapod.spec.robot.geometry, make_terrain("flat")))
    ex = Executor(hexapod, world, seed=0)
    ex.tick()
    assert world.commands[-1].bump_force == [40.0] * 6  # the spec's free_leg bump_force
    ex.set_param("free_leg[2]", "bump_force", 75.0)
    ex.tick()
    assert world.commands[-1].bump_force == [40.0, 40.0, 75.0, 40.0, 40.0, 40.0]
    ex.set_param("free_leg", "bump_force", 30.0)
    ex.tick()
    assert world.commands[-1].bump_force == [30.0] * 6


def test_the_spec_threshold_is_used_not_the_worlds_default():
    """Dante II's free_leg bump_force is 1500 N: a 770 kg frame walker's feet are not bumps at 40 N."""
    dante = hexnet.compile(hexnet.load(ROOT / "spec" / "dante2.yaml"))
    world = _Recorder(KinematicWorld(dante.spec.robot.geometry, make_terrain("flat")))
    ex = Executor(dante, world, seed=0)
    ex.tick()
    assert world.commands[-1].bump_force == [1500.0] * 8
