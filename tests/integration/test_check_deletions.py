"""The checker against bugs nobody planted by hand: every single-link deletion of the shipped hexapod's
support, raise_legs, free_leg and contact_leg templates (issue 17, item 1).

Each template is expanded into its links (one per leg, or per adjacent pair), and each expanded link is
deleted on its own (hexnet.testing.deletions). Every such network must be rejected by the default check
(every gait, the free gait and switching among them, with bumps and slips), or be listed below as
harmless with the reason. Before the check covered every gait with the full environment, four of
support's fourteen free_leg inhibits passed every property (2->1, 1->0, 5->4, 4->3).
"""

from __future__ import annotations

import os
from pathlib import Path

import pytest

import hexnet
from hexnet.testing.deletions import single_link_deletions
from verify.check import Options, check
from verify.model import DISCRETE_KINDS, Model

ROOT = Path(__file__).resolve().parents[2]
GRAPH = hexnet.compile(hexnet.load(ROOT / "spec" / "hexapod.yaml"))
TEMPLATES = ("support", "raise_legs", "free_leg", "contact_leg")
DELETIONS = list(single_link_deletions(GRAPH, TEMPLATES))

# Links into behaviors with no discrete effect (step_leg, move_legs, posture): the checker's model has
# no state for them (their part is continuous: strokes, swings, attitude), so no property it decides can
# see them. Their deletion shows at runtime (a free leg that strokes), which the monitor and the fuzz
# campaigns watch, not here.
OUTSIDE_THE_MODEL = "the receiver has no discrete effect: the model abstracts it (runtime only)"


def test_the_generator_covers_every_expanded_link_of_the_templates():
    """One deletion per expanded link of the four templates: 6 per per-leg template, 14 per support one."""
    per_sender = {}
    for _d, link, _g in DELETIONS:
        name = GRAPH.node(link.src).name
        per_sender[name] = per_sender.get(name, 0) + 1
    assert per_sender["support"] == 28  # 14 adjacent (i, j) pairs, an inhibit and an exhibit each
    assert per_sender["raise_legs"] == 6 + 6 + 2  # contact inhibits, free exhibits, move_body and move_legs
    assert per_sender["contact_leg"] == 6
    assert per_sender["free_leg"] == 18  # contact_leg, step_leg and move_body (bump) per leg
    assert all(len(g.edges) == len(GRAPH.edges) - 1 for _d, _l, g in DELETIONS)


def _harmless(link) -> str | None:
    """Why deleting ``link`` cannot change a verdict, or None."""
    if GRAPH.node(link.dst).kind not in DISCRETE_KINDS:
        return OUTSIDE_THE_MODEL
    return None


def test_the_harmless_deletions_are_outside_the_model():
    """Each deletion listed harmless removes a link the model slices away: its state is the same without it."""
    sliced = set(Model(GRAPH).sliced_edges)
    listed = [link for _d, link, _g in DELETIONS if _harmless(link)]
    assert listed and all(link.index in sliced for link in listed)
    assert {GRAPH.node(link.dst).name for link in listed} == {"step_leg", "move_legs"}


SOAK = bool(os.environ.get("HEXNET_SOAK"))
CHECKED = [d for d in DELETIONS if not _harmless(d[1]) and (SOAK or GRAPH.node(d[1].src).name != "support")]


@pytest.mark.parametrize("description, link, graph", CHECKED, ids=[d[0] for d in CHECKED])
def test_every_other_single_link_deletion_is_found_by_the_default_check(description, link, graph):
    """The default check (stopping at the first violation) rejects every deletion not listed harmless.

    support's 28 deletions run under HEXNET_SOAK (make soak): a deletion the check cannot reject costs
    a complete search of every gait and of switching (about 20 s each here)."""
    verdict = check(graph, Options(first_violation=True))
    assert verdict.verdict == "violated", f"{description}: the check says {verdict.verdict}"
