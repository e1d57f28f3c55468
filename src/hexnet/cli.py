"""The ``hexnet`` command line. ``main(argv) -> int`` is testable without a subprocess.

Results go to stdout, diagnostics to stderr (lint's findings are its results,
so they go to stdout). Exit codes: 0 ok, 1 findings or violations, 2 input that
cannot be loaded or a usage error, 3 inconclusive (a budget ran out), 4 an
internal error (a bug: please report it). Subcommands import what they need
lazily, so ``hexnet lint`` stays fast.
"""

from __future__ import annotations

import argparse
import gc
import os
import re
import sys
from typing import Sequence

__all__ = ["main", "entry", "parse_size"]

EXIT_OK, EXIT_FINDINGS, EXIT_INPUT, EXIT_INCONCLUSIVE, EXIT_INTERNAL = 0, 1, 2, 3, 4

_SIZE = re.compile(r"\s*(\d+(?:\.\d+)?)\s*([kmg]?i?b?)?\s*\Z", re.IGNORECASE)
_SCALE = {"": 1, "b": 1, "k": 1000, "kb": 1000, "kib": 1024, "m": 1000**2, "mb": 1000**2, "mib": 1024**2,
          "g": 1000**3, "gb": 1000**3, "gib": 1024**3, "ki": 1024, "mi": 1024**2, "gi": 1024**3}


def parse_size(text: str) -> int:
    """``"10MB"`` -> 10_000_000; ``"2MiB"`` -> 2_097_152; a bare number is bytes."""
    m = _SIZE.match(text)
    if not m or m.group(2).lower() not in _SCALE:
        raise argparse.ArgumentTypeError(f"not a size: {text!r} (try 10MB, 512KiB or a number of bytes)")
    return int(float(m.group(1)) * _SCALE[m.group(2).lower()])


class _Parser(argparse.ArgumentParser):
    def error(self, message: str):  # usage errors exit 2, with the usage line, never a traceback
        self.print_usage(sys.stderr)
        self.exit(EXIT_INPUT, f"{self.prog}: error: {message}\n")


def _switch(text: str) -> tuple[float, str]:
    minute, sep, gait = text.partition(":")
    try:
        if not sep or not gait:
            raise ValueError
        return float(minute), gait.strip()
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected MIN:GAIT, e.g. 5:tripod, not {text!r}") from None


def _assignment(text: str) -> tuple[str, str, object]:
    target, sep, value = text.partition("=")
    behavior, dot, param = target.rpartition(".")
    if not sep or not dot or not behavior or not param:
        raise argparse.ArgumentTypeError(f"expected BEHAVIOR.PARAM=VALUE, e.g. free_leg.lift_height=0.15, not {text!r}")
    parsed: object = value
    try:
        parsed = float(value)
    except ValueError:
        pass
    return behavior.strip(), param.strip(), parsed


def _set_at(text: str) -> tuple[float, str, str, object]:
    minute, sep, rest = text.partition(":")
    try:
        if not sep:
            raise ValueError
        m = float(minute)
        behavior, param, value = _assignment(rest)
    except (ValueError, argparse.ArgumentTypeError):
        raise argparse.ArgumentTypeError(f"expected MIN:BEHAVIOR.PARAM=VALUE, e.g. 3:free_leg.lift_height=0.2, "
                                         f"not {text!r}") from None
    return m, behavior, param, value


def _planner_host(args, terrain):
    """The planners and operator guidance of ``hexnet run`` (None when there are none)."""
    from hexnet.planners import PLANNERS, OperatorSchedule, PlannerHost, make_planner

    names: list[str] = []
    for n in args.planner:
        for name in (PLANNERS if n == "all" else [n]):
            if name not in names:
                names.append(name)
    planners = [make_planner(n) for n in names]
    if args.set_at:
        planners.insert(0, OperatorSchedule(args.set_at))
    if not planners:
        return None
    return PlannerHost(planners, terrain, sensing_range=args.sensing_range)


def _codes(text: str) -> list[str]:
    return [c.strip().upper() for c in text.split(",") if c.strip()]


