"""``check --backend spin``: the properties the Promela export covers, decided by SPIN on that model.

Every property the native checker would report is reported, in its order: the invariants,
``no-deadlock``, ``bounded-fifo`` and ``bump-response`` decided by SPIN; ``every-leg-recovers``,
``gait-cycles`` and ``gait-switching``, which the export does not cover, as :class:`NotChecked`
(``holds`` None, with a reason), so the verdict is then at best "inconclusive" (exit 3), never "holds".

Gaits: the native checker's (``verify.check.selected_gaits`` of ``Options.gaits``: every declared gait and
the free gait by default). Each is exported as its own model, started in that gait (raise_legs' initial
memory is ``Model(graph, gait=g).initial()``'s) and staying in it, and searched by its own pan; per property
the verdicts combine as natively (violated in any gait, with the shortest trail among them; else not decided
in any; else holds) and are reported per gait (``PropertyResult.gaits``, ``coverage.gaits``). Switching
among the gaits is not in the export: ``gait-switching`` is not checked.

Per gait, the model (:mod:`verify.promela`) is compiled and searched exhaustively (depth
first; ``spin -o2`` keeps write-only variables and the model is one process, so
its stored states are exactly the native checker's without symmetry reduction,
plus SPIN's start state, whichever properties are selected). ``pan -c0 -e`` keeps
searching after an error and writes a trail per violated property; each trail is
replayed with ``spin -t`` and its ``HX`` event markers are rebuilt into a native
:class:`~verify.counterexample.Counterexample`. That search is depth first, so its
trails are valid but not shortest; each violated property then gets a shortest one
(the native backend's are breadth-first shortest) from a second pan, compiled with
``-DREACH`` from a model asserting that property alone in every state, run with
``pan -i`` (iterative shortening: after each error the depth bound drops below it,
and REACH re-explores a state met again at a smaller depth, so the last trail is a
shortest one) within the depth of the first trail. That costs one more compile per
violated property. (``-DBFS`` would give shortest trails in one search, but it
refuses the model's ``hidden`` scratch variables and report flags.) With
``first_violation`` the trail is left as found (named in ``not_shortest``):
shortening searches all of the space below its depth, which on an unbounded-delay
model is the very search ``first_violation`` is there to avoid.

Budgets: ``timeout`` bounds the whole run over every gait (then every undecided property is
``None``, and the gaits not reached are named); ``max_memory`` becomes each pan's ``-DMEMLIM``;
``max_depth`` its ``-m``;
``max_states`` has no pan equivalent and is ignored.
"""

from __future__ import annotations

import dataclasses
import os
import re
import resource
import shutil
import subprocess
import tempfile
import time
from dataclasses import dataclass, field

from hexnet.errors import SemanticsError, UsageError
from hexnet.graph import NetGraph
from verify.check import Options, PropertyResult, Verdict, _combine, gaits_assumption, overall, plan
from verify.counterexample import build
from verify.promela import PromelaModel, parse_trail, translate

__all__ = ["check_spin", "SpinVerdict", "NotChecked", "NOT_CHECKED", "SPIN_FLAGS", "GCC_FLAGS", "PAN_FLAGS"]

NOT_CHECKED = {
    "every-leg-recovers": "liveness under the native checker's fairness (weak fairness per event class, the "
                          "environment finitely often between two gait steps) is not in the Promela export: "
                          "pan -f's weak fairness is per process, and the model is one process",
    "gait-cycles": "the gait order property is not in the Promela export",
    "gait-switching": "gait switching (the operator's set_gait events) is not in the Promela export",
}
"""Why SPIN does not decide these: each is reported as not checked (``holds`` None), never as holding."""
_LATE = ("every-leg-recovers", "gait-cycles", "gait-switching")  # verify.check reports these last, in this order

