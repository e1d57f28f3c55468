"""A planar two-link leg (hip and knee pitch) in the sagittal plane: kinematics and its pymunk bodies.

Coordinates are the body frame projected on the plane: ``(x, z)``, x forward, z up, the hip at
``(hip_x, 0)``. The femur leaves the hip at the absolute angle ``a1`` (from the body's +x axis,
counter-clockwise, so pointing down is about ``-pi/2``); the tibia leaves the knee at ``a2``.
Joints are ``(hip, knee) = (a1, a2 - a1)``: the knee is negative, folding the tibia clockwise, so
the knee sits ahead of the hip-to-foot line ("knee forward"), one IK branch for every leg.

The 3D leg of the spec (hip yaw, hip pitch, knee) becomes a pitch-pitch chain with the spec's
femur and tibia lengths; the coxa and the yaw, which only move the foot sideways in 3D, have no
counterpart in the plane. The foot is a circle at the tibia's end; the point the sensors report
(and the references address) is its sole, the circle's lowest point.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import pymunk

from hexnet.errors import UsageError

__all__ = ["PlanarLimits", "PlanarLeg", "LegBodies", "FOOT_RADIUS", "PAD_STIFFNESS", "PAD_TRAVEL"]

_HALF_PI, _TWO_PI = math.pi / 2, 2 * math.pi
FOOT_RADIUS = 0.02
"""m: radius of the foot's collision circle."""
PAD_MASS = 0.2
"""kg: the sprung foot pad (its spring's period stays over four physics steps at 1/240 s)."""
PAD_STIFFNESS = 12000.0
"""N/m: a foot carrying a sixth of the shipped hexapod's weight (50 N) compresses its pad 4 mm."""
PAD_DAMPING = 100.0
"""N s/m: damps the body's rocking on its pads, about 0.2 of critical for a sixth of the shipped
hexapod's mass on a pad (the pad alone is overdamped). At 60 N s/m, 0.6 of critical for the pad
alone, the body rocked at about 10 Hz, half the 20 Hz control rate, and on rough ground the
feet's loads alternated by up to 60 N from one control tick to the next."""
PAD_TRAVEL = 0.03
"""m: how far the pad can be pushed in before it bottoms out on the tibia."""
PAD_PRELOAD = 0.001
"""m: the spring holds the unloaded pad against its stop with 12 N."""


@dataclass(frozen=True, slots=True)
class PlanarLimits:
    """Joint ranges (rad) of a planar leg: ``hip`` is the femur's angle from the body's +x axis,
    ``knee`` the tibia's angle from the femur's line (negative: folded clockwise, knee forward).

    The knee reaches -3.0 rad (172 deg) so a foot 0.20 m below the hip can lift 0.12 m on the
    shipped hexapod's 0.22 m femur and 0.28 m tibia. The hip spans from pointing back and down
    (-2.0 rad) to up and back past the vertical (2.6 rad): a folded leg lifting its foot onto or
    over a rock almost as high as its hip raises its femur that far. The femur cannot point
    straight back (the gap between the two ends, across +-pi), so the IK's one branch never
    wraps from one end of the range to the other, which the servos would follow the long way
    round, sweeping the foot through the ground.

    ``top`` (m) is the highest the tibia's end may be above the hip: 0, the hip's own height, as
    for the kinematic world's legs (femur at most 1.5 rad up, knee folded down at least 0.1 rad:
    their foot stays below the hip). Above it the planar chain could only fold its tibia back
    over a femur pointing up and back, a pose from which no straight path leads forward.
    """

    hip: tuple[float, float] = (-2.0, 2.6)
    knee: tuple[float, float] = (-3.0, -0.08)
    top: float = 0.0

    def __post_init__(self) -> None:
        for name in ("hip", "knee"):
            lo, hi = getattr(self, name)
            if not lo <= hi:
                raise UsageError(f"planar joint limits {name}: lower bound {lo} is above upper bound {hi}")
        if self.knee[1] > 0 or self.knee[0] < -math.pi:
            raise UsageError(f"planar knee limits {self.knee} must lie inside [-pi, 0] (knee forward)")
        if not math.isfinite(self.top):
            raise UsageError(f"planar leg top {self.top} must be a finite height (m)")


