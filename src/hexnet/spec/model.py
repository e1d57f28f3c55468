"""The typed, immutable objects a spec loads into. Every object keeps its source span."""

from __future__ import annotations

import enum
from dataclasses import dataclass, field

from hexnet.diagnostics import Span

__all__ = ["LinkKind", "Per", "Source", "Expr", "Ref", "Param", "Behavior", "Link", "Geometry",
           "LegGeometry", "Robot", "Gait", "Invariant", "Spec", "GeometryKind", "Messages", "REMEMBER_LAST"]

REMEMBER_LAST = "remember_last"
"""raise_legs' boolean parameter (default true): it remembers the group it just recovered and never
chooses a leg of it next (paper, sections 3.2 and 4.1). ``false`` drops that memory: the free gait may
pick the leg it has just put down."""


class LinkKind(enum.Enum):
    """What a link carries (paper, section 2.2: inhibit and exhibit, each enable/disable)."""

    INHIBIT = "inhibit"
    """While enabled, the receiver cannot be active."""
    EXHIBIT = "exhibit"
    """While enabled (and no inhibit is), the receiver is active."""


class Per(enum.Enum):
    """How a behavior is replicated."""

    ONE = "one"
    """A single instance (``move_body``)."""
    LEG = "leg"
    """One instance per leg (``free_leg[0]`` .. ``free_leg[n-1]``)."""


class Source(enum.Enum):
    """Who can exhibit a behavior besides the network's own links (DESIGN section 3)."""

    NETWORK = "network"
    """Only links inside the network exhibit it."""
    OPERATOR = "operator"
    """The operator (a human or a planner, paper Fig. 11) exhibits it from the start."""


class GeometryKind(enum.Enum):
    ARTICULATED = "articulated"
    """Legs with hip yaw, hip pitch and knee (the free-gait hexapod, 18 DOF)."""
    FRAME_WALKER = "frame_walker"
    """Vertically actuated legs on two frames that translate relative to each other (Dante II)."""


@dataclass(frozen=True, slots=True)
class Expr:
    """An expression's text and the span of its first character."""

    text: str
    span: Span


@dataclass(frozen=True, slots=True)
class Ref:
    """A reference to a behavior, optionally indexed: ``free_leg[i]``, ``move_body``."""

    name: str
    index: str | None
    span: Span

    def __str__(self) -> str:
        return self.name if self.index is None else f"{self.name}[{self.index}]"


@dataclass(frozen=True, slots=True)
class Param:
    """A behavior parameter with its default, unit and allowed values (SI after loading)."""

    name: str
    default: float | int | str | bool
    unit: str | None = None
    range: tuple[float, float] | None = None
    choices: tuple[str, ...] | None = None
    doc: str | None = None
    span: Span = field(default=Span("<none>"), compare=False)


@dataclass(frozen=True, slots=True)
class Behavior:
    """A declared behavior; per-leg behaviors expand to one instance per leg."""

    name: str
    kind: str
    per: Per = Per.ONE
    exhibited_by: Source = Source.NETWORK
    params: tuple[Param, ...] = ()
    doc: str | None = None
    span: Span = field(default=Span("<none>"), compare=False)

    def param(self, name: str) -> Param:
        for p in self.params:
            if p.name == name:
                return p
        raise KeyError(name)


@dataclass(frozen=True, slots=True)
class Link:
    """A link template: ``from`` -> ``to`` of ``kind``, for every binding of ``for``, enabled ``when``."""

    src: Ref
    dst: Ref
    kind: LinkKind
    for_: Expr | None = None
    when: Expr | None = None
    doc: str | None = None
    span: Span = field(default=Span("<none>"), compare=False)


@dataclass(frozen=True, slots=True)
class LegGeometry:
    coxa: float
    femur: float
    tibia: float
    max_torque: float | None = None
    """N m: the torque limit of each leg joint (``geometry.leg.max_torque``), or None when the spec
    gives none (a world then derives one, see :mod:`sim2d.world`)."""


