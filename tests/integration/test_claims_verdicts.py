"""Every verdict of the catalogue, pinned; and the vocabulary's rules, each a check that can fail.

Each claim is its own test (the costly ones marked ``slow``, :mod:`tests.catalogue`); the
totals over the whole catalogue are tests of their own.

proved: a universal method, evidence that re-derives (each saved SMT-LIB query is rerun by a
fresh Z3 and must answer unsat); checked: a finite class named as data; refuted: a replayed
counterexample; unknown: a reason from the list.
"""

from __future__ import annotations

from typing import Any

import pytest
import z3

from proofs_check.catalogue import ids, missing
from proofs_check.report import counts
from proofs_check.verdicts import (
    UNKNOWN_KINDS,
    Check,
    ClaimResult,
    Counterexample,
    FiniteClass,
    Proof,
    Unresolved,
    families,
    is_universal,
)
from solver.decide import decide
from solver.verdicts import Verdict
from tests.catalogue import RESULTS, claim_params

# claim id: (main verdict, readings' verdicts, repair's verdict)
EXPECTED: dict[str, tuple[str, tuple[str, ...], str | None]] = {
    "def:symmetric_bounce": ("checked", ('refuted',), None),
    "sec:terminology/definition-endblock": ("checked", ('refuted',), None),
    "sec:terminology/definition-epsB": ("proved", ('refuted', 'refuted'), None),
    "sec:terminology/definition-epsT": ("proved", ('refuted', 'refuted'), 'proved'),
    "sec:terminology/remark": ("proved", (), None),
    "rmk:special_case": ("refuted", ('proved', 'checked', 'refuted', 'proved'), 'checked'),
    "thm:classification": ("refuted", (), 'proved'),
    "tab:robot_cases_final#case1": ("refuted", (), 'proved'),
    "tab:robot_cases_final#case2": ("refuted", (), 'proved'),
    "tab:robot_cases_final#case3": ("refuted", (), 'proved'),
    "tab:robot_cases_final#case4": ("proved", (), None),
    "tab:robot_cases_final#case5": ("proved", (), 'proved'),
    "tab:robot_cases_final#case6": ("proved", (), 'proved'),
    "tab:robot_cases_final#case7": ("refuted", ('refuted', 'refuted'), 'proved'),
    "tab:robot_cases_final#case8": ("refuted", ('refuted', 'refuted'), 'proved'),
    "tab:robot_cases_final#case9": ("refuted", (), 'proved'),
    "lemma:first_collision": ("refuted", (), 'proved'),
    "lemma:top_sequences": ("refuted", (), 'proved'),
    "lem:periodic": ("proved", ('refuted', 'refuted', 'refuted'), 'proved'),
    "sec:rect/remark": ("refuted", ('proved', 'proved'), 'proved'),
    "rmk:aperiodic_dense": ("refuted", ('refuted', 'unknown', 'checked'), 'checked'),
    "lemma:shallow": ("refuted", ('proved', 'proved', 'refuted', 'refuted'), 'checked'),
    "def:chain": ("checked", ('refuted', 'refuted'), None),
    "sec:chains/remark": ("refuted", ('checked', 'checked'), 'checked'),
    "obs:angle": ("proved", ('proved',), None),
    "lem:angle_chain": ("proved", (), None),
    "def:transition": ("refuted", ('refuted', 'refuted', 'refuted'), 'proved'),
    "thm:propagation": ("refuted", ('refuted', 'refuted', 'refuted'), 'checked'),
    "def:chain-transition": ("refuted", ('refuted', 'proved'), 'checked'),
    "rem:structure": ("unknown", ('refuted', 'checked'), 'proved'),
    "thm:pi4_chain": ("refuted", ('checked', 'checked', 'refuted'), 'checked'),
    "lem:dichotomy": ("refuted", ('checked', 'refuted', 'refuted', 'proved'), 'checked'),
    "thm:irrational_chain": ("refuted", ('checked', 'refuted', 'unknown'), 'checked'),
    "cor:irrational_chain": ("refuted", ('refuted', 'checked'), 'checked'),
    "cor:rational_chain": ("checked", ('refuted',), 'checked'),
    "def:single_pass": ("checked", (), None),
    "thm:single_pass": ("refuted", ('refuted', 'refuted'), 'checked'),
    "def:return": ("refuted", ('refuted',), 'checked'),
    "def:global_state": ("refuted", (), 'checked'),
    "thm:composite": ("refuted", ('checked', 'refuted'), 'checked'),
    "thm:eventual": ("refuted", ('refuted', 'checked', 'refuted'), 'checked'),
    "tab:chain_summary#row1": ("refuted", ('checked', 'refuted', 'checked'), 'checked'),
    "tab:chain_summary#row2": ("refuted", ('checked', 'refuted', 'checked'), 'checked'),
    "tab:chain_summary#row3": ("refuted", ('checked', 'refuted', 'checked'), 'checked'),
    "tab:chain_summary#row4": ("refuted", ('refuted', 'checked', 'refuted'), 'checked'),
    "tab:chain_summary#row5": ("checked", (), 'checked'),
    "sec:circular/theorem": ("refuted", ('refuted', 'unknown', 'checked'), 'proved'),
    "apx:B/remark": ("refuted", ('refuted', 'checked'), 'checked'),
}