class PlanarLeg:
    """Forward and inverse kinematics of a two-link leg with its hip at ``(hip_x, 0)``."""

    __slots__ = ("hx", "femur", "tibia", "limits", "_ff_tt", "_2ft", "_reach")

    def __init__(self, hip_x: float, femur: float, tibia: float, limits: PlanarLimits = PlanarLimits()):
        if femur <= 0 or tibia <= 0:
            raise UsageError(f"leg segments must be positive: femur {femur}, tibia {tibia}")
        self.hx, self.femur, self.tibia, self.limits = float(hip_x), float(femur), float(tibia), limits
        self._ff_tt = femur * femur + tibia * tibia
        self._2ft = 2 * femur * tibia
        self._reach = self.reach()

    def fk(self, hip: float, knee: float) -> tuple[float, float]:
        """Foot (the tibia's end) in the body plane for joint angles ``(hip, knee)``."""
        a2 = hip + knee
        return (self.hx + self.femur * math.cos(hip) + self.tibia * math.cos(a2),
                self.femur * math.sin(hip) + self.tibia * math.sin(a2))

    def reach(self) -> tuple[float, float]:
        """The least and greatest hip-to-foot distance the knee's range allows (m)."""
        lo, hi = self.limits.knee
        return (math.sqrt(max(0.0, self._ff_tt + self._2ft * math.cos(lo))),
                math.sqrt(self._ff_tt + self._2ft * math.cos(hi)))

    def clamp(self, x: float, z: float) -> tuple[float, float]:
        """``(x, z)`` moved down to ``limits.top`` if above it, then along the line from the hip onto
        the knee's reach (the annulus between :meth:`reach`'s radii), a hair inside it."""
        near, far = self._reach
        z = min(z, self.limits.top - 1e-9)
        dx, dz = x - self.hx, z
        d = math.hypot(dx, dz)
        if d < 1e-9:
            return x, z
        if d < near:
            k = near * (1 + 1e-6) / d
        elif d > far:
            k = far * (1 - 1e-6) / d
        else:
            return x, z
        return self.hx + dx * k, dz * k

    def around(self, x: float, z: float, tx: float, tz: float, step: float) -> tuple[float, float]:
        """From ``(x, z)``, ``step`` metres along the circle of the least reach towards ``(tx, tz)``,
        the way round under the hip: how a foot whose straight path would pass too close to the hip
        gets past it (the femur cannot fold over the top, see :class:`PlanarLimits`)."""
        near = self._reach[0] * (1 + 1e-6)
        # Angles about the hip as offsets from straight down, so the way between two of them that
        # does not cross straight up is the way under the hip.
        off = lambda a: (a + _HALF_PI + math.pi) % _TWO_PI - math.pi  # noqa: E731
        o, ot = off(math.atan2(z, x - self.hx)), off(math.atan2(tz, tx - self.hx))
        d = step / near
        o = ot if abs(ot - o) <= d else o + math.copysign(d, ot - o)
        return self.hx + near * math.cos(o - _HALF_PI), near * math.sin(o - _HALF_PI)

    def ik(self, x: float, z: float) -> tuple[float, float, bool]:
        """``(hip, knee, reachable)`` putting the tibia's end at ``(x, z)``; clamped when not reachable.

        Out of reach the knee is clamped for the distance (straight, or folded to its limit) and
        the hip keeps pointing at the target; outside a joint range the joint is clamped; above
        ``limits.top`` the joints are exact but the point counts as out of reach.
        """
        dx, dz = x - self.hx, z
        d2 = dx * dx + dz * dz
        ok = True
        c = (d2 - self._ff_tt) / self._2ft  # cosine of the knee's flexion, law of cosines
        if c > 1.0:
            ok, c = c <= 1.0 + 1e-9, 1.0
        elif c < -1.0:
            ok, c = c >= -1.0 - 1e-9, -1.0
        knee = -math.acos(c)
        lo, hi = self.limits.knee
        if knee < lo:
            ok, knee = False, lo
        elif knee > hi:
            ok, knee = knee >= hi - 1e-9 and ok, hi
        # Femur direction: towards the foot, turned by the angle the folded knee puts between them.
        hip = math.atan2(dz, dx) - math.atan2(self.tibia * math.sin(knee), self.femur + self.tibia * math.cos(knee))
        if hip > math.pi:
            hip -= 2 * math.pi
        elif hip < -math.pi:
            hip += 2 * math.pi
        lo, hi = self.limits.hip
        if hip < lo:
            ok, hip = False, lo
        elif hip > hi:
            ok, hip = False, hi
        if z > self.limits.top:
            ok = False
        return hip, knee, ok