SPIN_FLAGS = ("-a", "-o2")
"""Generate pan.c; ``-o2``: keep write-only variables in the state vector (SPIN hides them by default, which
merges states the native checker keeps apart, e.g. raise_legs' previous group when no-leg-recovered-twice is not
asked for), so SPIN stores exactly the native checker's states plus its own start state."""
GCC_FLAGS = ("-O1", "-w", "-DSAFETY", "-DNOREDUCE", "-DNOFAIR")
"""Safety only; no partial-order reduction: the model is one process (init), so SPIN's reduction, which prunes
interleavings of processes, has nothing to prune; NOREDUCE keeps the counts exact and skips its bookkeeping."""
PAN_FLAGS = ("-c0", "-e", "-E", "-n", "-w22")
"""Do not stop at an error and write a trail for each (the model reports each property once, so one trail per
violated property; with ``Options.first_violation``: ``-c1``, stop at the first), no invalid-end-state check
(no-deadlock is an assertion, in the native checker's sense), no unreached-code report, a 4M-slot hash table."""
SHORTEST_GCC_FLAGS = ("-DREACH",)
"""Added for the shortening run: a state met again at a smaller depth is explored again (what makes -i exact)."""
SHORTEST_PAN_FLAGS = ("-i", "-E", "-n", "-w22")
"""The shortening run: after each error pan lowers its depth bound below it and goes on (the trail file is
rewritten each time, so the last one is the shortest); no end-state check or unreached-code report, as above."""
DEFAULT_DEPTH = 1_000_000


class _Timeout(Exception):
    pass


class _Nothing(Exception):
    """No property SPIN decides was asked for."""


@dataclass(frozen=True)
class NotChecked(PropertyResult):
    """A property SPIN does not decide: ``holds`` is None (never True), and ``reason`` says why."""

    reason: str = ""

    def to_json(self) -> dict:
        return {**super().to_json(), "not_checked": True, "reason": self.reason}


def _run(cmd: list[str], cwd: str, deadline: float | None) -> subprocess.CompletedProcess:
    timeout = None if deadline is None else max(0.01, deadline - time.perf_counter())
    try:
        return subprocess.run(cmd, cwd=cwd, capture_output=True, text=True, timeout=timeout, check=False)
    except subprocess.TimeoutExpired:
        raise _Timeout from None


