"""A counterexample drawn as a basogram: one row per leg, dark while the leg is off the ground."""

from __future__ import annotations

from hexnet.graph import NetGraph
from verify.counterexample import Counterexample

__all__ = ["plot_counterexample"]

_SHADE = {"support": None, "lifting": "#9ecae1", "free": "#08519c", "lowering": "#6baed6"}


def plot_counterexample(cex: Counterexample, graph: NetGraph, path: str) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    legs = graph.legs
    n = max(len(cex.steps), 1)
    fig, ax = plt.subplots(figsize=(min(4 + 0.25 * n, 24), 1.2 + 0.45 * legs))
    for st in cex.steps:
        for leg, phase in enumerate(st.phases):
            color = _SHADE.get(phase)
            if color:
                ax.barh(leg, 1, left=st.number - 1, color=color, edgecolor="none", height=0.7)
        if st.event.kind.value == "percept" and st.event.leg >= 0:
            ax.plot(st.number - 0.5, st.event.leg, marker="v", color="#d62728", markersize=5)
    if cex.loop_start is not None:
        ax.axvline(cex.loop_start - 1, color="#444", linestyle="--", linewidth=1)
    ax.set_yticks(range(legs), [f"leg {i}" for i in range(legs)])
    ax.invert_yaxis()
    ax.set_xlim(0, n)
    ax.set_xlabel("event")
    ax.set_title(f"{cex.prop}: {cex.text}", fontsize=9)
    from matplotlib.patches import Patch

    ax.legend(handles=[Patch(color=c, label=p) for p, c in _SHADE.items() if c], loc="upper left",
              bbox_to_anchor=(1.0, 1.0), fontsize=7, frameon=False)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
