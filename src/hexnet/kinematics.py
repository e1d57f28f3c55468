"""Leg kinematics and the quasi-static 3D kinematic world (DESIGN sections 5 and 7).

Two parts, both plain Python floats (``math`` only) because they run every
control tick: a per-tick numpy array costs more than the arithmetic it holds
for six legs.

* Leg kinematics. :class:`ArticulatedLeg` is a 3 DOF leg (hip yaw about z,
  hip pitch, knee pitch; segments coxa, femur, tibia) with joint limits
  (:class:`JointLimits`); :class:`FrameLeg` is a frame walker's vertical leg
  (Dante II) whose joints are its extension and its frame's x translation.
  :class:`Kinematics` holds one solver per leg of a geometry and offers
  ``fk(leg, joints)`` and ``ik(leg, foot)``.
* :class:`KinematicWorld`, the :class:`hexnet.world.World` the executor drives
  on an elevation model (any object with ``height(x, y) -> float``).

Frames follow :mod:`hexnet.world`: x forward, y left, z up; the body frame is
attached to the body centre, hips lie in its z = 0 plane.

>>> import hexnet
>>> geo = hexnet.load("spec/hexapod.yaml").robot.geometry        # doctest: +SKIP
>>> kin = Kinematics(geo)                                          # doctest: +SKIP
>>> joints, ok = kin.ik(0, (0.3, 0.3, -0.3))                       # doctest: +SKIP
>>> ok, [round(v, 6) for v in kin.fk(0, joints)]                   # doctest: +SKIP
(True, [0.3, 0.3, -0.3])
"""

from __future__ import annotations

import dataclasses
import math
import os
import time as _time
from dataclasses import dataclass
from typing import Protocol, Sequence

from hexnet.errors import UsageError
from hexnet.geometry import convex_hull, edges_margin, hull_edges, hull_margin
from hexnet.spec.model import Geometry, GeometryKind, LegGeometry
from hexnet.world import BodySensors, Command, LegSensors, Sensors, Vec3, bump_thresholds, fast_record

__all__ = ["HeightField", "JointLimits", "ArticulatedLeg", "FrameLeg", "Kinematics", "KinematicWorld",
           "natural_height", "bench_ticks", "GRAVITY", "CONTACT_STIFFNESS", "LIFT_THRESHOLD"]

GRAVITY = 9.81
CONTACT_STIFFNESS = 20000.0
"""N/m: force on a swinging foot per metre of penetration into the terrain it was refused."""
LIFT_THRESHOLD = 0.005
"""m: a planted foot lifts when its target is this far above where the other planted feet hold it."""
_CONTACT_EPS = 1e-4  # m: a foot this close above the surface touches it (and plants onto it)
_PLANT_EPS = 1e-4  # m: a foot in contact plants when its target is at most this far above the surface
_TOL = 1e-9  # rad or m: how far outside a limit still counts as inside (rounding)
_HALF_PI = math.pi / 2
_PI, _TWO_PI = math.pi, 2 * math.pi
_atan2, _hypot, _cos, _sin, _acos = math.atan2, math.hypot, math.cos, math.sin, math.acos


def _load_native():
    """hexnet._kinematics (src/hexnet/_kinematics.c), or None: not built, or HEXNET_PURE_PYTHON=1.

    It repeats :meth:`ArticulatedLeg.ik` and :meth:`KinematicWorld._fit` operation for operation,
    so it changes how fast a walk runs, never its trace (tests/unit/test_native_kinematics.py).
    """
    if os.environ.get("HEXNET_PURE_PYTHON") == "1":
        return None
    try:
        from hexnet import _kinematics
    except ImportError:
        return None
    return _kinematics


_native = _load_native()


class HeightField(Protocol):
    """What the world needs of a terrain: the elevation (m) at a world (x, y)."""

    def height(self, x: float, y: float) -> float: ...


# -- leg kinematics -------------------------------------------------------------------------------

@dataclass(frozen=True, slots=True)
class JointLimits:
    """Joint ranges (rad) of an articulated leg.

    ``yaw``: hip yaw about z, right-hand rule (positive swings a left foot backwards and a right foot
    forwards); must lie inside (-pi/2, pi/2). ``hip``: hip pitch, the femur's elevation above the
    horizontal (positive up). ``knee``: knee flexion, the angle from the femur's line to the tibia
    (positive folds the tibia down), kept positive so the IK has one branch (knee out and up).

    The default knee range reaches 2.7 rad (155 deg) rather than a rounder 2.6 so the hexapod of
    ``spec/hexapod.yaml`` can lift a foot 10 cm from the executor's 0.20 m clearance at mid-stroke.
    """

    yaw: tuple[float, float] = (-0.8, 0.8)
    hip: tuple[float, float] = (-1.2, 1.5)
    knee: tuple[float, float] = (0.1, 2.7)

    def __post_init__(self) -> None:
        for name in ("yaw", "hip", "knee"):
            lo, hi = getattr(self, name)
            if not lo <= hi:
                raise UsageError(f"joint limits {name}: lower bound {lo} is above upper bound {hi}")
        if not (-_HALF_PI < self.yaw[0] and self.yaw[1] < _HALF_PI):
            raise UsageError(f"joint limits yaw {self.yaw} must lie inside (-pi/2, pi/2)")
        if self.knee[0] < 0 or self.knee[1] > math.pi:
            raise UsageError(f"joint limits knee {self.knee} must lie inside [0, pi]")