def check_spin(graph: NetGraph, options: Options = Options(), *, optimize: str = "-O1") -> Verdict:
    """Check ``graph``'s safety properties with SPIN; a :class:`Verdict` with backend ``spin``.

    The gaits searched are the native checker's (:func:`verify.check.selected_gaits` of ``options.gaits``:
    every declared gait and the free gait by default): one model per gait, started in it (no switching),
    compiled and searched by its own pan. Per property the verdicts combine as natively: violated in any
    gait (with the shortest counterexample, the first searched gait's among equals), else not decided in
    any, else holds; ``PropertyResult.gaits`` and ``coverage.gaits`` give them per gait.

    ``optimize`` is gcc's optimisation level for pan: ``-O1`` (the default) compiles in 2-3 s and searches
    about 1.6x faster than ``-O0``, which compiles in half the time and suits models of a few 10**4 states.
    """
    spin, gcc = shutil.which("spin"), shutil.which("gcc")
    if spin is None or gcc is None:
        raise UsageError("--backend spin needs Debian's spin and gcc: apt-get install spin")
    t0 = time.perf_counter()
    known, wanted, gaits, notes = plan(graph, options)
    # the native checker's order: as asked (or declared), liveness and the gait properties last
    order = [p for p in wanted if p not in _LATE] + [p for p in _LATE if p in wanted]
    decided = tuple(p for p in order if p not in NOT_CHECKED)
    budget = options.budget
    deadline = None if budget.timeout is None else t0 + budget.timeout
    depth_limit = budget.max_depth if budget.max_depth is not None else DEFAULT_DEPTH
    gcc_flags = [optimize, *GCC_FLAGS[1:]]
    if budget.max_memory is not None:
        gcc_flags.append(f"-DMEMLIM={max(1, budget.max_memory // (1 << 20))}")
    pan_flags = [f"-m{depth_limit}", *PAN_FLAGS]
    if options.first_violation:  # stop at the first error (pan's -e would ignore -c1)
        pan_flags = [f for f in pan_flags if f not in ("-c0", "-e")] + ["-c1"]
    runs: list[_SpinRun] = []
    for gait in gaits:
        if runs and deadline is not None and time.perf_counter() >= deadline:
            break  # the time ran out between two gaits: the rest are not searched
        run = _search_gait(graph, options, gait, decided, deadline, gcc_flags, pan_flags)
        runs.append(run)
        if run.stopped_by == "timeout":
            break
        if options.first_violation and run.findings:
            break  # --first-violation: the gaits not searched leave the other properties undecided
    skipped = [g for g in gaits if g not in {r.gait for r in runs}]
    if skipped:
        notes.append(f"the {', '.join(map(str, skipped))} gait(s) were not searched")
    searched = [r.gait for r in runs]
    declared = {g.name for g in graph.gaits}
    results: list[PropertyResult] = []
    disagreements = [f"{r.gait} gait: {d}" if r.gait is not None else d for r in runs for d in r.disagreements]
    for name in order:
        if name in NOT_CHECKED:  # per gait as natively: liveness in each, gait-cycles in each declared gait
            per_gait = {} if gaits == (None,) or name == "gait-switching" else {
                str(g): None for g in searched if name != "gait-cycles" or g in declared}
            results.append(NotChecked(name, None, known[name], None, per_gait, reason=NOT_CHECKED[name]))
            continue
        per = [(r.gait, r.result(name, known[name], disagreements)) for r in runs]
        combined = _combine(name, known[name], per)
        if skipped and combined.holds:
            combined = dataclasses.replace(combined, holds=None)
        results.append(combined)
    verdict = overall(results)
    model = runs[0].pm.model
    complete = all(r.complete for r in runs) and not skipped
    first_open = next((r for r in runs if not r.complete), None)
    stopped_by = first_open.stopped_by if first_open else "timeout" if skipped else None
    per_gait = {}
    for r in runs:  # as natively: each gait's search, with the properties it reports (gait-cycles: declared gaits)
        mine = [_in_gait(p, r.gait) for p in results
                if r.gait is None or p.name in decided or str(r.gait) in p.gaits]
        per_gait[str(r.gait)] = {"states": r.stats["states"], "transitions": r.stats["transitions"],
                                 "depth": r.stats["depth"], "complete": r.complete, "verdict": overall(mine),
                                 "properties": {p.name: p.holds for p in mine}, "seconds": round(r.seconds, 3)}
    coverage = {"complete": complete, "stopped_by": stopped_by, "frontier": 0,
                "relevant_links": len(model.relevant_edges), "sliced_links": len(model.sliced_edges),
                "bytes_per_state": max((r.stats.get("vector", 0) for r in runs), default=0),
                "reduced": options.reduce, "gaits": per_gait}
    phases = {k: round(sum(r.phases.get(k, 0.0) for r in runs), 3)
              for k in ("export_s", "compile_s", "search_s", "search_cpu_s", "replay_s", "shortest_s")}
    extra: dict = {"spin": {"spin_flags": list(SPIN_FLAGS), "gcc_flags": gcc_flags, "pan_flags": pan_flags,
                            "not_checked": {p: NOT_CHECKED[p] for p in order if p in NOT_CHECKED}},
                   "gaits_searched": [g for g in gaits if g is not None],
                   "assumed": {"max_delay": model.max_delay, "environment": model.environment.name(),
                               "fairness": None}}
    not_shortest = [f"{p} ({r.gait} gait)" if r.gait is not None else p for r in runs for p in r.not_shortest]
    if not_shortest:
        extra["spin"]["not_shortest"] = not_shortest
    if disagreements:
        extra["spin"]["disagreements"] = disagreements
    assumptions = _assumptions(model) + gaits_assumption(gaits, False)
    if gaits != (None,) and len(gaits) > 1:
        assumptions[-1] += " (one SPIN model per gait; switching among them is not in the export)"
    assumptions += notes
    return SpinVerdict(verdict, results, sum(r.stats["states"] for r in runs),
                       sum(r.stats["transitions"] for r in runs), max(r.stats["depth"] for r in runs),
                       options.mode.value, model.max_delay, "spin", assumptions, {}, coverage,
                       time.perf_counter() - t0, extra, phases=phases)


def _in_gait(p: PropertyResult, gait: str | None) -> PropertyResult:
    """``p``'s verdict in ``gait``'s search alone (its overall verdict where no gait applies)."""
    if gait is None or str(gait) not in p.gaits:
        return p
    return dataclasses.replace(p, holds=p.gaits[str(gait)])


@dataclass
class _SpinRun:
    """One gait's model and pan's search of it: the statistics and, per violated property, its trail."""

    gait: str | None
    pm: PromelaModel
    stats: dict = field(default_factory=lambda: {"states": 0, "transitions": 0, "depth": 0})
    findings: dict[str, tuple] = field(default_factory=dict)
    complete: bool = True
    stopped_by: str | None = None
    not_shortest: list[str] = field(default_factory=list)  # violated properties whose trail stayed depth-first
    disagreements: list[str] = field(default_factory=list)
    phases: dict[str, float] = field(default_factory=dict)
    seconds: float = 0.0

    def result(self, name: str, doc: str, disagreements: list[str]) -> PropertyResult:
        """``name``'s verdict in this gait: violated (with the trail, rebuilt natively), holds, or not decided."""
        f = self.findings.get(name)
        if f is None:
            return PropertyResult(name, True if self.complete else None, doc)
        events, text, detail = f
        try:
            cex = build(self.pm.model, events, name, text, detail)
        except SemanticsError as exc:
            where = f" ({self.gait} gait)" if self.gait is not None else ""
            disagreements.append(f"{name}{where}: SPIN's trail does not replay in the native model: {exc}")
            cex = None
        return PropertyResult(name, False, doc, cex)


