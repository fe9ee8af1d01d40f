"""Certificates: the independent checker accepts what the project emits, rejects corruptions.

(1) every certificate of many random partitions is accepted; (2) each kind of
corruption is rejected, every time; (3) the engine and the checker agree at random
heights.  Seeded ``random`` keeps the run fixed; bench/certificates.py runs more.
(1) and (2) also for answers at small slopes, whose long step lists are compressed
(format /2), with the corruptions of the compressed form.
"""

from __future__ import annotations

import ast
import pathlib
import random
from fractions import Fraction

import pytest
from gmpy2 import mpq

import certcheck
from certcheck.numbers import Field
from certcheck.replay import Chain as CheckChain
from certcheck.replay import Domain, replay
from certcheck.steps import steps_of
from solver.engine import EntranceStart, run
from solver.geometry import Chain
from tests.budget import examples
from tests.certs import (
    MUTATIONS,
    PACKED_MUTATIONS,
    answer_for,
    long_spec,
    mutate,
    random_spec,
    slope_of,
)

SMALL = {"max_len": 4, "max_den": 2, "max_pq": 4}
# each corruption is applied to the first rational answers and the last surd ones (a surd
# certificate takes the checker about 50 times as long as a rational one)
CORRUPTED = examples(200, fast=40)
SURDS_CORRUPTED = examples(15, fast=1)


def _answers(seed: int, n: int, surd_rate: float) -> list[dict]:
    rng = random.Random(seed)
    return [answer_for(random_spec(rng, surd_rate=surd_rate, **SMALL)) for _ in range(n)]


@pytest.fixture(scope="module")
def rational_answers() -> list[dict]:
    return _answers(1, examples(1200, fast=60), 0.0)  # the corruptions take the first ones


@pytest.fixture(scope="module")
def surd_answers() -> list[dict]:
    return _answers(2, examples(40, fast=3), 1.0)


@pytest.fixture(scope="module")
def packed_answers() -> list[dict]:
    """Answers at small slopes with at least one compressed step list."""
    rng = random.Random(4)
    out: list[dict] = []
    while len(out) < examples(40, fast=4):
        a = answer_for(long_spec(rng))
        if any(isinstance(e["steps"], dict) for e in a["certificate"]["cover"]):
            out.append(a)
    return out


def test_accepts_every_compressed_certificate(packed_answers):
    for a in packed_answers:
        assert a["certificate"]["format"] == "pipechain-cert/2"
        r = certcheck.check(a)
        assert r.accepted, (a["spec"], r.reason)


def _rejected(pool: list[dict], kind: str) -> int:
    """How many answers of ``pool`` the corruption ``kind`` applies to; each corrupted
    certificate must be rejected (with a reason), else the test fails."""
    rng = random.Random(kind)
    tried = 0
    for a in pool:
        bad = mutate(a, kind, rng)
        if bad is None:
            continue
        tried += 1
        r = certcheck.check(bad)
        assert not r.accepted, (kind, a["spec"])
        assert r.reason.startswith("rejected: "), (kind, r.reason)
    return tried


@pytest.mark.parametrize("kind", PACKED_MUTATIONS)
def test_rejects_every_corruption_of_compressed_steps(kind, packed_answers):
    assert _rejected(packed_answers, kind) >= len(packed_answers) // 4


def test_compressed_steps_need_format_2(packed_answers):
    a = {**packed_answers[0], "certificate": {**packed_answers[0]["certificate"],
                                              "format": "pipechain-cert/1"}}
    assert "steps must be a list (format /1)" in certcheck.check(a).reason


@pytest.fixture(scope="module")
def verdicts(rational_answers, surd_answers) -> list[tuple[dict, certcheck.Result]]:
    return [(a, certcheck.check(a)) for a in rational_answers + surd_answers]


def test_accepts_every_emitted_certificate(verdicts):
    for a, r in verdicts:
        assert r.accepted, (a["spec"], r.reason)


@pytest.mark.parametrize("kind", MUTATIONS)
def test_rejects_every_corruption(kind, verdicts):
    pool = [a for a, r in verdicts[:CORRUPTED] + verdicts[-SURDS_CORRUPTED:] if r.accepted]
    assert _rejected(pool, kind) >= CORRUPTED // 2


