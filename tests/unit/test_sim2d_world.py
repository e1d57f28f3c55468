"""The sim2d world on its own: planar kinematics, the World protocol, sensing from physics, faults."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

import hexnet
from hexnet.errors import UsageError
from hexnet.kinematics import GRAVITY
from hexnet.terrain import Terrain, make_terrain
from hexnet.world import Command, World
from sim2d.ground import Patch
from sim2d.legs import PlanarLeg, PlanarLimits
from sim2d.world import Sim2dWorld, Stone

ROOT = Path(__file__).resolve().parents[2]


@pytest.fixture(scope="module")
def geometry():
    return hexnet.load(ROOT / "spec" / "hexapod.yaml").robot.geometry


def block(x0: float, x1: float, height: float, side: str = "both") -> Terrain:
    """Flat ground with a box of ``height`` from x0 to x1, under the left (y > 0), right or both tracks."""
    xs = np.arange(0, 6.0001, 0.02)
    ys = np.arange(-1.0, 1.0001, 0.02)
    e = np.zeros((len(ys), len(xs)))
    rows = ys > 0 if side == "left" else (ys < 0 if side == "right" else np.ones_like(ys, bool))
    e[np.ix_(rows, (xs >= x0) & (xs <= x1))] = height
    return Terrain(e, cell=0.02, origin=(0.0, -1.0), name="block")


def hold(world: Sim2dWorld, seconds: float, feet=None):
    """Command the feet where they are (or ``feet``) for ``seconds``; the last sensors."""
    s = world.sense()
    feet = feet or [leg.foot for leg in s.legs]
    for _ in range(round(seconds / 0.05)):
        world.command(Command(list(feet)))
        s = world.step(0.05)
    return s


@pytest.mark.parametrize("x, z", [(0.3, -0.2), (0.42, -0.25), (0.18, -0.1), (0.3, -0.45)])
def test_planar_ik_round_trip(x, z):
    """The planar IK puts the foot where asked, knee forward, for reachable targets."""
    leg = PlanarLeg(0.3, 0.22, 0.28)
    hip, knee, ok = leg.ik(x, z)
    assert ok and knee < 0
    fx, fz = leg.fk(hip, knee)
    assert math.isclose(fx, x, abs_tol=1e-9) and math.isclose(fz, z, abs_tol=1e-9)


def test_planar_ik_out_of_reach_is_clamped_and_flagged():
    """A target beyond the leg's length is not reachable; the pose points at it, straightened."""
    leg = PlanarLeg(0.0, 0.22, 0.28)
    hip, knee, ok = leg.ik(0.0, -0.8)
    assert not ok
    assert math.isclose(leg.fk(hip, knee)[1], -0.5, abs_tol=0.05)
    with pytest.raises(UsageError):
        PlanarLimits(knee=(-1.0, 0.5))


def test_world_implements_the_protocol_and_stands(geometry):
    """An idle world is a World, stands on all six feet, carries the weight and stays put."""
    world = Sim2dWorld(geometry, make_terrain("flat", size=(4.0, 2.0)))
    assert isinstance(world, World) and world.legs == 6
    s0 = world.sense()
    s = hold(world, 1.0)
    assert all(leg.contact and leg.clearance == 0.0 for leg in s.legs)
    assert sum(leg.force for leg in s.legs) == pytest.approx(geometry.mass * GRAVITY, rel=0.15)
    assert abs(s.body.position[0] - s0.body.position[0]) < 0.005 and abs(s.body.pitch) < 0.01
    assert s.body.roll == 0.0 and not s.body.tipped and s.body.margin > 0.2
    assert s.time == pytest.approx(1.0)


def test_feet_keep_their_lateral_offsets(geometry):
    """Left feet report y = +tread/2, right feet -tread/2, in the body and the world frame."""
    s = Sim2dWorld(geometry, make_terrain("flat", size=(4.0, 2.0))).sense()
    for leg in range(6):
        y = geometry.foot(leg)[1]
        assert s.legs[leg].foot[1] == y and s.legs[leg].foot_world[1] == y
    assert {round(s.legs[leg].foot[1], 3) for leg in (0, 1, 2)} == {0.3}