def build_parser() -> argparse.ArgumentParser:
    from hexnet import __version__

    p = _Parser(prog="hexnet", description="Formally modeled behavior networks for legged robots: "
                "lint, draw, format, model-check and run YAML behavior networks.",
                epilog="Exit codes: 0 ok, 1 findings, 2 unloadable input or usage error, 3 inconclusive, "
                       "4 internal error. Run 'hexnet COMMAND --help' for a command's options.")
    p.add_argument("--version", action="version", version=f"hexnet {__version__}")
    sub = p.add_subparsers(dest="command", metavar="COMMAND", parser_class=_Parser)

    lint = sub.add_parser("lint", help="check specs and report located diagnostics",
                          description="Check behavior-network specs: YAML traps, schema and types, names, "
                          "units, dead behaviors, inhibit cycles, gaits that lift adjacent legs or leave "
                          "the centre of gravity unsupported. Prints 'path:line:col: CODE message'.",
                          epilog="Exit 0 when clean, 1 when there are findings, 2 when a file cannot be "
                                 "loaded as YAML (or on usage errors). Codes: 'hexnet lint --explain CODE'.")
    lint.add_argument("paths", nargs="*", metavar="PATH", help="spec files to check ('-' reads standard input)")
    lint.add_argument("--format", choices=("text", "json", "github", "sarif"), default="text",
                      help="output: text (default), json (one object per line), github annotations, sarif")
    lint.add_argument("--select", type=_codes, default=[], metavar="CODES",
                      help="only report these codes or prefixes, comma-separated (e.g. E1,W203)")
    lint.add_argument("--ignore", type=_codes, default=[], metavar="CODES",
                      help="do not report these codes or prefixes")
    lint.add_argument("--explain", metavar="CODE", help="explain a diagnostic code and exit")
    lint.add_argument("--list-codes", action="store_true", help="list every diagnostic code and exit")
    lint.add_argument("--max-size", type=parse_size, default=None, metavar="SIZE",
                      help="refuse files larger than this (default 10MB)")
    lint.set_defaults(func=cmd_lint)

    schema = sub.add_parser("schema", help="print the JSON Schema of the spec language",
                            description="Print the JSON Schema of the spec language, for editors "
                            "(yaml-language-server: '# yaml-language-server: $schema=PATH').")
    schema.add_argument("-o", "--output", metavar="FILE", help="write to FILE instead of stdout")
    schema.set_defaults(func=cmd_schema)

    graph = sub.add_parser("graph", help="draw a spec's network (.dot .svg .png .pdf .mmd)",
                           description="Draw the compiled network: inhibit and exhibit links, behaviors "
                           "clustered by leg. Graphviz renders .svg/.png/.pdf when 'dot' is installed; "
                           "otherwise matplotlib does.")
    graph.add_argument("path", metavar="PATH", help="spec file")
    graph.add_argument("-o", "--output", required=True, metavar="OUT",
                       help="output file; the suffix picks the format: .dot .gv .mmd .svg .png .pdf")
    graph.add_argument("--engine", choices=("auto", "graphviz", "matplotlib"), default="auto",
                       help="renderer for .svg/.png/.pdf (default: graphviz if installed)")
    graph.set_defaults(func=cmd_graph)

    run = sub.add_parser("run", help="walk a network through terrain in a world; write trace, metrics, plots",
                         description="Run the compiled network on a world (default: the quasi-static 3D "
                         "kinematic hexapod) through generated or loaded terrain, and write DIR/trace.jsonl, "
                         "DIR/metrics.json and the plots of the paper's Figures 7, 8 and 9.",
                         epilog="Exit 0 when the run completes with no invariant violation, 1 when the monitor "
                                "recorded a violation or the robot tipped over, 2 on bad input.")
    run.add_argument("path", metavar="SPEC", help="spec file")
    run.add_argument("--world", choices=("kinematic", "sim2d"), default="kinematic", help="world (default kinematic)")
    run.add_argument("--terrain", default="rough", metavar="PRESET|FILE",
                     help="terrain preset (flat, slope, step, rough, ...) or a .npy/.npz elevation file (default rough)")
    run.add_argument("--seed", type=int, default=0, help="seed of the terrain and of message delays (default 0)")
    run.add_argument("--gait", metavar="GAIT", help="starting gait (default: raise_legs' gait parameter)")
    run.add_argument("--switch-at", action="append", default=[], metavar="MIN:GAIT", type=_switch,
                     help="switch gait at MIN simulated minutes (repeatable)")
    run.add_argument("--set", action="append", default=[], metavar="BEHAVIOR.PARAM=VALUE", type=_assignment,
                     help="override a behavior parameter, e.g. free_leg.lift_height=0.15 (repeatable)")
    run.add_argument("--set-at", action="append", default=[], metavar="MIN:BEHAVIOR.PARAM=VALUE", type=_set_at,
                     help="operator guidance: set a parameter at MIN simulated minutes, e.g. "
                          "3:free_leg.lift_height=0.2 (repeatable; paper, Fig. 11)")
    run.add_argument("--planner", action="append", default=[], metavar="NAME",
                     help="guide the behaviors with a planner: step_height, gait, posture, or all (repeatable)")
    run.add_argument("--sensing-range", type=float, default=1.5, metavar="M",
                     help="how far ahead of the body (m) planners see the elevation grid (default 1.5)")
    run.add_argument("--minutes", type=float, default=10.0, help="simulated minutes (default 10)")
    run.add_argument("--control-hz", type=float, default=20.0, help="control rate in Hz (default 20)")
    run.add_argument("--mode", choices=("async", "sync"), default="async",
                     help="message delivery: async with seeded delays (default) or sync")
    run.add_argument("--out", default="out/run", metavar="DIR", help="output directory (default out/run)")
    run.add_argument("--crumble-rate", type=float, default=0.0, metavar="PER_MIN",
                     help="inject crumbling footholds: expected number per supporting leg per minute (default 0)")
    run.add_argument("--no-plots", action="store_true", help="write trace and metrics only")
    run.add_argument("--view", action="store_true", help="watch the walk in a live window (--world sim2d, needs a display)")
    run.add_argument("--video", metavar="OUT.mp4|OUT.gif",
                     help="record the walk (--world sim2d): .mp4 needs ffmpeg, .gif needs pillow")
    run.set_defaults(func=cmd_run)

    rep = sub.add_parser("reproduce", help="regenerate the paper's evidence on seeded terrains; write a report",
                         description="Run the paper's experiments on seeded Moore terrains: (a) the blind wave walk, "
                         "(b) gait switching, (c) the same terrains with and without planners, (d) Dante II, (e) "
                         "crawl and tetrapod gaits; write DIR/report.md, DIR/report.html (figures, paper versus "
                         "ours) and DIR/results.json.",
                         epilog="Exit 0 when every target is met, 1 when one is missed (the report says which), "
                                "2 on bad input.")
    rep.add_argument("--quick", action="store_true", help="3 seeds and short walks (a smoke test, minutes not hours)")
    rep.add_argument("--seeds", type=int, default=None, metavar="N",
                     help="terrain seeds 1..N for (c) (default 10, or 3 with --quick)")
    rep.add_argument("--out", default="out/reproduce", metavar="DIR", help="output directory (default out/reproduce)")
    rep.add_argument("--workers", type=int, default=None, metavar="N",
                     help="walk in N local processes (default 1); with --scheduler local, the cluster's size")
    rep.add_argument("--scheduler", metavar="ADDRESS|local",
                     help="walk on the Dask cluster at ADDRESS (e.g. tcp://host:8786), or on a new local one of "
                          "--workers processes ('local'); needs pip install 'hexnet[dask]'. Same results.json as "
                          "without it (outside timing); figures come back to DIR. See docs/scale-out.md")
    rep.add_argument("--spec", default=None, metavar="PATH",
                     help="hexapod spec (default: the shipped spec/hexapod.yaml, from any directory)")
    rep.add_argument("--dante", default=None, metavar="PATH",
                     help="Dante II spec (default: the shipped spec/dante2.yaml, from any directory)")
    rep.set_defaults(func=cmd_reproduce)

    terrain = sub.add_parser("terrain", help="generate a terrain (Moore's rock model) and write it",
                             description="Generate terrain and write DIR/rocks.json, DIR/elevation.npy (with its "
                             "cell size and origin in elevation.json) and DIR/terrain.png.")
    terrain.add_argument("--preset", default="rough", help="flat, slope, step, rough, ... (default rough)")
    terrain.add_argument("--seed", type=int, default=0, help="random seed (default 0)")
    terrain.add_argument("--size", default="6x3", metavar="WxL", help="extent in metres, along x by y (default 6x3)")
    terrain.add_argument("--out", default="out/terrain", metavar="DIR", help="output directory (default out/terrain)")
    terrain.set_defaults(func=cmd_terrain)

    fmt = sub.add_parser("fmt", help="print a spec in canonical form",
                         description="Print the spec in canonical YAML: every default explicit, values in "
                         "SI units. The result loads back to an identical network. Comments are NOT kept.")
    fmt.add_argument("path", metavar="PATH", help="spec file")
    group = fmt.add_mutually_exclusive_group()
    group.add_argument("--check", action="store_true", help="exit 1 if the file is not in canonical form")
    group.add_argument("-o", "--output", metavar="FILE", help="write to FILE instead of stdout")
    fmt.set_defaults(func=cmd_fmt)

    check = sub.add_parser(
        "check", help="model-check a network: safety, deadlock, bump response, liveness, gaits",
        description="Explore every state of the network under asynchronous message delivery (breadth-first) "
        "and check its properties: the spec's invariants and the built-ins (adjacent legs never both free, "
        "free/contact exclusive, CoG inside the support polygon, no leg recovered twice in a row, no deadlock, "
        "bounded FIFOs, bump response, every leg recovers, gait cycles, gait switching). A violation prints "
        "the shortest sequence of events that reaches it, with the YAML location of every link involved, "
        "and its suspects: links whose `when` was false at the decisive step and link templates that leave "
        "out a leg the violation involves.",
        epilog="A spec with lint errors is not checked: lint's findings are printed (exit 2). --timeout and "
               "--max-memory bound the whole check (building the model, the search, the report). "
               "Exit codes: 0 every property holds, 1 some property is violated, 2 the spec cannot be loaded, "
               "has lint errors, or a usage error, 3 inconclusive (a budget ran out: what was covered is "
               "reported), 130/143 stopped by SIGINT/SIGTERM (the search processes with it).")
    check.add_argument("path", help="the spec file")
    check.add_argument("--mode", choices=["async", "sync"], default="async",
                       help="message delivery: async (a send and its delivery are separate events; default) "
                            "or sync (delivered within the step)")
    check.add_argument("--property", action="append", default=[], metavar="NAME",
                       help="check only this property (repeatable); --list-properties names them")
    check.add_argument("--list-properties", action="store_true", help="list the properties of the spec and exit")
    check.add_argument("--max-delay", default=None, metavar="K",
                       help="world events a message in flight may be overtaken by: a number, or 'unbounded' "
                            "(default: the spec's messages.max_delay)")
    check.add_argument("--gait", action="append", default=[], metavar="NAME",
                       help="search only this gait, from its start (repeatable; default: every declared gait and "
                            "the free gait, each, and switching among them)")
    check.add_argument("--environment", default="bump,slip", metavar="LIST",
                       help="environment events to explore: any of bump, slip (slip and crumble), "
                            "'none', and 'unguarded' to allow slips beside lifted legs (default: bump,slip)")
    check.add_argument("--first-violation", action="store_true",
                       help="stop at the first violation found (still a shortest one); other properties "
                            "are then not decided")
    check.add_argument("--no-reduce", action="store_true",
                       help="explore without slicing, merged slip/crumble, the late gait choice and symmetry "
                            "(to compare: the verdicts must be the same)")
    check.add_argument("--max-states", type=int, default=None, metavar="N", help="stop after N states (exit 3)")
    check.add_argument("--max-memory", type=parse_size, default=None, metavar="SIZE",
                       help="stop when the check holds this much memory, e.g. 500MB (exit 3)")
    check.add_argument("--timeout", type=float, default=None, metavar="S",
                       help="stop after S seconds, model building included (exit 3)")
    check.add_argument("--max-depth", type=int, default=None, metavar="D", help="stop at depth D (exit 3)")
    check.add_argument("--format", choices=["text", "json"], default="text", help="output format (default text)")
    check.add_argument("--backend", choices=["native", "spin"], default="native",
                       help="native (default) or spin (exports Promela and runs Debian's spin, one model per gait "
                            "searched, the same gaits as native; what SPIN does not decide, every-leg-recovers "
                            "and the gait properties, is 'not checked': exit 3)")
    check.add_argument("--trace-out", metavar="FILE",
                       help="save the first counterexample as JSON (replay it with 'hexnet replay FILE')")
    check.add_argument("--trace-plot", metavar="FILE", help="draw the first counterexample as a basogram (.png/.svg)")
    check.set_defaults(func=cmd_check)

    replay = sub.add_parser("replay", help="replay a saved counterexample and show that it still fails",
                            description="Replay a counterexample saved by 'hexnet check --trace-out' against "
                            "the spec it names (or --spec), event by event, and report the violation it reaches.",
                            epilog="Exit codes: 0 the trace replays and reaches no violation, 1 it reproduces "
                                   "a violation, 2 the trace or spec cannot be loaded or an event is impossible, "
                                   "3 with --world: the world never made one of the events happen.\n\n"
                                   "Example: hexnet replay out/cex.json --world kinematic --out out/cex-world",
                            formatter_class=argparse.RawDescriptionHelpFormatter)
    replay.add_argument("trace", help="a counterexample JSON file")
    replay.add_argument("--spec", help="the spec to replay against (default: the one recorded in the trace)")
    replay.add_argument("--world", choices=["kinematic", "sim2d"], default=None,
                        help="also play the trace on a simulated robot: deliveries in the trace's order, "
                             "percepts when the world's sensors confirm them, slips as crumbling footholds")
    replay.add_argument("--terrain", default="flat", metavar="PRESET|FILE",
                        help="terrain for --world (default flat)")
    replay.add_argument("--seed", type=int, default=0, help="terrain seed for --world (default 0)")
    replay.add_argument("--settle", type=float, default=2.0, metavar="S",
                        help="seconds the world runs on after the last event (default 2)")
    replay.add_argument("--out", default=None, metavar="DIR",
                        help="where --world writes trace.jsonl, metrics.json and plots (default: TRACE's name + '-world')")
    replay.add_argument("--no-plots", action="store_true", help="with --world: skip the PNG plots")
    replay.set_defaults(func=cmd_replay)

    export = sub.add_parser("export", help="export a network's model (promela for SPIN)",
                            description="Write the network as a model for another tool. 'promela' writes a "
                            "Promela model equivalent to the native checker's (geometry as precomputed "
                            "tables of stable support sets, so at most 14 legs).",
                            epilog="Exit 0 written, 2 the spec cannot be loaded, has lint errors (printed), or is "
                                   "outside what the export covers.")
    export.add_argument("format", choices=["promela"], help="the model language")
    export.add_argument("path", help="the spec file")
    export.add_argument("-o", "--output", help="output file (default: stdout)")
    export.add_argument("--max-delay", default=None, metavar="K",
                        help="world events a message in flight may be overtaken by: a number, or 'unbounded' "
                             "(default: the spec's messages.max_delay), as for check")
    export.add_argument("--gait", default=None, metavar="NAME",
                        help="the gait raise_legs starts and stays in: a declared gait or 'free' (default: the "
                             "spec's, raise_legs' gait parameter); one gait per model, no switching "
                             "(check --backend spin searches one model per gait)")
    export.set_defaults(func=cmd_export)

    from hexnet.testing.fuzzcmd import add_parser as add_fuzz  # light: the campaign loads when it runs

    add_fuzz(sub)
    return p


