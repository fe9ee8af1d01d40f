"""The checks of the paper's claims: one module per paper section, in the paper's order.

Each module ends with ``CHECKS``, a dict from claim label to its check function (no
arguments, returns a :class:`~proofs_check.registry.Found`).  :data:`MODULES` lists every
module; :func:`checkers` merges their ``CHECKS``.  Nothing registers by being imported.
"""

from __future__ import annotations

from collections.abc import Callable
from types import ModuleType

from proofs_check.claims import (
    angle_propagation,
    appendix_figures,
    background,
    backtracking,
    chains,
    circular,
    endblock_classification,
    exit_guarantees,
    periodicity,
    terminology,
    transition_maps,
)
from proofs_check.registry import Found

__all__ = ["MODULES", "checkers"]

MODULES: tuple[ModuleType, ...] = (
    background,
    terminology,
    endblock_classification,
    periodicity,
    chains,
    angle_propagation,
    transition_maps,
    exit_guarantees,
    backtracking,
    circular,
    appendix_figures,
)


def checkers() -> dict[str, Callable[[], Found]]:
    """Every claim's check, keyed by label; two checks for one label raise ValueError."""
    out: dict[str, Callable[[], Found]] = {}
    for module in MODULES:
        for label, check in module.CHECKS.items():
            if label in out:
                raise ValueError(f"two checks for {label} (second in {module.__name__})")
            out[label] = check
    return out
