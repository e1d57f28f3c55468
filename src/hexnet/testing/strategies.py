"""Hypothesis strategies for behavior-network specs, public so users can test their own networks.

>>> from hypothesis import given
>>> from hexnet.testing.strategies import spec_texts
>>> @given(spec_texts())
... def test_loads(text):
...     import hexnet
...     hexnet.compile(hexnet.loads(text))

Every strategy shrinks towards a small, readable spec: two legs, the fewest
behaviors and links, default parameters.
"""

from __future__ import annotations

import json
from typing import Any

from hypothesis import strategies as st

from hexnet.testing import sampling

__all__ = ["adjacencies", "ADJACENCY_KINDS", "spec_documents", "small_spec_documents", "SMALL_BOUNDS", "spec_texts",
           "specs", "to_yaml", "mutations", "MUTATIONS", "network_mutations", "NETWORK_MUTATIONS", "terrains",
           "delay_schedules", "fault_plans", "gait_schedules", "scenarios", "from_choices"]


ADJACENCY_KINDS = ("ladder", "random", "complete", "none")
"""The adjacencies :func:`adjacencies` can be asked for."""


@st.composite
def adjacencies(draw, legs: int, kind: str | None = None) -> list[list[int]]:
    """An adjacency over ``legs`` legs: the ladder of DESIGN section 2 (sides and across) or a random subset of pairs.

    ``kind`` (one of :data:`ADJACENCY_KINDS`) fixes which: ``complete`` makes every pair adjacent (one
    leg off the ground at a time, and a foothold gives way only under the leg selected to lift),
    ``none`` declares no pair. Default: the ladder or a random subset, drawn.
    """
    if kind is not None and kind not in ADJACENCY_KINDS:
        raise ValueError(f"adjacency kind {kind!r}: use one of {', '.join(ADJACENCY_KINDS)}")
    half = legs // 2
    ladder = [[k, k + 1] for k in range(half - 1)] + [[half + k, half + k + 1] for k in range(half - 1)]
    ladder += [[k, half + k] for k in range(half)]
    if legs % 2:
        ladder.append([legs - 2, legs - 1])
    pairs = [[a, b] for a in range(legs) for b in range(a + 1, legs)]
    if kind == "complete":
        return pairs
    if kind == "none":
        return []
    if kind == "ladder" or (kind is None and draw(st.booleans())):
        return ladder
    chosen = draw(st.lists(st.sampled_from(pairs), unique_by=tuple, max_size=len(pairs)))
    return sorted(chosen)


def _independent_groups(legs: int, adjacency: list[list[int]], order: list[int],
                        max_group: int | None = None) -> list[list[int]]:
    """Greedy groups of non-adjacent legs (at most ``max_group`` each) covering every leg once, in the given order."""
    adjacent = {frozenset(p) for p in adjacency}
    groups: list[list[int]] = []
    for leg in order:
        for g in groups:
            room = max_group is None or len(g) < max_group
            if room and all(frozenset((leg, other)) not in adjacent for other in g):
                g.append(leg)
                break
        else:
            groups.append([leg])
    return [sorted(g) for g in groups]


_OPTIONAL = ("step_leg", "roll", "pitch", "clearance", "move_legs")