def _load_or_report(path: str):
    """Load and compile a spec, or print its diagnostics; returns (graph, exit code)."""
    from hexnet.compiler import compile as compile_spec
    from hexnet.diagnostics import LOAD_CODES, Severity
    from hexnet.errors import SpecError
    from hexnet.spec import check

    spec, diags = check(path)
    errors = [d for d in diags if d.severity is Severity.ERROR]
    if spec is None or errors:
        for d in sorted(errors or diags, key=lambda d: d.sort_key()):
            print(d.format(), file=sys.stderr)
        return None, EXIT_INPUT if any(d.code in LOAD_CODES for d in diags) or spec is None else EXIT_FINDINGS
    try:
        return compile_spec(spec), EXIT_OK
    except SpecError as exc:
        for d in exc.diagnostics:
            print(d.format(), file=sys.stderr)
        return None, EXIT_FINDINGS


def cmd_lint(args) -> int:
    from hexnet.diagnostics import CODES, explain
    from hexnet.lint import exit_code, lint_path, select
    from hexnet.report import format_diagnostics
    from hexnet.spec import Limits

    if args.explain:
        code = args.explain.upper()
        if code not in CODES:
            print(f"hexnet lint: unknown code {args.explain!r}; 'hexnet lint --list-codes' lists them", file=sys.stderr)
            return EXIT_INPUT
        sys.stdout.write(explain(code))
        return EXIT_OK
    if args.list_codes:
        for c in CODES.values():
            print(f"{c.code}  {c.severity.value:<7}  {c.title}")
        return EXIT_OK
    if not args.paths:
        print("hexnet lint: give at least one spec file (or --explain CODE)", file=sys.stderr)
        return EXIT_INPUT
    unknown = [c for c in args.select + args.ignore if not any(k.startswith(c) for k in CODES)]
    if unknown:
        print(f"hexnet lint: no diagnostic code matches {', '.join(unknown)}", file=sys.stderr)
        return EXIT_INPUT
    limits = Limits(max_size=args.max_size) if args.max_size is not None else Limits()
    results = [lint_path(p, limits) for p in args.paths]
    shown = select((d for r in results for d in r.diagnostics), args.select, args.ignore)
    from hexnet import __version__

    sys.stdout.write(format_diagnostics(shown, args.format, __version__))
    return exit_code(results, shown)


