"""``hexnet fuzz``: property campaigns from the command line (see :func:`hexnet.testing.campaign.fuzz`).

The parser is built without importing hypothesis or numpy (``hexnet lint`` builds every
subcommand's parser); the campaign is imported when the command runs.
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

__all__ = ["add_parser", "cmd_fuzz"]

EXIT_OK, EXIT_FINDINGS, EXIT_INPUT = 0, 1, 2


def _seconds(text: str) -> tuple[float, float]:
    lo, sep, hi = text.partition(":")
    try:
        a, b = float(lo), float(hi if sep else lo)
        if not 0 < a <= b:
            raise ValueError
        return a, b
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected MIN:MAX seconds with 0 < MIN <= MAX, e.g. 5:30, not {text!r}") from None


def add_parser(sub) -> argparse.ArgumentParser:
    """Add the ``fuzz`` subcommand to ``sub`` (the CLI's subparsers)."""
    from hexnet.testing.scenario import FAULT_KINDS

    fuzz = sub.add_parser(
        "fuzz", help="property campaign: random walks with faults, checked by the runtime monitor",
        description="Walk the network through random scenarios (terrain, message delays and losses, "
        "faults, gait switches) drawn from --seed (the same seed walks the same scenarios in any process "
        "and directory), checking the spec's invariants in every "
        "runtime state (the monitor) and that the robot never tips over. The first violation is "
        "shrunk to a small scenario and saved as a reproducer. Faults: slip (a foot slips 1 cm), "
        "crumble (a foothold gives way 5-20 cm), dropout (a leg's foot sensors repeat their last reading), "
        "stuck (a leg's servos hold their last reference), late_planner (a set_param call, the planners' "
        "seam, lands late). Slips and crumbles follow the checker's environment assumption: one at a "
        "time, never beside a leg selected or free.",
        epilog="Exit 0 when no example violates anything, 1 on a violation (reproducer saved), 2 on bad "
        "input. Example: hexnet fuzz spec/hexapod.yaml --examples 1000 --seed 1 --faults all")
    fuzz.add_argument("path", metavar="SPEC", help="spec file")
    fuzz.add_argument("--examples", type=int, default=100, metavar="N", help="scenarios to run (default 100)")
    fuzz.add_argument("--seed", type=int, default=0, metavar="S", help="seed of the campaign (default 0)")
    fuzz.add_argument("--faults", default="all", metavar="LIST",
                      help=f"comma-separated fault kinds: {', '.join(FAULT_KINDS)}; or all (default) or none")
    fuzz.add_argument("--max-faults", type=int, default=8, metavar="N",
                      help="faults a walk holds at most (default 8; each walk draws 0 to N)")
    fuzz.add_argument("--world", choices=("kinematic", "sim2d"), default="kinematic",
                      help="world to walk in (default kinematic; sim2d is a slower physics world)")
    fuzz.add_argument("--gaits", metavar="LIST",
                      help="comma-separated gaits to start with and switch to (default: every gait of the spec "
                           "and free); see --clear-gaits for gaits meant for clear ground")
    fuzz.add_argument("--clear-gaits", metavar="LIST", default="",
                      help="comma-separated gaits used only on terrain without rocks (flat, slope, step), as "
                           "the paper uses the tripod (default: none); e.g. --clear-gaits tripod")
    fuzz.add_argument("--terrains", metavar="LIST",
                      help="comma-separated terrain presets (default flat, rough, slope, step, rough-slope, rough-step)")
    fuzz.add_argument("--seconds", type=_seconds, default=(5.0, 30.0), metavar="MIN:MAX",
                      help="simulated length of each walk, in seconds (default 5:30)")
    fuzz.add_argument("--out", default="out/fuzz", metavar="DIR",
                      help="where a shrunk reproducer is written (default out/fuzz)")
    fuzz.add_argument("--shrink-budget", type=int, default=150, metavar="N",
                      help="walks tried to shrink a failing scenario (default 150; 0 reports it as found)")
    fuzz.add_argument("--replay", metavar="FILE", help="run a saved reproducer again instead of a campaign")
    fuzz.add_argument("--format", choices=("text", "json"), default="text", help="output format (default text)")
    fuzz.set_defaults(func=cmd_fuzz)
    return fuzz


def _progress(stream=None):
    stream = stream if stream is not None else sys.stderr  # read now: tests swap sys.stderr
    if not getattr(stream, "isatty", lambda: False)():
        return None

    def show(done: int, total: int) -> None:
        n = int(30 * done / total)
        stream.write(f"\r[{'#' * n}{' ' * (30 - n)}] {done}/{total} examples")
        if done >= total:
            stream.write("\n")
        stream.flush()
    return show


def cmd_fuzz(args) -> int:
    from hexnet.cli import _load_or_report
    from hexnet.errors import UsageError

    graph, code = _load_or_report(args.path)
    if graph is None:
        return EXIT_INPUT if code == EXIT_INPUT else code
    from hexnet.testing.campaign import fuzz, run_scenario
    from hexnet.testing.scenario import Scenario, parse_fault_kinds
    from hexnet.testing.trace_text import basogram_text

    try:
        if args.replay:
            try:
                doc = json.loads(Path(args.replay).read_text(encoding="utf-8"))
            except json.JSONDecodeError as exc:
                raise UsageError(f"{args.replay}: not a reproducer (invalid JSON: {exc})") from None
            if not isinstance(doc, dict) or "scenario" not in doc:
                raise UsageError(f"{args.replay}: not a hexnet fuzz reproducer (no 'scenario')")
            scenario = Scenario.from_dict(doc["scenario"])
            world = doc.get("world", args.world)
            out = run_scenario(graph, scenario, world, record_phases=True)
            if args.format == "json":
                print(json.dumps({"violations": [list(v) for v in out.violations], "injected": out.injected},
                                 sort_keys=True))
            else:
                print(f"replayed {args.replay} on {args.path} in the {world} world:")
                print(scenario.describe())
                print(_verdict(out))
                if out.violated:
                    print(basogram_text(out.phases, out.dt, marks=[(t, n) for t, n, _x in out.violations[:3]]))
            return EXIT_FINDINGS if out.violated else EXIT_OK
        if args.examples < 1:
            raise UsageError("--examples must be at least 1")
        if args.max_faults < 0:
            raise UsageError("--max-faults must be at least 0")
        kinds = parse_fault_kinds(args.faults)
        sampler = _sampler(graph, args, kinds)
        report = fuzz(graph, examples=args.examples, seed=args.seed, faults=kinds, world=args.world,
                      seconds=args.seconds, shrink_budget=args.shrink_budget, progress=_progress(), sampler=sampler)
    except UsageError as exc:
        print(f"hexnet fuzz: {exc}", file=sys.stderr)
        return EXIT_INPUT
    summary = report.summary()
    summary.update({"spec": args.path, "seed": args.seed, "world": args.world, "faults": list(kinds)})
    path = None
    if report.failure is not None:
        out = report.failure_outcome
        Path(args.out).mkdir(parents=True, exist_ok=True)
        path = Path(args.out) / f"{Path(args.path).stem}-seed{args.seed}.json"
        marks = [(t, n) for t, n, _x in out.violations[:3]]
        doc = {"hexnet_fuzz": 1, "spec": args.path, "world": args.world, "seed": args.seed,
               "scenario": report.failure.to_dict(),
               "violations": [{"t": t, "name": n, "instance": x} for t, n, x in out.violations],
               "basogram": basogram_text(out.phases, out.dt, marks=marks).splitlines(),
               "replay": f"hexnet fuzz {args.path} --replay {path}"}
        path.write_text(json.dumps(doc, indent=2) + "\n", encoding="utf-8")
        summary["reproducer"] = str(path)
    if args.format == "json":
        print(json.dumps(summary, sort_keys=True))
        return EXIT_FINDINGS if report.failure is not None else EXIT_OK
    injected = summary["faults_injected"]
    missed = summary["faults_not_injected"]
    print(f"hexnet fuzz {args.path}: {report.examples} examples (seed {args.seed}, {args.world} world, "
          f"faults: {', '.join(kinds) or 'none'}) in {report.wall_s:.1f} s")
    print(f"  {summary['simulated_seconds']:.0f} s of walking simulated; faults injected {sum(injected.values())} "
          f"({', '.join(f'{k} {v}' for k, v in injected.items())}); not injected {sum(missed.values())} "
          "(refused by the environment guard or due after the walk)")
    if report.failure is None:
        print(f"  violations: 0 (faults survived: {summary['faults_survived']})")
        return EXIT_OK
    out = report.failure_outcome
    print(f"  violations: 1 — {_verdict(out)}")
    print(f"  shrunk reproducer ({report.shrink_runs} shrink runs): {path}")
    for line in report.failure.describe().splitlines():
        print(f"    {line}")
    print(basogram_text(out.phases, out.dt, marks=[(t, n) for t, n, _x in out.violations[:3]]))
    print(f"  run it again: hexnet fuzz {args.path} --replay {path}")
    return EXIT_FINDINGS


def _listed(text: str, known, what: str, choices: str, where: str = "") -> tuple[str, ...]:
    """The names of a comma-separated option value; a usage error for an unknown one or none at all."""
    from hexnet.errors import UsageError

    names = tuple(n.strip() for n in text.split(",") if n.strip())
    bad = [n for n in names if n not in known]
    if bad or not names:
        raise UsageError(f"unknown {what} {', '.join(map(repr, bad)) or repr(text)}{where}; {choices}")
    return names


def _sampler(graph, args, kinds):
    """The scenario distribution (a function of :class:`~hexnet.testing.sampling.Choices`) for ``--gaits``, ``--clear-gaits`` and ``--terrains``, checked against the spec."""
    from hexnet.terrain import PRESETS
    from hexnet.testing.sampling import draw_scenario

    known = {g.name for g in graph.gaits} | {"free"}
    declared = f"this spec declares: {', '.join(sorted(known))}"
    gaits = _listed(args.gaits, known, "gait", declared) if args.gaits else None
    clear = _listed(args.clear_gaits, known, "gait", declared, " in --clear-gaits") if args.clear_gaits else ()
    presets = _listed(args.terrains, PRESETS, "terrain preset", f"choose from {', '.join(PRESETS)}") \
        if args.terrains else None
    if args.world == "sim2d":
        from hexnet.run import make_world
        from hexnet.terrain import make_terrain

        make_world("sim2d", graph, make_terrain("flat", size=(2.0, 1.0)))  # a clear error if it is missing

    def sampler(c):
        return draw_scenario(c, graph, faults=kinds, seconds=args.seconds, presets=presets, gaits=gaits,
                             clear_gaits=clear, max_faults=args.max_faults)
    return sampler


def _verdict(out) -> str:
    if not out.violated:
        return "no violation"
    first: dict[str, tuple[float, str]] = {}
    for t, name, text in out.violations:
        first.setdefault(name, (t, text))
    return "; ".join(f"{name} ({text}) at {t:.2f} s" for name, (t, text) in sorted(first.items(), key=lambda i: i[1][0]))
