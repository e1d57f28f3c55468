"""Symmetry verification refuses a leg permutation that raise_legs' next-group choice does not commute with."""

from __future__ import annotations

from pathlib import Path

import hexnet
from hexnet.vocabulary import Phase
from verify.model import Model
from verify.symmetry import automorphisms

ROOT = Path(__file__).resolve().parents[2]


def test_a_choice_that_favours_one_leg_is_not_mirrored():
    m = Model(hexnet.compile(hexnet.load(ROOT / "spec/dante2.yaml")), symmetry=False)
    assert len(automorphisms(m).group) == 3  # the network's own choice commutes with all three
    # A choice that always takes leg 0 while it stands: its image takes the mirror of leg 0, the mirrored
    # situation's choice takes leg 0 again.
    m.sem._advance_candidates = lambda state, acts, k: [(0,)] if state.phase[0] is Phase.SUPPORT else []
    report = automorphisms(m)
    assert report.group == ()
    refused = [reason for _, reason in report.rejected if "choice" in reason]
    assert len(refused) == 3 and all(r.endswith("is not mapped onto the choice in the mirrored situation")
                                     for r in refused)