def _emit(text: str, output: str | None) -> None:
    """Write a command's result to ``output``, or to stdout when it is None."""
    if output:
        with open(output, "w", encoding="utf-8") as fh:
            fh.write(text)
    else:
        sys.stdout.write(text)


def cmd_schema(args) -> int:
    from hexnet.spec import schema_text

    _emit(schema_text(), args.output)
    return EXIT_OK


def cmd_graph(args) -> int:
    from hexnet.errors import UsageError

    graph, code = _load_or_report(args.path)
    if graph is None:
        return code
    from hexnet.render import render

    try:
        engine = render(graph, args.output, engine=args.engine)
    except UsageError as exc:
        print(f"hexnet graph: {exc}", file=sys.stderr)
        return EXIT_INPUT
    print(f"wrote {args.output} ({engine})", file=sys.stderr)
    return EXIT_OK


def cmd_fmt(args) -> int:
    graph, code = _load_or_report(args.path)
    if graph is None:
        return code
    text = graph.spec.dump()
    if args.check:
        with open(args.path, encoding="utf-8") as fh:
            same = fh.read() == text
        if not same:
            print(f"{args.path}: not in canonical form (run 'hexnet fmt {args.path}')", file=sys.stderr)
        return EXIT_OK if same else EXIT_FINDINGS
    _emit(text, args.output)
    return EXIT_OK