@st.composite
def spec_documents(draw, min_legs: int = 2, max_legs: int = 8, *, adjacency: str | None = None,
                   support: bool | None = None, optional: tuple[str, ...] | None = None,
                   max_optional: int | None = None, max_extra_links: int = 3, max_group: int | None = None,
                   start_gaits: tuple[str, ...] | None = None) -> dict[str, Any]:
    """A valid spec as a plain document (dicts and lists), ready for :func:`to_yaml`.

    The keywords bound a network's size (its reachable state space) whatever its leg count:
    ``adjacency`` a kind of :func:`adjacencies`; ``support`` with or without the support behavior
    (default drawn; with it, two links per adjacent pair); ``optional`` the optional behaviors that
    may be drawn (default all of step_leg, roll, pitch, clearance, move_legs; step_leg adds two
    links per leg), ``max_optional`` at most this many of them; ``max_extra_links`` links between
    single-instance behaviors; ``max_group`` legs per group of the ``grouped`` gait (non-adjacent
    legs lifted together, declared where there is an adjacency: each leg lifted beside others
    multiplies the interleavings); ``start_gaits`` the gaits raise_legs may start in, among
    ``wave`` (one leg at a time), ``grouped`` and ``free``. Every declared gait and ``free`` stay
    among its choices. The defaults bound nothing.
    """
    legs = draw(st.integers(min_legs, max_legs))
    adjacency = draw(adjacencies(legs, adjacency))
    length = draw(st.sampled_from([0.4, 0.6, 1.0]))
    geometry = {
        "kind": "articulated", "body_length": length, "body_width": length / 2, "tread": length,
        "stride": round(length * draw(st.sampled_from([0.1, 0.2, 0.4])), 3), "step_height": round(0.3 * length, 3),
        "mass": draw(st.sampled_from([5, 30, 100])), "min_margin": 0.0,
        "leg": {"coxa": round(0.1 * length, 3), "femur": round(0.4 * length, 3), "tibia": round(0.5 * length, 3)},
    }
    behaviors: dict[str, Any] = {
        "contact_leg": {"exhibited_by": "operator"},
        "free_leg": {"params": {"lift_height": {"default": draw(st.sampled_from([0.05, 0.1, "8 cm"])),
                                                 "unit": "m", "range": [0, 0.5]}}},
        "raise_legs": {"exhibited_by": "operator"},
        "move_body": {},
        "lower_legs": {},
    }
    pool = _OPTIONAL if optional is None else tuple(n for n in _OPTIONAL if n in optional)
    extras = draw(st.lists(st.sampled_from(pool), unique=True, max_size=max_optional)) if pool else []
    with_support = draw(st.booleans()) if support is None else support
    if with_support:
        behaviors["support"] = {"exhibited_by": "operator"}
    for name in extras:
        behaviors[name] = {"exhibited_by": "operator"} if name in ("roll", "pitch", "clearance") else {}
    links = [
        {"from": "free_leg[i]", "to": "contact_leg[i]", "kind": "inhibit", "for": "i in legs"},
        {"from": "free_leg[i]", "to": "move_body", "kind": "inhibit", "for": "i in legs", "when": "bump(i)"},
        {"from": "raise_legs", "to": "free_leg[i]", "kind": "exhibit", "for": "i in legs",
         "when": "selected(i) and not placing"},
        {"from": "raise_legs", "to": "move_body", "kind": "exhibit", "when": "moving"},
        {"from": "move_body", "to": "lower_legs", "kind": "exhibit", "when": "moved"},
        {"from": "lower_legs", "to": "contact_leg[i]", "kind": "exhibit", "for": "i in legs", "when": "lowering(i)"},
        {"from": "lower_legs", "to": "raise_legs", "kind": "exhibit"},
    ]
    if with_support and adjacency:
        links += [
            {"from": "support", "to": "free_leg[j]", "kind": "inhibit", "for": "i in legs, j in adjacent(i)",
             "when": "free(i)"},
            {"from": "support", "to": "contact_leg[j]", "kind": "exhibit", "for": "i in legs, j in adjacent(i)",
             "when": "free(i)"},
        ]
    if "step_leg" in extras:
        links += [{"from": "move_body", "to": "step_leg[i]", "kind": "exhibit", "for": "i in legs"},
                  {"from": "free_leg[i]", "to": "step_leg[i]", "kind": "inhibit", "for": "i in legs"}]
    if "move_legs" in extras:
        links.append({"from": "raise_legs", "to": "move_legs", "kind": "exhibit", "when": "moving"})
    if extras:  # a few extra links between single-instance behaviors
        singles = [n for n in ("move_body", "lower_legs", *extras) if n != "step_leg"]
        extra = draw(st.lists(st.tuples(st.sampled_from(singles), st.sampled_from(singles),
                                        st.sampled_from(["inhibit", "exhibit"])), max_size=max_extra_links))
        links += [{"from": a, "to": b, "kind": k} for a, b, k in extra if a != b]
    order = draw(st.permutations(list(range(legs))))
    gaits: dict[str, Any] = {"wave": [[leg] for leg in order]}
    if adjacency:
        gaits["grouped"] = _independent_groups(legs, adjacency, list(order), max_group)
    choices = sorted(gaits) + ["free"]
    starts = [g for g in choices if start_gaits is None or g in start_gaits] or ["wave"]
    behaviors["raise_legs"]["params"] = {"gait": {"default": draw(st.sampled_from(starts)), "choices": choices}}
    invariants = [{"name": "cog-in-support", "always": "stable"}]
    if adjacency:
        invariants.append({"name": "adjacent-never-both-free", "never": "free(i) and free(j)",
                           "for": "(i, j) in adjacency"})
    return {"version": 1, "name": f"random-{legs}", "robot": {"legs": legs, "adjacency": adjacency, "geometry": geometry},
            "behaviors": behaviors, "links": links, "gaits": gaits, "invariants": invariants}


