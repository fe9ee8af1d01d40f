"""Certificates that jump (format /3) against the plain walk's (format /2).

Random chains at small slopes (rational ``1/q`` and ``sqrt(d)/q``, small ``q`` so that
the plain walk runs too), their certificates built twice: with jumps wherever the
accelerated engine jumps (``PLAIN_CROSSINGS = 0``) and with every step walked.  The two
are accepted alike, state the same pieces, and stand for the same steps.  Every
corruption of a jump is rejected: its count one more or one less (the length fixed up,
so that only the jump's own check can catch it), a step of its block, the bounces, and a
block that repeats as steps but does not come back moved by a constant (a true list of
steps, accepted plainly, whose jump is not a translation).
"""

from __future__ import annotations

import copy
import json
import random
from collections.abc import Iterator
from fractions import Fraction
from typing import Any

import pytest
from gmpy2 import mpq

import certcheck
import certcheck.jumps
import solver.certificate
from certcheck.numbers import Field
from certcheck.replay import Chain as CheckChain
from certcheck.replay import Domain, Walk
from certcheck.steps import expand, steps_of
from solver.certificate import certificate
from solver.certified import spec_json
from solver.geometry import Chain
from solver.partition import partition, partition_json
from tests.budget import examples
from tests.certificate_pairs import assert_alike
from tests.certs import random_spec, slope_of

SURDS = ["sqrt(2)/{q}", "sqrt(3)/{q}", "(1 + sqrt(5))/{q}", "{q}*sqrt(2)"]
RATIONAL_PAIRS = examples(30, fast=6)
SURD_PAIRS = examples(12, fast=1)   # a surd certificate takes about 0.1 s to check (and
# finding one about 0.3 s: most surd draws give no jump)


def _answer(chain: Chain, spec: dict[str, Any], plain: bool) -> dict[str, Any]:
    slope, heading = slope_of(spec["start"]["slope"]), spec["start"]["heading"]
    p = partition(chain, slope, heading)
    saved = solver.certificate.PLAIN_CROSSINGS
    solver.certificate.PLAIN_CROSSINGS = 1 << 62 if plain else 0
    try:
        cert = certificate(chain, slope, heading, p)
    finally:
        solver.certificate.PLAIN_CROSSINGS = saved
    return json.loads(json.dumps({**partition_json(p, certificate=cert), "spec": spec}))


def _pairs(seed: int, n: int, surd_rate: float) -> list[tuple[dict, dict]]:
    """``n`` pairs (jumped answer, plain answer) whose jumped certificate has a jump."""
    rng = random.Random(seed)
    out: list[tuple[dict, dict]] = []
    while len(out) < n:
        spec = random_spec(rng, max_k=5, max_len=6, max_den=3, surd_rate=0.0)
        q = rng.randint(30, 80 if surd_rate else 200)   # a surd's check costs more
        spec["start"]["slope"] = rng.choice(SURDS).format(q=q) if rng.random() < surd_rate \
            else str(Fraction(rng.choice([1, 1, 2, 3]), q))
        c = spec["chain"]
        chain = Chain.build([mpq(x) for x in c["lengths"]], c["turns"], c["exit"])
        jumped = _answer(chain, spec, plain=False)
        if jumped["certificate"]["format"] == "pipechain-cert/3":
            out.append((jumped, _answer(chain, spec, plain=True)))
    return out


@pytest.fixture(scope="module")
def pairs() -> list[tuple[dict, dict]]:
    return _pairs(11, RATIONAL_PAIRS, 0.0) + _pairs(12, SURD_PAIRS, 1.0)


def test_jumped_and_plain_certificates_agree(pairs):
    surds = 0
    for jumped, plain in pairs:
        assert plain["certificate"]["format"] == "pipechain-cert/2"
        assert_alike(jumped, plain)
        surds += jumped["certificate"]["field"] is not None
    assert surds >= SURD_PAIRS


def _jumps(x: Any) -> Iterator[dict[str, Any]]:
    """Every jump in step items (or lists of them), at any depth."""
    if isinstance(x, dict):
        yield x
        yield from _jumps(x["repeat"])
    elif isinstance(x, list):
        for y in x:
            yield from _jumps(y)


def _jumped_entries(answer: dict[str, Any]) -> list[dict[str, Any]]:
    return [e for e in answer["certificate"]["cover"] if isinstance(e["steps"], dict)
            and any(True for _ in _jumps([e["steps"]["items"], e["steps"]["rules"]]))]


def _fix_length(steps: dict[str, Any]) -> None:
    steps["length"] = sum(1 for _ in expand(steps["items"], steps["rules"],
                                            len(steps["rules"]), jumps=True))