@dataclass(frozen=True, slots=True)
class Geometry:
    """Robot geometry in SI units. Feet stand at ``hips`` offset outward to the tread."""

    kind: GeometryKind
    dof: int
    body_length: float
    body_width: float
    tread: float
    stride: float
    step_height: float
    mass: float
    cog: tuple[float, float]
    min_margin: float
    hips: tuple[tuple[float, float], ...]
    leg: LegGeometry | None = None
    leg_stroke: float | None = None  # vertical stroke of a frame walker's legs
    span: Span = field(default=Span("<none>"), compare=False)

    def foot(self, leg: int, dx: float = 0.0) -> tuple[float, float]:
        """The nominal foot position of ``leg`` in the body frame, shifted ``dx`` along x."""
        hx, hy = self.hips[leg]
        if self.kind is GeometryKind.FRAME_WALKER:
            return (hx + dx, hy)
        return (hx + dx, self.tread / 2 if hy >= 0 else -self.tread / 2)


@dataclass(frozen=True, slots=True)
class Robot:
    legs: int
    adjacency: tuple[tuple[int, int], ...]
    sets: tuple[tuple[str, tuple[int, ...]], ...]
    geometry: Geometry
    span: Span = field(default=Span("<none>"), compare=False)

    def neighbours(self, leg: int) -> tuple[int, ...]:
        out = {b for a, b in self.adjacency if a == leg} | {a for a, b in self.adjacency if b == leg}
        return tuple(sorted(out))

    def leg_set(self, name: str) -> tuple[int, ...]:
        return dict(self.sets)[name]


@dataclass(frozen=True, slots=True)
class Gait:
    """A fixed gait: groups of legs lifted together, in order, cyclically."""

    name: str
    groups: tuple[tuple[int, ...], ...]
    doc: str | None = None
    span: Span = field(default=Span("<none>"), compare=False)
    group_spans: tuple[Span, ...] = field(default=(), compare=False)

    def group_span(self, k: int) -> Span:
        """Where group ``k`` is written (the gait's own span if unknown)."""
        return self.group_spans[k] if k < len(self.group_spans) else self.span


@dataclass(frozen=True, slots=True)
class Invariant:
    """A safety invariant: ``never`` (must stay false) or ``always`` (must stay true), per binding of ``for``."""

    name: str
    never: Expr | None = None
    always: Expr | None = None
    for_: Expr | None = None
    doc: str | None = None
    span: Span = field(default=Span("<none>"), compare=False)

    @property
    def expr(self) -> Expr:
        return self.never if self.never is not None else self.always  # type: ignore[return-value]


@dataclass(frozen=True, slots=True)
class Messages:
    """Message delivery settings: each link's in-flight FIFO bound, and how late a message may be.

    ``max_delay`` bounds asynchrony: a message in flight is overtaken by at most that many
    world events (percepts: a foot lifting, clearing, touching down, a slip, a bump, the
    stroke ending) before it arrives. ``None`` is unbounded: fully asynchronous delivery.
    """

    capacity: int = 4
    max_delay: int | None = None
    response_bound: int = 1
    """After a bump, move_body must be inhibited within this many network steps (deliveries)."""
    span: Span = field(default=Span("<none>"), compare=False)


@dataclass(frozen=True, slots=True)
class Spec:
    """One behavior network, as declared."""

    path: str
    name: str
    robot: Robot
    behaviors: tuple[Behavior, ...]
    links: tuple[Link, ...]
    gaits: tuple[Gait, ...] = ()
    invariants: tuple[Invariant, ...] = ()
    messages: Messages = Messages()
    version: int = 1
    doc: str | None = None

    def behavior(self, name: str) -> Behavior:
        for b in self.behaviors:
            if b.name == name:
                return b
        raise KeyError(name)

    def gait(self, name: str) -> Gait:
        for g in self.gaits:
            if g.name == name:
                return g
        raise KeyError(name)

    def dump(self) -> str:
        """The spec as YAML text that loads back to an identical network (``hexnet fmt``)."""
        from hexnet.spec.dump import dump

        return dump(self)