def _search_gait(graph: NetGraph, options: Options, gait: str | None, decided: tuple[str, ...],
                 deadline: float | None, gcc_flags: list[str], pan_flags: list[str]) -> _SpinRun:
    """Export the model started in ``gait``, compile it and search it with pan; shorten each trail found."""
    spin, gcc = shutil.which("spin") or "spin", shutil.which("gcc") or "gcc"
    t0 = time.perf_counter()
    pm = translate(graph, dataclasses.replace(options, properties=decided or ("no-deadlock",)), gait=gait)
    run = _SpinRun(gait, pm)
    phases = run.phases
    phases.update({"export_s": time.perf_counter() - t0, "compile_s": 0.0, "search_s": 0.0, "search_cpu_s": 0.0,
                   "replay_s": 0.0, "shortest_s": 0.0})
    first = options.first_violation
    with tempfile.TemporaryDirectory(prefix="hexnet-spin-") as tmp:
        try:
            if not decided:  # nothing SPIN decides was asked for: do not run it
                raise _Nothing
            with open(os.path.join(tmp, "model.pml"), "w", encoding="utf-8") as fh:
                fh.write(pm.text)
            t = time.perf_counter()
            r = _run([spin, *SPIN_FLAGS, "model.pml"], tmp, deadline)
            if r.returncode != 0:
                raise UsageError(f"spin -a rejected the exported model: {(r.stdout + r.stderr).strip()[:2000]}")
            r = _run([gcc, *gcc_flags, "-o", "pan", "pan.c"], tmp, deadline)
            if r.returncode != 0:
                raise UsageError(f"gcc could not compile SPIN's verifier: {r.stderr.strip()[:2000]}")
            phases["compile_s"] = time.perf_counter() - t
            t = time.perf_counter()
            used = resource.getrusage(resource.RUSAGE_CHILDREN)
            try:
                r = _run(["./pan", *pan_flags], tmp, deadline)
            finally:
                phases["search_s"] = time.perf_counter() - t
                done = resource.getrusage(resource.RUSAGE_CHILDREN)  # pan's own CPU time, whatever the load
                phases["search_cpu_s"] = (done.ru_utime + done.ru_stime) - (used.ru_utime + used.ru_stime)
            out = r.stdout + r.stderr
            run.stats = _stats(out)
            if "max search depth too small" in out:
                run.complete, run.stopped_by = False, "depth"
            if "out of memory" in out or "reached -DMEMLIM" in out:
                run.complete, run.stopped_by = False, "max-memory"
            t = time.perf_counter()
            depths: dict[str, int] = {}
            for number, kind, assertion, at in _errors(out):
                if kind != "assertion" or assertion is None:
                    run.disagreements.append(f"pan error {number} names no assertion of the model")
                    continue
                trail = _run([spin, "-DREPLAY", "-t" if first else f"-t{number}", "model.pml"], tmp, deadline)
                prop = pm.asserts[assertion][0]
                if prop not in run.findings:
                    run.findings[prop] = _finding(graph, pm, assertion, trail.stdout)
                    depths[prop] = at
            phases["replay_s"] = time.perf_counter() - t
            t = time.perf_counter()
            if first:  # asked for the first trail: shortening would search the whole space below it
                run.not_shortest = list(depths)
            else:
                try:
                    for k, (prop, at) in enumerate(depths.items()):  # a shortest trail per violated property
                        flags = [*gcc_flags, *SHORTEST_GCC_FLAGS]
                        short = _shortest(graph, options, gait, prop, at, os.path.join(tmp, f"shortest{k}"),
                                          deadline, flags)
                        if short is None:
                            run.disagreements.append(f"{prop}: pan -i found no trail within the depth of the first one")
                        else:
                            run.findings[prop] = short
                            depths[prop] = -1  # shortened
                except _Timeout:  # the verdicts stand; the trails not shortened yet are the depth-first ones
                    run.not_shortest = [prop for prop, at in depths.items() if at >= 0]
            phases["shortest_s"] = time.perf_counter() - t
        except _Timeout:
            run.complete, run.stopped_by = False, "timeout"
        except _Nothing:
            pass
    run.seconds = time.perf_counter() - t0
    return run