def test_joint_angles_come_from_the_bodies(geometry):
    """The sensed joints put the tibia's end at the sensed foot (through the planar FK)."""
    world = Sim2dWorld(geometry, make_terrain("flat", size=(4.0, 2.0)))
    s = hold(world, 0.5)
    for leg in range(6):
        hip, knee = s.legs[leg].joints
        x, z = world.kin[leg].fk(hip, knee)
        assert x == pytest.approx(s.legs[leg].foot[0], abs=1e-3)
        assert z == pytest.approx(s.legs[leg].foot[2] + 0.02, abs=1e-3)  # the sole is a foot radius below


def test_planes_are_separate(geometry):
    """A box under the left track only: the left front foot stands on it, the right one does not."""
    world = Sim2dWorld(geometry, block(0.7, 0.9, 0.05, "left"), start_x=0.5)
    s = hold(world, 0.5)
    assert s.legs[0].foot_world[2] == pytest.approx(0.05, abs=0.01)
    assert s.legs[3].foot_world[2] == pytest.approx(0.0, abs=0.01)


def test_lifted_foot_loses_contact_and_reports_clearance(geometry):
    """A foot raised 8 cm is out of contact, unloaded, with about 8 cm of clearance."""
    world = Sim2dWorld(geometry, make_terrain("flat", size=(4.0, 2.0)))
    feet = [list(leg.foot) for leg in world.sense().legs]
    feet[1][2] += 0.08
    s = hold(world, 0.6, [tuple(f) for f in feet])
    assert not s.legs[1].contact and s.legs[1].force == 0.0
    assert s.legs[1].clearance == pytest.approx(0.08, abs=0.01)
    assert all(s.legs[leg].contact for leg in (0, 2, 3, 4, 5))


def test_swinging_foot_into_a_rock_side_is_a_bump(geometry):
    """A raised foot driven forward into a box's side reports a bump (with contact); a free swing does not."""
    world = Sim2dWorld(geometry, block(0.86, 1.2, 0.2, "left"), start_x=0.5)
    feet = [list(leg.foot) for leg in world.sense().legs]
    feet[0][2] += 0.05
    s = hold(world, 0.5, [tuple(f) for f in feet])
    assert not s.legs[0].bump
    bumps = []
    for _ in range(20):
        feet[0][0] += 0.01
        world.command(Command([tuple(f) for f in feet]))
        s = world.step(0.05)
        bumps.append(s.legs[0].bump)
    assert any(bumps)
    assert not any(s.legs[leg].bump for leg in (1, 2, 3, 4, 5))


def test_unreachable_reference_is_at_limit(geometry):
    """A reference beyond the leg's reach sets at_limit."""
    world = Sim2dWorld(geometry, make_terrain("flat", size=(4.0, 2.0)))
    feet = [leg.foot for leg in world.sense().legs]
    feet[2] = (feet[2][0] - 0.6, feet[2][1], feet[2][2])
    world.command(Command(feet))
    assert world.step(0.05).legs[2].at_limit


def test_crumble_sinks_the_foothold_and_the_foot_drops(geometry):
    """crumble() under a foot in contact: the foot falls into the pit and loses contact."""
    world = Sim2dWorld(geometry, make_terrain("flat", size=(4.0, 2.0)))
    z0 = world.sense().legs[1].foot_world[2]
    assert world.crumble(1)
    s = world.step(0.05)
    assert not s.legs[1].contact
    feet = [list(leg.foot) for leg in s.legs]
    feet[1][2] -= 0.05  # contact_leg's job: seek the ground again
    s = hold(world, 0.5, [tuple(f) for f in feet])
    assert s.legs[1].contact and s.legs[1].foot_world[2] < z0 - 0.025  # down in the 3 cm pit
    world.command(Command([leg.foot for leg in s.legs]))
    with pytest.raises(UsageError):
        world.crumble(9)


def test_low_friction_patch_lets_stroking_feet_slide(geometry):
    """A stroke (every foot pulled back 5 cm) carries the body forward on rock; on ice the feet slide instead."""
    moved, slid = {}, {}
    for mu in (0.9, 0.02):
        world = Sim2dWorld(geometry, make_terrain("flat", size=(4.0, 2.0)), patches=[Patch(-0.5, 1.5, mu)])
        s = hold(world, 0.3)
        x0, f0 = s.body.position[0], s.legs[1].foot_world[0]
        feet = [(leg.foot[0] - 0.05, leg.foot[1], leg.foot[2]) for leg in s.legs]
        for k in range(1, 11):  # 5 cm in 0.5 s, as step_leg strokes
            world.command(Command([(f[0] + 0.05 - 0.005 * k, f[1], f[2]) for f in feet]))
            s = world.step(0.05)
        s = hold(world, 0.3, feet)
        moved[mu], slid[mu] = s.body.position[0] - x0, abs(s.legs[1].foot_world[0] - f0)
    assert moved[0.9] == pytest.approx(0.05, abs=0.01) and slid[0.9] < 0.005
    assert slid[0.02] > 0.01 and moved[0.02] < moved[0.9] - 0.01


