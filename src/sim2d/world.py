"""The pymunk world: a hexapod in the sagittal plane whose contacts, bumps, slips and tip-overs are physics.

:class:`Sim2dWorld` implements :class:`hexnet.world.World`, so the executor drives it exactly as it
drives :class:`hexnet.kinematics.KinematicWorld`.

How six legs live in one plane
------------------------------
The plane is the robot's sagittal plane ``(x, z)``: x forward, z up, pitch the only rotation
(positive nose down, as in :mod:`hexnet.world`; roll is always 0). Each leg is a two-link chain
(:mod:`sim2d.legs`) pivoting at its hip's x on the body. Legs that share a lateral foot offset
(the hexapod's left legs 0, 1, 2 at ``y = +tread/2``; right legs 3, 4, 5 at ``-tread/2``) share
a **plane**: the ground profile of the terrain along that line (:mod:`sim2d.ground`). The planes
are overlaid, and collision filtering makes a foot touch its own plane's ground only; legs never
touch each other or the body. The sensors give each foot its lateral offset back, so foot
positions are 3D and the shared predicates (the support polygon margin, the invariants) see the
same robot as in the kinematic world. The body itself has no collision shape (the kinematic
world ignores the belly too).

Actuation
---------
Servo references are foot positions in the body frame (DESIGN section 7). Each substep, a
leg's internal reference moves towards the commanded one at most ``foot_speed`` m/s (the
command's per-leg limit, else ``default_foot_speed``); the planar IK turns it into hip and knee
angles, which are the targets of two position servos (:class:`sim2d.legs.LegBodies`) with a
torque limit. The commanded body speed is not applied to the body: the body moves because the
supporting legs' references move back (``step_leg``) and their feet grip.

Out of reach (the knee's fold or stretch, the hip's range, or above the hip, see
:class:`sim2d.legs.PlanarLimits`) the internal reference stops at the edge of the workspace, as a
leg controller's clamp does: projected from the hip onto the knee's reach (a path heading into
the hip goes round under it), else the furthest reachable point on the way from the last
reachable reference; with nothing reachable the servos hold. The clamped IK would instead aim
the femur at the unreachable point, and a target crossing the hip's range would swing the leg
round the long way through the ground, kicking the body.

Torque limit: each joint's is the spec's ``geometry.leg.max_torque`` (N m) when it gives one,
else :func:`default_torque`, ``mass * g * (femur + tibia) / 2``: half the robot's weight held at
the leg's full horizontal reach (74 N m for the shipped hexapod). ``torque`` overrides both.

Sensing
-------
All from physics after each step (the step's substeps at ``dt_inner``, default 1/240 s):

* ``joints``: ``(hip, knee)`` from the link bodies' angles.
* ``force``: the vertical ground reaction on the foot, the mean of its contact impulses
  (arbiters) over the step's last quarter divided by that time; ``contact``: the pad touched the
  ground (in any substep for a foot that was in the air, in the last quarter otherwise), or is
  within :data:`CONTACT_GAP` of it (:data:`RELEASE_GAP` for a foot already in contact). A foot in
  contact is reported where it touches: a sole hovering within the release gap is reported on
  the ground below it. The network holds a supporting foot where it is sensed, so it puts such a
  foot back down each tick instead of letting it rise with the body's sway until it is a slip.
* ``bump``: a swinging foot touched the ground with a peak contact force above ``bump_force``
  (a vertical bump), or any foot touched it through a contact whose normal is closer to
  horizontal than vertical (a rock's side: a horizontal bump) with that force. A foot is
  swinging from when it leaves the ground until it is put down: it touched while its reference
  was going down (contact_leg seeking the ground), or its reference then went down or back (a
  stroke). So a swinging foot that brushed a rock top lightly and is then dragged onto it by
  the swing still bumps once the force builds up, as the kinematic world's refused penetration.
* ``at_limit``: the reference is out of the leg's reach or joint ranges.
* ``clearance``: the sole's height above the ground straight below it (a segment query), 0 in
  contact. ``margin``: :func:`hexnet.geometry.margin` of the CoG over the feet in contact.
* ``tipped``: the body pitched beyond :data:`TIP_PITCH` or its centre came within
  :data:`FALLEN_HEIGHT` of the ground: then the world stops moving (the run ends).

Faults: :class:`sim2d.ground.Patch` gives low-friction ground (feet slide);
:meth:`Sim2dWorld.crumble` sinks the ground under a foot (the foothold gave way: the foot drops
into the pit and must seek the ground again); ``loose_rocks`` puts loose stones on the ground
as dynamic bodies that feet stand on and can knock away.
"""

