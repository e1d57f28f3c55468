"""``check --backend spin``: the same safety check, decided by SPIN on the exported Promela model.

The model (:mod:`verify.promela`) is compiled and searched exhaustively (depth
first, no partial-order reduction, so its stored states are the native
checker's plus SPIN's start state). ``pan -c0 -e`` keeps searching after an
error and writes a trail per violated property; each trail is replayed with
``spin -t`` and its ``HX`` event markers are rebuilt into a native
:class:`~verify.counterexample.Counterexample`. Trails come from a depth-first
search, so they are valid but not shortest (the native backend's are).

Budgets: ``timeout`` bounds the whole run (then every undecided property is
``None``); ``max_memory`` becomes pan's ``-DMEMLIM``; ``max_depth`` its ``-m``;
``max_states`` has no pan equivalent and is ignored.
"""

from __future__ import annotations

import os
import re
import shutil
import subprocess
import tempfile
import time

from hexnet.errors import SemanticsError, UsageError
from hexnet.graph import NetGraph
from verify.check import Options, PropertyResult, Verdict, overall, property_names
from verify.counterexample import build
from verify.promela import parse_trail, translate

__all__ = ["check_spin", "GCC_FLAGS", "PAN_FLAGS"]

GCC_FLAGS = ("-O1", "-w", "-DSAFETY", "-DNOREDUCE", "-DNOFAIR")
"""Safety only; no partial-order reduction (one process: it would save nothing, and keeps counts exact)."""
PAN_FLAGS = ("-c0", "-e", "-n", "-w22")
"""Do not stop at an error and write a trail for each (for one property other than no-deadlock: ``-c1``,
stop at the first), no unreached-code report, a 4M-slot hash table."""
DEFAULT_DEPTH = 1_000_000

_DEADLOCK_TEXT = "some event is always possible"
_DEADLOCK_DETAIL = "no event is possible: the network and the robot are stuck"


class _Timeout(Exception):
    pass


def _run(cmd: list[str], cwd: str, deadline: float | None) -> subprocess.CompletedProcess:
    timeout = None if deadline is None else max(0.01, deadline - time.perf_counter())
    try:
        return subprocess.run(cmd, cwd=cwd, capture_output=True, text=True, timeout=timeout, check=False)
    except subprocess.TimeoutExpired:
        raise _Timeout from None


