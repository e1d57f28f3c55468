"""Every budget stops the search near where it was set, on spaces of 2**10 to 2**40 states.

The family: ``n`` legs, each with only its contact_leg (exhibited by the operator), all mutually
adjacent, on a frame walker (three stride placements per support set, not 2**n), explored with
unguarded slips (``--environment slip,unguarded``). Each leg on its own slips (SUPPORT ->
LOWERING) and touches down again, so the reachable states are exactly the 2**n phase patterns,
at depth k the C(n, k) patterns with k legs lowering, each state with n successors.
``test_the_family_doubles`` checks that for n = 2 .. 12 by searching to the end.

For n = 10, 20, 30, 40 each budget (``--max-states``, ``--max-memory``, ``--timeout``,
``--max-depth``) must stop the search with exit 3 (nothing violated: the property checked,
free-contact-exclusive, holds in every state) and a partial report: states, depth, frontier,
``stopped_by``, the property "not decided", within 110 % of the budget. With a property the
search violates before the budget runs out, the exit is 1 and the same partial report carries
the violation found so far. A child that runs out of memory, or is killed, is exit 3 with a
message, never a traceback.
"""

from __future__ import annotations

import json
import math
import multiprocessing
import os
import resource
import signal
import threading
import time

import pytest

import hexnet
from hexnet import cli
from hexnet.testing.strategies import to_yaml
from verify.model import Environment, Model
from verify.search import explore

SIZES = (10, 20, 30, 40)
ENV = ["--environment", "slip,unguarded"]
HOLDS = ["--property", "free-contact-exclusive"]  # holds in every state: a budget is the only way to stop
MIB = 2**20
SCHEDULING = 0.03  # seconds a busy 2-core machine may keep the search off the CPU past its deadline


def doubling(n: int) -> dict:
    """The spec document of the family's member with ``n`` legs (2**n reachable states)."""
    return {"version": 1, "name": f"doubling-{n}", "doc": f"{n} independent legs: 2**{n} states",
            "robot": {"legs": n, "adjacency": [[a, b] for a in range(n) for b in range(a + 1, n)],
                      "geometry": {"kind": "frame_walker", "body_length": 1.0, "body_width": 0.5, "tread": 1.0,
                                   "stride": 0.1, "step_height": 0.3, "leg_stroke": 0.4, "mass": 30,
                                   "min_margin": 0.0}},
            "behaviors": {"contact_leg": {"exhibited_by": "operator"}},
            "links": []}


@pytest.fixture(scope="module")
def family(tmp_path_factory) -> dict[int, str]:
    root = tmp_path_factory.mktemp("doubling")
    out = {}
    for n in (*range(2, 13), *SIZES):
        path = root / f"doubling-{n}.yaml"
        path.write_text(to_yaml(doubling(n)), encoding="utf-8")
        out[n] = str(path)
    return out


def _cli(capsys, *argv: str) -> tuple[int, dict | None, str, float]:
    t0 = time.perf_counter()
    rc = cli.main([str(a) for a in argv])
    wall = time.perf_counter() - t0
    out, err = capsys.readouterr()
    assert "Traceback" not in err and "internal error" not in err, err
    return rc, (json.loads(out) if out.strip() else None), err, wall


def _partial(capsys, path: str, *budget: str, props=HOLDS, rc_expected: int = 3) -> tuple[dict, float]:
    rc, data, err, wall = _cli(capsys, "check", path, *ENV, *props, "--format", "json", *budget)
    assert rc == rc_expected, err
    cov = data["coverage"]
    assert cov["complete"] is False and cov["frontier"] > 0 and data["states"] > 0
    if rc_expected == 3:
        assert data["verdict"] == "inconclusive" and [p["holds"] for p in data["properties"]] == [None]
    return data, wall


def test_the_family_doubles(family, capsys):
    """2**n states, n * 2**n transitions, depth n: searched to the end for n = 2 .. 12."""
    for n in range(2, 13):
        graph = hexnet.compile(hexnet.load(family[n]))
        # Symmetry off: up to 8 legs every permutation is a candidate, and 8! of them take minutes to
        # refuse (the budgets below use 10 legs or more, where no symmetry is tried).
        model = Model(graph, environment=Environment(bumps=False, guarded_slips=False), symmetry=False)
        ex = explore(model)
        assert ex.complete and (ex.states, ex.transitions, ex.depth) == (2**n, n * 2**n, n), n
    rc, data, _, _ = _cli(capsys, "check", family[10], *ENV, *HOLDS, "--format", "json")
    assert rc == 0 and data["states"] == 2**10 and data["depth"] == 10  # the CLI's own search, the same