class ArticulatedLeg:
    """Forward and inverse kinematics of one 3 DOF leg whose hip sits at ``hip`` (body frame, z = 0).

    At zero yaw the leg points outwards: +y for a left leg (hip y > 0), -y for a right one. The coxa
    is horizontal from the yaw axis; femur and tibia pitch in the vertical plane through it. Joints
    are ``(yaw, hip, knee)``, see :class:`JointLimits` for the signs.

    Plain Python, precomputed per leg: about a microsecond a call. :attr:`solve`, what the kinematic
    world calls, is :meth:`ik` or its C twin in ``hexnet._kinematics`` (the same floats, about three
    times as fast), when that was built.
    """

    __slots__ = ("hx", "hy", "side", "coxa", "femur", "tibia", "limits", "_ylo", "_yhi", "_hlo", "_hhi",
                 "_klo", "_khi", "_ff_tt", "_2ft", "_tol", "_ik", "solve")

    def __init__(self, hip: tuple[float, float], leg: LegGeometry, limits: JointLimits = JointLimits()):
        self.hx, self.hy = float(hip[0]), float(hip[1])
        self.side = 1.0 if self.hy >= 0 else -1.0
        self.coxa, self.femur, self.tibia = float(leg.coxa), float(leg.femur), float(leg.tibia)
        if self.femur <= 0 or self.tibia <= 0 or self.coxa < 0:
            raise UsageError(f"leg segments must be positive (coxa may be 0): {leg}")
        self.limits = limits
        self._ylo, self._yhi = limits.yaw
        self._hlo, self._hhi = limits.hip
        self._klo, self._khi = limits.knee
        f, t = self.femur, self.tibia
        self._ff_tt = f * f + t * t
        self._2ft = 2 * f * t
        # The limits widened by the rounding tolerance: (yaw lo, yaw hi, knee lo, knee hi, hip lo, hip hi).
        self._tol = (self._ylo - _TOL, self._yhi + _TOL, self._klo - _TOL, self._khi + _TOL, self._hlo - _TOL,
                     self._hhi + _TOL)
        # What ik reads on every call, in one tuple: unpacking it is cheaper than a dozen attribute loads.
        self._ik = (self.side, self.hx, self.hy, self.coxa, self._ff_tt, self._2ft, self._klo, self._khi,
                    self._hlo, self._hhi, self.femur, self.tibia)
        # What the world calls: ik itself, or its C twin (the same floats, a few times faster).
        self.solve = (_native.Leg(self._ik, self._tol, self._ylo, self._yhi, _TOL).ik if _native is not None
                      else self.ik)

    def fk(self, joints: Sequence[float]) -> Vec3:
        """The foot position (body frame) for joint angles ``(yaw, hip, knee)``."""
        q1, q2, q3 = joints
        r = self.coxa + self.femur * math.cos(q2) + self.tibia * math.cos(q2 - q3)
        z = self.femur * math.sin(q2) + self.tibia * math.sin(q2 - q3)
        s = self.side
        return (self.hx - s * math.sin(q1) * r, self.hy + s * math.cos(q1) * r, z)

    def ik(self, foot: Sequence[float]) -> tuple[tuple[float, float, float], bool]:
        """Joint angles that put the foot at ``foot`` (body frame), and whether it is reachable.

        Out of reach or outside the limits, each joint is clamped in turn (yaw, then the knee
        for the distance, then the hip pitch for the direction): a nearby feasible pose, not
        the exact closest point, and ``reachable`` is False.
        """
        s, hx, hy, coxa, ff_tt, two_ft, klo, khi, hlo, hhi, femur, tibia = self._ik
        fx, fy, z = foot
        dx = fx - hx
        dy = fy - hy
        ok = True
        tol = self._tol  # the limits widened by the rounding tolerance, read where a limit is met
        # Yaw: the outward direction (-s sin q1, s cos q1) points at (dx, dy); a foot tucked behind
        # the yaw axis (towards the body) is the same plane with a negative radius.
        q1 = _atan2(-s * dx, s * dy)
        r = _hypot(dx, dy)
        if q1 > _HALF_PI:
            q1 -= _PI
            r = -r
        elif q1 < -_HALF_PI:
            q1 += _PI
            r = -r
        if q1 < tol[0] or q1 > tol[1]:
            ok = False
            q1 = self._ylo if q1 < self._ylo else self._yhi
            r = s * (dy * _cos(q1) - dx * _sin(q1))  # the target projected on the clamped plane
        # Knee from the hip-to-foot distance in the leg plane (law of cosines).
        u = r - coxa
        d2 = u * u + z * z
        c3 = (d2 - ff_tt) / two_ft
        if c3 > 1.0:
            if c3 > 1.0 + _TOL:
                ok = False
            c3 = 1.0
        elif c3 < -1.0:
            if c3 < -1.0 - _TOL:
                ok = False
            c3 = -1.0
        q3 = _acos(c3)
        if q3 < klo:
            if q3 < tol[2]:
                ok = False
            q3 = klo
        elif q3 > khi:
            if q3 > tol[3]:
                ok = False
            q3 = khi
        # Hip pitch: the direction to the foot plus the knee's angular offset.
        q2 = _atan2(z, u) + _atan2(tibia * _sin(q3), femur + tibia * _cos(q3))
        if q2 > _PI:
            q2 -= _TWO_PI
        if q2 < hlo:
            if q2 < tol[4]:
                ok = False
            q2 = hlo
        elif q2 > hhi:
            if q2 > tol[5]:
                ok = False
            q2 = hhi
        return (q1, q2, q3), ok


class FrameLeg:
    """A frame walker's vertical leg (Dante II): it stands at its hip's y, below the frame.

    Joints are ``(extension, shift)``: the extension (m) in ``[0, stroke]`` puts the foot at
    ``z = -extension``; the shift (m) in ``[-max_shift, max_shift]`` is its frame's x translation
    relative to the body, so the foot is at ``x = hip x + shift``. The foot's y is always the
    hip's: a target's y is ignored (the leg has no lateral joint), so ``reachable`` is about x and z.
    """

    __slots__ = ("hx", "hy", "stroke", "max_shift", "solve")

    def __init__(self, hip: tuple[float, float], stroke: float, max_shift: float):
        if stroke <= 0 or max_shift < 0:
            raise UsageError(f"a frame leg needs a positive stroke and a non-negative shift: {stroke}, {max_shift}")
        self.hx, self.hy = float(hip[0]), float(hip[1])
        self.stroke, self.max_shift = float(stroke), float(max_shift)
        self.solve = self.ik  # what the world calls (an articulated leg's may be C)

    def fk(self, joints: Sequence[float]) -> Vec3:
        """The foot position (body frame) for ``(extension, shift)``."""
        ext, shift = joints
        return (self.hx + shift, self.hy, -ext)

    def ik(self, foot: Sequence[float]) -> tuple[tuple[float, float], bool]:
        """``(extension, shift)`` for ``foot`` (body frame), clamped to the stroke and shift ranges."""
        ext = -foot[2]
        shift = foot[0] - self.hx
        ok = True
        if ext < 0.0:
            ok = ext >= -_TOL
            ext = 0.0
        elif ext > self.stroke:
            ok = ext <= self.stroke + _TOL
            ext = self.stroke
        m = self.max_shift
        if shift < -m:
            ok = ok and shift >= -m - _TOL
            shift = -m
        elif shift > m:
            ok = ok and shift <= m + _TOL
            shift = m
        return (ext, shift), ok


def natural_height(geometry: Geometry) -> float:
    """The default stance height of the body centre above the feet: 0.6 (femur + tibia) or 0.6 stroke."""
    if geometry.kind is GeometryKind.FRAME_WALKER:
        if geometry.leg_stroke is None:
            raise UsageError("a frame walker geometry needs leg_stroke")
        return 0.6 * geometry.leg_stroke
    if geometry.leg is None:
        raise UsageError("an articulated geometry needs leg segments (coxa, femur, tibia)")
    return 0.6 * (geometry.leg.femur + geometry.leg.tibia)