SMALL_BOUNDS: dict[str, Any] = dict(support=False, optional=("roll", "pitch", "clearance", "move_legs"),
                                    max_optional=2, max_extra_links=1, max_group=2, start_gaits=("wave", "grouped"))
"""The :func:`spec_documents` bounds :func:`small_spec_documents` applies past its ``unbounded_legs``."""


@st.composite
def small_spec_documents(draw, min_legs: int = 2, max_legs: int = 8, *, slips: bool = True,
                         unbounded_legs: int = 3) -> dict[str, Any]:
    """:func:`spec_documents` whose reachable state space stays small (a few thousand raw states) at any leg count.

    Up to ``unbounded_legs`` legs, anything :func:`spec_documents` draws. Beyond, :data:`SMALL_BOUNDS`:
    no support behavior and no step_leg (each adds links per adjacent pair or per leg), at most two
    optional behaviors and one extra link, groups of at most two legs, no start in the free gait. With
    ``slips`` (the checker will let footholds give way), every pair of legs is adjacent: one leg is off
    the ground at a time and, with guarded slips, a foothold gives way only under the leg selected to
    lift. (With the ladder and slips, the least 8-leg network already has 5,538 raw states.)
    """
    legs = draw(st.integers(min_legs, max_legs))
    if legs <= unbounded_legs:
        return draw(spec_documents(min_legs=legs, max_legs=legs))
    return draw(spec_documents(min_legs=legs, max_legs=legs, adjacency="complete" if slips else None,
                               **SMALL_BOUNDS))


def to_yaml(doc: Any, indent: int = 0) -> str:
    """Block-style YAML for a plain document; strings are JSON-quoted so YAML reads them back exactly."""
    pad = "  " * indent
    if isinstance(doc, dict):
        if not doc:
            return "{}\n"
        lines = []
        for key, value in doc.items():
            if isinstance(value, (dict, list)) and value:
                lines.append(f"{pad}{key}:\n{to_yaml(value, indent + 1)}")
            else:
                lines.append(f"{pad}{key}: {to_yaml(value, 0).strip()}\n")
        return "".join(lines)
    if isinstance(doc, list):
        if not doc:
            return "[]\n"
        if all(not isinstance(v, (dict, list)) or (isinstance(v, list) and all(not isinstance(x, (dict, list)) for x in v))
               for v in doc):
            return pad + json.dumps(doc) + "\n"
        out = []
        for value in doc:
            body = to_yaml(value, indent + 1)
            out.append(f"{pad}- {body.lstrip()}")
        return "".join(out)
    return json.dumps(doc) + "\n"


def spec_texts(**kwargs) -> st.SearchStrategy[str]:
    """Valid spec files as YAML text."""
    return spec_documents(**kwargs).map(to_yaml)


def specs(**kwargs):
    """Valid, loaded :class:`~hexnet.spec.Spec` objects."""
    from hexnet.spec import loads

    return spec_texts(**kwargs).map(loads)


def _paths(doc: Any, prefix: tuple = ()) -> list[tuple]:
    out = [prefix] if prefix else []
    if isinstance(doc, dict):
        for k, v in doc.items():
            out += _paths(v, prefix + (k,))
    elif isinstance(doc, list):
        for i, v in enumerate(doc):
            out += _paths(v, prefix + (i,))
    return out


def _get(doc: Any, path: tuple) -> Any:
    for p in path:
        doc = doc[p]
    return doc


MUTATIONS = ("delete", "wrong_type", "rename_ref", "unknown_key", "bad_leg")
"""The kinds of edit :func:`mutations` makes."""


