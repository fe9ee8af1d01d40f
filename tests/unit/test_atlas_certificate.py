"""Atlas certificates: the independent checker accepts the atlas's and rejects tampering."""

from __future__ import annotations

import copy
import json
from fractions import Fraction

import pytest
from gmpy2 import mpq

from certcheck.atlas import Laurent, check_atlas
from solver.atlas import atlas
from solver.atlas.certificate import atlas_certificate
from solver.geometry import Chain

CHAIN = Chain.build([mpq(5), mpq(3), mpq(4)], ["right", "left"])


@pytest.fixture(scope="module")
def cert():
    at = atlas(CHAIN, "up", slopes=("3/2", "2"))
    return json.loads(json.dumps(atlas_certificate(at, quantifier="for-all",
                                                   outcomes=["exit", "corner"])))


def test_the_atlas_certificate_is_accepted(cert):
    result = check_atlas(cert)
    assert result.accepted, result.reason
    assert result.reason.startswith("15 cells, ")
    assert cert["claim"]["verdict"] == "refuted"  # some cells return


def test_a_single_pipe_claim_is_proved_and_checked():
    at = atlas(Chain.build([mpq(2)], []), "up", slopes=("1/2", "2"))
    c = atlas_certificate(at, quantifier="for-all", outcomes=["exit", "corner"])
    assert c["claim"]["verdict"] == "proved"
    assert check_atlas(c).accepted


def _first(cert, kind, outcome=None):
    return next(j for j, e in enumerate(cert[kind]) if outcome is None or e["outcome"] == outcome)


@pytest.mark.parametrize("tamper", [
    "cell outcome", "cell dropped", "vertex moved", "edge dropped", "vertex dropped",
    "bounces", "verdict", "steps", "slopes"])
def test_tampering_is_rejected(cert, tamper):
    bad = copy.deepcopy(cert)
    if tamper == "cell outcome":
        j = _first(bad, "cells", "returned")
        bad["cells"][j]["outcome"] = "exit"
    elif tamper == "cell dropped":
        del bad["cells"][3]
    elif tamper == "vertex moved":
        v = bad["cells"][0]["vertices"][0]
        v[1] = str(mpq(v[1]) + mpq(1, 1000))
    elif tamper == "edge dropped":
        del bad["edges"][_first(bad, "edges", "corner")]
    elif tamper == "vertex dropped":
        del bad["vertices"][0]
    elif tamper == "bounces":
        bad["edges"][0]["bounces"] += 1
    elif tamper == "verdict":
        bad["claim"]["verdict"] = "proved"
    elif tamper == "steps":
        bad["cells"][0]["steps"] = bad["cells"][0]["steps"][:-1]
    else:
        bad["slopes"] = ["3/2", "3"]
    result = check_atlas(bad)
    assert not result.accepted
    assert result.reason.startswith("rejected")


def test_laurent_forms():
    s = Laurent({1: Fraction(1)})
    assert (1 / s) * s == 1
    assert (s + 1 - s).constant() == 1
    assert (s * 2).constant() is None


def test_python_m_certcheck_takes_an_atlas_answer(cert):
    import io

    from certcheck.__main__ import run_lines

    out = io.StringIO()
    assert run_lines(io.StringIO(json.dumps({"certificate": cert}) + "\n"), out) == 0
    assert json.loads(out.getvalue())["accepted"] is True


def test_a_complete_atlas_verdict_stands_only_with_its_certificate(monkeypatch):
    import certcheck.atlas
    from certcheck import Result
    from solver.atlas.prove import prove_over_range

    chain = Chain.build([mpq(2)], [])
    args = (chain, "up", ["exit", "returned", "corner"])
    kw = {"quantifier": "for-all", "slope_range": (mpq(1, 2), mpq(2))}
    ok = prove_over_range(*args, **kw)
    assert ok.verdict.value == "proved"
    assert ok.bound["certificate"]["accepted"] is True
    monkeypatch.setattr(certcheck.atlas, "check_atlas",
                        lambda cert: Result(False, "rejected: tampered"))
    bad = prove_over_range(*args, **kw)
    assert bad.verdict.value == "unknown"
    assert "certificate was not accepted" in bad.reason