def test_loose_stone_is_knocked_away(geometry):
    """A loose stone in a swinging foot's way is a rock body: the foot pushes it along."""
    world = Sim2dWorld(geometry, make_terrain("flat", size=(4.0, 2.0)), loose_rocks=[Stone(0.9, 0.04, 0)])
    stone = world.stones[0]
    x0 = stone.position.x
    feet = [list(leg.foot) for leg in world.sense().legs]
    feet[0][2] += 0.01
    hold(world, 0.3, [tuple(f) for f in feet])
    for _ in range(12):
        feet[0][0] += 0.01
        world.command(Command([tuple(f) for f in feet]))
        world.step(0.05)
    assert stone.position.x > x0 + 0.01


def test_bad_input_is_a_usage_error(geometry):
    """A frame walker, a wrong command length and a negative dt are usage errors with a message."""
    dante = hexnet.load(ROOT / "spec" / "dante2.yaml").robot.geometry
    with pytest.raises(UsageError, match="kinematic"):
        Sim2dWorld(dante, make_terrain("flat", size=(4.0, 2.0)))
    world = Sim2dWorld(geometry, make_terrain("flat", size=(4.0, 2.0)))
    with pytest.raises(UsageError):
        world.command(Command([(0.0, 0.0, 0.0)] * 5))
    with pytest.raises(UsageError):
        world.step(-1.0)
    with pytest.raises(UsageError):
        Patch(1.0, 0.5, 0.1)


def test_same_inputs_same_physics(geometry):
    """Two worlds driven alike end bit-identical (pymunk is deterministic given the same steps)."""
    ends = []
    for _ in range(2):
        world = Sim2dWorld(geometry, make_terrain("rough", seed=3, size=(4.0, 2.0)))
        feet = [list(leg.foot) for leg in world.sense().legs]
        feet[4][2] += 0.05
        s = hold(world, 0.5, [tuple(f) for f in feet])
        ends.append((s.body.position, s.body.pitch, tuple(leg.foot_world for leg in s.legs)))
    assert ends[0] == ends[1]


def test_joint_torque_limit_comes_from_the_spec(geometry):
    """geometry.leg.max_torque sets the servos' torque limit; without it the world derives
    mass * g * (femur + tibia) / 2; joints too weak for the weight let the body sag to the ground."""
    from dataclasses import replace

    from sim2d.world import default_torque
    flat = make_terrain("flat", size=(4.0, 2.0))
    assert geometry.leg.max_torque is None
    assert Sim2dWorld(geometry, flat, settle=0).torque == pytest.approx(default_torque(geometry))
    assert default_torque(geometry) == pytest.approx(30 * GRAVITY * 0.5 / 2)
    weak = replace(geometry, leg=replace(geometry.leg, max_torque=3.0))
    world = Sim2dWorld(weak, flat, settle=0)
    assert world.torque == 3.0
    assert all(lb.hip_servo.max_force == 3.0 for lb in world.legs_bodies)
    z0 = world.sense().body.position[2]
    s = hold(world, 1.0)
    assert z0 - s.body.position[2] > 0.05  # 3 N m cannot hold 30 kg up
    strong = hold(Sim2dWorld(geometry, flat), 1.0)
    assert abs(strong.body.position[2] - z0) < 0.02


def test_reach_clamp_keeps_the_foot_on_its_side_of_the_hip():
    """PlanarLeg.clamp puts a point too close to the hip, too far, or above the hip onto the leg's
    reach; around() goes round the hip underneath; the hip's range has a gap (the femur cannot point
    straight back) and nothing above the hip is reachable."""
    leg = PlanarLeg(0.3, 0.22, 0.28)
    near, far = leg.reach()
    assert near == pytest.approx(0.0695, abs=1e-3) and far == pytest.approx(0.4996, abs=1e-3)
    for x, z in [(0.31, -0.01), (0.3, -0.9), (0.5, 0.05), (0.25, 0.02)]:
        cx, cz = leg.clamp(x, z)
        assert leg.ik(cx, cz)[2], (x, z, cx, cz)
    assert not leg.ik(0.35, 0.03)[2]  # above the hip: out of reach at any distance
    # From behind the hip to in front of it, the way round is underneath.
    x, z = 0.3 - near, -0.001
    for _ in range(200):
        x, z = leg.around(x, z, 0.3 + near, -0.001, 0.005)
        assert z <= 1e-9 and math.hypot(x - 0.3, z) == pytest.approx(near, rel=1e-4)
    assert x == pytest.approx(0.3 + near, abs=1e-4)
    assert PlanarLimits().hip == (-2.0, 2.6) and PlanarLimits().top == 0.0


