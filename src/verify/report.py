"""Text output of a :class:`~verify.check.Verdict`: the verdict table a user reads."""

from __future__ import annotations

from verify.check import Verdict

__all__ = ["format_verdict"]

_MARK = {True: "holds", False: "VIOLATED", None: "not decided"}


def format_verdict(v: Verdict, path: str) -> str:
    width = max(len(p.name) for p in v.properties) if v.properties else 10
    # a property the backend does not decide at all (SPIN: outside the export), as opposed to a spent budget
    unchecked = [p for p in v.properties if getattr(p, "reason", None) is not None and p.holds is None]
    said = (f"; {v.backend.upper() if v.backend == 'spin' else v.backend} did not check "
            + ", ".join(p.name for p in unchecked)) if unchecked else ""
    searched = v.extra.get("gaits_searched") or []
    gaits = (f"{'gait' if len(searched) == 1 else 'gaits'} {', '.join(searched)}; ") if searched else ""
    lines = [f"{path}: {v.verdict}{said}  ({v.mode}, max_delay {'unbounded' if v.max_delay is None else v.max_delay}, "
             f"{v.backend}; {gaits}{v.states} states, {v.transitions} transitions, depth {v.depth})"]
    for p in v.properties:
        if p in unchecked:
            lines.append(f"  {p.name:<{width}}  not checked: {p.reason}")  # type: ignore[attr-defined]
        else:
            lines.append(f"  {p.name:<{width}}  {_MARK[p.holds]}")
    st = v.stability
    if st.get("min_margin_m") is not None:
        lines.append(f"  stability: minimum CoG margin {st['min_margin_m']:.3f} m with legs "
                     f"{st['min_margin_support']} supporting (required {st['required_margin_m']:.3f} m)")
    if st.get("largest_stable_stride_m") is not None:
        lines.append(f"  stability: the adjacency rule alone keeps the margin for strides up to "
                     f"{st['largest_stable_stride_m']:.3f} m (this spec: {st['stride_m']:.3f} m)")
    elif st.get("largest_stable_stride_not_computed"):
        lines.append(f"  stability: the largest stable stride was not computed: {st['largest_stable_stride_not_computed']}")
    cov = v.coverage
    sym = cov.get("symmetry")
    if sym and sym.get("used"):
        perms = ", ".join(str(a) for a in sym["automorphisms"])
        lines.append(f"  symmetry: one state stored per orbit of {len(sym['automorphisms']) + 1} verified "
                     f"leg permutations (identity and {perms})")
    elif cov.get("reduced") is False:
        lines.append("  reductions: none (--no-reduce)")
    if cov.get("stopped_while"):
        lines.append(f"  inconclusive: stopped by {cov['stopped_by']} while {cov['stopped_while']}, before the "
                     "search began: no state was explored and nothing was decided")
    elif not cov.get("complete", True):
        lines.append(f"  inconclusive: stopped by {cov['stopped_by']} after {v.states} states, depth {v.depth}, "
                     f"{cov['frontier']} states left unexplored; properties marked 'not decided' were not "
                     "violated in the part explored")
    if v.assumptions:
        lines.append("  assumptions:")
        lines += [f"    - {a}" for a in v.assumptions]
    for p in v.properties:
        if p.counterexample is not None:
            lines.append("")
            lines.append(p.counterexample.format())
    return "\n".join(lines) + "\n"