def _terrain_for(spec_text: str, seed: int, length: float):
    from hexnet.terrain import PRESETS, load_terrain, make_terrain

    if os.path.splitext(spec_text)[1].lower() in (".npy", ".npz") or os.path.exists(spec_text):
        return load_terrain(spec_text)
    if spec_text not in PRESETS:
        from hexnet.errors import UsageError

        raise UsageError(f"unknown terrain {spec_text!r}: a preset ({', '.join(PRESETS)}) or a .npy/.npz file")
    return make_terrain(spec_text, seed=seed, size=(length, 3.0))


def cmd_run(args) -> int:
    from hexnet.errors import UsageError

    graph, code = _load_or_report(args.path)
    if graph is None:
        return code
    from hexnet.run import make_world, progress_bar, simulate, write_outputs
    from hexnet.semantics import Mode

    try:
        # Long enough for a brisk walk (about 1 m/min) plus the start and a margin.
        length = max(6.0, 2.0 + 1.5 * args.minutes)
        terrain = _terrain_for(args.terrain, args.seed, length)
        world = make_world(args.world, graph, terrain)
        recorder = _watch(world, args)
        host = _planner_host(args, terrain)
        result = simulate(graph, world, minutes=args.minutes, gait=args.gait, switches=args.switch_at,
                          control_hz=args.control_hz, seed=args.seed, mode=Mode(args.mode), sets=args.set,
                          crumble_rate=args.crumble_rate, planners=host,
                          progress=progress_bar(),
                          meta={"spec": graph.spec.name, "terrain": args.terrain, "seed": args.seed,
                                "world": args.world, "mode": args.mode, "gait": args.gait,
                                "switches": [list(s) for s in args.switch_at],
                                **({"planners": args.planner, "set_at": [list(a) for a in args.set_at]}
                                   if host is not None else {})})
        # The walk's records (tens of thousands of ticks) live until the process exits: moved out of
        # the collector's sight, so the collections that writing them out triggers do not scan them again.
        gc.freeze()
        written = write_outputs(result, args.out, terrain=terrain, plots=not args.no_plots)
        if recorder is not None:
            written.append(recorder.close())
    except UsageError as exc:
        print(f"hexnet run: {exc}", file=sys.stderr)
        return EXIT_INPUT
    m = result.metrics
    print(f"walked {m['distance_m']:.2f} m in {m['sim_minutes']:.1f} min ({m['speed_m_per_min']:.3f} m/min), "
          f"{m['bumps']} bumps, min margin {m['min_stability_margin_m']:.3f} m, "
          f"{len(m['violations'])} violations{', TIPPED OVER' if m['tipped_over'] else ''}")
    for name, p in m.get("planning", {}).get("planners", {}).items():
        print(f"planner {name}: {p['decisions']} decisions in {p['calls']} calls"
              + (f", retired ({p['retired']})" if p["retired"] else ""))
    print(f"wrote {', '.join(str(p) for p in written)}", file=sys.stderr)
    return EXIT_FINDINGS if m["violations"] or m["tipped_over"] else EXIT_OK


def _watch(world, args):
    """Attach ``--view`` and ``--video`` to a sim2d world; the video recorder (to close), or None."""
    from hexnet.errors import UsageError

    if not (args.view or args.video):
        return None
    if args.world != "sim2d":
        raise UsageError("--view and --video show the sim2d world: add --world sim2d")
    from sim2d.view import LiveView, VideoRecorder

    if args.view:
        LiveView(world)
    return VideoRecorder(world, args.video) if args.video else None


