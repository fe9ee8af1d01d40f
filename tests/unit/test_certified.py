"""Answers that rest on a certificate (solver.certified), in this process.

* partition and fixed-slope prove answers from the CLI carry certificates certcheck accepts;
* ``pipechain certify`` accepts them, and exits non-zero on a corrupted one;
* a prove whose certificate the checker does not accept is never ``proved``;
* the partition route and Z3's path exploration agree on random fixed-slope queries.
"""

from __future__ import annotations

import io
import json
import random

import pytest
from gmpy2 import mpq

import certcheck
from cli.main import main
from solver.budgets import Budgets
from solver.certified import fixed_slope_prove_answer
from solver.geometry import Chain
from tests.budget import FAST, examples
from tests.certs import mutate, random_spec

ONE = {"chain": {"lengths": ["5"], "turns": [], "exit": "right"}, "start": {"slope": "1"}}
Z3_QUICK = Budgets(timeout_ms=3000)


@pytest.fixture
def run(monkeypatch, capsys):
    """``run(stdin, *argv)`` -> (status, stdout lines)."""

    def go(text, *argv):
        monkeypatch.setattr("sys.stdin", io.StringIO(text))
        status = main(list(argv))
        return status, capsys.readouterr().out.splitlines()

    return go


def _rational_specs(seed, n, **kw):
    rng = random.Random(seed)
    return [random_spec(rng, surd_rate=0.0, **kw) for _ in range(n)], rng


def _chain(spec):
    c = spec["chain"]
    return Chain.build([mpq(x) for x in c["lengths"]], c["turns"], c.get("exit", "end"))


def test_cli_partition_answers_carry_accepted_certificates(run):
    rng = random.Random(5)
    specs = [random_spec(rng, surd_rate=0.3) for _ in range(examples(25, fast=10))]
    rc, out = run("\n".join(json.dumps(s) for s in specs), "partition", "-")
    assert rc == 0
    answers = [json.loads(line) for line in out]
    assert len(answers) == len(specs)
    assert all(a["certificate"]["format"] == "pipechain-cert/2" for a in answers)
    # ``pipechain certify`` runs certcheck on each answer (checking them here first as well
    # would only run the same checker twice)
    rc, lines = run("\n".join(out), "certify", "-")
    assert rc == 0
    assert len(lines) == len(specs)
    for a, line in zip(answers, lines, strict=True):
        assert json.loads(line)["accepted"], (a["spec"], line)


def test_certify_exits_non_zero_on_a_corrupted_certificate(run, tmp_path):
    rc, out = run(json.dumps({"chain": {"lengths": ["5", "3"], "turns": ["right"]},
                              "start": {"slope": "3/2"}}), "partition", "-")
    assert rc == 0
    good = json.loads(out[0])
    rng = random.Random(1)
    for kind in ("outcome", "endpoint", "bounces", "step"):
        bad = mutate(good, kind, rng)
        path = tmp_path / f"{kind}.jsonl"
        path.write_text(json.dumps(good) + "\n" + json.dumps(bad) + "\n")
        rc, lines = run("", "certify", str(path))
        assert rc != 0, kind
        assert [json.loads(x)["accepted"] for x in lines] == [True, False], kind


def test_a_certificate_is_never_accepted_for_circular_joints(run):
    """A square chain's certificate says nothing of a chain with circular joints: grafting
    joints onto its spec makes it unsupported, while square joints change nothing."""
    rc, out = run(json.dumps({"chain": {"lengths": ["5", "3"], "turns": ["right"]},
                              "start": {"slope": "3/2"}}), "partition", "-")
    assert rc == 0
    good = json.loads(out[0])
    assert certcheck.check(good).accepted
    for joints, accepted in ((["square"], True), ([{"inner_radius": "1/2"}], False)):
        grafted = json.loads(json.dumps(good))
        grafted["spec"]["chain"]["joints"] = joints
        got = certcheck.check(grafted)
        assert got.accepted is accepted, got
    assert "circular joints" in got.reason


def test_cli_fixed_slope_prove_answers_carry_accepted_certificates(run):
    specs, rng = _rational_specs(7, 6, max_k=3, max_len=3, max_den=1, max_pq=3)
    for spec in specs:
        flag = rng.choice(["--for-all", "--exists"])
        rc, out = run(json.dumps(spec), "prove", "-", flag, rng.choice(["exit", "corner"]),
                      "--timeout-ms", "3000")
        assert rc == 0
        a = json.loads(out[0])
        assert a["method"] == "partition+certificate", a["routes"]
        assert a["verdict"] in ("proved", "refuted")
        assert a["routes"]["partition+certificate"]["checker"]["accepted"] is True
        assert certcheck.check(a).accepted


