"""``hexnet lint``: every check of DESIGN section 4, as located diagnostics.

Loading problems (E0xx) and schema/type problems (E1xx) come from the loader;
this module adds the network checks (dead behaviors, links to nothing, inhibit
cycles), the gait and geometry checks, and filtering. It never imports numpy,
matplotlib or networkx: lint runs in an editor loop.
"""

from __future__ import annotations

import os
from dataclasses import dataclass
from typing import Iterable, Sequence

from hexnet.compiler import expand, leg_gaps
from hexnet.diagnostics import CODES, LOAD_CODES, Diagnostic, Severity, Span
from hexnet.geometry import envelope_margin
from hexnet.graph import Network
from hexnet.spec import Limits, check
from hexnet.spec.model import LinkKind, Spec
from hexnet.vocabulary import KINDS

__all__ = ["LintResult", "lint_path", "load_linted", "lint_spec", "select", "exit_code"]


@dataclass(frozen=True, slots=True)
class LintResult:
    path: str
    diagnostics: tuple[Diagnostic, ...]
    loaded: bool  # False when the file could not be read as YAML at all


def _d(span: Span, code: str, message: str, hint: str | None = None) -> Diagnostic:
    return Diagnostic(span, code, message, CODES[code].severity, hint)


def lint_path(path: str | os.PathLike, limits: Limits = Limits()) -> LintResult:
    """Lint one file: load it, then run every network, gait and geometry check."""
    return load_linted(path, limits)[1]


def load_linted(path: str | os.PathLike, limits: Limits = Limits()) -> tuple[Spec | None, LintResult]:
    """:func:`lint_path`, and the spec as loaded (``None`` if unusable): what ``check`` and ``export`` refuse
    to go ahead on is exactly what lint reports as an error."""
    info: dict = {}
    spec, diags = check(path, limits, info)
    loaded = not any(d.code in LOAD_CODES for d in diags)
    if spec is not None and not any(d.severity is Severity.ERROR for d in diags):
        diags = diags + lint_spec(spec)
    elif spec is not None and info.get("robot_ok"):
        # Network checks on a spec with errors would only report consequences of what the loader
        # dropped (a misspelt link makes a dead behavior); gait checks need only the robot.
        diags = diags + _gaits(spec)
    name = "<stdin>" if os.fspath(path) == "-" else os.fspath(path)
    return spec, LintResult(name, tuple(sorted(set(diags), key=Diagnostic.sort_key)), loaded)


def lint_spec(spec: Spec) -> list[Diagnostic]:
    """The network, gait and geometry checks of a loaded spec."""
    network, diags = expand(spec)
    diags += _dead(spec, network)
    diags += _inhibit_cycles(network)
    diags += _without_effect(spec, network)
    diags += _exclusion(spec, network)
    diags += _leg_templates(spec, network)
    diags += _gaits(spec)
    return diags


def _dead(spec: Spec, network: Network) -> list[Diagnostic]:
    exhibited = {e.dst for e in network.edges if e.kind is LinkKind.EXHIBIT}
    out = []
    for b in spec.behaviors:
        dead = [n.id for n in network.nodes if n.name == b.name and n.id not in exhibited]
        if dead:
            which = "it" if len(dead) == 1 and dead[0] == b.name else ", ".join(dead)
            out.append(_d(b.span, "E202", f"nothing can exhibit {which}: '{b.name}' can never become active",
                          "add an exhibit link to it, or declare 'exhibited_by: operator'"))
    return out


def _inhibit_cycles(network: Network) -> list[Diagnostic]:
    succ: dict[str, list] = {}
    for e in network.edges:
        if e.kind is LinkKind.INHIBIT:
            succ.setdefault(e.src, []).append(e)
    leg_of = {n.id: n.leg for n in network.nodes}
    out = []
    for comp in _sccs([n.id for n in network.nodes], {k: [e.dst for e in v] for k, v in succ.items()}):
        if len(comp) < 2:
            continue
        legs = {leg_of[n] for n in comp}
        if len(comp) == 2 and len(legs) == 1 and None not in legs:
            # Two behaviors of one leg inhibiting each other: the paper's arbitration between
            # competitors for the same servo (section 2.2), not a lock. The checker judges it.
            continue
        members = sorted(comp)
        first = min((e for n in members for e in succ.get(n, ()) if e.dst in comp), key=lambda e: e.index)
        out.append(_d(first.span, "W203", "inhibit cycle " + " -| ".join(members + [members[0]]),
                      "if all become active together they can hold each other inhibited"))
    return out


def _sccs(nodes: Sequence[str], succ: dict[str, list[str]]) -> list[set[str]]:
    """Tarjan's strongly connected components, iteratively (no recursion limit)."""
    index: dict[str, int] = {}
    low: dict[str, int] = {}
    on_stack: set[str] = set()
    stack: list[str] = []
    comps: list[set[str]] = []
    counter = 0
    for root in nodes:
        if root in index:
            continue
        work = [(root, 0)]
        while work:
            v, i = work.pop()
            if i == 0:
                index[v] = low[v] = counter
                counter += 1
                stack.append(v)
                on_stack.add(v)
            children = succ.get(v, [])
            if i < len(children):
                work.append((v, i + 1))
                w = children[i]
                if w not in index:
                    work.append((w, 0))
                elif w in on_stack:
                    low[v] = min(low[v], index[w])
                continue
            if low[v] == index[v]:
                comp = set()
                while True:
                    w = stack.pop()
                    on_stack.discard(w)
                    comp.add(w)
                    if w == v:
                        break
                comps.append(comp)
            if work:
                parent = work[-1][0]
                low[parent] = min(low[parent], low[v])
    return comps