def _corrupt(answer: dict[str, Any], kind: str, rng: random.Random) -> dict[str, Any] | None:
    a = copy.deepcopy(answer)
    entry = rng.choice(_jumped_entries(a))
    steps = entry["steps"]
    jumps = [j for j in _jumps([steps["items"], steps["rules"]]) if j["times"] > 1]
    if not jumps:
        return None
    jump = rng.choice(jumps)
    if kind in ("more", "fewer"):
        jump["times"] += 1 if kind == "more" else -1
        _fix_length(steps)
    elif kind == "bounces":
        entry["bounces"] += rng.choice([-1, 1, jump["times"]])
    else:   # a step of the block
        sites = [i for i, s in enumerate(jump["repeat"]) if isinstance(s, str)]
        if not sites:
            return None
        i = rng.choice(sites)
        s = jump["repeat"][i]
        jump["repeat"][i] = rng.choice([t for t in "seb" if t != s]) if s[0] != "f" else \
            f"f{int(s[1:].rstrip('w')) + 1}"
    return a


@pytest.mark.parametrize("kind", ["more", "fewer", "bounces", "block step"])
def test_rejects_every_corruption_of_a_jump(kind, pairs):
    rng = random.Random(kind)
    reasons = []
    for jumped, _ in pairs[:RATIONAL_PAIRS + 3]:
        bad = _corrupt(jumped, kind, rng)
        if bad is None:
            continue
        r = certcheck.check(bad)
        assert not r.accepted, (kind, jumped["spec"])
        assert r.reason.startswith("rejected: "), (kind, r.reason)
        reasons.append(r.reason)
    assert len(reasons) >= RATIONAL_PAIRS // 2
    if kind == "more":   # the extra repetition leaves the block's branches: a sign check
        assert sum("need" in r for r in reasons) >= len(reasons) // 2, reasons


def _states(ch: CheckChain, slope: Any, heading: str, dom: Domain, steps: list[str]
            ) -> list[Any]:
    walk = Walk(ch, slope, heading, dom)
    out = [walk.state()]
    for s in steps:
        walk.step(s)
        out.append(walk.state())
    return out


def _unclosed(answer: dict[str, Any]) -> dict[str, Any] | None:
    """The answer with one true repetition of steps written as a jump whose block does not
    come back moved by a constant (``w`` or ``u`` moved by a form in ``y0``), or None."""
    cert, spec = answer["certificate"], answer["spec"]
    c = spec["chain"]
    ch = CheckChain([Fraction(x) for x in c["lengths"]], c["turns"], c["exit"])
    field = Field(cert["field"])
    slope = field.num(cert["slope"])
    for j in range(0, len(cert["cover"]), 2):
        entry = cert["cover"][j]
        if not entry["steps"]:
            continue
        steps = list(steps_of(entry["steps"], compressed=True, jumps=True))
        dom = Domain(field.num(entry["from"]), field.num(entry["to"]), point=False)
        states = _states(ch, slope, cert["heading"], dom, steps)
        for a in range(len(steps)):
            for p in range(1, 17):
                b = a + p
                if steps[a:b] != steps[b:b + p] or b + p > len(steps):
                    continue
                x, y = states[a], states[b]
                if (x[0], x[3], x[4], x[5]) != (y[0], y[3], y[4], y[5]):
                    continue
                if (y[1] - x[1]).const() is not None and (y[2] - x[2]).const() is not None:
                    continue
                bad = copy.deepcopy(answer)
                items = [*steps[:a], {"repeat": steps[a:b], "times": 2}, *steps[b + p:]]
                bad["certificate"]["format"] = "pipechain-cert/3"
                bad["certificate"]["cover"][j]["steps"] = {"length": len(steps),
                                                           "items": items, "rules": []}
                return bad
    return None


def test_rejects_a_block_that_does_not_close(pairs):
    """The steps are right (the /2 answer is accepted), but a jump over them is not."""
    found = 0
    for _, plain in pairs[:12]:
        bad = _unclosed(plain)
        if bad is None:
            continue
        found += 1
        r = certcheck.check(bad)
        assert not r.accepted
        assert "is not moved by a constant" in r.reason, r.reason
    assert found >= 3


def test_the_checkers_bounds(pairs, monkeypatch):
    jumped = pairs[0][0]
    assert certcheck.check(jumped).accepted
    monkeypatch.setattr(certcheck.jumps, "MAX_LEVELS", 0)
    assert "jumps nested deeper than 0" in certcheck.check(jumped).reason
    monkeypatch.setattr(certcheck.jumps, "MAX_LEVELS", 4)
    monkeypatch.setattr(certcheck.jumps, "MAX_WORK", 10)
    assert "the check replays more than 10 steps" in certcheck.check(jumped).reason
    monkeypatch.undo()
    as2 = {**jumped, "certificate": {**jumped["certificate"], "format": "pipechain-cert/2"}}
    assert "bad step item" in certcheck.check(as2).reason
    for times in (0, -1, "2", 2.0, True):
        bad = copy.deepcopy(jumped)
        entry = _jumped_entries(bad)[0]
        next(_jumps([entry["steps"]["items"], entry["steps"]["rules"]]))["times"] = times
        assert not certcheck.check(bad).accepted, times
    # a jump's block must not end the trajectory
    bad = copy.deepcopy(pairs[0][1])
    entry = bad["certificate"]["cover"][0]
    steps = list(steps_of(entry["steps"], compressed=True))
    entry["steps"] = {"length": len(steps),
                      "items": [*steps[:-1], {"repeat": steps[-1:], "times": 1}], "rules": []}
    bad["certificate"]["format"] = "pipechain-cert/3"
    assert "a jump's block reaches the outcome" in certcheck.check(bad).reason


