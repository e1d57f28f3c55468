"""Generate the checker golden corpus in this folder, deterministically.

    .venv/bin/python tests/corpus/check/generate.py          (from the repo root)

Candidates are small versions (2 to 4 legs) of ``spec/hexapod.yaml``'s network: the same
behaviors and links, with the robot's legs, adjacency, sets and gaits replaced, optionally
without the posture, step_leg or move_legs behaviors, enumerated in a fixed order. The
cog-in-support property is checked only where a case is about it (two to four legs cannot keep
the CoG inside the support polygon with a leg lifted, so it is violated wherever it is checked). The violating ones carry one of the seeded bugs
of tests/specs/mutants (or keep cog-in-support). Each is checked for the safety properties below
with the native checker (asynchronous mode, the spec's delay bound); the first ``HOLD`` that hold
and the first ``VIOLATE`` that violate, under ``MAX_STATES`` states and each with a checker result
(counts, verdicts, counterexample lengths) no earlier case has, become cases:

    <case>/spec.yaml                       the network
    <case>/expect.json                     verdict per property, states, transitions, depth and,
                                           per violated property, the counterexample's length
    <case>/cex-<property>.json             each counterexample, as ``hexnet check --trace-out`` saves it

The figures are what the checker computed when the corpus was generated: a regression guard, not
an independent truth (tests/corpus/README.md). Re-run this script after an intended change of
the checker's counts and review the diff.
"""

from __future__ import annotations

import json
import shutil
import sys
from pathlib import Path

HERE = Path(__file__).resolve().parent
ROOT = HERE.parents[2]

SAFETY = ("adjacent-never-both-free", "free-contact-exclusive", "cog-in-support", "no-leg-recovered-twice",
          "no-deadlock", "bounded-fifo", "bump-response")
# properties whose violation replay() reports at the end of the trace
REPLAYED = ("adjacent-never-both-free", "free-contact-exclusive", "cog-in-support", "no-deadlock", "bounded-fifo")
HOLD, VIOLATE = 28, 36
MAX_STATES = 2500


BASE_ADJ = {2: [[[0, 1]]],
            3: [[[0, 1], [1, 2]], [[0, 1], [1, 2], [0, 2]], [[0, 2], [1, 2]]],
            4: [[[0, 1], [2, 3], [0, 2], [1, 3]], [[0, 1], [2, 3]], [[0, 1], [2, 3], [0, 2], [1, 3], [0, 3]],
                [[0, 2], [1, 3]], [[0, 1], [1, 2], [2, 3]], [[0, 1], [1, 3], [2, 3], [0, 2], [1, 2]]]}
MESSAGES = ({}, {"capacity": 2})  # max_delay 1 gives over MAX_STATES states already on two legs
DROPS = ((), ("roll", "pitch", "clearance"), ("step_leg",), ("move_legs",), ("step_leg", "move_legs", "roll", "pitch"))


def _groups(n: int, adj: list[list[int]], order: list[int]) -> list[list[int]]:
    bad = {frozenset(p) for p in adj}
    groups: list[list[int]] = []
    for leg in order:
        for g in groups:
            if all(frozenset((leg, o)) not in bad for o in g):
                g.append(leg)
                break
        else:
            groups.append([leg])
    return [sorted(g) for g in groups]


def _variant(base: dict, n: int, adj: list[list[int]], order: list[int], drop: tuple[str, ...], grouped: bool,
             messages: dict) -> dict:
    d = json.loads(json.dumps(base))
    d["messages"].update(messages)
    robot = d["robot"]
    robot["legs"], robot["adjacency"] = n, adj
    half = (n + 1) // 2
    robot["sets"] = {"left": list(range(half)), "right": list(range(half, n))}
    gaits = {"wave": [[leg] for leg in order]}
    if grouped:
        gaits["grouped"] = _groups(n, adj, order)
    d["gaits"] = gaits
    default = "grouped" if grouped else "wave"
    d["behaviors"]["raise_legs"]["params"]["gait"] = {"default": default, "choices": sorted(gaits) + ["free"]}
    for name in drop:
        del d["behaviors"][name]
        d["links"] = [l for l in d["links"] if name not in (l["from"].split("[")[0], l["to"].split("[")[0])]
    return d