def _without_effect(spec: Spec, network: Network) -> list[Diagnostic]:
    senders = {e.src for e in network.edges}
    out = []
    for b in spec.behaviors:
        if KINDS[b.kind].action is None and not any(n.id in senders for n in network.nodes if n.name == b.name):
            out.append(_d(b.span, "W204", f"'{b.name}' sends no messages and kind '{b.kind}' has no servo action",
                          "link it to something, or remove it"))
    return out


def _exclusion(spec: Spec, network: Network) -> list[Diagnostic]:
    inhibits = {(e.src, e.dst) for e in network.edges if e.kind is LinkKind.INHIBIT}
    pairs: dict[tuple[str, str], list[int]] = {}
    for leg in range(spec.robot.legs):
        nodes = [n for n in network.nodes if n.leg == leg]
        for free in (n for n in nodes if n.kind == "free_leg"):
            for contact in (n for n in nodes if n.kind == "contact_leg"):
                if (free.id, contact.id) not in inhibits:
                    pairs.setdefault((free.name, contact.name), []).append(leg)
    out = []
    for (free, contact), legs in sorted(pairs.items()):
        span = spec.behavior(free).span
        out.append(_d(span, "W206", f"{free} does not inhibit {contact} of the same leg (legs {legs}): "
                                    "both could drive the leg",
                      f'add {{from: "{free}[i]", to: "{contact}[i]", kind: inhibit, for: "i in legs"}}'))
    return out


def _legs_text(legs: Sequence[int]) -> str:
    return ("leg " if len(legs) == 1 else "legs ") + ", ".join(str(i) for i in legs)


def _leg_templates(spec: Spec, network: Network) -> list[Diagnostic]:
    """W207: a per-leg link template (``for: "i in range(5)"`` on six legs) that leaves out a leg."""
    out = []
    for gap in leg_gaps(spec, network):
        link = spec.links[gap.link]
        arrow = "-|" if link.kind is LinkKind.INHIBIT else "->"
        assert link.for_ is not None
        out.append(_d(link.for_.span, "W207",
                      f"link template {link.src} {arrow} {link.dst} leaves out {_legs_text(gap.missing)} of the "
                      f"robot's {spec.robot.legs}: '{gap.clause}' never binds {gap.variable} to "
                      + ("it" if len(gap.missing) == 1 else "them"),
                      f"write '{gap.variable} in legs', or a declared leg set if the subset is meant"))
    return out


def _gaits(spec: Spec) -> list[Diagnostic]:
    robot, geometry = spec.robot, spec.robot.geometry
    adjacent = {frozenset(p) for p in robot.adjacency}
    legs = set(range(robot.legs))
    out = []
    for gait in spec.gaits:
        seen: list[int] = [leg for g in gait.groups for leg in g]
        missing = sorted(legs - set(seen))
        twice = sorted({leg for leg in seen if seen.count(leg) > 1})
        if missing or twice:
            parts = ([f"never lifts {missing}"] if missing else []) + ([f"lifts {twice} more than once"] if twice else [])
            out.append(_d(gait.span, "E303", f"gait '{gait.name}' " + " and ".join(parts) + " per cycle"))
        for k, group in enumerate(gait.groups):
            pairs = sorted(tuple(sorted(p)) for p in adjacent if p <= set(group))
            if pairs:
                out.append(_d(gait.group_span(k), "E301", f"gait '{gait.name}' group {k} {list(group)} lifts adjacent legs "
                                                 + ", ".join(f"{a}&{b}" for a, b in pairs)))
            supporting = sorted(legs - set(group))
            worst, shifts = envelope_margin(geometry, supporting)
            if worst < geometry.min_margin:
                where = ", ".join(f"foot {leg} {dx:+.3f} m" for leg, dx in sorted(shifts.items()) if dx)
                out.append(_d(gait.group_span(k), "E302",
                              f"gait '{gait.name}' group {k} {list(group)}: CoG margin {worst:.3f} m < min_margin "
                              f"{geometry.min_margin:.3f} m" + (f" (at {where})" if where else ""),
                              "shorten the stride, widen the tread, or change the group"))
            nxt_k = (k + 1) % len(gait.groups)
            nxt = gait.groups[nxt_k]
            # A one-group gait repeats its group: every leg is recovered twice in a row.
            if set(group) & set(nxt) and not (len(gait.groups) == 2 and k == 1):
                which = f"groups {k} and {nxt_k}" if nxt_k != k else "its only group, again and again"
                out.append(_d(gait.group_span(nxt_k), "W304", f"gait '{gait.name}' recovers leg(s) "
                                                      f"{sorted(set(group) & set(nxt))} twice in a row ({which})"))
    return out


def _matches(code: str, patterns: Iterable[str]) -> bool:
    return any(code.startswith(p) for p in patterns)


def select(diags: Iterable[Diagnostic], selected: Sequence[str] = (), ignored: Sequence[str] = ()) -> list[Diagnostic]:
    """Keep diagnostics whose code starts with a selected prefix (all if none) and no ignored one.

    Load failures (E0xx) are never filtered out: nothing else could be checked.
    """
    out = []
    for d in diags:
        if d.code in LOAD_CODES:
            out.append(d)
        elif (not selected or _matches(d.code, selected)) and not _matches(d.code, ignored):
            out.append(d)
    return out


def exit_code(results: Iterable[LintResult], shown: Iterable[Diagnostic]) -> int:
    """2 if any file could not be loaded, 1 if any finding is shown, else 0."""
    if any(not r.loaded for r in results):
        return 2
    return 1 if any(True for _ in shown) else 0