@pytest.mark.parametrize("n", SIZES)
def test_max_states(family, capsys, n):
    budget = 500
    data, _ = _partial(capsys, family[n], "--max-states", str(budget))
    assert data["coverage"]["stopped_by"] == "max-states"
    assert budget <= data["states"] <= 1.1 * budget


@pytest.mark.parametrize("n", SIZES)
def test_max_depth(family, capsys, n):
    """Stopped at depth 2: exactly 1 + n + C(n, 2) states, the C(n, 2) at depth 2 the frontier."""
    data, _ = _partial(capsys, family[n], "--max-depth", "2")
    assert data["coverage"]["stopped_by"] == "depth" and data["depth"] == 2
    assert data["states"] == 1 + n + math.comb(n, 2) and data["coverage"]["frontier"] == math.comb(n, 2)


@pytest.mark.parametrize("n", SIZES)
def test_max_memory(family, capsys, n):
    """The heap the check holds (traced from its start: the model, 1.2 MiB at 40 legs, counts too), at its
    peak during the search, within 110 % of the budget: 1 MiB for n = 10 (its whole search fits in 2), else 2."""
    mib = 1 if n == 10 else 2
    budget = mib * MIB
    data, _ = _partial(capsys, family[n], "--max-memory", f"{mib}MiB")
    assert data["coverage"]["stopped_by"] == "max-memory"
    peak = data["coverage"]["bytes_per_state"] * data["states"]  # bytes_per_state is the peak / states
    assert 0.99 * budget <= peak <= 1.1 * budget, f"peak {peak / MIB:.3f} MiB for a {mib} MiB budget"


@pytest.mark.parametrize("n", SIZES)
def test_timeout(family, capsys, n):
    """The check (``timing.seconds``: building the model, the search and the report) stops within 110 % of
    --timeout (plus 30 ms of scheduling on a loaded machine), the search (``timing.search_s``) within what
    the building left; the CLI call returns within that plus its start-up, measured here as the same
    call stopped at depth 1 (load, compile, fork, the checker's set-up and report, JSON), allowed 1.5
    times over for a busy machine. n = 10 has 1,024 states only: its budget is 0.1 s, the others' 0.5 s, or
    twice what building the check took in that depth-1 call, if more: on a busy machine building a 40-leg
    model can take over a second, and a budget spent before the search begins tests nothing here."""
    first, startup = _partial(capsys, family[n], "--max-depth", "1")
    budget = round(max(0.1 if n == 10 else 0.5, 2 * first["timing"]["seconds"]), 3)
    data, wall = _partial(capsys, family[n], "--timeout", str(budget))
    assert data["coverage"]["stopped_by"] == "timeout"
    # The search looks at the clock every 16 transitions (a few ms here); on a loaded machine the
    # process may also wait for a CPU between two looks: 30 ms of slack for that, no more.
    assert budget <= data["timing"]["seconds"] <= 1.1 * budget + SCHEDULING, (
        f"--timeout {budget}: the check ran {data['timing']['seconds']} s; allowed 1.1 x {budget} s "
        f"+ {SCHEDULING} s for a busy machine's scheduling")
    assert 0 < data["timing"]["search_s"] <= data["timing"]["seconds"]
    allowed = 1.1 * budget + SCHEDULING + 1.5 * startup
    assert wall <= allowed, (f"--timeout {budget}: the call took {wall:.3f} s; allowed 1.1 x {budget} s + "
                             f"{SCHEDULING} s + 1.5 x {startup:.3f} s start-up (the same call with --max-depth 1)"
                             f" = {allowed:.3f} s")


@pytest.mark.parametrize("budget", [["--max-states", "500"], ["--max-depth", "2"], ["--timeout", "2"],
                                    ["--max-memory", "2MiB"]], ids=lambda b: b[0])
def test_violations_found_before_the_budget_are_reported(family, capsys, budget):
    """Two legs lowering break adjacency at depth 2: found before any budget stops the search. The
    verdict is then 'violated' (exit 1), with the shortest counterexample, the other property not
    decided, and the same partial coverage."""
    props = ["--property", "adjacent-never-both-free", *HOLDS]
    if budget[0] == "--timeout":  # at least three times what building the check takes on this machine now
        first, _ = _partial(capsys, family[40], "--max-depth", "1")
        budget = ["--timeout", str(round(max(2.0, 3 * first["timing"]["seconds"]), 3))]
    data, _ = _partial(capsys, family[40], *budget, props=props, rc_expected=1)
    assert data["verdict"] == "violated" and data["coverage"]["stopped_by"] is not None
    adjacency, exclusive = data["properties"]
    assert adjacency["holds"] is False and len(adjacency["counterexample"]["events"]) == 2
    assert exclusive["holds"] is None