def cmd_reproduce(args) -> int:
    from hexnet.errors import UsageError
    from hexnet.reproduce import reproduce
    from hexnet.run import progress_bar

    n = args.seeds if args.seeds is not None else (3 if args.quick else 10)
    if n < 1:
        print("hexnet reproduce: --seeds must be at least 1", file=sys.stderr)
        return EXIT_INPUT
    if args.scheduler not in (None, "local") and args.workers is not None:
        print(f"hexnet reproduce: --workers sizes a local pool or --scheduler local; the cluster at "
              f"{args.scheduler} has its own workers", file=sys.stderr)
        return EXIT_INPUT
    # How the walks are spread (--workers, --scheduler) is left out: it does not change results.json.
    command = "hexnet reproduce" + (" --quick" if args.quick else "") + \
        (f" --seeds {args.seeds}" if args.seeds is not None else "")
    try:
        res = reproduce(args.out, seeds=list(range(1, n + 1)), quick=args.quick,
                        workers=1 if args.workers is None else args.workers, spec=args.spec, dante=args.dante,
                        progress=progress_bar(), command=command, scheduler=args.scheduler)
    except UsageError as exc:
        print(f"hexnet reproduce: {exc}", file=sys.stderr)
        return EXIT_INPUT
    print(f"speed without planning {res['speed_without_planning_m_per_min']:.3f} m/min, with "
          f"{res['speed_with_planning_m_per_min']:.3f} m/min (ratio {res['speed_ratio']:.2f}; paper 0.23, 0.47, 2.04); "
          f"bumps/m {res['bumps_per_m_without']:.3f} -> {res['bumps_per_m_with']:.3f}; "
          f"{res['violations']} violations, {res['tip_overs']} tip-overs; seeds {n}")
    missed = [k for k, v in res["targets"].items() if not v["met"]]
    if missed:
        print(f"targets missed: {', '.join(missed)}")
    print(f"report: {os.path.join(args.out, 'report.md')} (and report.html, results.json)")
    return EXIT_FINDINGS if missed else EXIT_OK


def cmd_terrain(args) -> int:
    from hexnet.errors import UsageError
    from hexnet.terrain import make_terrain, parse_size, write_terrain

    try:
        size = parse_size(args.size)
        terrain = make_terrain(args.preset, seed=args.seed, size=size)
        written = write_terrain(terrain, args.out)
    except UsageError as exc:
        print(f"hexnet terrain: {exc}", file=sys.stderr)
        return EXIT_INPUT
    print(f"{len(terrain.rocks)} rocks on {size[0]:g} x {size[1]:g} m; wrote {', '.join(str(p) for p in written)}")
    return EXIT_OK


_DONE = {"check": "checked", "export": "exported", "replay": "replayed"}


def _load_for_check(path: str, command: str = "check"):
    """Load and compile a spec for checking, or print its lint errors (as lint does) and return None.

    No verdict on an invalid spec: whatever ``hexnet lint`` reports as an error (a value out of range,
    a misspelt link the loader dropped, a section of the wrong shape, a duplicate key, a gait lifting
    adjacent legs) is refused here, before anything is built.
    """
    from hexnet.compiler import compile as compile_spec
    from hexnet.diagnostics import Severity
    from hexnet.errors import SpecError
    from hexnet.lint import load_linted

    spec, result = load_linted(path)
    errors = [d for d in result.diagnostics if d.severity is Severity.ERROR]
    if spec is not None and not errors:
        try:
            return compile_spec(spec)
        except SpecError as exc:  # lint expands the links as the compiler does: not expected, but never a verdict
            errors = list(exc.diagnostics)
    for d in errors:
        print(d.format(), file=sys.stderr)
    print(f"hexnet {command}: {result.path}: {len(errors)} lint error{'s' if len(errors) != 1 else ''}; "
          f"nothing was {_DONE.get(command, 'done')} ('hexnet lint {result.path}' shows every finding)",
          file=sys.stderr)
    return None


def _check_options(args):
    from hexnet.semantics import Mode
    from verify.check import Options
    from verify.search import Budget

    delay = _max_delay(args.max_delay)
    words = {w.strip() for w in args.environment.split(",") if w.strip()}
    bad = words - {"bump", "slip", "crumble", "none", "unguarded"}
    if bad:
        raise _UsageExit(f"--environment: unknown event {sorted(bad)[0]!r} (use bump, slip, none, unguarded)")
    env = _environment(words)
    for name in ("max_states", "max_depth"):
        value = getattr(args, name)
        if value is not None and value < 1:
            raise _UsageExit(f"--{name.replace('_', '-')} must be at least 1")
    if args.timeout is not None and not (0 < args.timeout < float("inf")):
        raise _UsageExit(f"--timeout must be a positive number of seconds, not {args.timeout:g}")
    if args.max_memory is not None and args.max_memory < 1:
        raise _UsageExit("--max-memory must be at least 1 byte")
    budget = Budget(args.max_states, args.max_memory, args.timeout, args.max_depth)
    return Options(Mode(args.mode), tuple(args.property), budget, env, delay,
                   first_violation=args.first_violation, reduce=not args.no_reduce, gaits=tuple(args.gait))


def _max_delay(value: str | None) -> object:
    """``--max-delay``: "spec" (not given), None (unbounded) or a non-negative int."""
    if value is None:
        return "spec"
    text = value.strip()
    if text == "unbounded":
        return None
    if re.fullmatch(r"[0-9]+", text) and int(text) <= _MAX_DELAY:
        return int(text)
    raise _UsageExit(f"--max-delay must be a whole number of world events from 0 to {_MAX_DELAY}, "
                     f"or 'unbounded', not {value!r}")


def _environment(words: set[str]):
    """The checker's environment from ``--environment`` words (bump, slip/crumble, unguarded)."""
    from verify.model import Environment

    return Environment(bumps="bump" in words, slips=bool(words & {"slip", "crumble"}),
                       guarded_slips="unguarded" not in words)