def test_an_unreachable_reference_stops_the_foot_at_the_edge_of_its_reach(geometry):
    """A reference raised above the hip and moved across in front of it: the foot stops at the top of
    its workspace and follows along it; the joint targets never jump (no swing round through the
    ground), the other feet stay loaded, and the body stays level."""
    world = Sim2dWorld(geometry, make_terrain("flat", size=(4.0, 2.0)))
    feet = [list(leg.foot) for leg in world.sense().legs]
    hips = [], []
    for k in range(40):
        feet[1][2] = min(0.1, feet[1][2] + 0.02)  # up past the hip (z = 0 in the body frame)
        feet[1][0] = -0.15 + 0.3 * k / 39  # from behind the hip to in front of it
        world.command(Command([tuple(f) for f in feet]))
        s = world.step(0.05)
        servo = world.legs_bodies[1].hip_servo.phase
        hips[0].append(servo)
        hips[1].append(s.legs[1].foot[2])
        assert s.legs[1].at_limit or k < 20
        assert all(s.legs[leg].contact for leg in (0, 2, 3, 4, 5))
        assert abs(s.body.pitch) < 0.05
    assert max(abs(a - b) for a, b in zip(hips[0], hips[0][1:])) < 0.6  # rad per tick: no jump
    assert max(hips[1]) <= 0.001  # the foot never above the hip


def test_hovering_supporting_foot_is_reported_on_the_ground(geometry):
    """A foot lifted 3 mm (within the release gap) still counts as touching, and is reported where
    it would touch: commanding that position puts it back on the ground, loaded."""
    world = Sim2dWorld(geometry, make_terrain("flat", size=(4.0, 2.0)))
    feet = [list(leg.foot) for leg in world.sense().legs]
    feet[4][2] += 0.003 + world.legs_bodies[4].compression()
    s = hold(world, 0.5, [tuple(f) for f in feet])
    assert s.legs[4].contact and s.legs[4].force < 5.0
    assert s.legs[4].foot_world[2] == pytest.approx(0.0, abs=0.0015)  # on the ground, not 3 mm up
    feet[4][2] = s.legs[4].foot[2] - 0.002
    s = hold(world, 0.5, [tuple(f) for f in feet])
    assert s.legs[4].contact and s.legs[4].force > 10.0


def test_swinging_foot_dragged_onto_a_rock_top_bumps(geometry):
    """A lifted foot that brushes a low box's top and is then swung on over it bumps once the force
    builds up (it is still swinging), while a foot lowered onto the ground does not."""
    world = Sim2dWorld(geometry, block(0.86, 1.4, 0.10, "left"), start_x=0.5)
    feet = [list(leg.foot) for leg in world.sense().legs]
    z0 = feet[0][2]
    feet[0][2] = z0 + 0.11  # a hair above the box top (0.10 m up)
    s = hold(world, 0.5, [tuple(f) for f in feet])
    assert not s.legs[0].contact
    bumps = []
    for _ in range(12):
        feet[0][0] += 0.012
        feet[0][2] -= 0.004  # sinking onto the box as it swings
        world.command(Command([tuple(f) for f in feet]))
        bumps.append(world.step(0.05).legs[0].bump)
    assert any(bumps)
    # A foot put down (lowered onto flat ground) is placed, not bumped.
    flat = Sim2dWorld(geometry, make_terrain("flat", size=(4.0, 2.0)))
    feet = [list(leg.foot) for leg in flat.sense().legs]
    feet[3][2] += 0.05
    hold(flat, 0.5, [tuple(f) for f in feet])
    placed = []
    for _ in range(12):
        feet[3][2] -= 0.01
        flat.command(Command([tuple(f) for f in feet]))
        placed.append(flat.step(0.05).legs[3])
    assert placed[-1].contact and not any(leg.bump for leg in placed[-6:])
