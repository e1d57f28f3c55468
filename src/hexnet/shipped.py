"""The specs hexnet ships (``spec/hexapod.yaml``, ``spec/dante2.yaml``), found from any working directory.

A wheel carries them as package data (``hexnet/specs/``, copied by ``setup.py``); a checkout or an
editable install reads them from the repository's ``spec/``. Commands that default to a shipped
spec (``hexnet reproduce``) resolve it here, not against the working directory.
"""

from __future__ import annotations

from pathlib import Path

from hexnet.errors import UsageError

__all__ = ["SHIPPED", "shipped_spec"]

SHIPPED = ("hexapod.yaml", "dante2.yaml")
"""The file names of the shipped specs."""

_HERE = Path(__file__).resolve().parent


def shipped_spec(name: str) -> Path:
    """The path of the shipped spec ``name`` (``"hexapod.yaml"`` or ``"dante2.yaml"``)."""
    if name not in SHIPPED:
        raise UsageError(f"no shipped spec {name!r}; hexnet ships {', '.join(SHIPPED)}")
    for where in (_HERE / "specs" / name, _HERE.parents[1] / "spec" / name):
        if where.is_file():
            return where
    raise UsageError(f"the shipped spec {name} is missing from this installation (looked in {_HERE / 'specs'} "
                     f"and {_HERE.parents[1] / 'spec'}); reinstall hexnet or pass the spec's path")