class LegBodies:
    """The pymunk bodies and constraints of one leg attached to ``body``.

    Femur and tibia are thin rods (mass ``femur_mass``, ``tibia_mass``) joined by pivots at the hip
    and the knee. Each joint is a position servo: a :class:`pymunk.GearJoint` whose phase is the
    joint's target angle, an implicit constraint (stable at any stiffness) whose ``max_force`` is
    the joint's torque limit and whose ``max_bias`` bounds how fast it corrects an error (rad/s).

    The foot is a sprung pad: a non-rotating body with the collision circle, sliding
    :data:`PAD_TRAVEL` along the tibia's axis on a groove and pushed out to the tibia's end by a
    damped spring (:data:`PAD_STIFFNESS`). Six rigid position-servoed legs on the ground are
    statically indeterminate: without it the whole weight sits on whichever feet are a
    millimetre longer, and a foot carrying nothing loses contact at the slightest sway. The pad
    shares the load as its compression (a few millimetres), as compliant feet do on real walkers.
    The foot the sensors report is the tibia's end (the pad uncompressed), so a reference set to
    where the foot is keeps the pad's load.
    """

    __slots__ = ("femur", "tibia", "pad", "foot", "hip_servo", "knee_servo", "leg")

    def __init__(self, space: pymunk.Space, body: pymunk.Body, leg: PlanarLeg, joints: tuple[float, float], *,
                 femur_mass: float, tibia_mass: float, torque: float, joint_speed: float, correction: float,
                 shape_filter: pymunk.ShapeFilter, friction: float):
        self.leg = leg
        hip, knee = joints
        a1, a2 = body.angle + hip, body.angle + hip + knee
        hip_w = body.local_to_world((leg.hx, 0.0))
        self.femur = _rod(femur_mass, leg.femur, hip_w, a1)
        knee_w = hip_w + pymunk.Vec2d(leg.femur, 0).rotated(a1)
        self.tibia = _rod(tibia_mass, leg.tibia, knee_w, a2)
        self.pad = pymunk.Body(PAD_MASS, math.inf)  # the pad slides, it does not roll
        self.pad.position = self.tibia.local_to_world((leg.tibia, 0.0))
        self.foot = pymunk.Circle(self.pad, FOOT_RADIUS)
        self.foot.friction = friction
        self.foot.filter = shape_filter
        self.foot.elasticity = 0.0
        hip_pivot = pymunk.PivotJoint(body, self.femur, (leg.hx, 0.0), (0.0, 0.0))
        knee_pivot = pymunk.PivotJoint(self.femur, self.tibia, (leg.femur, 0.0), (0.0, 0.0))
        groove = pymunk.GrooveJoint(self.tibia, self.pad, (leg.tibia - PAD_TRAVEL, 0.0), (leg.tibia, 0.0), (0.0, 0.0))
        spring = pymunk.DampedSpring(self.tibia, self.pad, (leg.tibia - 0.1, 0.0), (0.0, 0.0), 0.1 + PAD_PRELOAD,
                                     PAD_STIFFNESS, PAD_DAMPING)
        self.hip_servo = pymunk.GearJoint(body, self.femur, hip, 1.0)
        self.knee_servo = pymunk.GearJoint(self.femur, self.tibia, knee, 1.0)
        for servo in (self.hip_servo, self.knee_servo):
            servo.max_force = torque
            servo.max_bias = joint_speed
            servo.error_bias = correction
        joints = (hip_pivot, knee_pivot, self.hip_servo, self.knee_servo, groove, spring)
        for c in joints:
            c.collide_bodies = False
        space.add(self.femur, self.tibia, self.pad, self.foot, *joints)

    def compression(self) -> float:
        """How far the pad is pushed in from the tibia's end (m)."""
        return self.leg.tibia - self.tibia.world_to_local(self.pad.position).x

    def set_targets(self, hip: float, knee: float) -> None:
        self.hip_servo.phase = hip
        self.knee_servo.phase = knee


def _rod(mass: float, length: float, start: pymunk.Vec2d, angle: float) -> pymunk.Body:
    """A rigid rod from ``start`` at ``angle``, its local x axis along it (local origin at ``start``)."""
    moment = pymunk.moment_for_segment(mass, (-length / 2, 0), (length / 2, 0), 0.0)  # about its centre
    body = pymunk.Body(mass, moment)
    body.center_of_gravity = (length / 2, 0.0)
    body.angle = angle  # before the position: pymunk turns a body about its centre of gravity
    body.position = start
    return body
