"""Safety invariants, defined once and evaluated on network states.

The checker evaluates them on abstract states, the runtime monitor on the
states it reaches, the tests on both: all through :class:`Invariants`. An
invariant is an expression over the terms of
:data:`hexnet.vocabulary.INVARIANT_TERMS`; the built-in ones below are added
to a spec's own unless it declares an invariant of the same name.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Callable

from hexnet import expr as X
from hexnet.diagnostics import Span
from hexnet.geometry import envelope_margin
from hexnet.semantics import NetState, RaiseMemory, Semantics, _View
from hexnet.spec.build import for_env
from hexnet.spec.model import Expr, Invariant
from hexnet.vocabulary import Phase

__all__ = ["BUILTIN", "Violation", "Invariants", "CompiledInvariant"]


def _builtin(name: str, doc: str, never: str | None = None, always: str | None = None,
             for_: str | None = None) -> Invariant:
    span = Span("<builtin>")
    return Invariant(name, Expr(never, span) if never else None, Expr(always, span) if always else None,
                     Expr(for_, span) if for_ else None, doc, span)


BUILTIN: tuple[Invariant, ...] = (
    _builtin("adjacent-never-both-free", "two adjacent legs are never both off the ground (section 3.1)",
             never="free(i) and free(j)", for_="(i, j) in adjacency"),
    _builtin("free-contact-exclusive", "free_leg and contact_leg of a leg are never both active (section 2.2)",
             never="active(free_leg[i]) and active(contact_leg[i])", for_="i in legs"),
    _builtin("cog-in-support", "the CoG stays inside the support polygon by geometry.min_margin (section 3.1)",
             always="stable"),
    _builtin("no-leg-recovered-twice", "no leg is recovered twice in a row (sections 3.2, 4.1)",
             never="recovering(i) and recovered_last(i)", for_="i in legs"),
)


@dataclass(frozen=True, slots=True)
class Violation:
    """An invariant instance that fails in a state."""

    name: str
    text: str  # the instance, loop variables substituted
    bindings: tuple[tuple[str, object], ...]
    span: Span


@dataclass(frozen=True, slots=True)
class CompiledInvariant:
    name: str
    text: str
    bindings: tuple[tuple[str, object], ...]
    never: bool
    span: Span
    fn: Callable


class _InvariantView(_View):
    __slots__ = ("inv",)

    def __init__(self, inv: Invariants, state: NetState):
        super().__init__(inv.sem, state, -1)
        self.inv = inv

    def active(self, node_id: str) -> bool:
        return self.sem.active(self.s, node_id) if node_id in self.sem.index else False

    def recovering(self, i: int) -> bool:
        mem = self.s.mem
        return any(i in mem[k].group for k in self.sem.raisers)  # type: ignore[union-attr]

    def recovered_last(self, i: int) -> bool:
        mem = self.s.mem
        return any(i in mem[k].previous for k in self.sem.raisers)  # type: ignore[union-attr]

    def stable(self) -> bool:
        support = tuple(k for k, p in enumerate(self.s.phase) if p is Phase.SUPPORT)
        return self.inv.margin(support) >= self.inv.min_margin


class Invariants:
    """The invariants of one network (the spec's and the built-ins), ready to evaluate."""

    def __init__(self, sem: Semantics, builtins: bool = True):
        self.sem = sem
        spec = sem.graph.spec
        self.geometry = spec.robot.geometry
        self.min_margin = self.geometry.min_margin
        declared = list(spec.invariants)
        names = {i.name for i in declared}
        if builtins:
            declared += [b for b in BUILTIN if b.name not in names]
        self.declared = tuple(declared)
        env = for_env(spec.robot)
        self._margins: dict[tuple[int, ...], float] = {}
        compiled = []
        known = set(sem.index)
        for inv in declared:
            bindings = X.expand_for(X.parse_for(inv.for_.text), env) if inv.for_ else [{}]
            tree = X.parse_expr(inv.expr.text)
            for b in bindings:
                text = X.substitute(tree, b)
                if "active(" in text and not all(ref in known for ref in _refs(text)):
                    continue  # the network has no such instance (e.g. no free_leg): vacuous
                compiled.append(CompiledInvariant(inv.name, text, tuple(b.items()), inv.never is not None,
                                                  inv.span, X.compile_condition(text, {"stable"})))
        self.compiled = tuple(compiled)

    def margin(self, support: tuple[int, ...]) -> float:
        """Worst CoG margin over the stride envelope with ``support`` on the ground (memoized)."""
        m = self._margins.get(support)
        if m is None:
            m = self._margins[support] = envelope_margin(self.geometry, support)[0]
        return m

    def violations(self, state: NetState) -> list[Violation]:
        """Every invariant instance that fails in ``state``."""
        view = _InvariantView(self, state)
        out = []
        for c in self.compiled:
            value = bool(c.fn(view))
            if value is c.never:
                out.append(Violation(c.name, c.text, c.bindings, c.span))
        return out

    def holds(self, state: NetState) -> bool:
        return not self.violations(state)


def _refs(text: str) -> list[str]:
    import re

    return re.findall(r"active\('([^']+)'\)", text)
