"""Symmetry reduction, under leg permutations the checker verifies are automorphisms of the network.

A leg permutation ``p`` is used only if, for the compiled network at hand, it maps

* the adjacency relation onto itself;
* every behavior instance onto one of the same behavior (``free_leg[i]`` to ``free_leg[p(i)]``);
* every link onto a link of the same kind between the mapped behaviors, whose condition is the
  original with its legs renamed;
* every declared gait onto itself, its cycle of groups rotated;
* every invariant instance onto an instance of the same invariant with its legs renamed;
* the stability margin of every support set onto the margin of the mapped set;
* raise_legs' choice of the next group (in every gait, pending gait, last group and support pattern)
  onto the choice in the mapped situation.

Then every transition of the model maps onto a transition and every property onto itself, so
storing one state per orbit (the least encoding of its images) keeps each verdict. The left/right
mirror of the shipped hexapod is rejected, for example: it maps the tetrapod pair 0&4 onto 3&1.
"""

from __future__ import annotations

import ast
import itertools
import operator
import re
from dataclasses import dataclass

from hexnet.semantics import LowerMemory, NetState, RaiseMemory, Stage
from hexnet.vocabulary import FREE_GAIT, Phase

__all__ = ["Automorphism", "automorphisms", "SymmetryReport", "apply", "apply_net", "canonical", "image_memories", "rename"]

MAX_LEGS = 8
"""Candidate permutations are enumerated up to this many legs (8! = 40,320)."""

_LEG_REF = re.compile(r"\b(\w+)([\[(])(\d+)([\])])")


@dataclass(frozen=True, slots=True)
class Automorphism:
    """A verified leg permutation and what it does to behaviors and links (index -> index)."""

    legs: tuple[int, ...]
    nodes: tuple[int, ...]
    edges: tuple[int, ...]


@dataclass(frozen=True, slots=True)
class SymmetryReport:
    group: tuple[Automorphism, ...]  # the non-identity automorphisms used
    rejected: tuple[tuple[tuple[int, ...], str], ...]  # candidate permutations and why each was refused

    def to_json(self) -> dict:
        return {"automorphisms": [list(a.legs) for a in self.group], "candidates_rejected": len(self.rejected),
                "first_rejected": [{"legs": list(p), "reason": r} for p, r in self.rejected[:3]]}


def rename(text: str, perm: tuple[int, ...]) -> str:
    """``text`` with every leg reference (``free(2)``, ``free_leg[2]``) renamed by ``perm``."""
    def sub(m: re.Match) -> str:
        leg = int(m.group(3))
        return f"{m.group(1)}{m.group(2)}{perm[leg] if leg < len(perm) else leg}{m.group(4)}"
    return _LEG_REF.sub(sub, text)


class _Sorted(ast.NodeTransformer):
    """Operands of ``and``/``or`` in a fixed order, so ``a and b`` and ``b and a`` compare equal."""

    def visit_BoolOp(self, node: ast.BoolOp) -> ast.AST:
        self.generic_visit(node)
        node.values.sort(key=ast.dump)
        return node


def canonical(text: str | None, perm: tuple[int, ...] | None = None) -> str | None:
    """A normal form of an expression (legs renamed by ``perm`` first): equal for equivalent spellings."""
    if text is None:
        return None
    if perm is not None:
        text = rename(text, perm)
    return ast.dump(_Sorted().visit(ast.parse(text, mode="eval")))


def _candidates(legs: int, adjacency: set[frozenset[int]]):
    """The leg permutations but the identity that map adjacent legs onto adjacent legs, in lexicographic order
    (``itertools.permutations``'): built leg by leg, a prefix that already breaks an adjacency is dropped."""
    if legs > MAX_LEGS:
        return
    before = [[j for j in range(i) if frozenset((i, j)) in adjacency] for i in range(legs)]  # adjacent, smaller
    perm: list[int] = []
    free = [True] * legs

    def extend():
        i = len(perm)
        if i == legs:
            if any(k != p for k, p in enumerate(perm)):
                yield tuple(perm)
            return
        for t in range(legs):
            if free[t] and all(frozenset((t, perm[j])) in adjacency for j in before[i]):
                free[t] = False
                perm.append(t)
                yield from extend()
                perm.pop()
                free[t] = True

    yield from extend()


