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


def test_one_verdict_everywhere():
    """The Z3 queries, proofs_check, the service schema and the facade share one enum."""
    from proofs_check import verdicts as claim_verdicts
    from service.answers import ProofAnswer
    from solver.smt import queries
    from solver.verdicts import Verdict

    assert [v.value for v in Verdict] == ["proved", "refuted", "checked", "unknown"]
    assert solver.Verdict is Verdict
    assert queries.Verdict is Verdict
    assert claim_verdicts.Verdict is Verdict
    assert ProofAnswer.model_fields["verdict"].annotation is Verdict
