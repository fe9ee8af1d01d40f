"""A fixed-slope prove and its certificate: Z3's verdict, the certificate's claim and the
independent checker agree."""

from __future__ import annotations

import json
import random

import pytest
from gmpy2 import mpq

import certcheck
from solver.certificate import prove_certificate
from solver.geometry import Chain
from solver.partition import partition, partition_json
from solver.smt.queries import prove
from tests.certs import random_spec

pytestmark = pytest.mark.slow


@pytest.mark.parametrize("seed", range(6))
def test_prove_verdict_matches_certificate(seed):
    rng = random.Random(seed)
    spec = random_spec(rng, max_k=3, max_len=3, max_den=1, max_pq=3, surd_rate=0.0)
    c, st = spec["chain"], spec["start"]
    chain = Chain.build([mpq(x) for x in c["lengths"]], c["turns"], c["exit"])
    slope = mpq(st["slope"])
    outcomes, quantifier = [rng.choice(["exit", "returned", "corner"])], \
        rng.choice(["for-all", "exists"])
    z3_verdict = prove(chain, slope, st["heading"], outcomes, quantifier=quantifier).verdict.value
    p = partition(chain, slope, st["heading"])
    cert = prove_certificate(chain, slope, st["heading"], p, outcomes, quantifier)
    answer = json.loads(json.dumps({**partition_json(p, certificate=cert), "spec": spec,
                                    "verdict": z3_verdict}))
    assert cert["claim"]["verdict"] == z3_verdict
    assert certcheck.check(answer).accepted
    answer["verdict"] = "proved" if z3_verdict == "refuted" else "refuted"
    assert not certcheck.check(answer).accepted