class _UsageExit(Exception):
    pass


_MAX_DELAY = 64  # as messages.max_delay in a spec


def _check_property_names(graph, wanted) -> None:
    """Unknown ``--property`` names are a usage error, said before anything is searched."""
    from hexnet.errors import did_you_mean
    from verify.check import property_names

    known = property_names(graph)
    for name in wanted:
        if name not in known:
            hint = did_you_mean(name, known)
            raise _UsageExit(f"unknown property {name!r}" + (f"; {hint}" if hint else "")
                             + " ('--list-properties' names them)")


class _Signalled(BaseException):
    """SIGINT or SIGTERM reached ``hexnet check``: its search processes are stopped on the way out."""

    def __init__(self, signum: int):
        super().__init__(signum)
        self.signum = signum


def _on_signal(signum, frame) -> None:
    import signal

    for sig in (signal.SIGINT, signal.SIGTERM):  # a second Ctrl-C while stopping never prints a traceback
        signal.signal(sig, signal.SIG_IGN)
    raise _Signalled(signum)


def cmd_check(args) -> int:
    """``hexnet check``; SIGINT and SIGTERM stop the search's processes and exit 130 or 143."""
    import signal

    before = {sig: signal.signal(sig, _on_signal) for sig in (signal.SIGINT, signal.SIGTERM)}
    try:
        code = _cmd_check(args)
    except _Signalled:
        raise  # the handlers stay ignored: the process is on its way out
    except BaseException:
        for sig, handler in before.items():
            signal.signal(sig, handler)
        raise
    for sig, handler in before.items():
        signal.signal(sig, handler)
    return code


def _cmd_check(args) -> int:
    import json

    graph = _load_for_check(args.path)
    if graph is None:
        return EXIT_INPUT
    from hexnet.errors import SettleError, UsageError
    from hexnet.processes import ChildDied, start_in_child
    from verify.check import check, property_names
    from verify.report import format_verdict

    if args.list_properties:
        for name, doc in property_names(graph).items():
            print(f"{name:<26} {doc}")
        return EXIT_OK
    try:
        options = _check_options(args)
        _check_property_names(graph, options.properties)
        if args.backend == "spin":
            from verify.spin import check_spin

            verdict = start_in_child(check_spin, graph, options)()
        else:
            verdict = start_in_child(check, graph, options)()
    except (_UsageExit, UsageError) as exc:
        print(f"hexnet check: {exc}", file=sys.stderr)
        return EXIT_INPUT
    except SettleError as exc:
        print(f"hexnet check: {args.path}: in {args.mode} mode {exc}, so it has no start state to check"
              + ("; --mode async delivers each message as its own event" if args.mode == "sync" else ""),
              file=sys.stderr)
        return EXIT_INPUT
    except ChildDied as exc:
        print(f"hexnet check: the search process {exc}; nothing was decided. Give it a budget "
              "(--max-memory, --max-states, --timeout) to get a partial report instead", file=sys.stderr)
        return EXIT_INCONCLUSIVE
    except MemoryError:  # raised in the child outside the search itself (which reports it), handed over
        print("hexnet check: the search process ran out of memory before it could report; nothing was "
              "decided. Give it a budget (--max-memory, --max-states, --timeout) to get a partial report "
              "instead", file=sys.stderr)
        return EXIT_INCONCLUSIVE
    if args.format == "json":
        sys.stdout.write(json.dumps(verdict.to_json(), indent=2, sort_keys=True) + "\n")
    else:
        sys.stdout.write(format_verdict(verdict, args.path))
    cex = next((p.counterexample for p in verdict.properties if p.counterexample is not None), None)
    if cex is not None and (args.trace_out or args.trace_plot):
        if args.trace_out:
            from verify.counterexample import dumps

            meta = {"spec": os.path.abspath(args.path), "mode": verdict.mode, "max_delay": verdict.max_delay,
                    "environment": args.environment}
            if cex.prop == "gait-switching":  # found with raise_legs switched among the searched gaits
                meta["switch_among"] = verdict.extra.get("gaits_searched", [])
            with open(args.trace_out, "w", encoding="utf-8") as fh:
                fh.write(dumps(cex, meta))
            print(f"hexnet check: counterexample saved to {args.trace_out}", file=sys.stderr)
        if args.trace_plot:
            from verify.plot import plot_counterexample

            plot_counterexample(cex, graph, args.trace_plot)
            print(f"hexnet check: counterexample drawn in {args.trace_plot}", file=sys.stderr)
    return verdict.exit_code