def test_engine_and_checker_agree_at_random_heights(rational_answers, surd_answers):
    rng = random.Random(3)
    for a in rational_answers[:400] + surd_answers[:20]:
        spec, cert = a["spec"], a["certificate"]
        c = spec["chain"]
        chain = Chain.build([mpq(x) for x in c["lengths"]], c["turns"], c["exit"])
        mine = CheckChain([Fraction(x) for x in c["lengths"]], c["turns"], c["exit"])
        field = Field(cert["field"])
        slope, heading = slope_of(spec["start"]["slope"]), spec["start"]["heading"]
        for _ in range(3):
            y = Fraction(rng.randint(1, 999), 1000)
            entry = next(e for j, e in enumerate(cert["cover"]) if (
                field.num(e["from"]) < y < field.num(e["to"]) if j % 2 == 0
                else field.num(e["y0"]) == y))
            d = run(chain, EntranceStart(mpq(y) if field.degree == 1 else
                                         slope.field.element(mpq(y)), slope, heading))
            assert (d.outcome.value, d.bounces) == (entry["outcome"], entry["bounces"])
            dom = Domain(field.num(str(y)), field.num(str(y)), point=True)
            steps = steps_of(entry["steps"], compressed=True)
            assert replay(mine, field.num(cert["slope"]), heading, dom, steps) == \
                (entry["outcome"], entry["bounces"])


def test_worked_cases_and_unsupported():
    a = answer_for({"chain": {"lengths": ["5"], "turns": [], "exit": "right"},
                    "start": {"slope": "5/2", "heading": "up"}})
    assert certcheck.check(a).accepted
    cube = {"spec": {"chain": a["spec"]["chain"], "start": {"slope": "2**(1/3)"}},
            "certificate": {**a["certificate"], "field": {"minpoly": ["-2", "0", "0", "1"],
                                                          "interval": ["1", "2"]}}}
    r = certcheck.check(cube)   # a degree-3 field is read now; its slope is not the spec's
    assert r.reason.startswith("rejected: slope differs from the spec"), r.reason
    big = {**cube, "certificate": {**cube["certificate"], "field": {
        "minpoly": ["-2"] + ["0"] * 69 + ["1"], "interval": ["1", "2"]}}}
    assert certcheck.check(big).reason.startswith("unsupported: slope of degree 70")
    free = {"spec": {"chain": a["spec"]["chain"],
                     "start": {"point": ["1", "1/2"], "velocity": ["1", "1"]}},
            "certificate": a["certificate"]}
    assert certcheck.check(free).reason == "unsupported: free starts"
    other = {**a, "spec": {**a["spec"], "start": {"slope": "2", "heading": "up"}}}
    assert certcheck.check(other).reason.startswith("rejected: slope differs from the spec")


def test_no_phantom_bounce_on_a_wall_line_at_an_irrational_slope():
    """Regression: an algebraic zero was truthy, so the engine counted one reflection twice
    when it entered a unit segment exactly on a wall line (the checker found it)."""
    s = slope_of("2*sqrt(7)")
    theta = s.field.theta
    y = 6 - theta * mpq(29, 28)          # 6 - 29*sqrt(7)/14, a point of the partition
    assert 0 < y < 1
    chain = Chain.build([mpq(2), mpq(3), mpq(2), mpq(1)], ["left", "left", "right"], "right")
    d = run(chain, EntranceStart(y, s, "up"))
    assert (d.outcome.value, d.bounces) == ("exit", 20)   # one reflection at (-1, 4)
    a = answer_for({"chain": chain.as_json(), "start": {"slope": "2*sqrt(7)", "heading": "up"}})
    assert certcheck.check(a).accepted


def test_checker_surface_and_malformed_input():
    assert certcheck.__all__ == ["FORMAT", "FORMATS", "Result", "check"]
    assert not certcheck.check({}).accepted
    deep = {"chain": {"lengths": ["1"], "turns": [], "exit": "end"},
            "start": {"slope": "(" * 900 + "1" + ")" * 900},
            "certificate": {"format": "pipechain-cert/1", "heading": "up", "field": None,
                            "slope": "1", "cover": []}}
    assert not certcheck.check(deep).accepted


def test_checker_imports_nothing_from_solver():
    for path in pathlib.Path(certcheck.__file__).parent.glob("*.py"):
        for node in ast.walk(ast.parse(path.read_text())):
            names = [a.name for a in node.names] if isinstance(node, ast.Import) else \
                [node.module or ""] if isinstance(node, ast.ImportFrom) else []
            assert not any(n.split(".")[0] in ("solver", "service", "proofs_check")
                           for n in names), path


def test_jsonl_loop(rational_answers, tmp_path):
    import io
    import json

    from certcheck.__main__ import main, run_lines
    good = json.dumps(rational_answers[0])
    bad = json.dumps(mutate(rational_answers[0], "outcome", random.Random(0)))
    out = io.StringIO()
    assert run_lines(io.StringIO(good + "\n\n" + good + "\n"), out) == 0
    assert [json.loads(x)["accepted"] for x in out.getvalue().splitlines()] == [True, True]
    f = tmp_path / "answers.jsonl"
    f.write_text(good + "\n" + bad + "\nnot json\n")
    assert main([str(f)]) == 1