@st.composite
def mutations(draw, doc: dict[str, Any] | None = None) -> tuple[str, dict[str, Any]]:
    """A (kind, document) pair: a valid document with one random edit of a kind in :data:`MUTATIONS`."""
    doc = json.loads(json.dumps(doc if doc is not None else draw(spec_documents())))
    kind = draw(st.sampled_from(MUTATIONS))
    if kind == "delete":
        path = draw(st.sampled_from(_paths(doc)))
        parent = _get(doc, path[:-1])
        del parent[path[-1]]
    elif kind == "wrong_type":
        path = draw(st.sampled_from(_paths(doc)))
        parent = _get(doc, path[:-1])
        old = parent[path[-1]]
        parent[path[-1]] = draw(st.sampled_from([v for v in ("text", 3, [1, 2], {"x": 1}, None)
                                                 if type(v) is not type(old)]))
    elif kind == "rename_ref":
        link = draw(st.sampled_from(doc["links"]))
        end = draw(st.sampled_from(["from", "to"]))
        name = link[end]
        cut = draw(st.integers(0, max(0, len(name.split("[")[0]) - 1)))
        link[end] = name[:cut] + "x" + name[cut + 1:]
    elif kind == "unknown_key":
        # Only mappings with a fixed set of keys: in behaviors, params, gaits and sets every key is a name.
        open_maps = ("behaviors", "params", "gaits", "sets")
        maps = [p for p in _paths(doc) if isinstance(_get(doc, p), dict) and p[-1] not in open_maps] + [()]
        _get(doc, draw(st.sampled_from(maps)))["colour"] = 1
    else:
        doc["gaits"]["wave"].append([doc["robot"]["legs"] + draw(st.integers(0, 3))])
    return kind, doc


NETWORK_MUTATIONS = ("drop_link", "swap_kind", "drop_condition")
"""The kinds of edit :func:`network_mutations` makes: each leaves a spec that loads."""


@st.composite
def network_mutations(draw, doc: dict[str, Any] | None = None) -> tuple[str, dict[str, Any]]:
    """A (description, document) pair: a valid document with one link changed, still a valid spec.

    ``drop_link`` removes a link, ``swap_kind`` turns an inhibit into an exhibit or back,
    ``drop_condition`` removes a link's ``when`` (it is then enabled whenever its sender is
    active). These are the seeded bugs of ``tests/specs/mutants`` drawn at random: a test can
    check that its property notices them.
    """
    doc = json.loads(json.dumps(doc if doc is not None else draw(spec_documents())))
    links = doc["links"]
    kind = draw(st.sampled_from(NETWORK_MUTATIONS))
    if kind == "drop_condition" and not any("when" in link for link in links):
        kind = "drop_link"
    if kind == "drop_condition":
        k = draw(st.sampled_from([i for i, link in enumerate(links) if "when" in link]))
        del links[k]["when"]
    else:
        k = draw(st.integers(0, len(links) - 1))
        if kind == "drop_link":
            del links[k]
        else:
            links[k]["kind"] = "exhibit" if links[k]["kind"] == "inhibit" else "inhibit"
    return f"{kind} #{k}", doc


# -- walks: terrains, message timing, faults, gait switches ----------------------------------------
# The distributions are defined once, in hexnet.testing.sampling; here hypothesis makes the choices
# (and shrinks them), where hexnet fuzz makes them from a seeded random.Random.

class _Drawn:
    """:class:`hexnet.testing.sampling.Choices` made by a hypothesis ``draw``."""

    __slots__ = ("draw",)

    def __init__(self, draw):
        self.draw = draw

    def integer(self, lo: int, hi: int) -> int:
        return self.draw(st.integers(lo, hi))

    def boolean(self) -> bool:
        return self.draw(st.booleans())

    def sample(self, values):
        return self.draw(st.sampled_from(values))


