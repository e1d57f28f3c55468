"""Assertions for tests of behavior networks, failing with a readable basogram-style trace.

>>> from hexnet.testing.campaign import Outcome
>>> ok = Outcome((), {}, {}, 0.3, 5.0, 100)
>>> assert_invariants_hold(ok)
"""

from __future__ import annotations

from typing import Iterable

from hexnet.testing.trace_text import basogram_text

__all__ = ["assert_invariants_hold", "violation_report"]


def _parts(result):
    """(violations as (t, name, text), per-tick phases, dt, events per tick) of an Outcome or a RunResult."""
    from hexnet.run import RunResult
    from hexnet.testing.campaign import TIPPED, Outcome

    if isinstance(result, Outcome):
        return list(result.violations), list(result.phases), result.dt, None
    if isinstance(result, RunResult):
        ticks = result.trace.ticks
        violations = [(r.t, r.name, r.text) for r in result.records]
        if result.metrics.get("tipped_over") and ticks:
            violations.append((round(ticks[-1].t, 3), TIPPED, "the robot tipped over"))
        dt = result.trace.dt if hasattr(result.trace, "dt") else 0.05
        return violations, [t.phase for t in ticks], dt, [(t.t, t.events) for t in ticks]
    raise TypeError(f"expected a hexnet.testing.campaign.Outcome or a hexnet.run.RunResult, not {type(result).__name__}")


def violation_report(result, *, allow: Iterable[str] = ()) -> str | None:
    """The failure text :func:`assert_invariants_hold` would raise, or None when nothing is violated."""
    violations, phases, dt, events = _parts(result)
    allowed = set(allow)
    bad = [v for v in violations if v[1] not in allowed]
    if not bad:
        return None
    lines = [f"{len(bad)} violation{'s' if len(bad) != 1 else ''} in the walk:"]
    lines += [f"  {t:7.2f} s  {name}: {text}" for t, name, text in bad[:8]]
    if phases:
        lines.append(basogram_text(phases, dt, marks=[(t, name) for t, name, _x in bad[:3]]))
    else:
        lines.append("(no per-tick phases recorded: run_scenario(..., record_phases=True) draws the basogram)")
    if events:
        first = bad[0][0]
        recent = [(t, e) for t, evs in events if t <= first + 1e-9 for e in evs][-10:]
        if recent:
            lines.append("the discrete events just before the first violation:")
            lines += [f"  {t:7.2f} s  {e}" for t, e in recent]
    return "\n".join(lines)


def assert_invariants_hold(result, *, allow: Iterable[str] = ()) -> None:
    """Fail when the walk broke an invariant of the spec or tipped over (names in ``allow`` excepted).

    ``result`` is a :class:`hexnet.testing.campaign.Outcome` (from ``run_scenario``, with
    ``record_phases=True`` for the basogram) or a :class:`hexnet.run.RunResult` (from
    ``hexnet.run.simulate``). The message lists the violations, draws the legs' phases as a text
    basogram (``#`` while off the ground) with the violations marked, and, for a RunResult, the
    discrete events just before the first one.
    """
    __tracebackhide__ = True  # pytest shows the assertion, not this helper's frame
    text = violation_report(result, allow=allow)
    if text is not None:
        raise AssertionError(text)
