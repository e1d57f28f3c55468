"""Compile a :class:`Spec` into a :class:`NetGraph`: replicate per-leg behaviors, expand link templates."""

from __future__ import annotations

from dataclasses import dataclass

from hexnet import expr as X
from hexnet.diagnostics import Diagnostic, Severity, Span
from hexnet.errors import SpecError
from hexnet.graph import OPERATOR, BehaviorNode, LinkEdge, NetGraph, Network
from hexnet.spec.build import for_env
from hexnet.spec.model import LinkKind, Per, Ref, Source, Spec

__all__ = ["compile", "expand", "instance_id", "LegGap", "leg_gaps"]


def instance_id(name: str, leg: int | None) -> str:
    return name if leg is None else f"{name}[{leg}]"


def _resolve(ref: Ref, binding: dict) -> str:
    if ref.index is None:
        return ref.name
    value = X.eval_static(X.parse_expr(ref.index).body, binding)
    if isinstance(value, bool) or not isinstance(value, int):
        raise X.ExprError(f"index of '{ref}' is {value!r}, not a leg number")
    return f"{ref.name}[{value}]"


def expand(spec: Spec) -> tuple[Network, list[Diagnostic]]:
    """Expand the spec into instances and links; problems found on the way come back as diagnostics."""
    diags: list[Diagnostic] = []
    nodes: list[BehaviorNode] = []
    operator_targets: list[BehaviorNode] = []
    for b in spec.behaviors:
        params = tuple((p.name, p.default) for p in b.params)
        legs = range(spec.robot.legs) if b.per is Per.LEG else (None,)
        for leg in legs:
            node = BehaviorNode(instance_id(b.name, leg), b.name, b.kind, leg, params,
                                b.exhibited_by is Source.OPERATOR, b.span)
            nodes.append(node)
            if node.operator_exhibited:
                operator_targets.append(node)
    if operator_targets:
        nodes.insert(0, BehaviorNode(OPERATOR, OPERATOR, OPERATOR, span=Span(spec.path)))
    ids = {n.id for n in nodes}
    edges: list[LinkEdge] = []
    for node in operator_targets:
        edges.append(LinkEdge(len(edges), OPERATOR, node.id, LinkKind.EXHIBIT, None, (), -1, node.span))
    env = for_env(spec.robot)
    for k, link in enumerate(spec.links):
        try:
            bindings = X.expand_for(X.parse_for(link.for_.text), env) if link.for_ is not None else [{}]
        except X.ExprError as exc:
            span = link.for_.span if link.for_ else link.span
            diags.append(Diagnostic(Span(span.file, span.line, span.col + exc.offset), "E107", exc.message))
            continue
        except Exception as exc:  # evaluation of user expressions: report, never crash
            span = link.for_.span if link.for_ else link.span
            diags.append(Diagnostic(span, "E107", f"cannot expand for-template: {type(exc).__name__}: {exc}"))
            continue
        when_tree = X.parse_expr(link.when.text) if link.when is not None else None
        made = 0
        for binding in bindings:
            try:
                src, dst = _resolve(link.src, binding), _resolve(link.dst, binding)
            except Exception as exc:
                diags.append(Diagnostic(link.src.span, "E107", f"cannot resolve link ends: {exc}"))
                break
            missing = [(ref, name) for ref, name in ((link.src, src), (link.dst, dst)) if name not in ids]
            if missing:
                for ref, name in missing:
                    where = ", ".join(f"{k}={v}" for k, v in binding.items())
                    diags.append(Diagnostic(ref.span, "E201", f"'{name}' does not exist"
                                            + (f" (for {where})" if where else "")))
                continue
            if src == dst:
                diags.append(Diagnostic(link.span, "E112", f"'{src}' cannot link to itself"))
                continue
            when = X.substitute(when_tree, binding) if when_tree is not None else None
            edges.append(LinkEdge(len(edges), src, dst, link.kind, when, tuple(binding.items()), k, link.span,
                                  link.when.span if link.when else None))
            made += 1
        if made == 0 and bindings == [] and link.for_ is not None:
            diags.append(Diagnostic(link.for_.span, "E201", f"for-template '{link.for_.text}' expands to no link",
                                    Severity.ERROR))
    return Network(tuple(nodes), tuple(edges)), diags