# every claim of the catalogue that has a check, in the catalogue's order
CLAIMS = [i for i in ids() if i not in missing()]
EACH = claim_params(CLAIMS)


@pytest.fixture(scope="module")
def results() -> dict[str, ClaimResult]:
    return RESULTS


def _checks(r: ClaimResult) -> list[tuple[str, Check]]:
    out = [(r.id, r.check)]
    out += [(f"{r.id} / {rd.reading}", rd.check) for rd in r.readings]
    if r.repair:
        out.append((f"{r.id} / repair", r.repair.check))
    return out


def test_every_claim_of_the_catalogue_is_pinned():
    assert sorted(CLAIMS) == sorted(EXPECTED)


@pytest.mark.parametrize("claim_id", EACH)
def test_every_verdict_is_pinned(results, claim_id):
    r = results[claim_id]
    got = (r.verdict.value, tuple(rd.check.verdict.value for rd in r.readings),
           r.repair.check.verdict.value if r.repair else None)
    assert got == EXPECTED[claim_id]


@pytest.mark.slow
def test_the_counts(results):
    assert counts([results[i] for i in CLAIMS]) == {
        "claims": {"proved": 9, "refuted": 32, "checked": 6, "unknown": 1},
        "readings": {"proved": 9, "refuted": 46, "checked": 21, "unknown": 3},
        "repairs": {"proved": 17, "refuted": 0, "checked": 22, "unknown": 0},
    }


def _smtlib(ev: Any) -> list[str]:
    if isinstance(ev, dict):
        return [v for k, v in ev.items() if k == "smtlib" and isinstance(v, str)] + [
            s for k, v in ev.items() if k != "smtlib" for s in _smtlib(v)]
    if isinstance(ev, list):
        return [s for v in ev for s in _smtlib(v)]
    return []


@pytest.mark.parametrize("claim_id", EACH)
def test_no_proved_rests_on_a_finite_class(results, claim_id):
    for where, c in _checks(results[claim_id]):
        if c.verdict is Verdict.PROVED:
            assert is_universal(c.method), where
            assert c.scope == "every case", where
            assert "over the class" not in c.reason, where
            assert isinstance(c.typed_evidence(), Proof)


def _proved_texts(r: ClaimResult) -> list[tuple[str, str]]:
    """The SMT-LIB texts the proofs of the claim keep, each a Z3 proof's certificate."""
    texts: list[tuple[str, str]] = []
    for where, c in _checks(r):
        if c.verdict is Verdict.PROVED:
            found = _smtlib(c.evidence)
            z3_family = any(f.endswith("z3") for f in families(c.method))
            # an End Block proof with no query: no path could break it (paths enumerated)
            vacuous = c.evidence.get("queries") == [] and c.evidence.get("paths", 0) > 0
            assert found or vacuous or not z3_family, f"{where}: a Z3 proof without SMT-LIB"
            assert c.evidence, f"{where}: a proof without evidence"
            texts += [(where, t) for t in found]
    return texts


@pytest.mark.parametrize("claim_id", EACH)
def test_every_proved_z3_certificate_is_rederived_by_a_fresh_solver(results, claim_id):
    """Each SMT-LIB text kept as a proof's certificate is rerun and must be unsat."""
    seen = set()
    for where, text in _proved_texts(results[claim_id]):
        if text in seen:
            continue
        seen.add(text)
        solver = z3.Solver()
        solver.set("timeout", 60_000)
        solver.from_string(text)
        assert solver.check() == z3.unsat, where


@pytest.mark.slow
def test_the_proofs_keep_at_least_20_smtlib_texts(results):
    assert sum(len(_proved_texts(results[i])) for i in CLAIMS) >= 20


def _proof_texts(results: dict[str, ClaimResult]) -> list[tuple[str, str]]:
    seen: dict[str, str] = {}
    for where, c in (wc for i in CLAIMS for wc in _checks(results[i])):
        if c.verdict is Verdict.PROVED:
            for text in _smtlib(c.evidence):
                seen.setdefault(text, where)
    return [(where, text) for text, where in seen.items()]