def cmd_replay(args) -> int:
    import json

    from hexnet.errors import UsageError

    try:
        with open(args.trace, encoding="utf-8") as fh:
            data = json.load(fh)
    except json.JSONDecodeError as exc:
        print(f"{args.trace}:{exc.lineno}:{exc.colno}: not a counterexample: {exc.msg}", file=sys.stderr)
        return EXIT_INPUT
    if not isinstance(data, dict) or "events" not in data:
        print(f"{args.trace}: not a counterexample (no 'events')", file=sys.stderr)
        return EXIT_INPUT
    spec_path = args.spec or data.get("spec")
    if not spec_path:
        print(f"{args.trace}: names no spec; give --spec PATH", file=sys.stderr)
        return EXIT_INPUT
    graph = _load_for_check(spec_path, "replay")
    if graph is None:
        return EXIT_INPUT
    from hexnet.semantics import Mode
    from verify.counterexample import replay
    from verify.model import Model

    env = _environment(set(str(data.get("environment", "bump,slip")).split(",")))
    try:
        model = Model(graph, Mode(data.get("mode", "async")), environment=env,
                      max_delay=data.get("max_delay", "spec"), gait=data.get("gait"),
                      gaits=data.get("switch_among", ()))
        cex, violated = replay(model, data)
    except (UsageError, ValueError) as exc:
        print(f"hexnet replay: {args.trace}: {exc}", file=sys.stderr)
        return EXIT_INPUT
    print(cex.format())
    if args.world:
        code = _replay_world(args, model, cex, violated)
        if code is not None:
            return code
    if violated:
        print(f"replayed {len(cex.steps)} events: the last state violates {', '.join(violated)}")
        return EXIT_FINDINGS
    if cex.loop_start is not None:
        print(f"replayed {len(cex.steps)} events: the loop from event {cex.loop_start} repeats without "
              "recovering the leg")
        return EXIT_FINDINGS
    print(f"replayed {len(cex.steps)} events: no invariant is violated at the end")
    return EXIT_OK


def _replay_world(args, model, cex, violated: list[str]) -> int | None:
    """Play the trace in ``--world``; an exit code if that decides it (3: the world got stuck)."""
    from hexnet.errors import UsageError
    from hexnet.run import make_world, write_outputs
    from verify.world_replay import replay_in_world

    events = [st.event for st in cex.steps]
    out = args.out or os.path.splitext(args.trace)[0] + "-world"
    try:
        terrain = _terrain_for(args.terrain, args.seed, 6.0)
        world = make_world(args.world, model.graph, terrain)
        played = replay_in_world(model, events, world, settle_s=args.settle,
                                 meta={"spec": model.graph.spec.name, "trace": os.path.basename(args.trace),
                                       "world": args.world, "terrain": args.terrain, "seed": args.seed})
        written = write_outputs(played.result, out, terrain=terrain, plots=not args.no_plots)
    except UsageError as exc:
        print(f"hexnet replay: {exc}", file=sys.stderr)
        return EXIT_INPUT
    m = played.result.metrics
    print(f"\nin the {args.world} world ({args.terrain} terrain): {m['events_replayed']} of {m['events']} events "
          f"in {m['sim_seconds']:.2f} s simulated")
    for n, t, how in played.confirmed:
        print(f"  {n:3d}. at {t:6.2f} s  {cex.steps[n - 1].text}: {how}")
    print(f"wrote {', '.join(str(p) for p in written)}", file=sys.stderr)
    if played.stuck:
        n, text = played.stuck
        print(f"the world never made event {n} ({text}) happen: the replay is inconclusive")
        return EXIT_INCONCLUSIVE
    seen = played.violated
    for r in played.result.records:
        print(f"  the runtime monitor flags {r.name} ({r.text}) at {r.t:.2f} s, margin {r.margin:.3f} m")
    if m["tipped_over"]:
        print("  the robot tipped over")
    wanted = [v for v in violated if v in {c.name for c in model.inv.compiled}]
    if wanted and all(v in seen for v in wanted):
        print(f"the world reproduces the violation of {', '.join(wanted)}")
    elif wanted:
        print(f"the world did not reproduce {', '.join(v for v in wanted if v not in seen)} "
              "(the model's abstract state violates it; the robot's sensors did not show it)")
    return None


def cmd_export(args) -> int:
    graph = _load_for_check(args.path, "export")
    if graph is None:
        return EXIT_INPUT
    from hexnet.errors import UsageError
    from verify.check import Options
    from verify.promela import export_promela

    try:
        text = export_promela(graph, Options(max_delay=_max_delay(args.max_delay)), gait=args.gait)
    except (_UsageExit, UsageError) as exc:  # what the export does not cover (too many legs, say): never exit 4
        print(f"hexnet export: {args.path}: {exc}", file=sys.stderr)
        return EXIT_INPUT
    _emit(text, args.output)
    return EXIT_OK


def main(argv: Sequence[str] | None = None) -> int:
    """Run the CLI with ``argv`` (default ``sys.argv[1:]``); returns the exit code."""
    parser = build_parser()
    try:
        args = parser.parse_args(argv)
    except SystemExit as exc:  # --help, --version and usage errors
        return int(exc.code or 0)
    if not getattr(args, "func", None):
        parser.print_help(sys.stderr)
        return EXIT_INPUT
    try:
        return args.func(args)
    except KeyboardInterrupt:
        print("hexnet: interrupted", file=sys.stderr)
        return 130
    except _Signalled as exc:  # hexnet check: its search processes are stopped already
        import signal

        print(f"hexnet: {'interrupted' if exc.signum == signal.SIGINT else 'terminated'}", file=sys.stderr)
        return 128 + exc.signum
    except BrokenPipeError:
        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, sys.stdout.fileno())
        return EXIT_OK
    except OSError as exc:
        print(f"hexnet: {exc.filename or ''}: {exc.strerror or exc}", file=sys.stderr)
        return EXIT_INPUT
    except Exception as exc:  # a bug in hexnet, never the user's fault: say so briefly
        if os.environ.get("HEXNET_DEBUG"):
            raise
        print(f"hexnet: internal error: {type(exc).__name__}: {exc} "
              "(set HEXNET_DEBUG=1 for a traceback, and please report it)", file=sys.stderr)
        return EXIT_INTERNAL


def entry() -> None:
    """Console-script entry point."""
    sys.exit(main())


if __name__ == "__main__":  # pragma: no cover
    entry()
