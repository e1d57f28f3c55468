"""The environment's one assumption about lost footholds, shared by the checker and the runtime.

``verify`` explores slips and crumbling footholds only where :func:`foothold_may_give_way`
allows them (``Environment.guarded_slips``), and ``hexnet run --crumble-rate`` injects them
only there, so a fault campaign stays inside what was proved.
"""

from __future__ import annotations

from hexnet.semantics import NetState, Semantics
from hexnet.vocabulary import Phase

__all__ = ["foothold_may_give_way"]


def foothold_may_give_way(sem: Semantics, state: NetState, acts: tuple[bool, ...], leg: int) -> bool:
    """Whether the foothold under ``leg`` may be lost now, under the guarded-slip assumption.

    Footholds are lost one at a time (no other leg is still regaining one: a leg off the ground
    that raise_legs has not selected), and only under a leg whose neighbours all support, none of
    them selected for lifting or with an active free_leg. Without the guard a slip beside a leg
    already on its way up breaks adjacency whatever the network does.
    """
    selected = {i for k in sem.raisers for i in state.mem[k].group}  # type: ignore[union-attr]
    if any(p is not Phase.SUPPORT and i not in selected for i, p in enumerate(state.phase)):
        return False
    for j in sem._adjacent[leg]:
        if state.phase[j] is not Phase.SUPPORT or j in selected or any(acts[k] for k in sem.up[j]):
            return False
    return True