def _bases(base: dict) -> list[tuple[str, dict]]:
    """Small networks in a fixed order, the leg counts interleaved."""
    import itertools
    per_n = {}
    for n, adjs in BASE_ADJ.items():
        orders = [list(p) for p in itertools.permutations(reversed(range(n)))][:4]
        per_n[n] = [(f"{n} legs, adjacency {adj}, order {order}, {'grouped' if g else 'wave'} gait"
                     + (f", without {'/'.join(drop)}" if drop else "") + "".join(f", {k} {v}" for k, v in msg.items()),
                     _variant(base, n, adj, order, drop, g, msg))
                    for drop, msg, adj, order, g in itertools.product(DROPS, MESSAGES, adjs, orders, (False, True))
                    if not (n == 4 and "max_delay" in msg)]  # four legs with delays: too big for the corpus
    out = []
    for row in itertools.zip_longest(*per_n.values()):
        out += [x for x in row if x is not None]
    return out


def _link(links: list[dict], frm: str, to: str) -> int:
    return next(k for k, l in enumerate(links) if l["from"] == frm and l["to"] == to)


def _mutants(doc: dict) -> list[tuple[str, dict]]:
    """The seeded bugs of tests/specs/mutants applied to ``doc`` (cog-in-support already dropped)."""
    out = []

    def m(desc, fn):
        d = json.loads(json.dumps(doc))
        if fn(d) is not False:
            out.append((desc, d))

    def keep_cog(d):
        pass  # the doc is unchanged: the property is selected (properties())

    def no_support(d):
        d["links"] = [l for l in d["links"] if l["from"] != "support"]
        d["gaits"]["wave"] = [sorted(sum(d["gaits"]["wave"][:2], []))] + d["gaits"]["wave"][2:]

    def swap(frm, to):
        def f(d):
            l = d["links"][_link(d["links"], frm, to)]
            l["kind"] = "exhibit" if l["kind"] == "inhibit" else "inhibit"
        return f

    def drop(*pairs):
        def f(d):
            for frm, to in pairs:
                del d["links"][_link(d["links"], frm, to)]
        return f

    def tiny_fifo(d):
        d["messages"]["capacity"] = 1

    def gait_adjacent(d):
        a, b = d["robot"]["adjacency"][0]
        rest = [[leg] for leg in range(d["robot"]["legs"]) if leg not in (a, b)]
        d["gaits"]["wave"] = [[a, b], *rest]

    m("cog-in-support kept", keep_cog)
    m("support's links removed and the first two wave groups merged", no_support)
    m("contact_leg exhibits its free_leg (arbitration_exhibit)", swap("contact_leg[i]", "free_leg[i]"))
    m("only free_leg inhibits contact_leg (paper_literal)", drop(("contact_leg[i]", "free_leg[i]"),
                                                                  ("raise_legs", "contact_leg[i]")))
    m("no bump reflex (no_bump_reflex)", drop(("free_leg[i]", "move_body")))
    m("lower_legs never signals raise_legs (no_lower_signal)", drop(("lower_legs", "raise_legs")))
    m("move_body never signals lower_legs (no_moved_signal)", drop(("move_body", "lower_legs")))
    m("raise_legs never exhibits move_body (no_move_body)", drop(("raise_legs", "move_body")))
    m("one-message FIFOs (tiny_fifo)", tiny_fifo)
    m("a wave whose first group lifts two adjacent legs (gait_adjacent)", gait_adjacent)
    return out