@dataclass(frozen=True, slots=True)
class LegGap:
    """A per-leg link template that leaves out legs the robot has (lint W207, counterexample suspects).

    ``variable`` is the loop variable of the clause ``clause`` (the text of that for-clause), ``covered``
    the legs it takes in the template's expansion and ``missing`` the robot's legs it never takes.
    """

    link: int  # position of the template in spec.links
    variable: str
    clause: str
    covered: tuple[int, ...]
    missing: tuple[int, ...]


def _per_leg_domain(node) -> bool:
    """Whether a for-clause's iterable is a per-leg pattern meant to range over legs: ``legs``, a
    ``range(...)`` or a literal list. A declared leg set (``left``) or ``adjacent(i)`` names its subset
    on purpose, and a clause over pairs (``(i, j) in adjacency``) is not one variable per leg."""
    import ast

    if isinstance(node, ast.Name):
        return node.id == "legs"
    if isinstance(node, ast.Call):
        return isinstance(node.func, ast.Name) and node.func.id == "range"
    return isinstance(node, (ast.List, ast.Tuple))


def leg_gaps(spec: Spec, network: Network | None = None) -> list[LegGap]:
    """The per-leg link templates of ``spec`` whose expansion does not cover every leg of the robot.

    A template counts when one of its for-clauses binds a single variable over a per-leg pattern
    (``legs``, ``range(...)``, a literal list; see :func:`_per_leg_domain`) that does not depend on
    an earlier clause's variable, and the variable is used as a leg (in an end's index or in the
    ``when``). Its coverage is the set of values it takes in the links the template made; the gap
    is every leg of ``range(robot.legs)`` it never takes: ``for: "i in range(5)"`` on six legs, or
    ``for: "i in [0, 1, 2, 3, 4]"``. A template that failed to expand, or made fewer links than it
    has bindings (a link to nothing, a self link: lint's errors), is left to those errors.
    """
    if network is None:
        network, _ = expand(spec)
    legs = set(range(spec.robot.legs))
    env = for_env(spec.robot)
    made: dict[int, list] = {}
    for e in network.edges:
        if e.link >= 0:
            made.setdefault(e.link, []).append(e)
    out = []
    for k, link in enumerate(spec.links):
        if link.for_ is None:
            continue
        try:
            clauses = X.parse_for(link.for_.text)
            bindings = X.expand_for(clauses, env)
            used = set()
            for ref in (link.src, link.dst):
                if ref.index is not None:
                    used |= {n for n, arity, _c in X.names_used(X.parse_expr(ref.index)) if arity == -1}
            if link.when is not None:
                used |= {n for n, arity, _c in X.names_used(X.parse_expr(link.when.text)) if arity == -1}
        except Exception:  # reported by expand (E107) and the loader
            continue
        edges = made.get(k, [])
        if not bindings or len(edges) != len(bindings):
            continue
        earlier: set[str] = set()
        for clause in clauses:
            names = {n for n, arity, _c in X.names_used(clause.iterable) if arity == -1}
            single = len(clause.targets) == 1
            if single and not names & earlier and _per_leg_domain(clause.iterable) and clause.targets[0] in used:
                v = clause.targets[0]
                values = [dict(e.bindings).get(v) for e in edges]
                if all(isinstance(x, int) and not isinstance(x, bool) for x in values):
                    covered = set(values)
                    missing = sorted(legs - covered)
                    if missing and covered <= legs:
                        out.append(LegGap(k, v, clause.text, tuple(sorted(covered)), tuple(missing)))
            earlier |= set(clause.targets)
    return out


def compile(spec: Spec) -> NetGraph:  # noqa: A001 - the public name the design fixes
    """Compile ``spec`` into a :class:`NetGraph`; raise :class:`SpecError` if links point at nothing."""
    network, diags = expand(spec)
    errors = [d for d in diags if d.severity is Severity.ERROR]
    if errors:
        raise SpecError(tuple(sorted(errors, key=Diagnostic.sort_key)))
    return NetGraph(spec, network)
