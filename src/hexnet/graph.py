"""The compiled message graph: frozen node and edge payloads behind a typed facade.

Only this module touches networkx attribute dicts; everything else asks the
facade (``graph.inhibitors(node)``). The payload types import nothing heavy,
so ``hexnet lint`` can use them without loading networkx.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Iterator

from hexnet.diagnostics import Span
from hexnet.spec.model import LinkKind

if TYPE_CHECKING:
    import networkx as nx

    from hexnet.spec.model import Gait, Invariant, Robot, Spec

__all__ = ["OPERATOR", "BehaviorNode", "LinkEdge", "Network", "NetGraph"]

OPERATOR = "operator"
"""Node id of the implicit operator: the human or planner that exhibits operator behaviors."""


@dataclass(frozen=True, slots=True)
class BehaviorNode:
    """One behavior instance (``free_leg[2]``), or the implicit operator (kind ``operator``)."""

    id: str
    name: str
    kind: str
    leg: int | None = None
    params: tuple[tuple[str, object], ...] = ()
    operator_exhibited: bool = False
    span: Span = field(default=Span("<none>"), compare=False)

    def param(self, name: str, default=None):
        for key, value in self.params:
            if key == name:
                return value
        return default


@dataclass(frozen=True, slots=True)
class LinkEdge:
    """One expanded link: ``src`` -> ``dst`` of ``kind``, enabled by its sender when ``when`` holds."""

    index: int
    src: str
    dst: str
    kind: LinkKind
    when: str | None = None
    bindings: tuple[tuple[str, object], ...] = ()
    link: int = -1  # position of the template in spec.links; -1 for operator edges
    span: Span = field(default=Span("<none>"), compare=False)
    when_span: Span | None = field(default=None, compare=False)

    @property
    def is_operator(self) -> bool:
        return self.src == OPERATOR


@dataclass(frozen=True, slots=True)
class Network:
    """The expansion of a spec: instances and links, before any graph library is involved."""

    nodes: tuple[BehaviorNode, ...]
    edges: tuple[LinkEdge, ...]


class NetGraph:
    """A compiled behavior network backed by a frozen :class:`networkx.MultiDiGraph`.

    >>> import hexnet
    >>> g = hexnet.compile(hexnet.load("spec/hexapod.yaml"))     # doctest: +SKIP
    >>> [e.src for e in g.inhibitors("contact_leg[0]")]          # doctest: +SKIP
    ['free_leg[0]']
    """

    __slots__ = ("spec", "_nodes", "_edges", "_by_id", "_in", "_out", "_by_name", "_by_leg", "_nx")

    def __init__(self, spec: Spec, network: Network):
        self.spec = spec
        self._nodes = network.nodes
        self._edges = network.edges
        self._by_id = {n.id: n for n in network.nodes}
        self._in: dict[str, list[LinkEdge]] = {n.id: [] for n in network.nodes}
        self._out: dict[str, list[LinkEdge]] = {n.id: [] for n in network.nodes}
        self._by_name: dict[str, list[BehaviorNode]] = {}
        self._by_leg: dict[int, list[BehaviorNode]] = {}
        for n in network.nodes:
            self._by_name.setdefault(n.name, []).append(n)
            if n.leg is not None:
                self._by_leg.setdefault(n.leg, []).append(n)
        for e in network.edges:
            self._in[e.dst].append(e)
            self._out[e.src].append(e)
        self._nx: nx.MultiDiGraph | None = None

    def _build_nx(self) -> nx.MultiDiGraph:
        import networkx as nx

        g = nx.MultiDiGraph(name=self.spec.name)
        for n in self._nodes:
            g.add_node(n.id, data=n)
        for e in self._edges:
            g.add_edge(e.src, e.dst, key=e.index, data=e)
        return nx.freeze(g)

    # -- the graph ---------------------------------------------------------------------------
    @property
    def nx(self) -> nx.MultiDiGraph:
        """The underlying (frozen) networkx graph, for algorithms; payloads under ``data``.

        Built on first use: walking and checking read the facade's own indexes, and a run
        should not pay for importing networkx and building a graph it never asks for.
        """
        if self._nx is None:
            self._nx = self._build_nx()
        return self._nx

    @property
    def nodes(self) -> tuple[BehaviorNode, ...]:
        """Every instance, in declaration order (the operator first when present)."""
        return self._nodes

    @property
    def edges(self) -> tuple[LinkEdge, ...]:
        """Every expanded link, operator edges included, by index."""
        return self._edges

    @property
    def behaviors(self) -> tuple[BehaviorNode, ...]:
        """Every behavior instance, without the operator."""
        return tuple(n for n in self._nodes if n.kind != OPERATOR)

    def node(self, node_id: str) -> BehaviorNode:
        return self._by_id[node_id]

    def edge(self, index: int) -> LinkEdge:
        return self._edges[index]

    def __contains__(self, node_id: object) -> bool:
        return node_id in self._by_id

    def __iter__(self) -> Iterator[BehaviorNode]:
        return iter(self._nodes)

    def __len__(self) -> int:
        return len(self._nodes)

    # -- queries -----------------------------------------------------------------------------
    def incoming(self, node_id: str) -> tuple[LinkEdge, ...]:
        return tuple(self._in[node_id])

    def outgoing(self, node_id: str) -> tuple[LinkEdge, ...]:
        return tuple(self._out[node_id])

    def inhibitors(self, node_id: str) -> tuple[LinkEdge, ...]:
        """The inhibit links into ``node_id``."""
        return tuple(e for e in self._in[node_id] if e.kind is LinkKind.INHIBIT)

    def exhibitors(self, node_id: str) -> tuple[LinkEdge, ...]:
        """The exhibit links into ``node_id`` (operator edges included)."""
        return tuple(e for e in self._in[node_id] if e.kind is LinkKind.EXHIBIT)

    def instances(self, name: str) -> tuple[BehaviorNode, ...]:
        """The instances of a declared behavior: ``instances("free_leg")``."""
        return tuple(self._by_name.get(name, ()))

    def of_kind(self, kind: str) -> tuple[BehaviorNode, ...]:
        return tuple(n for n in self._nodes if n.kind == kind)

    def behaviors_of_leg(self, leg: int) -> tuple[BehaviorNode, ...]:
        """The per-leg instances acting on ``leg``."""
        return tuple(self._by_leg.get(leg, ()))

    def neighbours(self, leg: int) -> tuple[int, ...]:
        """The legs adjacent to ``leg`` (the support neighbourhood)."""
        return self.spec.robot.neighbours(leg)

    @property
    def legs(self) -> int:
        return self.spec.robot.legs

    @property
    def robot(self) -> Robot:
        return self.spec.robot

    @property
    def gaits(self) -> tuple[Gait, ...]:
        return self.spec.gaits

    @property
    def invariants(self) -> tuple[Invariant, ...]:
        return self.spec.invariants

    # -- identity ----------------------------------------------------------------------------
    def canonical(self) -> tuple:
        """Everything that defines the network, without source positions (for round trips)."""
        r = self.spec.robot
        return (self._nodes, self._edges, r.legs, r.adjacency, r.sets, r.geometry,
                tuple((g.name, g.groups) for g in self.spec.gaits),
                tuple((i.name, i.expr.text, i.never is not None, i.for_.text if i.for_ else None)
                      for i in self.spec.invariants), self.spec.messages.capacity)

    def __eq__(self, other: object) -> bool:
        return isinstance(other, NetGraph) and self.canonical() == other.canonical()

    def __hash__(self) -> int:
        return hash(self.canonical())

    def __repr__(self) -> str:
        return f"<NetGraph {self.spec.name!r}: {len(self.behaviors)} behaviors, {len(self._edges)} links>"