def _finding(graph: NetGraph, pm: PromelaModel, assertion: int, replayed: str) -> tuple:
    """(events, instance text, detail) of the trail ``spin -DREPLAY -t`` printed for assertion ``assertion``."""
    events, edge = parse_trail(pm, replayed)
    prop, text, detail = pm.asserts[assertion]
    if prop == "bounded-fifo" and edge is not None:
        link = graph.edge(edge)
        text = f"{link.src} -> {link.dst} never holds more than {pm.model.sem.capacity} messages"
    if prop == "bump-response" and events:  # the trail ends with the bump: name its leg, as natively
        text = f"after a bump on leg {events[-1].leg}, " + text.split(", ", 1)[1]
    return events, text, detail


def _shortest(graph: NetGraph, options: Options, gait: str | None, prop: str, depth: int, tmp: str,
              deadline: float | None, gcc_flags: list[str]) -> tuple | None:
    """A shortest trail violating ``prop`` (``depth``: pan's depth of a known one), as :func:`_finding`'s tuple.

    The model asserts ``prop`` alone, in every state (no once-only report flags, which would hide the shorter
    violations ``pan -i`` looks for); None if pan found none, which cannot happen when ``depth`` is right.
    """
    spin, gcc = shutil.which("spin") or "spin", shutil.which("gcc") or "gcc"
    pm = translate(graph, dataclasses.replace(options, properties=(prop,)), gait=gait, report_once=False)
    os.mkdir(tmp)
    with open(os.path.join(tmp, "model.pml"), "w", encoding="utf-8") as fh:
        fh.write(pm.text)
    for cmd in ([spin, *SPIN_FLAGS, "model.pml"], [gcc, *gcc_flags, "-o", "pan", "pan.c"]):
        r = _run(cmd, tmp, deadline)
        if r.returncode != 0:
            raise UsageError(f"{cmd[0]} failed on the shortening model: {(r.stdout + r.stderr).strip()[:2000]}")
    # Within the known trail's depth: the first error found is no deeper, and each one after it is shorter.
    r = _run(["./pan", f"-m{depth + 1}", *SHORTEST_PAN_FLAGS], tmp, deadline)
    errors = [e for e in _errors(r.stdout + r.stderr) if e[1] == "assertion" and e[2] is not None]
    if not errors:
        return None
    trail = _run([spin, "-DREPLAY", "-t", "model.pml"], tmp, deadline)  # the last trail written: the shortest
    return _finding(graph, pm, errors[-1][2], trail.stdout)


@dataclass
class SpinVerdict(Verdict):
    """A :class:`Verdict` whose JSON ``timing`` also splits SPIN's wall time: export, compile (spin -a and gcc),
    search (pan) and replay (spin -t of each trail)."""

    phases: dict = field(default_factory=dict)

    def to_json(self) -> dict:
        out = super().to_json()
        out["timing"].update(self.phases)
        return out


def _assumptions(model) -> list[str]:
    out = list(model.environment.assumptions())
    out.append("messages in flight may be overtaken by " + (
        "any number of world events (unbounded delay)" if model.max_delay is None else
        f"at most {model.max_delay} world events" if model.max_delay else
        "no world event: the network settles between world events, its deliveries in every order"))
    return out


_ERROR = re.compile(r"^pan:(\d+): (.*?)(?: \(at depth (\d+)\))?$", re.M)


def _errors(out: str) -> list[tuple[int, str, int | None, int]]:
    """Each error pan reported: its trail number, ``assertion`` or ``deadlock``, the assertion number and
    pan's depth of the error (0 if not printed)."""
    found: list[tuple[int, str, int | None, int]] = []
    for m in _ERROR.finditer(out):
        what, at = m.group(2), int(m.group(3) or 0)
        if what.startswith("assertion violated"):
            tag = re.search(r"hx\[(\d+)\]", what)
            found.append((int(m.group(1)), "assertion", int(tag.group(1)) if tag else None, at))
        elif what.startswith("invalid end state"):
            found.append((int(m.group(1)), "deadlock", None, at))
    return found


def _stats(out: str) -> dict:
    def num(pattern: str) -> int:
        m = re.search(pattern, out)
        return int(m.group(1)) if m else 0

    return {"states": num(r"(\d+) states, stored"), "transitions": num(r"(\d+) transitions"),
            "depth": num(r"depth reached (\d+)"), "vector": num(r"State-vector (\d+) byte")}