from __future__ import annotations

import math
import random
from dataclasses import dataclass
from typing import Callable, Sequence

import pymunk

from hexnet.errors import UsageError
from hexnet.geometry import margin
from hexnet.kinematics import GRAVITY, natural_height
from hexnet.spec.model import Geometry, GeometryKind
from hexnet.world import BodySensors, Command, LegSensors, Sensors, Vec3, bump_thresholds

from sim2d.ground import FEET_CATEGORY, Ground, HeightField, Patch, plane_filter
from sim2d.legs import FOOT_RADIUS, LegBodies, PlanarLeg, PlanarLimits

__all__ = ["Sim2dWorld", "default_torque", "STILL_SPEED", "TIP_PITCH", "FALLEN_HEIGHT", "CONTACT_GAP", "DT_INNER",
           "Stone"]

DT_INNER = 1.0 / 240.0
"""s: the physics step (position servos are stable at it; see the module docstring)."""
TIP_PITCH = 0.5
"""rad (29 deg): a body pitched further than this has tipped over."""
FALLEN_HEIGHT = 0.05
"""m: a body centre this close to the ground (either plane, straight below it) has fallen."""
CONTACT_GAP = 0.002
"""m: a sole this close above the ground counts as touching it (no contact flicker at rest)."""
TOUCH_PRESS = 0.004
"""m: how far a guarded foot presses its pad in where it touched down (about 50 N)."""
RELEASE_GAP = 0.005
"""m: a foot in contact loses it only when its sole is this far above the ground (or it was in the air)."""
_MOVE_EPS = 1e-4  # m: a reference moved less than this between commands has not moved
_SWING_EPS = 0.003  # m: a reference raised or moved forward this much in one command is swinging
_BODY_HEIGHT = 0.08  # m: thickness of the body box (its mass and moment; drawn, never collides)
_LEG_MASS_SHARE = 0.02  # of the robot's mass, per link (femur and tibia): light legs, as on most walkers


def default_torque(geometry: Geometry) -> float:
    """N m: the joint torque limit when the spec gives none: half the robot's weight at full reach."""
    leg = geometry.leg
    assert leg is not None
    return geometry.mass * GRAVITY * (leg.femur + leg.tibia) / 2


@dataclass(frozen=True, slots=True)
class Stone:
    """A loose stone: a dynamic box resting on the ground of ``plane`` at world ``x`` (m)."""

    x: float
    size: float
    plane: int


STILL_SPEED = 0.008
"""m/s: a body slower than this has stopped (two fifths of the shipped spec's body speed: a bump
pushes the body back and it springs forward again on its pads by up to 0.4 mm a control tick)."""