def check_spin(graph: NetGraph, options: Options = Options()) -> Verdict:
    """Check ``graph``'s safety properties with SPIN; a :class:`Verdict` with backend ``spin``."""
    spin, gcc = shutil.which("spin"), shutil.which("gcc")
    if spin is None or gcc is None:
        raise UsageError("--backend spin needs Debian's spin and gcc: apt-get install spin")
    known = property_names(graph)
    unknown = [p for p in options.properties if p not in known]
    if unknown:
        raise UsageError(f"unknown property {unknown[0]!r}; known: {', '.join(sorted(known))}")
    pm = translate(graph, options)
    budget = options.budget
    t0 = time.perf_counter()
    deadline = None if budget.timeout is None else t0 + budget.timeout
    depth_limit = budget.max_depth if budget.max_depth is not None else DEFAULT_DEPTH
    gcc_flags = list(GCC_FLAGS)
    if budget.max_memory is not None:
        gcc_flags.append(f"-DMEMLIM={max(1, budget.max_memory // (1 << 20))}")
    pan_flags = [f"-m{depth_limit}", *PAN_FLAGS]
    single = len(pm.properties) == 1 and pm.properties != ["no-deadlock"]
    if single:  # stop at the first error (pan's -e would ignore -c1)
        pan_flags = [f for f in pan_flags if f not in ("-c0", "-e")] + ["-c1"]
    if "no-deadlock" not in pm.properties:
        pan_flags.append("-E")  # invalid end states are not asked for
    stats = {"states": 0, "transitions": 0, "depth": 0}
    findings: dict[str, tuple] = {}
    disagreements: list[str] = []
    complete, stopped_by = True, None
    with tempfile.TemporaryDirectory(prefix="hexnet-spin-") as tmp:
        try:
            with open(os.path.join(tmp, "model.pml"), "w", encoding="utf-8") as fh:
                fh.write(pm.text)
            r = _run([spin, "-a", "model.pml"], tmp, deadline)
            if r.returncode != 0:
                raise UsageError(f"spin -a rejected the exported model: {(r.stdout + r.stderr).strip()[:2000]}")
            r = _run([gcc, *gcc_flags, "-o", "pan", "pan.c"], tmp, deadline)
            if r.returncode != 0:
                raise UsageError(f"gcc could not compile SPIN's verifier: {r.stderr.strip()[:2000]}")
            r = _run(["./pan", *pan_flags], tmp, deadline)
            out = r.stdout + r.stderr
            stats = _stats(out)
            if "max search depth too small" in out:
                complete, stopped_by = False, "depth"
            if "out of memory" in out or "reached -DMEMLIM" in out:
                complete, stopped_by = False, "max-memory"
            for number, kind, assertion in _errors(out):
                if kind == "deadlock" and "no-deadlock" in findings:
                    continue
                trail = _run([spin, "-DREPLAY", "-t" if single else f"-t{number}", "model.pml"], tmp, deadline)
                events, edge = parse_trail(pm, trail.stdout)
                if kind == "deadlock":
                    findings["no-deadlock"] = (events, _DEADLOCK_TEXT, _DEADLOCK_DETAIL)
                elif assertion is not None:
                    prop, text, detail = pm.asserts[assertion]
                    if prop == "bounded-fifo" and edge is not None:
                        link = graph.edge(edge)
                        text = f"{link.src} -> {link.dst} never holds more than {pm.model.sem.capacity} messages"
                    findings.setdefault(prop, (events, text, detail))
                else:
                    disagreements.append(f"pan error {number} names no assertion of the model")
        except _Timeout:
            complete, stopped_by = False, "timeout"
    results = []
    for name in pm.properties:
        f = findings.get(name)
        if f is None:
            results.append(PropertyResult(name, True if complete else None, known[name]))
            continue
        events, text, detail = f
        try:
            cex = build(pm.model, events, name, text, detail)
        except SemanticsError as exc:
            disagreements.append(f"{name}: SPIN's trail does not replay in the native model: {exc}")
            cex = None
        results.append(PropertyResult(name, False, known[name], cex))
    verdict = overall(results)
    model = pm.model
    coverage = {"complete": complete, "stopped_by": stopped_by, "frontier": 0,
                "relevant_links": len(model.relevant_edges), "sliced_links": len(model.sliced_edges),
                "bytes_per_state": stats.get("vector")}
    extra: dict = {"spin": {"gcc_flags": gcc_flags, "pan_flags": pan_flags,
                            "not_covered": [] if options.properties else [p for p in known if p not in pm.properties]}}
    if disagreements:
        extra["spin"]["disagreements"] = disagreements
    return Verdict(verdict, results, stats["states"], stats["transitions"], stats["depth"], options.mode.value,
                   model.max_delay, "spin", _assumptions(model), {}, coverage, time.perf_counter() - t0, extra)


def _assumptions(model) -> list[str]:
    out = list(model.environment.assumptions())
    out.append("messages in flight may be overtaken by " + (
        "any number of world events (unbounded delay)" if model.max_delay is None else
        "no world event: the network settles between world events, its deliveries in every order"))
    return out


_ERROR = re.compile(r"^pan:(\d+): (.*?)(?: \(at depth \d+\))?$", re.M)


def _errors(out: str) -> list[tuple[int, str, int | None]]:
    """Each error pan reported: its trail number, ``assertion`` or ``deadlock``, and the assertion number."""
    found: list[tuple[int, str, int | None]] = []
    for m in _ERROR.finditer(out):
        what = m.group(2)
        if what.startswith("assertion violated"):
            tag = re.search(r"hx\[(\d+)\]", what)
            found.append((int(m.group(1)), "assertion", int(tag.group(1)) if tag else None))
        elif what.startswith("invalid end state"):
            found.append((int(m.group(1)), "deadlock", None))
    return found


def _stats(out: str) -> dict:
    def num(pattern: str) -> int:
        m = re.search(pattern, out)
        return int(m.group(1)) if m else 0

    return {"states": num(r"(\d+) states, stored"), "transitions": num(r"(\d+) transitions"),
            "depth": num(r"depth reached (\d+)"), "vector": num(r"State-vector (\d+) byte")}
