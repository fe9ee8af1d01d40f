"""Certificates whose jumps move along a periodic chain (``{"repeat", "times", "shift"}``).

Random periodic chains (staircases, zigzags, random motifs of turns and lengths repeated
5..20 times, some with a non-periodic tail) at slopes ``1/q`` small enough that the robot
climbs them in moved patterns: the certificate with jumps (``PLAIN_CROSSINGS = 0``) and
the step-by-step ``/2`` one are accepted alike, with the same cover and the same steps.
Every corruption of a shifted jump is rejected: one repetition more (the chain is not
alike that far, or the last one meets the end otherwise), a wrong shift, a segment
inside the shifted range edited in the spec (repetition 0 unchanged: only the
periodicity check can see it), wrong bounces.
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
from solver.certificate import certificate
from solver.certified import spec_json
from solver.errors import SelfIntersection
from solver.geometry import Chain
from solver.partition import partition, partition_json
from tests.budget import FAST, examples
from tests.certificate_pairs import assert_alike, expanded_steps, steps_length


def _periodic(rng: random.Random) -> Chain:
    """A random chain made of one motif repeated, sometimes with a tail of other turns."""
    while True:
        kind = rng.choice(["staircase", "zigzag", "motif"])
        if kind == "staircase":
            turns = ["left", "right"]
            lengths = [Fraction(rng.choice([2, 2, 3, 5]), rng.choice([1, 1, 2]))] * 2
        elif kind == "zigzag":
            turns, lengths = ["left", "left", "right", "right"], [Fraction(2)] * 4
        else:
            n = rng.randint(2, 3)
            turns = [rng.choice(["left", "right"]) for _ in range(n)]
            lengths = [Fraction(rng.randint(2, 6), rng.choice([1, 2])) for _ in range(n)]
        lengths = [max(x, Fraction(1)) for x in lengths]
        k = rng.randint(5, 20) * len(turns)
        tail = rng.choice([0, 0, 1, 2])
        all_lengths = [lengths[j % len(lengths)] for j in range(k)] + \
            [Fraction(rng.randint(2, 9), rng.choice([1, 2])) for _ in range(tail)]
        all_turns = [turns[j % len(turns)] for j in range(len(all_lengths) - 1)]
        for j in range(len(all_turns) - tail, len(all_turns)):
            all_turns[j] = rng.choice(["left", "right"])
        try:
            return Chain.build([mpq(x) for x in all_lengths], all_turns, "end")
        except SelfIntersection:
            continue


def _answer(chain: Chain, slope: mpq, *, plain: bool) -> dict[str, Any]:
    p = partition(chain, slope, "up")
    saved = solver.certificate.PLAIN_CROSSINGS
    solver.certificate.PLAIN_CROSSINGS = 1 << 62 if plain else 0
    try:
        cert = certificate(chain, slope, "up", p)
    finally:
        solver.certificate.PLAIN_CROSSINGS = saved
    return json.loads(json.dumps({**partition_json(p, certificate=cert),
                                  "spec": spec_json(chain, slope, "up")}))


def _shifts(x: Any) -> Iterator[dict[str, Any]]:
    """Every shifted jump in step items (or lists of them), at any depth."""
    if isinstance(x, dict):
        if "shift" in x:
            yield x
        yield from _shifts(x["repeat"])
    elif isinstance(x, list):
        for y in x:
            yield from _shifts(y)


def _entry_shifts(answer: dict[str, Any]) -> list[tuple[dict[str, Any], dict[str, Any]]]:
    return [(e, j) for e in answer["certificate"]["cover"] if isinstance(e["steps"], dict)
            for j in _shifts([e["steps"]["items"], e["steps"]["rules"]])]


@pytest.fixture(scope="module")
def pairs() -> list[tuple[dict[str, Any], dict[str, Any]]]:
    """(jumped, plain) answers of random periodic chains whose certificate shifts."""
    rng = random.Random(8)
    out: list[tuple[dict[str, Any], dict[str, Any]]] = []
    while len(out) < examples(20, fast=2):
        chain = _periodic(rng)
        slope = mpq(1, rng.randint(20, 150))
        jumped = _answer(chain, slope, plain=False)
        if _entry_shifts(jumped):
            out.append((jumped, _answer(chain, slope, plain=True)))
    return out


def test_shifted_and_plain_certificates_agree(pairs):
    for jumped, plain in pairs:
        assert jumped["certificate"]["format"] == "pipechain-cert/3"
        assert plain["certificate"]["format"] == "pipechain-cert/2"
        assert_alike(jumped, plain)


def _fix_length(steps: dict[str, Any]) -> None:
    steps["length"] = steps_length(steps)


def _corrupted(jumped: dict[str, Any], kind: str, rng: random.Random) -> dict[str, Any]:
    bad = copy.deepcopy(jumped)
    entry, jump = rng.choice(_entry_shifts(bad))
    if kind == "more":
        jump["times"] += 1
        _fix_length(entry["steps"])
    elif kind == "shift":
        jump["shift"] += rng.choice([-2, -1, 1, 2, jump["shift"]])
    elif kind == "bounces":
        entry["bounces"] += rng.choice([-1, 1, jump["times"]])
    return bad


@pytest.mark.parametrize("kind", ["more", "shift", "bounces"])
def test_rejects_every_corruption_of_a_shifted_jump(kind, pairs):
    rng = random.Random(kind)
    for jumped, _ in pairs:
        r = certcheck.check(_corrupted(jumped, kind, rng))
        assert not r.accepted, (kind, jumped["spec"])
        assert r.reason.startswith("rejected: "), (kind, r.reason)


def _stairs(k: int) -> Chain:
    return Chain.build([mpq(2)] * k, ["left" if j % 2 == 0 else "right"
                                      for j in range(k - 1)], "end")


@pytest.fixture(scope="module")
def stairs() -> dict[str, Any]:
    """The k=100 staircase at 1/10^4: one shifted jump climbs it."""
    return _answer(_stairs(100), mpq(1, 10**4), plain=False)


def test_an_edited_segment_inside_the_shifted_range_is_seen(stairs):
    """A length changed by 1/7 where only repetitions after the first one go: repetition
    0 replays as before, the periodicity check on the chain data rejects."""
    assert certcheck.check(stairs).accepted
    [(_, jump)] = _entry_shifts(stairs)
    assert jump["times"] >= 10
    for j in (40, 41, 60):
        bad = copy.deepcopy(stairs)
        lengths = bad["spec"]["chain"]["lengths"]
        lengths[j] = str(Fraction(lengths[j]) + Fraction(1, 7))
        r = certcheck.check(bad)
        assert not r.accepted
        assert f"segment {j + 1} is not alike" in r.reason or \
            f"is not alike to segment {j + 1} " in r.reason, r.reason


def test_the_last_repetition_must_stay_clear_of_the_end(stairs):
    """One more repetition reaches the segments next to the exit: the chain is not alike
    there (the last segment is the last), so the periodicity check rejects it before
    any replay goes wrong."""
    bad = copy.deepcopy(stairs)
    [(entry, jump)] = _entry_shifts(bad)
    jump["times"] += 1
    _fix_length(entry["steps"])
    r = certcheck.check(bad)
    assert not r.accepted
    assert "not alike" in r.reason, r.reason


def test_a_shifted_block_must_end_where_it_says(stairs):
    for shift in (0, "2", 2.0, None):
        bad = copy.deepcopy(stairs)
        [(_, jump)] = _entry_shifts(bad)
        jump["shift"] = shift
        r = certcheck.check(bad)
        assert "a jump's shift must be a non-zero integer" in r.reason, (shift, r.reason)
    bad = copy.deepcopy(stairs)
    [(_, jump)] = _entry_shifts(bad)
    jump["shift"] = -jump["shift"]
    assert "does not end" in certcheck.check(bad).reason
    # the block's own steps, corrupted, fail the replay of repetition 0
    bad = copy.deepcopy(stairs)
    [(_, jump)] = _entry_shifts(bad)
    items, i = _a_fold(jump["repeat"])
    items[i] = f"f{int(items[i][1:]) + 1}"
    r = certcheck.check(bad)
    assert not r.accepted
    assert "fold count" in r.reason, r.reason


def _a_fold(items: list[Any]) -> tuple[list[Any], int]:
    """The list and place of the first fold step written in ``items`` (not in a rule)."""
    for i, x in enumerate(items):
        if isinstance(x, str) and x[0] == "f" and x[1:].isdigit():
            return items, i
        if isinstance(x, list):
            try:
                return _a_fold(x)
            except LookupError:
                continue
    raise LookupError("no fold step")


def test_the_work_counts_steps_and_segments(stairs, monkeypatch):
    """The climb is checked in under 2,000 steps and segment comparisons (576), where its
    steps are 2,450,199; a cap below that rejects."""
    monkeypatch.setattr(certcheck.jumps, "MAX_WORK", 2_000)
    assert certcheck.check(stairs).accepted
    monkeypatch.setattr(certcheck.jumps, "MAX_WORK", 60)
    assert "the check replays more than 60 steps and segments" in \
        certcheck.check(stairs).reason


def test_long_periodic_chains_at_tiny_slopes():
    """The k=1000 staircase and zigzag at 1/10^6 (k=300 under make test-fast): certificates
    of about 1 KB, accepted with a cap of 10^5 steps and segments (step by step: about
    0.67*k*q steps)."""
    k = 300 if FAST else 1000
    zigzag = Chain.build([mpq(2)] * k, ["left" if j % 4 < 2 else "right"
                                        for j in range(k - 1)], "end")
    for chain in (_stairs(k), zigzag):
        answer = _answer(chain, mpq(1, 10**6), plain=False)
        assert len(json.dumps(answer["certificate"])) < 4_000
        assert _entry_shifts(answer)
        saved = certcheck.jumps.MAX_WORK
        certcheck.jumps.MAX_WORK = 100_000
        try:
            r = certcheck.check(answer)
        finally:
            certcheck.jumps.MAX_WORK = saved
        assert r.accepted, r.reason


def test_a_shifted_jump_inside_a_shifted_block(stairs):
    """The climb rewritten as pairs of pairs (a shifted jump in a shifted block) plus the
    odd one: the same steps, accepted; one pair of pairs more reaches the end, rejected."""
    [(entry, jump)] = _entry_shifts(stairs)
    m, p = jump["times"], jump["shift"]
    inner = {"repeat": jump["repeat"], "times": 2, "shift": p}
    nested = copy.deepcopy(stairs)
    [(entry2, jump2)] = _entry_shifts(nested)
    # the outer jump: m // 2 pairs of two repetitions, then the odd one
    jump2.update({"repeat": [inner], "times": m // 2, "shift": 2 * p})
    if m % 2:
        items = entry2["steps"]["items"]
        at = next(i for i, x in enumerate(items) if x is jump2)
        items.insert(at + 1, {"repeat": jump["repeat"], "times": 1, "shift": p})
    assert expanded_steps(entry2) == expanded_steps(entry)
    r = certcheck.check(nested)
    assert r.accepted, r.reason
    jump2["times"] += 1
    _fix_length(entry2["steps"])
    r = certcheck.check(nested)
    assert not r.accepted
    assert "not alike" in r.reason, r.reason
