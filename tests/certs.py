"""Random partition answers with certificates, and the corruptions the checker must catch.

Shared by tests/property/test_certificates.py and bench/certificates.py.  Seeded
``random`` (not hypothesis) so that a run of N certificates is cheap to repeat.
"""

from __future__ import annotations

import copy
import json
import random
from fractions import Fraction
from typing import Any

import sympy
from gmpy2 import mpq

from solver.certificate import certificate
from solver.certified import spec_json
from solver.errors import SelfIntersection
from solver.geometry import Chain
from solver.numbers.exact import Number, from_sympy
from solver.partition import partition, partition_json

SURD_SLOPES = ["sqrt(2)", "-1 + sqrt(2)", "1 + sqrt(3)/2", "sqrt(5)", "2 - sqrt(3)",
               "2*sqrt(7)", "sqrt(2)/3", "(1 + sqrt(5))/2"]
MUTATIONS = ["outcome", "endpoint", "drop", "step", "reorder", "folds", "bounces"]
PACKED_MUTATIONS = ["step", "folds", "length", "count", "forward"]
"""Corruptions of compressed steps (format /2): a step in a rule or at the top level, the
claimed length, a run's count, a rule reference made forward (or to itself)."""


def slope_of(text: str) -> Number:
    if "sqrt" in text:
        return from_sympy(sympy.sympify(text))[0]
    return mpq(text)


def random_spec(rng: random.Random, *, max_k: int = 6, max_len: int = 5, max_den: int = 3,
                max_pq: int = 5, surd_rate: float = 0.2) -> dict[str, Any]:
    """A random valid chain with rational lengths and a random slope and heading."""
    while True:
        k = rng.randint(1, max_k)
        lengths = [Fraction(rng.randint(max_den, max_len * max_den), rng.randint(1, max_den))
                   for _ in range(k)]
        lengths = [max(x, Fraction(1)) for x in lengths]
        exit_ = rng.choice(["end", "left", "right"])
        if exit_ == "end" and rng.random() < 0.3:
            lengths[-1] = Fraction(rng.randint(1, 4 * max_den), 2 * max_den)
        turns = [rng.choice(["left", "right"]) for _ in range(k - 1)]
        try:
            Chain.build([mpq(x) for x in lengths], turns, exit_)
        except SelfIntersection:
            continue
        if rng.random() < surd_rate:
            slope = rng.choice(SURD_SLOPES)
        else:
            slope = str(Fraction(rng.randint(1, max_pq), rng.randint(1, max_pq)))
        return {"chain": {"lengths": [str(x) for x in lengths], "turns": turns, "exit": exit_},
                "start": {"slope": slope, "heading": rng.choice(["up", "down"])}}


def long_spec(rng: random.Random) -> dict[str, Any]:
    """A random chain at a small slope ``1/q``: long step lists, sent compressed."""
    spec = random_spec(rng, max_k=5, max_len=6, max_den=3, surd_rate=0.0)
    spec["start"]["slope"] = str(Fraction(1, rng.randint(20, 300)))
    return spec


def answer_for(spec: dict[str, Any]) -> dict[str, Any]:
    """The partition answer (JSON round-tripped) with its certificate and spec."""
    c = spec["chain"]
    chain = Chain.build([mpq(x) for x in c["lengths"]], c["turns"], c["exit"])
    slope, heading = slope_of(spec["start"]["slope"]), spec["start"]["heading"]
    p = partition(chain, slope, heading)
    answer = partition_json(p, certificate=certificate(chain, slope, heading, p))
    answer["spec"] = spec
    return json.loads(json.dumps(answer))


