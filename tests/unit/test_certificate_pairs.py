"""The tests' own expansion of compressed steps (:mod:`tests.certificate_pairs`) is the
checker's (:func:`certcheck.steps.steps_of`): the same steps, and as many, on random
nested runs, rules, jumps and shifted jumps."""

from __future__ import annotations

import random
from typing import Any

from certcheck.steps import steps_of
from tests.budget import examples
from tests.certificate_pairs import expanded_steps, steps_length


def _items(rng: random.Random, below: int, depth: int) -> list[Any]:
    """A non-empty item list naming only rules ``< below``, nested at most ``depth`` deep."""
    out: list[Any] = []
    for _ in range(rng.randint(1, 3)):
        kind = rng.randrange(5 if depth else 2)
        if kind == 0 or (kind == 1 and not below):
            out.append(rng.choice(["c0", "c1", "e0", "w1"]))
        elif kind == 1:
            out.append(rng.randrange(below))
        elif kind == 2:
            out.append([_items(rng, below, depth - 1), rng.randint(1, 3)])
        else:
            jump = {"repeat": _items(rng, below, depth - 1), "times": rng.randint(1, 3)}
            if kind == 4:
                jump["shift"] = rng.randint(-3, 3)
            out.append(jump)
    return out


def test_the_tests_expansion_is_the_checkers():
    rng = random.Random(5)
    kinds = set()
    for _ in range(examples(600)):
        rules: list[list[Any]] = []
        for i in range(rng.randint(0, 3)):
            rules.append(_items(rng, i, 2))
        steps = {"items": _items(rng, len(rules), 3), "rules": rules}
        n = steps_length(steps)
        want = list(steps_of({**steps, "length": n}, compressed=True, jumps=True))
        assert expanded_steps({"steps": steps}) == want, steps
        assert len(want) == n
        kinds |= {type(x).__name__ for x in steps["items"]}
    assert kinds == {"str", "int", "list", "dict"}


def test_a_plain_list_is_its_own_expansion():
    assert expanded_steps({"steps": ["c0", "w1"]}) == ["c0", "w1"]