def automorphisms(model, allowance=None) -> SymmetryReport:
    """Every non-identity leg permutation that is a verified automorphism of ``model``'s network.

    ``allowance`` (a :class:`verify.search.Allowance`): raise its :class:`~verify.search.BudgetSpent` when the
    check's time or memory runs out here (up to 8! candidates, each verified over 2**legs support sets).
    """
    sem = model.sem
    adjacency = {frozenset((i, j)) for i in range(sem.legs) for j in sem._adjacent[i]}
    found, rejected = [], []
    cache = _Cache(model)
    for n, perm in enumerate(_candidates(sem.legs, adjacency)):
        if allowance is not None and n % 16 == 0:
            allowance.check(f"looking for symmetries (leg permutation {n + 1} of up to {_factorial(sem.legs) - 1})")
        auto, reason = _verify(model, perm, cache)
        if auto is None:
            rejected.append((perm, reason))
        else:
            found.append(auto)
    return SymmetryReport(tuple(found), tuple(rejected))


def _factorial(n: int) -> int:
    import math

    return math.factorial(n)


class _Cache:
    """What the candidate permutations of one model share: normal forms and raise_legs' choices."""

    def __init__(self, model):
        self.forms: dict[str, str | None] = {}
        self.choices: dict[tuple, frozenset] = {}
        graph = model.graph
        free: dict[tuple, list[int]] = {}
        for e in graph.edges:
            free.setdefault((e.src, e.dst, e.kind, self.canonical(e.when)), []).append(e.index)
        self.links = free  # the links by (sender, receiver, kind, normal form of the condition)
        self.texts = {(c.name, c.never, self.canonical(c.text)) for c in model.inv.compiled}

    def canonical(self, text: str | None, perm: tuple[int, ...] | None = None) -> str | None:
        """:func:`canonical`, remembered by the renamed text."""
        if text is None:
            return None
        if perm is not None:
            text = rename(text, perm)
        form = self.forms.get(text)
        if form is None:
            form = self.forms[text] = canonical(text)
        return form


def _verify(model, perm: tuple[int, ...], cache: _Cache | None = None) -> tuple[Automorphism | None, str]:
    sem, graph = model.sem, model.graph
    if cache is None:
        cache = _Cache(model)
    for gait in graph.gaits:
        mapped = tuple(tuple(sorted(perm[i] for i in g)) for g in gait.groups)
        original = tuple(tuple(sorted(g)) for g in gait.groups)
        if not any(mapped[k:] + mapped[:k] == original for k in range(len(original))):
            return None, f"gait {gait.name} is not mapped onto itself"
    nodes = []
    for node in graph.nodes:
        target = node.id if node.leg is None else f"{node.name}[{perm[node.leg]}]"
        k = sem.index.get(target)
        if k is None or sem.kinds[k] != node.kind:
            return None, f"{node.id} has no counterpart {target}"
        nodes.append(k)
    free = {key: list(pool) for key, pool in cache.links.items()}
    edges = []
    for e in graph.edges:
        want = (sem.node_ids[nodes[sem.index[e.src]]], sem.node_ids[nodes[sem.index[e.dst]]], e.kind,
                cache.canonical(e.when, perm))
        pool = free.get(want)
        if not pool:
            return None, f"link {e.src} -> {e.dst} ({e.when or 'always'}) has no counterpart"
        edges.append(pool.pop(0))
    texts = cache.texts
    for c in model.inv.compiled:
        if (c.name, c.never, cache.canonical(c.text, perm)) not in texts:
            return None, f"invariant {c.name} instance {c.text!r} has no counterpart"
    for mask in range(1 << sem.legs):
        support = tuple(i for i in range(sem.legs) if mask >> i & 1)
        image = tuple(sorted(perm[i] for i in support))
        a, b = model.inv.margin(support), model.inv.margin(image)
        if not (a == b or abs(a - b) <= 1e-9):
            return None, f"support {list(support)} has margin {a:.4f} m, its image {b:.4f} m"
    auto = Automorphism(perm, tuple(nodes), tuple(edges))
    reason = _check_choices(model, auto, cache.choices)
    return (None, reason) if reason else (auto, "")