def from_choices(distribution, *args, **kwargs) -> st.SearchStrategy:
    """A strategy of ``distribution(choices, *args, **kwargs)``: a distribution written over
    :class:`hexnet.testing.sampling.Choices` (as :func:`hexnet.testing.sampling.draw_scenario` is), with
    hypothesis making the choices and shrinking them. The same function drawn from
    :class:`~hexnet.testing.sampling.SeededChoices` gives a campaign that is a function of its seed.

    >>> from hexnet.testing.sampling import draw_terrain
    >>> flat_or_step = from_choices(draw_terrain, ("flat", "step"))
    """
    return st.composite(lambda draw: distribution(_Drawn(draw), *args, **kwargs))()


@st.composite
def terrains(draw, presets: tuple[str, ...] | None = None, size: tuple[float, float] = (4.0, 2.0)):
    """A :class:`~hexnet.testing.scenario.TerrainSpec` (:func:`hexnet.testing.sampling.draw_terrain`).

    Rough presets draw Moore's law parameters (``alpha`` in [-3.0, -2.3], ``beta`` about the
    fitted 0.013, ``density`` 1 to 5); slopes a grade of -10 to 10 degrees; steps a height of
    up to 8 cm. Shrinks to flat terrain with seed 0.
    """
    return sampling.draw_terrain(_Drawn(draw), presets, size)


@st.composite
def delay_schedules(draw, seconds: float = 30.0, max_delay: float = 0.05, max_loss: float = 0.2,
                    max_windows: int = 3):
    """Message timing over a walk (:func:`hexnet.testing.sampling.draw_delays`): a tuple of
    :class:`~hexnet.testing.scenario.DelayWindow`, the first starting at 0 s. Each window draws a
    delay bound up to ``max_delay`` seconds and a loss probability up to ``max_loss``.
    Shrinks to one window of no delay and no loss.
    """
    return sampling.draw_delays(_Drawn(draw), seconds, max_delay, max_loss, max_windows)


@st.composite
def fault_plans(draw, graph, seconds: float = 30.0, kinds: tuple[str, ...] | None = None, max_faults: int = 8,
                gaits: tuple[str, ...] | None = None):
    """A tuple of :class:`~hexnet.testing.scenario.Fault` for ``graph`` (a compiled network) over a walk
    (:func:`hexnet.testing.sampling.draw_faults`).

    Slips leave the foot 1 cm up; crumbling footholds 5 to 20 cm (a broken rock); dropouts and
    stuck servos last 0.1 to 2 s; a late planner's ``set_param`` (a gait, a lift height or a body
    speed within its spec range; a gait among ``gaits``, default every gait) lands 0.1 to 3 s late.
    Shrinks to no faults.
    """
    return sampling.draw_faults(_Drawn(draw), graph, seconds, kinds, max_faults, gaits)


@st.composite
def gait_schedules(draw, gaits: list[str] | tuple[str, ...], seconds: float = 30.0, max_switches: int = 3):
    """Operator gait switches over a walk: a time-ordered tuple of
    :class:`~hexnet.testing.scenario.GaitSwitch` among ``gaits``. Shrinks to no switch."""
    return sampling.draw_switches(_Drawn(draw), gaits, seconds, max_switches)


@st.composite
def scenarios(draw, graph, *, faults: tuple[str, ...] | None = None, seconds: tuple[float, float] = (5.0, 30.0),
              presets: tuple[str, ...] | None = None, gaits: tuple[str, ...] | None = None,
              max_delay: float = 0.05, max_loss: float = 0.2, clear_gaits: tuple[str, ...] = (),
              max_faults: int = 8):
    """A whole :class:`~hexnet.testing.scenario.Scenario` for ``graph``
    (:func:`hexnet.testing.sampling.draw_scenario`, the distribution ``hexnet fuzz`` samples): a walk of
    ``seconds`` (a range), a terrain, delay windows, a fault plan of the ``faults`` kinds and gait switches.

    ``gaits`` (default: every gait of the spec and ``free``) are the starting and switched-to
    gaits; those in ``clear_gaits`` only on terrain without rocks (as the paper uses the tripod,
    and as the gait planner chooses it). Shrinks to a 5 s walk on flat ground with no delay, no
    fault and no switch.
    """
    return sampling.draw_scenario(_Drawn(draw), graph, faults=faults, seconds=seconds, presets=presets, gaits=gaits,
                                  max_delay=max_delay, max_loss=max_loss, clear_gaits=clear_gaits,
                                  max_faults=max_faults)