def _with_address_space_limit(extra: int):
    """verify.check.check, run under RLIMIT_AS of the child's present size plus ``extra`` bytes."""
    import verify.check

    real = verify.check.check

    def limited(graph, options):
        with open("/proc/self/status", encoding="ascii") as fh:
            size = next(int(line.split()[1]) * 1024 for line in fh if line.startswith("VmSize"))
        resource.setrlimit(resource.RLIMIT_AS, (size + extra, resource.RLIM_INFINITY))  # in the child only
        return real(graph, options)
    return limited


@pytest.mark.skipif(not os.path.exists("/proc/self/status"), reason="needs Linux /proc")
@pytest.mark.parametrize("extra_mib", [1, 4])
def test_a_child_out_of_memory_is_exit_3_not_a_traceback(family, capsys, monkeypatch, extra_mib):
    """A real MemoryError in the search process, with no budget: 1 MiB of headroom runs out while the
    checker sets up or reports (a message), 4 MiB inside the search (a partial report, stopped_by
    'memory', with its frontier); which one depends on the allocator, so either is accepted, both
    exit 3."""
    import verify.check

    monkeypatch.setattr(verify.check, "check", _with_address_space_limit(extra_mib * MIB))
    rc, data, err, _ = _cli(capsys, "check", family[40], *ENV, *HOLDS, "--format", "json")
    assert rc == 3
    if data is None:
        assert "ran out of memory" in err and "--max-memory" in err
    else:
        cov = data["coverage"]
        assert cov["stopped_by"] == "memory" and cov["complete"] is False and cov["frontier"] > 0
        assert data["properties"][0]["holds"] is None


def test_a_child_killed_mid_search_is_exit_3_with_a_message(family, capsys):
    """SIGKILL to the search process from outside, as the out-of-memory killer sends it."""
    def killer():
        deadline = time.monotonic() + 20
        while time.monotonic() < deadline:
            children = multiprocessing.active_children()
            if children:
                time.sleep(0.3)  # well inside the search of 2**40 states
                os.kill(children[0].pid, signal.SIGKILL)
                return
            time.sleep(0.01)

    thread = threading.Thread(target=killer, daemon=True)
    thread.start()
    rc, data, err, _ = _cli(capsys, "check", family[40], *ENV, *HOLDS, "--format", "json")
    thread.join()
    assert rc == 3 and data is None
    assert "killed by signal 9 (most likely out of memory)" in err and "nothing was decided" in err


def _figures() -> None:
    """The README's figures: ``python tests/integration/test_check_limits_family.py``."""
    import contextlib
    import io
    import tempfile

    def run(path: str, *budget: str) -> tuple[dict, float]:
        out = io.StringIO()
        t0 = time.perf_counter()
        with contextlib.redirect_stdout(out):
            cli.main(["check", path, *ENV, *HOLDS, "--format", "json", *budget])
        return json.loads(out.getvalue()), time.perf_counter() - t0

    print("n   max-states 500   max-depth 2 (states, frontier)   max-memory 1MiB (peak, states)   "
          "timeout (search_s, CLI wall, wall at depth 1)")
    with tempfile.TemporaryDirectory() as tmp:
        for n in SIZES:
            path = os.path.join(tmp, f"doubling-{n}.yaml")
            with open(path, "w", encoding="utf-8") as fh:
                fh.write(to_yaml(doubling(n)))
            states = run(path, "--max-states", "500")[0]["states"]
            depth = run(path, "--max-depth", "2")[0]
            mem = run(path, "--max-memory", "1MiB")[0]
            peak = mem["coverage"]["bytes_per_state"] * mem["states"] / MIB
            budget = 0.1 if n == 10 else 0.5
            startup = run(path, "--max-depth", "1")[1]
            timed, wall = run(path, "--timeout", str(budget))
            print(f"{n:<3} {states:<16} {depth['states']:>5}, {depth['coverage']['frontier']:<26} "
                  f"{peak:.3f} MiB, {mem['states']:<19} {budget} s: {timed['timing']['search_s']:.3f} s, "
                  f"{wall:.3f} s, {startup:.3f} s", flush=True)


if __name__ == "__main__":
    _figures()