class Kinematics:
    """One kinematic solver per leg of ``geometry``: :class:`ArticulatedLeg` or :class:`FrameLeg`.

    ``limits`` applies to articulated legs; ``frame_shift`` (default: half the stride) bounds a frame
    walker's frame translation relative to the body.
    """

    __slots__ = ("geometry", "legs", "kind")

    def __init__(self, geometry: Geometry, *, limits: JointLimits | None = None, frame_shift: float | None = None):
        self.geometry = geometry
        self.kind = geometry.kind
        if geometry.kind is GeometryKind.FRAME_WALKER:
            if geometry.leg_stroke is None:
                raise UsageError("a frame walker geometry needs leg_stroke")
            shift = geometry.stride / 2 if frame_shift is None else frame_shift
            self.legs: tuple[ArticulatedLeg | FrameLeg, ...] = tuple(
                FrameLeg(h, geometry.leg_stroke, shift) for h in geometry.hips)
        else:
            if geometry.leg is None:
                raise UsageError("an articulated geometry needs leg segments (coxa, femur, tibia)")
            lim = limits or JointLimits()
            self.legs = tuple(ArticulatedLeg(h, geometry.leg, lim) for h in geometry.hips)

    def fk(self, leg: int, joints: Sequence[float]) -> Vec3:
        """Foot position (body frame) of ``leg`` for ``joints``."""
        return self.legs[leg].fk(joints)

    def ik(self, leg: int, foot: Sequence[float]) -> tuple[tuple[float, ...], bool]:
        """Joints of ``leg`` that reach ``foot`` (body frame) and whether they do; clamped if not."""
        return self.legs[leg].ik(foot)


# -- the kinematic world --------------------------------------------------------------------------

_FIT_SETTLED = 1e-8
"""A posture-fit step (m, rad) after which the next would be below the 1e-12 that ends the fit.

At 1e-7 one fit in 300 still took a step of 1e-12 or more after it; at 1e-8 none did, over
50,000 fits of the shipped specs on rough ground, so the fits are the floats they were."""


def _inverse3(a11: float, a12: float, a13: float, a22: float, a23: float,
              a33: float) -> tuple[float, float, float, float, float, float] | None:
    """The inverse (upper triangle) of a symmetric 3x3 matrix; None when (relatively) singular."""
    c11 = a22 * a33 - a23 * a23
    c12 = a13 * a23 - a12 * a33
    c13 = a12 * a23 - a13 * a22
    det = a11 * c11 + a12 * c12 + a13 * c13
    if abs(det) <= 1e-9 * (abs(a11 * a22 * a33) + 1e-300):
        return None
    inv = 1.0 / det
    return (c11 * inv, c12 * inv, c13 * inv, (a11 * a33 - a13 * a13) * inv, (a12 * a13 - a11 * a23) * inv,
            (a11 * a22 - a12 * a12) * inv)