def mutate(answer: dict[str, Any], kind: str, rng: random.Random) -> dict[str, Any] | None:
    """A corrupted copy of ``answer`` (``None`` when ``kind`` does not apply to it)."""
    a = copy.deepcopy(answer)
    cover = a["certificate"]["cover"]
    decided = [e for e in cover if e["steps"]]
    if kind == "outcome":
        e = rng.choice(cover)
        e["outcome"] = rng.choice([o for o in ("exit", "returned", "corner") if o != e["outcome"]])
    elif kind == "bounces":
        rng.choice(cover)["bounces"] += rng.choice([-1, 1, 2])
    elif kind == "endpoint":
        j = rng.randrange(len(cover))
        e = cover[j]
        key = rng.choice(["from", "to"]) if j % 2 == 0 else "y0"
        old = e[key]
        if isinstance(old, list):
            e[key] = [str(Fraction(old[0]) + Fraction(1, rng.randint(3, 10**6))), old[1]]
        else:
            e[key] = str(Fraction(old) + Fraction(rng.choice([-1, 1]), rng.randint(3, 10**6)))
    elif kind == "drop":
        if len(cover) < 3:
            return None
        j = 2 * rng.randrange(len(cover) // 2 + 1)
        if j + 2 <= len(cover):
            del cover[j: j + 2]
        else:
            del cover[j - 1: j + 1]
    elif kind == "reorder":
        if len(cover) < 3:
            return None
        j = 2 * rng.randrange(len(cover) // 2)
        cover[j], cover[j + 2] = cover[j + 2], cover[j]
    elif kind in ("step", "folds"):
        sites = [(lst, i) for e in decided for lst, i in _sites(e["steps"], str)
                 if kind == "step" or lst[i][0] == "f"]
        lst, i = rng.choice(sites)
        lst[i] = _changed(lst[i], kind, rng)
    elif kind in ("length", "count", "forward"):
        packed = [e["steps"] for e in decided if isinstance(e["steps"], dict)]
        if not packed:
            return None
        steps = rng.choice(packed)
        if kind == "length":
            steps["length"] += rng.choice([-1, 1])
            return a
        runs = [(lst, i) for lst, i in _sites(steps, list) if lst[i][1] > 1]
        refs = [(lst, i) for lst, i in _sites(steps, int)]
        if not (runs if kind == "count" else refs):
            return None
        lst, i = rng.choice(runs if kind == "count" else refs)
        if kind == "count":
            lst[i][1] = rng.choice([lst[i][1] - 1, lst[i][1] + 1, 0, -1])
        else:   # the rule itself, or one after it (at the top level: past the last rule)
            owner = next((j for j, r in enumerate(steps["rules"]) if _holds(r, lst)),
                         len(steps["rules"]))
            lst[i] = owner + rng.randint(0, 1)
    else:
        raise ValueError(kind)
    return a


def _changed(s: str, kind: str, rng: random.Random) -> str:
    """Another step in place of ``s`` (for ``folds``: another fold count)."""
    if s[0] != "f":
        return rng.choice([t for t in "seb" if t != s])
    n, wall = int(s[1:].rstrip("w")), s.endswith("w")
    if kind == "folds" or rng.random() < 0.5:
        n = max(0, n + rng.choice([-2, -1, 1, 2])) if n else rng.choice([1, 2])
    else:
        wall = not wall
    return f"f{n}{'w' if wall else ''}"


def _sites(steps: Any, kind: type) -> list[tuple[list[Any], int]]:
    """Every ``(list, index)`` of a step (``str``), a run (``list``) or a rule reference
    (``int``) in plain or compressed steps."""
    lists = [steps] if isinstance(steps, list) else [steps["items"], *steps["rules"]]
    out = []
    while lists:
        lst = lists.pop()
        for i, item in enumerate(lst):
            if isinstance(item, list):
                lists.append(item[0])
            if type(item) is kind:
                out.append((lst, i))
    return out


def _holds(rule: list[Any], lst: list[Any]) -> bool:
    """Whether ``lst`` is ``rule`` or a list of items nested in it."""
    return rule is lst or any(isinstance(x, list) and _holds(x[0], lst) for x in rule)


def certified_answer(chain: Chain, text: str) -> dict[str, Any]:
    """The partition answer at the slope ``text`` (heading up) with its certificate and
    spec, through JSON, as ``certcheck.check`` reads it."""
    slope = from_sympy(sympy.sympify(text))[0]
    p = partition(chain, slope, "up")
    cert = certificate(chain, slope, "up", p)
    out = {**partition_json(p, certificate=cert), "spec": spec_json(chain, slope, "up")}
    return json.loads(json.dumps(out))