def pool() -> list[tuple[str, dict]]:
    """(description, document) candidates, in a fixed order: first every holding candidate, then the mutants."""
    import yaml
    base = yaml.safe_load((ROOT / "spec" / "hexapod.yaml").read_text(encoding="utf-8"))
    bases = _bases(base)
    out = []
    seen = set()
    for desc, doc in bases:
        key = json.dumps(doc, sort_keys=True)
        if key not in seen:
            seen.add(key)
            out.append((desc, doc))
    bases = out
    out = list(bases)
    muts = [_mutants(doc) for _, doc in bases[::3]]
    kinds = len(muts[0])
    for k in range(kinds):  # each base with every bug kind, the kinds rotating
        for i, (desc, ms) in enumerate(zip([d for d, _ in bases[::3]], muts)):
            bug, doc = ms[(i + k) % kinds]
            out.append((f"{desc}; seeded bug: {bug}", doc))
    return out


def properties(graph, desc: str) -> tuple[str, ...]:
    """The safety properties checked: cog-in-support only where the case is about it."""
    from verify.check import property_names
    known = property_names(graph)
    return tuple(p for p in SAFETY if p in known and (p != "cog-in-support" or "cog-in-support kept" in desc))


def run(text: str, desc: str):
    """(graph, verdict) of the native check of ``text`` for its safety properties."""
    import hexnet
    from verify.check import Options, check
    from verify.search import Budget

    graph = hexnet.compile(hexnet.loads(text))
    return graph, check(graph, Options(properties=properties(graph, desc), budget=Budget(max_states=MAX_STATES)))


def expectation(v) -> dict:
    return {
        "verdict": v.verdict, "states": v.states, "transitions": v.transitions, "depth": v.depth,
        "mode": v.mode, "max_delay": v.max_delay,
        "properties": {p.name: {"holds": p.holds, **({"counterexample_length": len(p.counterexample.steps)}
                                                     if p.counterexample is not None else {})}
                       for p in v.properties},
    }


def main() -> int:
    sys.path.insert(0, str(ROOT / "src"))
    from hexnet.testing.strategies import to_yaml  # block YAML, strings JSON-quoted
    from verify.counterexample import dumps

    for old in HERE.iterdir():
        if old.is_dir() and (old / "expect.json").exists():
            shutil.rmtree(old)
    held = violated = 0
    signatures = set()  # one case per distinct checker result: variants the slicer makes equal are kept once
    for n, (desc, doc) in enumerate(pool()):
        if held >= HOLD and violated >= VIOLATE:
            break
        if ("seeded bug" in desc and violated >= VIOLATE) or ("seeded bug" not in desc and held >= HOLD):
            continue
        body = to_yaml({**doc, "name": f"corpus-{n:03d}"})
        text = f"# Checker golden corpus (tests/corpus/check/generate.py), candidate {n}: {desc}.\n" + body
        try:
            graph, v = run(text, desc)
        except Exception as exc:  # a candidate the checker cannot take is reported, not kept
            print(f"candidate {n}: {type(exc).__name__}: {exc}", file=sys.stderr)
            continue
        if not v.properties or any(p.holds is None for p in v.properties) or v.states >= MAX_STATES:
            continue
        signature = json.dumps(expectation(v), sort_keys=True)
        if signature in signatures:
            continue
        signatures.add(signature)
        if v.verdict == "holds":
            if held >= HOLD:
                continue
            held += 1
        else:
            if violated >= VIOLATE:
                continue
            violated += 1
        folder = HERE / f"{v.verdict}-{doc['robot']['legs']}legs-{n:03d}"
        folder.mkdir()
        (folder / "spec.yaml").write_text(text, encoding="utf-8")
        (folder / "expect.json").write_text(json.dumps({"source": desc, **expectation(v)}, indent=2) + "\n")
        for p in v.properties:
            if p.counterexample is not None:
                (folder / f"cex-{p.name}.json").write_text(dumps(p.counterexample, {"spec": "spec.yaml"}))
    print(f"{held} holding and {violated} violating networks written")
    return 0 if (held, violated) == (HOLD, VIOLATE) else 1


if __name__ == "__main__":
    sys.exit(main())