def test_the_producer_nests_no_deeper_than_the_checker_reads():
    assert 1 <= solver.certificate.MAX_JUMP_LEVELS <= certcheck.jumps.MAX_LEVELS


def _depth(x: Any) -> int:
    if isinstance(x, dict):
        return 1 + _depth(x["repeat"])
    return max([_depth(y) for y in x] + [0]) if isinstance(x, list) else 0


def test_chain_a_at_small_slopes_is_certified(monkeypatch):
    """At 1/10^6 the jumps nest (a jump over blocks that hold jumps: two indices)."""
    chain = Chain.build([mpq(4), mpq(20), mpq(22, 7), mpq(5), mpq(6)],
                        ["right", "right", "left", "right"], "end")
    for q, nested in ((10**6, 2), (10**9, 1))[:examples(2, fast=1)]:
        p = partition(chain, mpq(1, q), "up")
        cert = certificate(chain, mpq(1, q), "up", p)
        assert cert["format"] == "pipechain-cert/3"
        assert max(_depth([e["steps"]["items"], e["steps"]["rules"]])
                   for e in cert["cover"]) == nested
        a = json.loads(json.dumps({**partition_json(p, certificate=cert),
                                   "spec": spec_json(chain, mpq(1, q), "up")}))
        assert certcheck.check(a).accepted
        assert len(json.dumps(cert)) < 20_000
        if nested > 1:
            monkeypatch.setattr(certcheck.jumps, "MAX_LEVELS", nested - 1)
            assert f"jumps nested deeper than {nested - 1}" in certcheck.check(a).reason
            monkeypatch.undo()


def _translations(answer: dict[str, Any]) -> list[dict[str, Any]]:
    """Every translation jump (no shift) of the answer's certificate."""
    return [j for e in _jumped_entries(answer)
            for j in _jumps([e["steps"]["items"], e["steps"]["rules"]]) if "shift" not in j]


def test_surd_jumps_give_their_delta(pairs):
    """At an irrational slope every translation jump says its delta (``by``: the checker
    replays its block once); at a rational one none does (the ``/3`` of before)."""
    surd = [a for a, _ in pairs if a["certificate"]["field"] is not None]
    assert len(surd) >= SURD_PAIRS
    for jumped, _ in pairs:
        moves = _translations(jumped)
        gives = [("by" in j) for j in moves]
        assert all(gives) if jumped["certificate"]["field"] else not any(gives), jumped["spec"]
    assert sum(len(_translations(a)) for a in surd) >= SURD_PAIRS


def test_a_surd_jump_without_its_delta_is_read_as_before(pairs):
    for jumped, _ in pairs[RATIONAL_PAIRS:RATIONAL_PAIRS + 4]:
        bare = copy.deepcopy(jumped)
        for j in _translations(bare):
            j.pop("by")
        assert certcheck.check(bare).accepted, jumped["spec"]


def _bump(x: Any, k: int, by: Fraction) -> Any:
    """The certificate's number ``x`` (a rational text or field coefficients) with
    coefficient ``k`` moved by ``by``."""
    cs = [Fraction(c) for c in (x if isinstance(x, list) else [x, "0"])]
    cs[k] += by
    return [str(c) for c in cs]


def test_rejects_a_wrong_delta(pairs):
    """A ``by`` off by a rational or an irrational amount, in ``u`` or in ``w``, or not two
    numbers of the field, is rejected: the block's end tells its true delta."""
    rng = random.Random(5)
    surd = [a for a, _ in pairs[RATIONAL_PAIRS:]]
    tried = 0
    for jumped in surd:
        for _ in range(2):
            bad = copy.deepcopy(jumped)
            jump = rng.choice([j for j in _translations(bad) if j["times"] > 1])
            which, k = rng.randint(0, 1), rng.randint(0, 1)
            jump["by"][which] = _bump(jump["by"][which], k,
                                      Fraction(rng.choice([-1, 1]), rng.choice([7, 1000, 10**9])))
            r = certcheck.check(bad)
            assert not r.accepted, (jumped["spec"], which, k)
            assert r.reason.startswith("rejected: "), r.reason
            tried += 1
    assert tried >= 2 * SURD_PAIRS
    jumped = surd[0]
    for by in (None, [], ["0"], ["0", "0", "0"], "0", [["1", "2", "3"], "0"], ["x", "0"],
               [True, "0"], [["1"], "0"]):
        bad = copy.deepcopy(jumped)
        _translations(bad)[0]["by"] = by
        r = certcheck.check(bad)
        assert not r.accepted, by
        assert r.reason.startswith("rejected: "), (by, r.reason)