def test_a_prove_whose_certificate_is_not_accepted_is_not_proved(monkeypatch):
    chain = _chain(ONE)
    args = (chain, mpq(1), "up", ["exit", "corner"])
    kw = {"quantifier": "for-all", "budgets": Z3_QUICK, "crossings": 100_000}
    honest = fixed_slope_prove_answer(*args, **kw)
    assert honest["verdict"] == "proved"
    assert honest["agree"] is True   # Z3 proves it too: the drop must not fall back on it
    monkeypatch.setattr(certcheck, "check",
                        lambda answer: certcheck.Result(False, "rejected: by the test"))
    a = fixed_slope_prove_answer(*args, **kw)
    assert a["verdict"] == "unknown"
    assert "rejected: by the test" in a["reason"]
    assert a["method"] is None
    assert "certificate" not in a
    assert "witness" not in a
    assert a["routes"]["partition+certificate"]["claimed"] == "proved"
    assert a["routes"]["z3 path exploration"]["verdict"] == "proved"


def test_an_unsupported_certificate_is_unknown_not_rounded_up(monkeypatch):
    monkeypatch.setattr(certcheck, "check",
                        lambda answer: certcheck.Result(False, "unsupported: by the test"))
    a = fixed_slope_prove_answer(_chain(ONE), mpq(1), "up", ["returned"],
                                 quantifier="exists", budgets=Z3_QUICK, crossings=100_000)
    assert a["verdict"] == "unknown"
    assert "unsupported: by the test" in a["reason"]


def test_partition_route_and_z3_agree_on_random_fixed_slope_queries():
    specs, rng = _rational_specs(23, examples(20, fast=2), max_k=3, max_len=3, max_den=2,
                                 max_pq=4)
    counts = {"agree": 0, "z3 unknown": 0}
    for spec in specs:
        outcomes = sorted(set(rng.sample(["exit", "returned", "corner"], rng.randint(1, 2))))
        a = fixed_slope_prove_answer(_chain(spec), mpq(spec["start"]["slope"]),
                                     spec["start"]["heading"], outcomes,
                                     quantifier=rng.choice(["for-all", "exists"]),
                                     budgets=Z3_QUICK, crossings=100_000)
        assert a["agree"] is not False, a["routes"]
        assert a["verdict"] in ("proved", "refuted")
        assert certcheck.check(json.loads(json.dumps(a))).accepted
        counts["agree" if a["agree"] else "z3 unknown"] += 1
    print(counts)
    assert counts["agree"] >= len(specs) // 2


def test_a_certificate_over_its_cap_is_left_out_and_z3_decides_alone(monkeypatch, run):
    import solver.certificate

    monkeypatch.setattr(solver.certificate, "MAX_STEPS", 3)
    spec = {"chain": {"lengths": ["5", "3"], "turns": ["right"]}, "start": {"slope": "3/2"}}
    rc, out = run(json.dumps(spec), "partition", "-")
    assert rc == 0
    a = json.loads(out[0])
    assert a["certificate"] is None
    assert a["certificate_limit"]["certificate_steps"] == 3
    assert a["intervals"]
    p = fixed_slope_prove_answer(_chain(spec), mpq(3, 2), "up", ["exit"],
                                 quantifier="for-all", budgets=Z3_QUICK, crossings=100_000)
    assert p["routes"]["partition+certificate"]["verdict"] == "unknown"
    assert "certificate" not in p
    assert (p["verdict"], p["method"], p["agree"]) == ("refuted", "z3 path exploration", None)


# make test only: make test-fast checks chain A's jumped certificate at 1/10^6
# (tests/property/test_certificate_jumps.py) and the prove route's certificates (the CLI
# test above); 1/10^9 takes the same route as 1/10^6, jumps nested the same way
@pytest.mark.slow
@pytest.mark.parametrize("q", [10**6, 10**9])
def test_the_partition_route_decides_chain_a_at_small_slopes_with_a_jumped_certificate(q):
    """Chain A at 1/10^6 and 1/10^9: the plain walk's certificate would need millions of
    steps (over ``MAX_STEPS``); with jumps (format /3) it is small, the checker accepts
    it, and the partition route's verdict stands (a returned height refutes for-all exit;
    exists returned is proved)."""
    chain = Chain.build([mpq(4), mpq(20), mpq(22, 7), mpq(5), mpq(6)],
                        ["right", "right", "left", "right"], "end")
    for outcomes, quantifier, verdict in ((["exit"], "for-all", "refuted"),
                                          (["returned"], "exists", "proved")):
        a = fixed_slope_prove_answer(chain, mpq(1, q), "up", outcomes, quantifier=quantifier,
                                     budgets=Budgets(timeout_ms=500), crossings=100_000)
        route = a["routes"]["partition+certificate"]
        assert route["verdict"] == verdict, route
        assert route["checker"]["accepted"], route
        assert (a["verdict"], a["method"]) == (verdict, "partition+certificate")
        assert a["certificate"]["format"] == "pipechain-cert/3"
        if quantifier == "for-all" or not FAST:    # the served form, checked again (the
            # route's checker accepted both: under make test-fast the first only)
            assert certcheck.check(json.loads(json.dumps(a))).accepted
