"""The exceptions hexnet raises. Each also subclasses the builtin it refines."""

from __future__ import annotations

from typing import TYPE_CHECKING, Iterable

if TYPE_CHECKING:
    from hexnet.diagnostics import Diagnostic

__all__ = ["HexnetError", "SpecError", "UsageError", "SemanticsError", "SettleError", "did_you_mean"]


class HexnetError(Exception):
    """Base class of every error hexnet raises on purpose."""


class SpecError(HexnetError, ValueError):
    """A spec could not be loaded or compiled; ``diagnostics`` says where and why."""

    def __init__(self, diagnostics: tuple[Diagnostic, ...]):
        self.diagnostics = tuple(diagnostics)
        first = self.diagnostics[0].format() if self.diagnostics else "invalid spec"
        more = len(self.diagnostics) - 1
        super().__init__(first + (f" (and {more} more)" if more > 0 else ""))


class UsageError(HexnetError, ValueError):
    """A command or API was called with arguments it cannot accept."""


class SemanticsError(HexnetError, ValueError):
    """An event was applied to a network state in which it is not enabled."""


class SettleError(SemanticsError):
    """The network's messages never come to rest within one step (synchronous delivery, or the quiescent
    start): the semantics gives it no successor there. A property of the network, not a bug of hexnet."""


def did_you_mean(name: str, known: Iterable[str]) -> str:
    """``"did you mean 'tripod'?"`` for the closest of ``known`` to a misspelt ``name``, or ``""``.

    For messages about unknown names (properties, gaits, ...): ``f"unknown gait {name!r}"`` plus
    ``"; " + hint`` when there is one.
    """
    import difflib  # only when there is a typo to explain

    close = difflib.get_close_matches(name, list(known), n=1, cutoff=0.6)
    return f"did you mean {close[0]!r}?" if close else ""