@pytest.mark.slow
def test_cvc5_never_contradicts_a_z3_proof_of_the_catalogue(results):
    """The second solver re-decides every SMT-LIB text that a proof of the catalogue keeps.

    A ``sat`` from cvc5 where Z3 said ``unsat`` would be a disagreement (the claim could not
    stay proved); cvc5 running out of time is an honest unknown, counted but allowed.
    """
    from solver.smt.cvc5_backend import run_script

    answers: dict[str, int] = {}
    for where, text in _proof_texts(results):
        for check in run_script(text, timeout_ms=10_000):
            assert check.status != "sat", f"{where}: cvc5 says sat where Z3 said unsat"
            answers[check.status] = answers.get(check.status, 0) + 1
    print(f"cvc5 on the catalogue's proofs: {answers}")
    assert answers.get("unsat", 0) >= 2 * answers.get("unknown", 0)


def _named_classes(r: ClaimResult) -> tuple[int, int]:
    """Each checked verdict of the claim names its class; how many classes are data, and
    how many of those are a whole slope interval."""
    n_data = n_range = 0
    for where, c in _checks(r):
        if c.verdict is Verdict.CHECKED:
            cls = c.typed_evidence()
            assert isinstance(cls, FiniteClass)
            assert cls.description, where
            n_data += bool(cls.data)
            if cls.data:
                assert cls.data["k"], where
                assert cls.data["lengths"], where
                # a finite set of slopes, or a whole interval [A, B] (the atlas)
                assert cls.data.get("slopes") or len(cls.data["slope_range"]) == 2, where
                n_range += "slope_range" in cls.data
    return n_data, n_range


@pytest.mark.parametrize("claim_id", EACH)
def test_every_checked_names_its_class(results, claim_id):
    _named_classes(results[claim_id])


@pytest.mark.slow
def test_the_checked_classes_are_data_and_slope_intervals(results):
    named = [_named_classes(results[i]) for i in CLAIMS]
    assert sum(n_data for n_data, _ in named) >= 25
    # whole slope intervals: the irrational-slope readings and rmk:aperiodic_dense
    assert sum(n_range for _, n_range in named) >= 5


@pytest.mark.parametrize("claim_id", EACH)
def test_every_refuted_check_replays(results, claim_id):
    for where, c in _checks(results[claim_id]):
        if c.verdict is Verdict.REFUTED:
            cex = c.typed_evidence()
            assert isinstance(cex, Counterexample)
            spec = cex.case.get("spec")
            if isinstance(spec, dict) and "chain" in spec and "outcome" in cex.case:
                assert decide(spec).outcome.value == cex.case["outcome"], where


@pytest.mark.parametrize("claim_id", EACH)
def test_every_unknown_says_why(results, claim_id):
    kinds = set()
    for where, c in _checks(results[claim_id]):
        if c.verdict is Verdict.UNKNOWN:
            why = c.typed_evidence()
            assert isinstance(why, Unresolved)
            assert why.kind in UNKNOWN_KINDS, where
            kinds.add(why.kind)
    assert kinds <= {"outside-model", "not-computable"}


def test_measure_zero_failures_are_told_apart(results):
    assert results["rmk:special_case"].failure == "measure-zero"
    assert results["thm:pi4_chain"].failure == "measure-zero"
    assert results["thm:classification"].failure == "open set"
    assert results["def:transition"].failure == "open set"
    assert results["lem:periodic"].failure == ""


def test_def_transition_is_judged_on_what_the_map_is_for(results):
    r = results["def:transition"]
    assert r.verdict is Verdict.REFUTED
    assert "entry position" in r.check.reason
    assert r.repair is not None
    assert r.repair.check.verdict is Verdict.PROVED     # only the range property holds
    assert all(rd.check.verdict is Verdict.REFUTED for rd in r.readings)


def test_a_finite_method_is_capped_at_checked():
    c = Check(Verdict.PROVED, "engine-exhaustive", "no counterexample over the class (x)")
    assert c.verdict is Verdict.CHECKED
    mixed = Check(Verdict.PROVED, "engine-exhaustive + endblock-z3", "both")
    assert mixed.verdict is Verdict.CHECKED
    assert Check(Verdict.PROVED, "endblock-z3", "Z3").verdict is Verdict.PROVED
    with pytest.raises(ValueError, match="counterexample"):
        Check(Verdict.REFUTED, "engine-search", "no data")
    with pytest.raises(ValueError, match="unknown method family"):
        families("guesswork")
