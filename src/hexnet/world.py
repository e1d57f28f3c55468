"""The World protocol: what the executor reads from a world and what it writes to it.

The executor depends on this protocol only, so the kinematic world
(:mod:`hexnet.kinematics`) and the pymunk world (:mod:`sim2d`) run the same
network unchanged. Frames: the world frame has x forward (the walking
direction), y to the left, z up; the body frame is attached to the body centre
with the same axes when the body is level. Units are SI.

Servo references are **foot positions in the body frame** (DESIGN section 7):
each world does its own inverse kinematics, so worlds with different joint
counts run the same behaviors. The body's forward motion is commanded as a
velocity (move_body's action); attitude and height follow from where the
supporting feet are and from the legs' vertical references (posture behaviors
adjust every leg's reference).
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass, field
from typing import Protocol, runtime_checkable

from hexnet.errors import UsageError

__all__ = ["Vec3", "LegSensors", "BodySensors", "Sensors", "Command", "World", "bump_thresholds"]

Vec3 = tuple[float, float, float]


@dataclass(frozen=True, slots=True)
class LegSensors:
    """What one leg senses in a tick."""

    joints: tuple[float, ...]
    """Joint angles (rad) or, for a frame walker's vertical leg, its extension (m)."""
    foot: Vec3
    """Foot position in the body frame (m)."""
    foot_world: Vec3
    """Foot position in the world frame (m)."""
    force: float
    """Vertical ground reaction on the foot (N); 0 when the foot is in the air."""
    contact: bool
    """The foot touches the terrain."""
    bump: bool
    """A swinging foot met terrain this tick, vertically or horizontally, with more than the bump force."""
    at_limit: bool
    """The leg cannot follow its reference: a joint limit or the end of its reach."""
    clearance: float
    """Height of the foot above the terrain directly below it (m); 0 in contact."""


@dataclass(frozen=True, slots=True)
class BodySensors:
    position: Vec3
    """Body centre in the world frame (m)."""
    roll: float
    pitch: float
    """Attitude (rad): roll about x (positive: left side up), pitch about y (positive: nose down)."""
    margin: float
    """Signed distance of the centre of gravity inside the polygon of loaded feet (m)."""
    tipped: bool
    """The robot has tipped over; the world no longer moves it."""


@dataclass(frozen=True, slots=True)
class Sensors:
    time: float
    legs: tuple[LegSensors, ...]
    body: BodySensors


@dataclass(slots=True)
class Command:
    """Servo references for one tick: a foot target per leg (body frame) and the body's forward speed."""

    feet: list[Vec3]
    body_speed: float = 0.0
    foot_speed: list[float] = field(default_factory=list)
    """Per-leg limit on how fast a foot may move towards its target (m/s); empty: the world's default."""
    bump_force: list[float] = field(default_factory=list)
    """Per-leg contact force above which a swinging foot's touch is a bump (N): each leg's
    free_leg ``bump_force``, which planners may change. Empty: the world's default. A world may
    keep the thresholds while the executor hands it the same list object."""


@runtime_checkable
class World(Protocol):
    """A simulated (or real) robot the executor can drive."""

    @property
    def legs(self) -> int: ...

    def sense(self) -> Sensors:
        """The sensors now, without advancing time."""
        ...

    def command(self, command: Command) -> None:
        """Set the servo references used by the following :meth:`step` calls."""
        ...

    def step(self, dt: float) -> Sensors:
        """Advance by ``dt`` seconds (a world may integrate finer inside) and return the new sensors."""
        ...


def bump_thresholds(values: list[float], legs: int, default: float) -> list[float]:
    """Per-leg bump thresholds (N) from a command's ``bump_force``; empty: ``default`` for every leg."""
    if values and len(values) != legs:
        raise UsageError(f"the command has {len(values)} bump thresholds for {legs} legs")
    return [float(v) for v in values] if values else [default] * legs


def fast_record(cls: type, names: tuple[str, ...]):
    """A constructor of the frozen slotted dataclass ``cls`` (positional, fields ``names`` in order)
    about four times as fast as the dataclass's ``__init__`` (a world builds eight a tick, a run one
    :class:`hexnet.trace.Tick`).

    A frozen dataclass's ``__init__`` fills each slot through ``object.__setattr__``. This builds the
    record as an instance of an unfrozen twin class with the same slots, whose ``__init__`` stores
    them as plain attributes (the interpreter's fastest store), then makes it a ``cls`` by
    ``__class__`` assignment (allowed: the layouts are the same): an ordinary, frozen ``cls``.
    Falls back to the class itself unless ``cls`` is exactly the record its caller was written
    against (fields ``names`` in that order, no ``__post_init__``, plain slots, no base class).
    """
    if (tuple(f.name for f in dataclasses.fields(cls)) != names or hasattr(cls, "__post_init__")
            or tuple(getattr(cls, "__slots__", ())) != names or cls.__bases__ != (object,)):
        return cls
    args = ", ".join(names)
    src = (f"def __init__(self, {args}):\n"
           + "".join(f"    self.{n} = {n}\n" for n in names)
           + "    self.__class__ = cls\n")
    scope: dict = {"cls": cls}
    exec(src, scope)  # noqa: S102 -- generated from the field names checked above, as dataclasses does
    return type(f"_{cls.__name__}Twin", (object,), {"__slots__": names, "__init__": scope["__init__"]})