def _check_choices(model, auto: Automorphism, choices: dict | None = None) -> str:
    """raise_legs' next-group choice commutes with the permutation in every situation it can meet.

    ``choices`` remembers the choice per (raise_legs, memory, phases) across permutations: it reads
    nothing else of the state (the raise_legs' activation is set, the other memories are the start's).
    Keys name the memory by its fields and the phases by their support bitmask (hashing memories and
    phase tuples dominated this check).
    """
    sem = model.sem
    choices = {} if choices is None else choices
    gaits = [g.name for g in model.graph.gaits] + [FREE_GAIT]
    base = model.initial().net
    base_image = apply_net(model, auto, base)
    groups = list(model._groups)
    legs = sem.legs
    patterns = [tuple(Phase.SUPPORT if mask >> i & 1 else Phase.FREE for i in range(legs))
                for mask in range(1 << legs)]
    image_mask = [0] * (1 << legs)  # the support bitmask of the mirrored situation's phases
    for mask in range(1 << legs):
        image_mask[mask] = sum(1 << t for i, t in enumerate(auto.legs) if mask >> i & 1)
    images = _Memo(lambda mine: frozenset(_group(model, auto, g) for g in mine))  # a choice -> its image
    mirrored = operator.itemgetter(*image_mask)  # the choices of the mirrored situations, in mask order

    def situations(key: tuple, net: NetState, k: int, m, acts: tuple[bool, ...]) -> list[frozenset]:
        """The choices of raise_legs ``k`` with memory ``m`` (named by ``key``), per support bitmask."""
        found = choices.get(key)
        if found is None:
            mem = _with(net, k, m, net.phase).mem
            found = choices[key] = [
                frozenset(sem._advance_candidates(_Situation(mem, phase), acts, k))  # type: ignore[arg-type]
                for phase in patterns]
        return found

    for k in sem.raisers:
        acts = list(sem.activations(base))
        acts[k] = True
        acts_t = tuple(acts)
        k_image = auto.nodes[k]
        for gait, pending, group in itertools.product(gaits, [None, *gaits], groups):
            m = RaiseMemory(gait, group, Stage.LOWER, False, (), pending)
            m_image = _memory(model, auto, m)
            mine_all = situations((k, gait, pending, group), base, k, m, acts_t)
            got_all = situations((k_image, m_image.gait, m_image.pending_gait, m_image.group), base_image, k_image,
                                 m_image, acts_t)
            if tuple(map(images.__getitem__, mine_all)) != mirrored(got_all):
                return (f"raise_legs' next group from {list(group)} in gait {pending or gait} "
                        "is not mapped onto the choice in the mirrored situation")
    return ""


class _Memo(dict):
    """A dict that fills a missing entry with its function of the key."""

    def __init__(self, fn):
        super().__init__()
        self.fn = fn

    def __missing__(self, key):
        value = self[key] = self.fn(key)
        return value


class _Situation:
    """What raise_legs' choice reads of a state: the memories and the phases (a NetState costs more to build)."""

    __slots__ = ("mem", "phase")

    def __init__(self, mem: tuple, phase: tuple[Phase, ...]):
        self.mem, self.phase = mem, phase


def _with(net: NetState, k: int, m, phase) -> NetState:
    mem = list(net.mem)
    mem[k] = m
    return NetState(net.regs, net.out, net.chans, phase, net.bump, tuple(mem), net.coalesced)


def _group(model, auto: Automorphism, group: tuple[int, ...]) -> tuple[int, ...]:
    """The image of ``group`` as the semantics spells it (the gait's own tuple, else sorted)."""
    image = frozenset(auto.legs[i] for i in group)
    return model._group_spelling.get(image, tuple(sorted(image)))


def _memory(model, auto: Automorphism, m):
    if isinstance(m, RaiseMemory):
        return RaiseMemory(m.gait, _group(model, auto, m.group), m.stage, m.armed,
                           _group(model, auto, m.previous), m.pending_gait)
    if isinstance(m, LowerMemory) and m.lowering is not None:
        return LowerMemory(tuple(sorted(auto.legs[i] for i in m.lowering)))
    return m


def apply_net(model, auto: Automorphism, net: NetState) -> NetState:
    """The image of ``net`` under ``auto``."""
    n = len(net.regs)
    regs, out, chans = [False] * n, [False] * n, [()] * n
    for e, t in enumerate(auto.edges):
        regs[t], out[t], chans[t] = net.regs[e], net.out[e], net.chans[e]
    legs = len(net.phase)
    phase, bump = [Phase.SUPPORT] * legs, [False] * legs
    for i, t in enumerate(auto.legs):
        phase[t], bump[t] = net.phase[i], net.bump[i]
    return NetState(tuple(regs), tuple(out), tuple(chans), tuple(phase), tuple(bump),
                    image_memories(model, auto, net.mem), net.coalesced)


def image_memories(model, auto: Automorphism, mem: tuple) -> tuple:
    """The image of a network's memories (one per behavior) under ``auto``."""
    out = [None] * len(mem)
    for k, t in enumerate(auto.nodes):
        out[t] = _memory(model, auto, mem[k])
    return tuple(out)


def apply(model, auto: Automorphism, state):
    """The image of a model state (network and ages) under ``auto``."""
    net = apply_net(model, auto, state.net)
    if not state.ages:
        return type(state)(net, ())
    by_edge = dict(zip(model._tracked, state.ages))
    preimage = {t: e for e, t in enumerate(auto.edges)}
    return type(state)(net, tuple(by_edge[preimage[f]] for f in model._tracked))