class Sim2dWorld:
    """A planar pymunk hexapod on a terrain (see the module docstring for the model).

    ``terrain`` is any object with ``height(x, y)``; its ``bounds`` (x_min, x_max, ...) if it has
    them, else ``x_range``, set how far the ground is laid. The robot starts level at
    ``start_x`` with every foot at its nominal position on the ground and the body centre
    ``body_height`` (default :func:`hexnet.kinematics.natural_height`) above the mean foot
    height, and is let settle for ``settle`` seconds (not counted in the world's time).

    >>> from hexnet.terrain import make_terrain
    >>> import hexnet
    >>> geo = hexnet.load("spec/hexapod.yaml").robot.geometry               # doctest: +SKIP
    >>> world = Sim2dWorld(geo, make_terrain("flat", size=(4.0, 2.0)))      # doctest: +SKIP
    >>> world.step(0.05).legs[0].contact                                     # doctest: +SKIP
    True
    """

    still_speed = STILL_SPEED
    """Read by :func:`hexnet.run.simulate`'s reflex timing: below this speed the body has stopped."""

    def __init__(self, geometry: Geometry, terrain: HeightField, *, start_x: float = 0.5,
                 body_height: float | None = None, dt_inner: float = DT_INNER, bump_force: float = 40.0,
                 default_foot_speed: float = 0.5, friction: float = 0.9, patches: Sequence[Patch] = (),
                 torque: float | None = None, joint_speed: float = 8.0, limits: PlanarLimits | None = None,
                 x_range: tuple[float, float] | None = None, loose_rocks: Sequence[Stone] = (),
                 settle: float = 0.5, iterations: int = 30, crumble_depth: float = 0.03):
        if geometry.kind is not GeometryKind.ARTICULATED or geometry.leg is None:
            raise UsageError("the sim2d world models articulated legs (hip and knee); "
                             f"this geometry is {geometry.kind.value}: use --world kinematic")
        if dt_inner <= 0:
            raise UsageError(f"dt_inner must be positive, not {dt_inner}")
        if default_foot_speed <= 0:
            raise UsageError(f"default_foot_speed must be positive, not {default_foot_speed}")
        if friction < 0:
            raise UsageError(f"friction must not be negative, not {friction}")
        if crumble_depth <= 0:
            raise UsageError(f"crumble_depth must be positive, not {crumble_depth}")
        self.crumble_depth = float(crumble_depth)
        self.geometry, self.terrain = geometry, terrain
        self.dt_inner = float(dt_inner)
        self.bump_force = float(bump_force)
        self._bump_src: list[float] | None = None  # the command's per-leg thresholds, by identity
        self.default_foot_speed = float(default_foot_speed)
        n = self._n = len(geometry.hips)
        self._bump_at = [self.bump_force] * n
        leg_geo = geometry.leg
        if torque is None:
            torque = leg_geo.max_torque if leg_geo.max_torque is not None else default_torque(geometry)
        self.torque = float(torque)
        if self.torque <= 0:
            raise UsageError(f"the joint torque limit must be positive, not {self.torque}")
        # Planes: one per distinct lateral foot offset, in order of first appearance.
        self.lateral = tuple(geometry.foot(leg)[1] for leg in range(n))
        lines: list[float] = []
        for y in self.lateral:
            if not any(abs(y - v) < 1e-9 for v in lines):
                lines.append(y)
        self.plane_of = tuple(next(k for k, v in enumerate(lines) if abs(y - v) < 1e-9) for y in self.lateral)

        space = self.space = pymunk.Space()
        space.gravity = (0.0, -GRAVITY)
        space.iterations = int(iterations)
        space.collision_slop = 0.0005  # the default 0.1 is in the caller's units: 10 cm here
        if x_range is None:
            bounds = getattr(terrain, "bounds", None)
            if bounds is None:
                raise UsageError("a terrain without bounds needs x_range=(x_min, x_max)")
            x_range = (min(bounds[0], start_x) - 2.0, bounds[1] + 2.0)
        self.ground = Ground(space, terrain, lines, x_range, friction=friction, patches=patches)
        self._plane_filters = [pymunk.ShapeFilter(mask=1 << p) for p in range(len(lines))]  # queries: one plane

        # Start pose: level, feet on the ground at their nominal x, body natural_height above them.
        height = natural_height(geometry) if body_height is None else float(body_height)
        feet_x = [start_x + geometry.foot(leg)[0] for leg in range(n)]
        feet_z = [self.ground.height(self.plane_of[leg], feet_x[leg]) for leg in range(n)]
        z0 = sum(feet_z) / n + height
        link_mass = geometry.mass * _LEG_MASS_SHARE
        body_mass = geometry.mass - 2 * n * link_mass
        length = geometry.body_length
        body = self.body = pymunk.Body(body_mass, pymunk.moment_for_box(body_mass, (length, _BODY_HEIGHT)))
        body.center_of_gravity = (geometry.cog[0], 0.0)
        body.position = (start_x, z0)
        space.add(body)
        lim = limits or PlanarLimits()
        self.kin = tuple(PlanarLeg(geometry.hips[leg][0], leg_geo.femur, leg_geo.tibia, lim) for leg in range(n))
        # Servo error correction, as pymunk wants it: the fraction of an error left after one
        # second. Removing 20 % per substep meets a reference within a control tick (7 % left
        # after 12 substeps) without the jitter stronger settings give; the solver needs its 30
        # iterations for a body on six stiff legs to come to rest.
        correction = (1.0 - 0.2) ** (1.0 / self.dt_inner)
        self.legs_bodies: list[LegBodies] = []
        self._refs: list[list[float]] = []
        for leg in range(n):
            sole = (geometry.foot(leg)[0], feet_z[leg] - z0)
            hip, knee, ok = self.kin[leg].ik(sole[0], sole[1] + FOOT_RADIUS)
            if not ok:
                raise UsageError(f"leg {leg} cannot reach the ground {height:.3f} m below the body at the start")
            self.legs_bodies.append(LegBodies(space, body, self.kin[leg], (hip, knee), femur_mass=link_mass,
                                              tibia_mass=link_mass, torque=self.torque, joint_speed=joint_speed,
                                              correction=correction, shape_filter=plane_filter(self.plane_of[leg]),
                                              friction=friction))
            self._refs.append([sole[0], sole[1]])
        self.stones: list[pymunk.Body] = []
        for stone in loose_rocks:
            self._add_stone(stone)
        self._targets: list[tuple[float, float]] = [tuple(r) for r in self._refs]  # type: ignore[misc]
        self._last_ok: list[tuple[float, float] | None] = [None] * n  # the last reference the leg could reach
        self._speeds = [self.default_foot_speed] * n
        self._reach = [True] * n
        self._time = 0.0
        self._tipped = False
        self._was_contact = [True] * n
        self._swinging = [False] * n  # touched terrain during a swing and not put down since
        self._placing = [False] * n  # the reference went down and has not been raised or swung since
        self._force = [0.0] * n
        self._contact = [True] * n
        self._bump = [False] * n
        self.observers: list[Callable[[Sim2dWorld], None]] = []
        """Called after every :meth:`step` (the live view and the video recorder)."""
        self._touch_window = 0
        if settle > 0:
            for _ in range(max(1, round(settle / self.dt_inner))):
                space.step(self.dt_inner)
            # References start where the settled feet are, so an idle world stays put.
            for leg in range(n):
                self._refs[leg] = list(self._sole_body(leg))
            self._targets = [tuple(r) for r in self._refs]  # type: ignore[misc]
        self._sensors = self._build(*self._sample(1))

    # -- the World protocol ----------------------------------------------------------------------
    @property
    def legs(self) -> int:
        return self._n

    def sense(self) -> Sensors:
        """The sensors now, without advancing time."""
        return self._sensors

    def command(self, command: Command) -> None:
        """Set foot targets (body frame; y is ignored: it is the leg's plane) and the foot speed limits."""
        feet = command.feet
        n = self._n
        if len(feet) != n:
            raise UsageError(f"the command has {len(feet)} foot targets for {n} legs")
        targets = []
        for leg, f in enumerate(feet):
            x, z = float(f[0]), float(f[2])
            if not (math.isfinite(x) and math.isfinite(z)):
                raise UsageError(f"foot target of leg {leg} is not finite: {f}")
            targets.append((x, z))
        old, self._targets = self._targets, targets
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
        for leg, (x, z) in enumerate(targets):
            self._reach[leg] = self.kin[leg].ik(x, z + FOOT_RADIUS)[2]
            dx, dz = x - old[leg][0], z - old[leg][1]
            # Placing: the reference went down (contact_leg seeking the ground), and has not been
            # raised or swung forward since (the network's few-millimetre adjustments aside).
            if dz < -_MOVE_EPS and -dz >= abs(dx):
                self._placing[leg] = True
            elif dz > _SWING_EPS or dx > _SWING_EPS:
                self._placing[leg] = False
            if self._swinging[leg] and self._was_contact[leg] and (
                    (dz < -_MOVE_EPS and -dz >= abs(dx)) or (dx < -_MOVE_EPS and -dx > abs(dz))):
                self._swinging[leg] = False  # put down (lowered, or stroked as a support)

    def step(self, dt: float) -> Sensors:
        """Advance by ``dt`` seconds in substeps of at most ``dt_inner`` and return the new sensors."""
        if dt < 0:
            raise UsageError(f"dt must not be negative, not {dt}")
        n = self._n
        parts = max(1, math.ceil(dt / self.dt_inner - 1e-9)) if dt > 0 else 0
        if self._tipped or parts == 0:
            self._time += dt
            self._sensors = self._build(*self._sample(1))
            return self._sensors
        h = dt / parts
        impulse_z = [0.0] * n
        peak = [0.0] * n
        side = [False] * n
        touched = [0] * n
        tail = max(1, parts // 4)
        # Guarded moves: a foot that was in the air and touches something stops where it met it
        # (pressed TOUCH_PRESS into its pad, so a placed foot takes a share of the load) for the
        # rest of the step, as a real leg's touch sensing does: a reference a tick's travel inside
        # a rock or below the ground does not lever the other feet off theirs. The network sees
        # the contact (and a bump) at the end of the step and decides.
        held: list[tuple[float, float] | None] = [None] * n
        airborne = [i for i in range(n) if not self._was_contact[i]]
        watched = [i for i in range(n) if not self._was_contact[i] or self._swinging[i]]
        everyone = list(range(n))
        # The sole is the circle's lowest point in the world: the circle's centre is FOOT_RADIUS
        # above it along world z, which the body frame sees turned by -angle (fixed for the step:
        # the body turns by milliradians in a tick).
        angle = self.body.angle
        lift = (FOOT_RADIUS * math.sin(angle), FOOT_RADIUS * math.cos(angle))
        self._ik_key = [None] * n
        for k in range(parts):
            self._advance_refs(h, held, lift)
            self.space.step(h)
            # Swinging feet are watched every substep (touch, bump); all feet in the last quarter
            # of the step, whose mean contact impulse is the force the sensors report.
            last = k >= parts - tail
            self._contacts(everyone if last else watched, impulse_z if last else None, peak, side, touched)
            for i in airborne:
                if held[i] is None and touched[i]:
                    bx, bz = self._sole_body(i)
                    held[i] = (bx, bz - TOUCH_PRESS)
        self._time += dt
        force = [iz / (tail * h) for iz in impulse_z]
        self._sensors = self._build(force, peak, side, touched)
        for observe in self.observers:
            observe(self)
        return self._sensors

    # -- faults ------------------------------------------------------------------------------------
    def crumble(self, leg: int, depth: float | None = None, half_width: float = 0.05) -> bool:
        """The foothold under a foot in contact gives way: the ground there sinks ``depth`` metres
        (default the world's ``crumble_depth``, 3 cm unless given).

        The ground of the leg's plane within ``half_width`` of the foot drops (a pit with upright
        walls); physics does the rest: the foot falls in and loses contact, and the leg's contact
        behavior must seek the ground again. Returns False (and does nothing) when the foot is
        not in contact or the robot has tipped.
        """
        if not 0 <= leg < self._n:
            raise UsageError(f"no leg {leg} on a {self._n}-legged robot")
        if self._tipped or not self._sensors.legs[leg].contact:
            return False
        x = self._sensors.legs[leg].foot_world[0]
        self.ground.sink(self.plane_of[leg], x, half_width, self.crumble_depth if depth is None else depth)
        return True

    def _add_stone(self, stone: Stone) -> None:
        if not 0 <= stone.plane < len(self.ground.lines) or stone.size <= 0:
            raise UsageError(f"a loose stone needs a plane of this robot and a positive size: {stone}")
        mass = 2500.0 * stone.size ** 2 * 0.3  # a rock-dense slab 0.3 m deep across the track
        b = pymunk.Body(mass, pymunk.moment_for_box(mass, (stone.size, stone.size)))
        b.position = (stone.x, self.ground.height(stone.plane, stone.x) + stone.size / 2 + 1e-4)
        shape = pymunk.Poly.create_box(b, (stone.size, stone.size), 0.002)
        shape.friction = self.ground.friction
        shape.filter = pymunk.ShapeFilter(categories=1 << stone.plane, mask=(1 << stone.plane) | FEET_CATEGORY)
        self.space.add(b, shape)
        self.stones.append(b)

    # -- state queries -----------------------------------------------------------------------------
    @property
    def tipped(self) -> bool:
        return self._tipped

    @property
    def time(self) -> float:
        return self._time

    def pitch(self) -> float:
        """Body pitch (rad), positive nose down."""
        return -self.body.angle

    # -- internals ---------------------------------------------------------------------------------
    def _advance_refs(self, h: float, held: list[tuple[float, float] | None], lift: tuple[float, float]) -> None:
        """Move each internal reference towards its target by at most its foot speed, and servo to it.

        ``held``: per leg, where a guarded foot stopped (body frame), or None; ``lift``: the
        body-frame offset from a sole to its circle's centre.
        """
        keys = self._ik_key
        for leg in range(self._n):
            ref = self._refs[leg]
            stop = held[leg]
            tx, tz = self._targets[leg] if stop is None else stop
            dx, dz = tx - ref[0], tz - ref[1]
            if dx or dz:
                d = math.hypot(dx, dz)
                step = self._speeds[leg] * h
                if d > step:
                    ref[0] += dx * step / d
                    ref[1] += dz * step / d
                else:
                    ref[0], ref[1] = tx, tz
            key = (ref[0], ref[1])
            if key != keys[leg]:  # a reference that holds needs no new IK
                keys[leg] = key
                kin = self.kin[leg]
                hip, knee, ok = kin.ik(ref[0] + lift[0], ref[1] + lift[1])
                if not ok:
                    hip, knee, ok = self._reachable(leg, ref, lift, (tx, tz), self._speeds[leg] * h)
                    keys[leg] = (ref[0], ref[1])
                    if not ok:
                        continue  # nothing reachable on the way: the servos hold their targets
                self._last_ok[leg] = (ref[0], ref[1])
                self.legs_bodies[leg].set_targets(hip, knee)

    def _reachable(self, leg: int, ref: list[float], lift: tuple[float, float], target: tuple[float, float],
                   step: float) -> tuple[float, float, bool]:
        """Move an out-of-reach reference ``ref`` (in place) to a nearby point the leg can reach.

        Along the line from the hip onto the knee's reach (beyond full stretch, or too close to the
        hip; a foot whose path heads into the hip goes round under it, ``step`` metres a substep
        towards ``target``); failing that, to the furthest reachable point on the way from the
        last reachable reference (a joint range: the femur cannot point straight back). A real leg
        controller clamps so: the clamped IK (:meth:`PlanarLeg.ik`) would instead aim the femur at
        the unreachable point, and a target that crosses the hip's range would swing the leg round
        the long way, through the ground. Returns the joints and whether a point was found (if not,
        ``ref`` is put back on the last reachable reference, if any, and the servos hold).
        """
        kin = self.kin[leg]
        last = self._last_ok[leg]
        cx, cz = kin.clamp(ref[0] + lift[0], ref[1] + lift[1])
        hip, knee, ok = kin.ik(cx, cz)
        if ok and last is not None and step > 0:
            # Projected onto the least reach, a step towards the hip makes no headway: go round.
            tx, tz = target
            gain = math.hypot(last[0] - tx, last[1] - tz) - math.hypot(cx - lift[0] - tx, cz - lift[1] - tz)
            if gain < 0.25 * step:
                ax, az = kin.around(last[0] + lift[0], last[1] + lift[1], tx + lift[0], tz + lift[1], step)
                h2, k2, ok2 = kin.ik(ax, az)
                if ok2:
                    cx, cz, hip, knee = ax, az, h2, k2
        if ok:
            ref[0], ref[1] = cx - lift[0], cz - lift[1]
            return hip, knee, True
        if last is None:
            return hip, knee, False
        lo, hi, best = 0.0, 1.0, None
        for _ in range(10):
            mid = (lo + hi) / 2
            h, k, good = kin.ik(last[0] + (ref[0] - last[0]) * mid + lift[0],
                                last[1] + (ref[1] - last[1]) * mid + lift[1])
            if good:
                lo, best = mid, (h, k)
            else:
                hi = mid
        ref[0], ref[1] = last[0] + (ref[0] - last[0]) * lo, last[1] + (ref[1] - last[1]) * lo
        if best is None:
            return hip, knee, False
        return best[0], best[1], True

    def _contacts(self, legs: list[int], impulse_z: list[float] | None, peak: list[float], side: list[bool],
                  touched: list[int]) -> None:
        """Read the contact impulses (arbiters) of ``legs``' pads after a substep."""
        inv_h = 1.0 / self.space.current_time_step
        bump_at = self._bump_at
        for leg in legs:
            arbs: list[pymunk.Arbiter] = []
            self.legs_bodies[leg].pad.each_arbiter(arbs.append)
            if not arbs:
                continue
            touched[leg] += 1
            for arb in arbs:
                j = arb.total_impulse
                if impulse_z is not None:
                    impulse_z[leg] += abs(j.y)
                f = math.hypot(j.x, j.y) * inv_h
                if f > peak[leg]:
                    peak[leg] = f
                n = arb.normal
                if f > bump_at[leg] and abs(n.x) > abs(n.y):  # a rock's side: a horizontal bump
                    side[leg] = True

    def _sole_world(self, leg: int) -> tuple[float, float]:
        lb = self.legs_bodies[leg]
        p = lb.tibia.local_to_world((lb.leg.tibia, 0.0))
        return p.x, p.y - FOOT_RADIUS

    def _sole_body(self, leg: int) -> tuple[float, float]:
        wx, wz = self._sole_world(leg)
        local = self.body.world_to_local((wx, wz))
        return local.x, local.y

    def _sample(self, _parts: int):
        """Sensor inputs when no physics step ran (construction, a tipped robot)."""
        n = self._n
        return [self._force[i] if self._contact[i] else 0.0 for i in range(n)], [0.0] * n, [False] * n, \
            [1 if self._contact[i] else 0 for i in range(n)]

    def _ground_below(self, leg: int, x: float, z: float) -> float:
        """Height of the ground of the leg's plane straight below (x, z), stones included."""
        plane = self.plane_of[leg]
        hit = self.space.segment_query_first((x, z + 0.01), (x, z - 5.0), 0.0, self._plane_filters[plane])
        return hit.point.y if hit is not None else self.ground.height(plane, x)

    def _gap(self, leg: int) -> float:
        """Distance from the foot's pad to the nearest ground of its plane (on a slope the sole,
        the circle's lowest point, stands above the ground straight below it)."""
        reach = FOOT_RADIUS + 0.05
        hit = self.space.point_query_nearest(self.legs_bodies[leg].pad.position, reach,
                                             self._plane_filters[self.plane_of[leg]])
        return hit.distance - FOOT_RADIUS if hit is not None else 0.05

    def _build(self, force: list[float], peak: list[float], side: list[bool], touched: list[int]) -> Sensors:
        n = self._n
        body = self.body
        angle = body.angle
        pos = body.position
        legs: list[LegSensors] = []
        contacts = []
        for i in range(n):
            lb = self.legs_bodies[i]
            wx, wz = self._sole_world(i)
            bx, bz = self._sole_body(i)
            below = self._ground_below(i, wx, wz)
            gap = self._gap(i)
            # Hysteresis: a foot in contact keeps it until it is RELEASE_GAP clear of the ground or
            # was in the air through the step's last quarter (a lever of a few millimetres is no slip).
            contact = touched[i] > 0 or gap <= (RELEASE_GAP if self._was_contact[i] else CONTACT_GAP)
            if contact:
                # A foot counted as touching is reported where it touches: a sole hovering within
                # the release gap is reported on the ground (the pad's compression is no gap), so
                # the network, which holds a supporting foot where it is sensed, puts it back down
                # instead of letting it rise with each sway of the body until it is a slip.
                drop = gap - lb.compression()
                if drop > 0:
                    wz -= drop
                    local = body.world_to_local((wx, wz))
                    bx, bz = local.x, local.y
            if not contact:
                self._swinging[i] = True
            elif not self._was_contact[i]:
                self._swinging[i] = not self._placing[i]  # touched while swinging, not while being put down
            bump = contact and peak[i] > self._bump_at[i] and (self._swinging[i] or side[i])
            hip, knee = lb.femur.angle - angle, lb.tibia.angle - lb.femur.angle
            lo_h, hi_h = lb.leg.limits.hip
            lo_k, hi_k = lb.leg.limits.knee
            at_limit = not self._reach[i] or not (lo_h <= hip <= hi_h and lo_k <= knee <= hi_k)
            y = self.lateral[i]
            legs.append(LegSensors((hip, knee), (bx, y, bz), (wx, y, wz), force[i] if contact else 0.0, contact,
                                   bump, at_limit, 0.0 if contact else max(0.0, wz - below)))
            contacts.append(contact)
            self._contact[i] = contact
            self._force[i] = force[i]
            self._bump[i] = bump
        self._was_contact = contacts
        cog = body.local_to_world(body.center_of_gravity)
        loaded = [(legs[i].foot_world[0], legs[i].foot_world[1]) for i in range(n) if contacts[i]]
        m = margin((cog.x, self.geometry.cog[1]), loaded) if loaded else -math.inf
        pitch = -angle
        if not self._tipped:
            ground = max(self.ground.height(p, pos.x) for p in range(len(self.ground.lines)))
            if abs(pitch) > TIP_PITCH or pos.y - ground < FALLEN_HEIGHT:
                self._tipped = True
        return Sensors(self._time, tuple(legs), BodySensors((pos.x, 0.0, pos.y), 0.0, pitch, m, self._tipped))
