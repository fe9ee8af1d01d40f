"""The public surface is pinned: adding or removing a name is a deliberate change."""

from __future__ import annotations

import solver


def test_solver_exports():
    assert solver.__all__ == sorted(solver.__all__)
    assert set(solver.__all__) == {
        "Bounds", "Budgets", "Chain", "Decision", "EntranceStart", "FreeStart", "InvalidInput",
        "Limits", "Outcome", "Partition", "PipeError", "ProofResult", "Spec", "Verdict", "decide",
        "find_orbits", "parse_query", "parse_spec", "partition", "prove", "run"}
    for name in solver.__all__:
        assert getattr(solver, name) is not None