class KinematicWorld:
    """A quasi-static 3D world on an elevation model: feet either planted (fixed) or moving to targets.

    ``terrain`` is any object with ``height(x, y) -> float`` (m, world frame). The robot starts
    level at ``x = start_x``, ``y = 0``, every foot at its nominal position ``geometry.foot(leg)``
    on the terrain and planted, the body centre ``body_height`` (default :func:`natural_height`)
    above the mean of the feet's terrain heights. Servo references (:meth:`command`) are foot
    targets in the body frame and the body's forward speed; they hold until the next command, and
    before the first one every target is where its foot stands.

    **State**: body pose (x, y, z, roll, pitch; yaw is 0 and y never changes), each foot's world
    position and a planted flag per foot. Nothing has inertia: each (inner) step goes from one
    static equilibrium to the next.

    **One step** of ``dt`` (split into equal steps of at most ``dt_inner`` if given; ``bump`` and
    ``at_limit`` then report any inner step, the rest the last one):

    0. *Posture and lift*: body z, roll and pitch follow the planted feet: Gauss-Newton (exact
       rotations, a 3x3 normal-equation solve per iteration, at most four) on the least-squares
       mismatch between each planted foot's body-frame z and its target's z. A target 1 cm lower
       on every planted leg raises the body 1 cm, 1 cm higher lowers it 1 cm; lower targets at
       the front pitch the nose up. With fewer than three planted feet (or collinear ones) only z
       is fitted. Feet are unilateral: a planted foot lets go (unplants) when its target is more
       than :data:`LIFT_THRESHOLD` (5 mm) above where the *other* planted feet hold it: the feet
       whose targets rose that far above their positions are checked against the pose the rest
       fix (when the rest are at least three, not collinear), else all are fitted and, of those
       feet, the one left hanging most goes first while its leave-one-out gap exceeds the
       threshold; a foot whose target did not rise never lets go. So raising
       one leg's or one tripod's targets lifts those feet and leaves the body where the rest hold
       it, while the same rise on every leg lowers the body, and retracting one whole side rolls
       the body rather than lifting (nothing holds it on the other side alone). Between 0.1 mm
       and 5 mm a planted foot stays planted (hysteresis). A pose that would take a reachable
       planted foot out of reach is cut back (bisection) to the furthest one that does not, and
       those legs report ``at_limit``.
    1. *Body motion*: the body translates along world x by ``body_speed * dt`` if at least three
       feet are planted, no planted foot leaves its reach (joint limits; a foot already out of
       reach does not block) and the CoG margin over the planted feet stays >= 0; otherwise it
       does not move at all, and the planted legs that would leave their reach report
       ``at_limit`` (a margin refusal flags no leg). A frame walker also needs all its planted
       feet on one frame (legs ``0..n/2-1`` or ``n/2..n-1``): its body moves by translating the
       frames relative to each other. Planted feet never slip, so their body-frame positions move
       backwards by the same amount: the stroke.
    2. *Swing*: every unplanted foot moves towards its target (first clamped to the leg's reach,
       then ``at_limit``; converted to the world with the current pose) by at most
       ``foot_speed * dt`` along the straight line, probing ``terrain.height`` every ``probe``
       metres and at the end point. A probe below the terrain stops the foot:

       - *from above* (the foot's previous probe was above the terrain height here): the foot stops
         on the surface where the path crosses it, in contact. The depth below that surface of the
         end point it was refused, times ``contact_stiffness``, is its penetration force; above
         ``bump_force`` it is a *vertical bump*. This includes a touchdown driven down faster than
         ``bump_force / contact_stiffness`` per step: the world reports ``contact``, ``force`` and
         ``bump``, and the executor decides whether it was a touchdown (a lowering leg) or a bump
         (a free leg).
       - *from the side* (the terrain here is higher than the foot was: a rock's side): the foot
         stops at its previous probe with ``bump`` (a *horizontal bump*; no vertical force, and no
         contact unless it also rests on the surface there). What is left of the move is spent
         vertically towards the target's height, so a raised reference slides the foot up the
         side and a lowered one puts it down on the ground before the side.
    3. *Plant*: an unplanted foot in contact (within 0.1 mm of the surface) whose target lies at or
       below the surface under the foot (within 0.1 mm) plants, wherever the surface stopped it,
       and is snapped onto the surface; not a foot that let go in this step's step 0 (so a lift
       always shows for at least one step).
    4. *Posture again*, as in step 0, when feet planted in step 3.
    5. *Loads*: ``mass * g`` is shared over the planted feet by the least-norm vertical forces that
       balance the weight and its moments about the CoG (for three feet the exact statics); a
       negative share is clipped to 0 and the rest rescaled to the weight, and a degenerate
       support (fewer than three or collinear feet) shares equally. An unplanted foot reports its
       penetration force of step 2 (0 in the air); a foot that planted this step reports the larger
       of its share and that force.
    6. *Stability*: :func:`hexnet.geometry.margin` of the CoG (``geometry.cog`` in the body frame,
       at body height, projected) over the planted feet's world xy. Below zero, or with fewer than
       three planted feet, the robot has tipped over: ``tipped`` is True and every later step only
       advances the clock.
    7. *Clearance*: foot z minus the terrain height under it, 0 in contact.

    Joints in the sensors come from the IK of each foot's body-frame position (articulated:
    ``(yaw, hip, knee)`` rad; frame walker: ``(extension, shift)`` m); ``at_limit`` is also set
    for a leg whose foot is out of its reach. A frame walker's swinging feet move independently
    (a gait that gives a frame's legs the same x keeps the frame rigid) and always at their hip's y.
    """

    def __init__(self, geometry: Geometry, terrain: HeightField, *, start_x: float = 0.5,
                 body_height: float | None = None, dt_inner: float | None = None, bump_force: float = 40.0,
                 default_foot_speed: float = 0.5, limits: JointLimits | None = None,
                 contact_stiffness: float = CONTACT_STIFFNESS, probe: float = 0.01):
        if dt_inner is not None and dt_inner <= 0:
            raise UsageError(f"dt_inner must be positive, not {dt_inner}")
        if default_foot_speed <= 0:
            raise UsageError(f"default_foot_speed must be positive, not {default_foot_speed}")
        if probe <= 0:
            raise UsageError(f"probe must be positive, not {probe}")
        self.geometry = geometry
        self.terrain = terrain
        self.kin = Kinematics(geometry, limits=limits)
        self._solvers = self.kin.legs
        self._solve = [leg.solve for leg in self._solvers]  # each leg's IK, as hexnet._kinematics.feet calls it
        self._n = n = len(geometry.hips)
        self.dt_inner = dt_inner
        self.bump_force = float(bump_force)
        self._bump_src: list[float] | None = None  # the command's per-leg thresholds, by identity
        self._bump_at = [self.bump_force] * n
        self.default_foot_speed = float(default_foot_speed)
        self.stiffness = float(contact_stiffness)
        self.probe = float(probe)
        self._weight = geometry.mass * GRAVITY
        self._cog = (float(geometry.cog[0]), float(geometry.cog[1]))
        self._frame_walker = geometry.kind is GeometryKind.FRAME_WALKER
        self._frame_of = tuple(0 if leg < n // 2 else 1 for leg in range(n))
        height = natural_height(geometry) if body_height is None else float(body_height)
        # Pose and rotation (yaw 0): world = pos + R body, R = Ry(pitch) Rx(roll).
        self._x, self._y, self._roll, self._pitch = float(start_x), 0.0, 0.0, 0.0
        self._set_rotation()
        feet_xy = [geometry.foot(leg) for leg in range(n)]
        hs = [float(terrain.height(self._x + fx, self._y + fy)) for fx, fy in feet_xy]
        self._z = sum(hs) / n + height if n else height
        self._fx = [self._x + fx for fx, _ in feet_xy]
        self._fy = [self._y + fy for _, fy in feet_xy]
        self._fz = hs
        self._surf = list(hs)  # terrain height under each foot, kept current as feet move
        self._planted = [True] * n
        self._tipped = False
        self._time = 0.0
        # References: targets start where the feet are, so an idle world stays put.
        self._targets: list[Vec3] = [self._to_body(self._fx[i], self._fy[i], self._fz[i]) for i in range(n)]
        self._speeds = [self.default_foot_speed] * n
        self._body_speed = 0.0
        # Per-leg caches: clamped target (raw, clamped, joints, ok), joints of the body-frame foot.
        self._tcache: list[tuple | None] = [None] * n
        self._jcache: list[tuple | None] = [None] * n
        self._foot_b: list[Vec3] = list(self._targets)
        self._joints: list[tuple] = [()] * n
        self._reach = [True] * n
        self._force = [0.0] * n
        self._press = [0.0] * n  # penetration force of an unplanted foot in contact
        self._contact = [True] * n
        self._bump = [False] * n
        self._limit = [False] * n
        self._statics_key: tuple | None = None  # (cog xy, planted feet xy) of the cached margin and shares
        self._hull_feet: tuple | None = None  # planted feet xy of the cached support polygon
        self._hull: list = []
        self._edges: tuple | None = None  # hull_edges of the cached support polygon
        self._margin = 0.0
        self._shares: list[float] = []
        self._fit_key: tuple | None = None  # inputs of the last posture fit that left the pose as it is
        self._lifted: list[int] = []  # feet released in the current inner step
        self._world_feet: list[Vec3 | None] = [None] * n  # the last world position tuple reported per foot
        self._update_joints(range(n))
        self._statics()
        self._loads()
        self._sensors = self._build()

    # -- the World protocol --------------------------------------------------------------------
    @property
    def legs(self) -> int:
        return self._n

    def sense(self) -> Sensors:
        """The sensors now, without advancing time."""
        return self._sensors

    def command(self, command: Command) -> None:
        """Set foot targets (body frame) and body speed; empty ``foot_speed`` means the default."""
        feet = command.feet
        n = self._n
        if len(feet) != n:
            raise UsageError(f"the command has {len(feet)} foot targets for {n} legs")
        self._targets = [(f[0], f[1], f[2]) for f in feet]
        self._body_speed = float(command.body_speed)
        speeds = command.foot_speed
        if speeds:
            if len(speeds) != n:
                raise UsageError(f"the command has {len(speeds)} foot speeds for {n} legs")
            self._speeds = [float(v) if v > 0 else 0.0 for v in speeds]
        else:
            self._speeds = [self.default_foot_speed] * n
        bumps = command.bump_force
        if bumps is not self._bump_src:
            self._bump_src, self._bump_at = bumps, bump_thresholds(bumps, n, self.bump_force)

    def crumble(self, leg: int, drop: float = 0.01) -> bool:
        """The foothold under a planted foot gives way (a fault): the foot loses its hold and contact.

        The foot is left hanging ``drop`` metres above the surface, unloaded, so the leg's
        contact behavior must seek the ground again; with fewer feet planted the body may tip.
        Returns False (and does nothing) if the foot is not planted or the robot has tipped.
        """
        if not 0 <= leg < self._n:
            raise UsageError(f"no leg {leg} on a {self._n}-legged robot")
        if self._tipped or not self._planted[leg]:
            return False
        self._planted[leg] = False
        self._fz[leg] += drop
        self._contact[leg] = False
        self._force[leg] = 0.0
        self._fit_key = None
        self._statics_key = None
        self._update_joints([leg])
        if self._statics() < 0:
            self._tipped = True
        self._loads()
        self._sensors = self._build()
        return True

    def step(self, dt: float) -> Sensors:
        """Advance by ``dt`` seconds and return the new sensors."""
        if dt < 0:
            raise UsageError(f"dt must not be negative, not {dt}")
        n = self._n
        self._bump = [False] * n
        self._limit = [False] * n
        if not self._tipped and dt > 0:
            parts = 1 if self.dt_inner is None else max(1, math.ceil(dt / self.dt_inner - 1e-9))
            h = dt / parts
            for _ in range(parts):
                self._advance(h)
                if self._tipped:
                    break
        self._time += dt
        self._sensors = self._build()
        return self._sensors

    # -- state queries -------------------------------------------------------------------------
    @property
    def planted(self) -> tuple[bool, ...]:
        """Which feet carry load."""
        return tuple(self._planted)

    @property
    def tipped(self) -> bool:
        return self._tipped

    # -- frames --------------------------------------------------------------------------------
    def _set_rotation(self) -> None:
        cr, sr = math.cos(self._roll), math.sin(self._roll)
        cp, sp = math.cos(self._pitch), math.sin(self._pitch)
        self._cr, self._sr, self._cp, self._sp = cr, sr, cp, sp
        # R = Ry(pitch) Rx(roll); r10 = 0.
        self._r = (cp, sp * sr, sp * cr, cr, -sr, -sp, cp * sr, cp * cr)  # r00 r01 r02 r11 r12 r20 r21 r22

    def _to_body(self, wx: float, wy: float, wz: float) -> Vec3:
        r00, r01, r02, r11, r12, r20, r21, r22 = self._r
        dx, dy, dz = wx - self._x, wy - self._y, wz - self._z
        return (r00 * dx + r20 * dz, r01 * dx + r11 * dy + r21 * dz, r02 * dx + r12 * dy + r22 * dz)

    def _statics(self) -> float:
        """Margin and weight shares of the planted feet in the current pose (cached on their inputs).

        The support polygon is cached on the feet alone: planted feet stay put while the body moves.
        """
        fx, fy, planted = self._fx, self._fy, self._planted
        feet = tuple([(fx[i], fy[i]) for i in range(self._n) if planted[i]])
        r = self._r
        cx, cy = self._cog
        cog = (self._x + r[0] * cx + r[1] * cy, self._y + r[3] * cy)  # the CoG in the world (x, y)
        key = (cog, feet)
        if key != self._statics_key:
            self._statics_key = key
            if feet != self._hull_feet:
                self._hull_feet, self._hull = feet, convex_hull(feet)
                self._edges = hull_edges(self._hull)
            edges = self._edges
            if edges is None:
                self._margin = hull_margin(cog, self._hull) if feet else -math.inf
            elif _native is not None:
                self._margin = _native.edges_margin(cog[0], cog[1], edges)
            else:
                self._margin = edges_margin(cog, edges)
            self._shares = []
        return self._margin

    # -- IK caches -----------------------------------------------------------------------------
    def _clamped_target(self, leg: int) -> tuple[Vec3, tuple, bool]:
        raw = self._targets[leg]
        c = self._tcache[leg]
        if c is not None and c[0] == raw:
            return c[1], c[2], c[3]
        solver = self._solvers[leg]
        joints, ok = solver.solve(raw)
        clamped = raw if ok and not self._frame_walker else solver.fk(joints)  # a frame leg's y is its hip's
        self._tcache[leg] = (raw, clamped, joints, ok)
        return clamped, joints, ok

    def _update_joints(self, legs) -> None:
        """Body-frame feet, joints and reach of ``legs`` in the current pose."""
        if _native is not None:
            _native.feet(legs, self._r, self._x, self._y, self._z, self._fx, self._fy, self._fz, self._jcache,
                         self._solve, (self._foot_b, self._joints, self._reach))
            return
        self._update_joints_py(legs)

    def _update_joints_py(self, legs) -> None:
        """:meth:`_update_joints` in Python: the definition (hexnet._kinematics.feet repeats it)."""
        r00, r01, r02, r11, r12, r20, r21, r22 = self._r
        X, Y, Z = self._x, self._y, self._z
        fx, fy, fz, jcache, solvers = self._fx, self._fy, self._fz, self._jcache, self._solvers
        foot_b, joints, reach = self._foot_b, self._joints, self._reach
        for i in legs:
            dx, dy, dz = fx[i] - X, fy[i] - Y, fz[i] - Z
            fb = (r00 * dx + r20 * dz, r01 * dx + r11 * dy + r21 * dz, r02 * dx + r12 * dy + r22 * dz)
            foot_b[i] = fb
            c = jcache[i]
            if c is not None and c[0] == fb:
                joints[i], reach[i] = c[1], c[2]
            else:
                q, ok = solvers[i].solve(fb)
                jcache[i] = (fb, q, ok)
                joints[i], reach[i] = q, ok

    # -- one inner step ------------------------------------------------------------------------
    def _advance(self, dt: float) -> None:
        n = self._n
        planted = self._planted
        targets = self._targets
        # 0. Posture and lift: fit the pose to the planted feet's references; a foot whose reference
        # is above where the others hold it lets go.
        self._lifted = lifted = []
        support = [i for i in range(n) if planted[i]]
        if support:
            self._settle(support)
        # 1. Body motion.
        v = self._body_speed
        fresh = False  # the statics hold for the final pose (the body moved and nothing planted since)
        if v != 0.0 and len(support) >= 3:
            fresh = self._move_body(v * dt, support)
        # 2. Swing.
        press = self._press
        arrived = []
        for i in range(n):
            press[i] = 0.0
            if not planted[i] and self._swing(i, dt):
                arrived.append(i)
        # 3. Plant.
        changed = False
        r20, r21, r22 = self._r[5:]
        for i in range(n):
            if not planted[i] and self._contact[i] and i not in lifted:  # a lift shows for a step at least
                t = targets[i]
                tz = self._z + r20 * t[0] + r21 * t[1] + r22 * t[2]
                if tz - self._surf[i] <= _PLANT_EPS:
                    planted[i] = True
                    self._fz[i] = self._surf[i]  # snap the last 0.1 mm
                    changed = True
        if changed:
            self._fit_key = None  # a foot planted somewhere new: the last fit's inputs no longer hold
        # 4. Posture again, for the feet that planted.
        moved = False
        if changed:
            support = [i for i in range(n) if planted[i]]
            moved = self._settle(support)
        # Joints of the moving feet in the final pose (planted ones are current after posture); a
        # foot that reached its target in an unchanged pose is exactly there.
        if moved:
            self._update_joints([i for i in range(n) if not planted[i]])
        else:
            for i in arrived:
                if not planted[i]:
                    c = self._tcache[i]
                    self._foot_b[i], self._joints[i], self._reach[i] = c[1], c[2], c[3]
            self._update_joints([i for i in range(n) if not planted[i] and i not in arrived])
        for i in range(n):
            if not self._reach[i]:
                self._limit[i] = True
        # 5. Loads and 6. stability.
        m = self._margin if fresh and not changed else self._statics()
        self._loads()
        if m < 0 or len(support) < 3:
            self._tipped = True
        # Vertical bumps: the terrain refused more than the leg's bump_force of penetration this step.
        bump_at = self._bump_at
        for i in range(n):
            if press[i] > bump_at[i]:
                self._bump[i] = True

    def _move_body(self, d: float, support: list[int]) -> bool:
        """Translate the body by ``d`` along x if the planted feet allow it (step 1); True if it moved."""
        if self._frame_walker and len({self._frame_of[i] for i in support}) > 1:
            counts = [0, 0]
            for i in support:
                counts[self._frame_of[i]] += 1
            blockers = [i for i in support if counts[self._frame_of[i]] <= counts[1 - self._frame_of[i]]]
            for i in blockers:
                self._limit[i] = True
            return False
        x0 = self._x
        self._x = x0 + d
        trial = self._trial(support)
        reach = self._reach
        blocked = [i for i, _fb, _q, ok in trial if not ok and reach[i]]
        if blocked:
            self._x = x0
            for i in blocked:
                self._limit[i] = True
            return False
        if self._statics() < 0:
            self._x = x0
            return False
        for i, fb, joints, ok in trial:
            self._foot_b[i] = fb
            self._joints[i] = joints
            self._reach[i] = ok
        return True

    def _trial(self, support: list[int]) -> list[tuple[int, Vec3, tuple, bool]]:
        """``(leg, body-frame foot, joints, reachable)`` of each planted foot in the current pose, not applied
        (the joint cache is kept)."""
        if _native is not None:
            return _native.feet(support, self._r, self._x, self._y, self._z, self._fx, self._fy, self._fz,
                                self._jcache, self._solve, None)
        return self._trial_py(support)

    def _trial_py(self, support: list[int]) -> list[tuple[int, Vec3, tuple, bool]]:
        """:meth:`_trial` in Python: the definition (hexnet._kinematics.feet repeats it)."""
        trial = []
        r00, r01, r02, r11, r12, r20, r21, r22 = self._r
        X, Y, Z = self._x, self._y, self._z
        fx, fy, fz, jcache, solvers = self._fx, self._fy, self._fz, self._jcache, self._solvers
        for i in support:
            dx, dy, dz = fx[i] - X, fy[i] - Y, fz[i] - Z  # _to_body, inlined
            fb = (r00 * dx + r20 * dz, r01 * dx + r11 * dy + r21 * dz, r02 * dx + r12 * dy + r22 * dz)
            c = jcache[i]
            if c is not None and c[0] == fb:
                joints, ok = c[1], c[2]
            else:
                joints, ok = solvers[i].solve(fb)
                jcache[i] = (fb, joints, ok)
            trial.append((i, fb, joints, ok))
        return trial

    def _swing(self, i: int, dt: float) -> bool:
        """Move unplanted foot ``i`` towards its target (step 2); True if it reached the target."""
        c = self._tcache[i]
        if c is not None and c[0] == self._targets[i]:
            target, tok = c[1], c[3]
        else:
            target, _q, tok = self._clamped_target(i)
        if not tok:
            self._limit[i] = True
        r00, r01, r02, r11, r12, r20, r21, r22 = self._r
        x, y, z = target
        tx = self._x + r00 * x + r01 * y + r02 * z
        ty = self._y + r11 * y + r12 * z
        tz = self._z + r20 * x + r21 * y + r22 * z
        fx, fy, fz = self._fx[i], self._fy[i], self._fz[i]
        ddx, ddy, ddz = tx - fx, ty - fy, tz - fz
        dist = math.sqrt(ddx * ddx + ddy * ddy + ddz * ddz)
        budget = self._speeds[i] * dt
        if dist <= 1e-12 or budget <= 0.0:
            self._contact[i] = fz - self._surf[i] <= _CONTACT_EPS
            return dist <= 1e-12
        frac = 1.0 if budget >= dist else budget / dist
        nx, ny, nz = fx + frac * ddx, fy + frac * ddy, fz + frac * ddz
        length = frac * dist
        k = max(1, math.ceil(length / self.probe - 1e-9))
        height = self.terrain.height
        px, py, pz, ph = fx, fy, fz, self._surf[i]
        for j in range(1, k + 1):
            if j == k:
                qx, qy, qz = nx, ny, nz
            else:
                s = j / k
                qx, qy, qz = fx + s * (nx - fx), fy + s * (ny - fy), fz + s * (nz - fz)
            h = float(height(qx, qy))
            if qz < h:
                if pz >= h:
                    # Entered from above: stop on the surface where the path crosses it.
                    g0, g1 = pz - ph, qz - h
                    s = g0 / (g0 - g1) if g0 > 0 else 0.0
                    cx, cy = px + s * (qx - px), py + s * (qy - py)
                    ch = float(height(cx, cy))
                    self._fx[i], self._fy[i], self._fz[i], self._surf[i] = cx, cy, ch, ch
                    self._contact[i] = True
                    self._press[i] = self.stiffness * max(0.0, ch - nz)
                else:
                    # Entered from the side: stop before it, and spend the rest of the move on the
                    # vertical towards the target's height: up the side, or down onto the ground.
                    rest = budget - math.sqrt((px - fx) ** 2 + (py - fy) ** 2 + (pz - fz) ** 2)
                    if rest > 0:
                        pz = min(tz, pz + rest) if tz > pz else max(ph, tz, pz - rest)
                    self._fx[i], self._fy[i], self._fz[i], self._surf[i] = px, py, pz, ph
                    self._contact[i] = pz - ph <= _CONTACT_EPS
                    self._bump[i] = True
                return False
            px, py, pz, ph = qx, qy, qz, h
        if frac == 1.0:
            nx, ny, nz = tx, ty, tz
        self._fx[i], self._fy[i], self._fz[i], self._surf[i] = nx, ny, nz, ph
        self._contact[i] = nz - ph <= _CONTACT_EPS
        return frac == 1.0

    def _settle(self, support: list[int]) -> bool:
        """Posture (steps 0 and 4): fit the pose to the planted feet, releasing the ones that let go.

        A planted foot lets go when its reference is more than :data:`LIFT_THRESHOLD` above where
        the other planted feet hold it. The feet whose references rose that far above their
        current positions are the candidates; when the others can hold the body on their own (at
        least three, not collinear) they fix the pose and each candidate still more than the
        threshold above it lifts, the rest stay. When they cannot (every reference rose, as when a
        posture behavior lowers the body), all planted feet are fitted and the candidate with the
        largest residual lets go while its leave-one-out gap exceeds the threshold. A foot whose
        reference did not rise never lets go (a leg pushing down tilts the body, it does not
        release the others). So a reference raised on one leg (or on a tripod) lifts those feet,
        and the same rise on every leg lowers the body. Removes released legs from ``support``
        (and unplants them); True if the pose changed.
        """
        targets = self._targets
        key = (tuple(support), tuple([targets[i][2] for i in support]), self._x if self._sp else 0.0, self._z,
               self._roll, self._pitch)
        if key == self._fit_key:
            self._update_joints(support)
            return False
        released = False
        _r00, _r01, r02, _r11, r12, _r20, _r21, r22 = self._r
        X, Y, Z = self._x, self._y, self._z
        fx, fy, fz = self._fx, self._fy, self._fz
        rising, steady = [], []
        for i in support:
            bz = r02 * (fx[i] - X) + r12 * (fy[i] - Y) + r22 * (fz[i] - Z)
            (rising if targets[i][2] - bz > LIFT_THRESHOLD else steady).append(i)
        determined = False
        if rising and len(steady) >= 3:
            z, roll, pitch, _gaps, determined = self._fit(steady, gaps=False)
            if determined:
                cr, sr, cp, sp = math.cos(roll), math.sin(roll), math.cos(pitch), math.sin(pitch)
                for i in rising:
                    bz = sp * cr * (fx[i] - X) - sr * (fy[i] - Y) + cp * cr * (fz[i] - z)
                    if targets[i][2] - bz > LIFT_THRESHOLD:
                        self._planted[i] = False
                        self._lifted.append(i)
                        support.remove(i)
                        released = True
        while True:
            # The gaps are only looked at when some reference rose and the rest could not fix the pose.
            z, roll, pitch, gaps, _full = self._fit(support, gaps=bool(rising) and not determined)
            if determined or not rising:
                break
            # Of the feet whose references rose, the one the fit leaves hanging most (largest
            # residual) goes first, if the others hold it more than the threshold below its
            # reference; repeat with the rest. A foot whose reference did not rise never lets go.
            leg = -1
            for i, _residual, gap in sorted(gaps, key=lambda g: -g[1]):
                if gap > LIFT_THRESHOLD and i in rising:
                    leg = i
                    break
            if leg < 0:
                break
            self._planted[leg] = False
            self._lifted.append(leg)
            support.remove(leg)
            released = True
            if not support:
                return False
        moved = self._apply_pose(z, roll, pitch, support)
        self._fit_key = key if not moved and not released else None
        return moved

    def _fit(self, support: list[int], gaps: bool = True
             ) -> tuple[float, float, float, list[tuple[int, float, float]], bool]:
        """Gauss-Newton fit of (z, roll, pitch) from the current pose, not applied.

        Minimises the squared mismatch between each planted foot's body-frame z and its target's
        z (exact rotations; x and y stay). Returns the pose and, for each foot whose target lies
        above its fitted position, ``(leg, residual, gap)``: the residual and the leave-one-out
        gap ``residual / (1 - leverage)``, how far above where the other feet hold it; and
        whether the feet determine roll and pitch (else only z was fitted). With ``gaps`` False
        the gaps are not computed (an empty list): the common case, where nothing rose.
        """
        if not gaps and _native is not None:
            z, roll, pitch, determined = _native.fit(support, self._fx, self._fy, self._fz, self._targets, self._x,
                                                     self._y, self._z, self._roll, self._pitch, self._cr, self._sr,
                                                     self._cp, self._sp, _FIT_SETTLED)
            return z, roll, pitch, [], determined
        return self._fit_py(support, gaps)

    def _fit_py(self, support: list[int], gaps: bool) -> tuple[float, float, float, list[tuple[int, float, float]], bool]:
        """:meth:`_fit` in Python: the definition (hexnet._kinematics.fit repeats it without the gaps)."""
        targets = self._targets
        fx, fy, fz = self._fx, self._fy, self._fz
        X, Y = self._x, self._y
        Z, roll, pitch = self._z, self._roll, self._pitch
        cr, sr, cp, sp = self._cr, self._sr, self._cp, self._sp
        full = len(support) >= 3
        inv = None
        feet = [(i, fx[i] - X, fy[i] - Y, fz[i], targets[i][2]) for i in support]
        cos, sin = math.cos, math.sin
        for it in range(4):
            if it:
                cr, sr, cp, sp = cos(roll), sin(roll), cos(pitch), sin(pitch)
            a11 = a12 = a13 = a22 = a23 = a33 = b1 = b2 = b3 = 0.0
            spcr, cpcr, cpsr, spsr = sp * cr, cp * cr, cp * sr, sp * sr
            jz = -cpcr  # the same for every foot
            jzjz = jz * jz
            for _i, dx, dy, z, tz in feet:
                dz = z - Z
                f = spcr * dx - sr * dy + cpcr * dz - tz  # body-frame z minus its target
                jr = -spsr * dx - cr * dy - cpsr * dz
                jp = cpcr * dx - spcr * dz
                a11 += jzjz
                a12 += jz * jr
                a13 += jz * jp
                a22 += jr * jr
                a23 += jr * jp
                a33 += jp * jp
                b1 -= jz * f
                b2 -= jr * f
                b3 -= jp * f
            inv = _inverse3(a11, a12, a13, a22, a23, a33) if full else None
            if inv is None:
                dz_, dr, dp = b1 / a11, 0.0, 0.0
            else:
                c11, c12, c13, c22, c23, c33 = inv
                dz_ = c11 * b1 + c12 * b2 + c13 * b3
                dr = c12 * b1 + c22 * b2 + c23 * b3
                dp = c13 * b1 + c23 * b2 + c33 * b3
            if (abs(dz_) < 1e-12 and abs(dr) < 1e-12 and abs(dp) < 1e-12) or it == 3:
                break
            Z += dz_
            roll += dr
            pitch += dp
            if it and not gaps and abs(dz_) < _FIT_SETTLED and abs(dr) < _FIT_SETTLED and abs(dp) < _FIT_SETTLED:
                # Gauss-Newton on these small residuals converges quadratically: the next step would
                # be about this one squared (times the fit's curvature), far below 1e-12, and only
                # tell the loop to stop. The gaps need that last iteration's residuals, so they take it.
                break
        if not gaps:
            return Z, roll, pitch, [], inv is not None
        # The last iteration's residuals and Jacobian rows, at the pose it started from (the loop
        # leaves Z, roll, pitch and their sines and cosines there): the same floats it summed.
        spcr, cpcr, cpsr, spsr = sp * cr, cp * cr, cp * sr, sp * sr
        jz = -cpcr
        rows = []
        for i, dx, dy, z, tz in feet:
            dz = z - Z
            rows.append((i, spcr * dx - sr * dy + cpcr * dz - tz, jz, -spsr * dx - cr * dy - cpsr * dz,
                         cpcr * dx - spcr * dz))
        out = []
        if any(f < -1e-12 for _i, f, _a, _b, _c in rows):
            k = float(len(rows))
            for i, f, jz, jr, jp in rows:
                if f >= 0:
                    continue
                if inv is None:
                    lev = 1.0 / k
                else:
                    c11, c12, c13, c22, c23, c33 = inv
                    lev = (c11 * jz * jz + c22 * jr * jr + c33 * jp * jp
                           + 2 * (c12 * jz * jr + c13 * jz * jp + c23 * jr * jp))
                if lev < 1 - 1e-9:  # a foot the fit cannot do without never lets go this way
                    out.append((i, -f, -f / (1 - lev)))
        return Z, roll, pitch, out, inv is not None

    def _apply_pose(self, z: float, roll: float, pitch: float, support: list[int]) -> bool:
        """Move the body to the fitted pose, or as far towards it as keeps the planted feet reachable."""
        z0, r0, p0 = self._z, self._roll, self._pitch
        if abs(z - z0) < 1e-12 and abs(roll - r0) < 1e-12 and abs(pitch - p0) < 1e-12:
            self._update_joints(support)  # newly planted feet; the others hit the IK cache
            return False
        reach = self._reach
        was = [reach[i] for i in support]
        # The whole way first (t = 1, spelled as the bisection's poses are, so the same floats).
        self._z, self._roll, self._pitch = z0 + 1.0 * (z - z0), r0 + 1.0 * (roll - r0), p0 + 1.0 * (pitch - p0)
        self._set_rotation()
        self._update_joints(support)
        if all([reach[i] or not ok for i, ok in zip(support, was)]):
            return True

        def put(t: float) -> list[int]:
            self._z, self._roll, self._pitch = z0 + t * (z - z0), r0 + t * (roll - r0), p0 + t * (pitch - p0)
            self._set_rotation()
            self._update_joints(support)
            return [i for i, ok in zip(support, was) if ok and not reach[i]]

        blocked = [i for i, ok in zip(support, was) if ok and not reach[i]]
        lo, hi = 0.0, 1.0  # bisect for the furthest reachable pose; the blocking legs are at their limit
        for _ in range(8):
            mid = (lo + hi) / 2
            if put(mid):
                hi = mid
            else:
                lo = mid
        put(lo)
        for i in blocked:
            self._limit[i] = True
        return True

    def _loads(self) -> None:
        """Share the weight over the planted feet (step 5), after :meth:`_statics` for this pose."""
        n = self._n
        force = self._force
        planted = self._planted
        press = self._press
        feet = self._statics_key[1] if self._statics_key else ()
        if feet and not self._shares:
            self._shares = self._share(feet)
        shares = iter(self._shares)
        for i in range(n):
            force[i] = max(next(shares), press[i]) if planted[i] else press[i]

    def _share(self, feet: tuple[tuple[float, float], ...]) -> list[float]:
        """Least-norm vertical forces on ``feet`` balancing the weight and its moments about the CoG."""
        if _native is not None:
            cx, cy = self._statics_key[0]  # type: ignore[index]
            return _native.share(feet, cx, cy, self._weight)
        return self._share_py(feet)

    def _share_py(self, feet: tuple[tuple[float, float], ...]) -> list[float]:
        """:meth:`_share` in Python: the definition (hexnet._kinematics.share repeats it)."""
        w = self._weight
        cx, cy = self._statics_key[0]  # type: ignore[index]
        k = len(feet)
        if k >= 3:
            sx = sy = sxx = sxy = syy = 0.0
            for x, y in feet:
                dx, dy = x - cx, y - cy
                sx += dx
                sy += dy
                sxx += dx * dx
                sxy += dx * dy
                syy += dy * dy
            inv = _inverse3(float(k), sx, sy, sxx, sxy, syy)
            if inv is not None:  # solve [k sx sy; sx sxx sxy; sy sxy syy] l = (w, 0, 0)
                l0, l1, l2 = w * inv[0], w * inv[1], w * inv[2]
                shares = [max(0.0, l0 + l1 * (x - cx) + l2 * (y - cy)) for x, y in feet]
                total = 0.0
                for f in shares:  # added in order (sum() compensates its rounding from Python 3.12 on)
                    total += f
                if total > 0:
                    return [f * w / total for f in shares]
        return [w / k] * k

    def _build(self) -> Sensors:
        legs = []
        add = legs.append
        make = _leg_sensors
        world = self._world_feet  # a foot that has not moved keeps its position tuple (the trace shares it)
        for i, (q, fb, x, y, z, h, f, p, c, b, a) in enumerate(zip(
                self._joints, self._foot_b, self._fx, self._fy, self._fz, self._surf, self._force, self._planted,
                self._contact, self._bump, self._limit)):
            touch = p or c
            w = world[i]
            if w is None or w[0] is not x or w[1] is not y or w[2] is not z:
                w = world[i] = (x, y, z)
            add(make(q, fb, w, f, touch, b, a, 0.0 if touch else z - h))
        body = _body_sensors((self._x, self._y, self._z), self._roll, self._pitch, self._margin, self._tipped)
        return _sensors(self._time, tuple(legs), body)


_leg_sensors = fast_record(LegSensors, ("joints", "foot", "foot_world", "force", "contact", "bump", "at_limit",
                                         "clearance"))
_body_sensors = fast_record(BodySensors, ("position", "roll", "pitch", "margin", "tipped"))
_sensors = fast_record(Sensors, ("time", "legs", "body"))


# -- benchmark ------------------------------------------------------------------------------------

class _Flat:
    def height(self, x: float, y: float) -> float:
        return 0.0


def _bench_geometry() -> Geometry:
    """The hexapod of ``spec/hexapod.yaml`` (kept here so the benchmark needs no spec file)."""
    hips = ((0.3, 0.15), (0.0, 0.15), (-0.3, 0.15), (0.3, -0.15), (0.0, -0.15), (-0.3, -0.15))
    return Geometry(GeometryKind.ARTICULATED, 18, 0.6, 0.3, 0.6, 0.24, 0.18, 30.0, (0.0, 0.0), 0.025, hips,
                    LegGeometry(0.06, 0.22, 0.28))


def bench_ticks(n: int = 20000, geometry: Geometry | None = None, terrain: HeightField | None = None,
                dt: float = 0.05) -> float:
    """Seconds of wall clock per world tick (``command`` + ``step``) for an alternating gait.

    Two leg groups take turns (the hexapod's tripods; a frame walker's frames; else even and odd
    legs), 20 ticks each: lift 5 cm (5 ticks), swing forward while the body moves at 5 cm/s
    (9 ticks), lower 2 cm a tick until contact and hold there (6 ticks). ``geometry`` defaults to
    the shipped hexapod's, ``terrain`` to flat ground. This open-loop pattern can tip the robot on
    rough ground; it then starts again from a new world, outside the timed part.
    """
    geo = geometry or _bench_geometry()
    ground = terrain if terrain is not None else _Flat()
    legs = len(geo.hips)
    half = legs // 2
    if legs == 6 and geo.kind is GeometryKind.ARTICULATED:
        groups: tuple[tuple[int, ...], ...] = ((0, 2, 4), (1, 3, 5))
    elif geo.kind is GeometryKind.FRAME_WALKER:
        groups = (tuple(range(half, legs)), tuple(range(half)))
    else:
        groups = (tuple(range(0, legs, 2)), tuple(range(1, legs, 2)))
    speed = 0.05
    reach = speed * 9 * dt / 2
    elapsed = 0.0
    tick = n
    while tick > 0:
        world = KinematicWorld(geo, ground)
        s = world.sense()
        base = [list(leg.foot) for leg in s.legs]
        targets = [list(f) for f in base]
        start = _time.perf_counter()
        for k in range(tick):
            phase = k % 20
            group = groups[(k // 20) % 2]
            body_speed = 0.0
            if phase < 5:
                for leg in group:
                    targets[leg][2] = base[leg][2] + 0.05
            elif phase < 14:
                body_speed = speed
                for leg in group:
                    targets[leg][0] = base[leg][0] + reach
            else:
                for leg in group:  # lower until contact, then hold the reference where the foot is
                    targets[leg][2] = s.legs[leg].foot[2] if s.legs[leg].contact else targets[leg][2] - 0.02
            world.command(Command([tuple(f) for f in targets], body_speed))
            s = world.step(dt)
            if s.body.tipped:
                tick -= k + 1
                break
        else:
            tick = 0
        elapsed += _time.perf_counter() - start
    return elapsed / n
