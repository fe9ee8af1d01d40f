"""Rauzy–Zorich induction against the brute force: the first return, point by point.

:func:`~solver.engine.induction.iet.induce` gives the first return of a random interval
exchange (2 to 40 labels, random permutations) to a random prefix, with a word per
induced label.  At the midpoint of every induced label and at a random interior point of
each, :func:`brute_return` iterates ``T`` point by point until the orbit is back in the
prefix: the induced image and the word's expansion must be exactly what it saw.  Lengths
are rational with small denominators (connections are common) and with denominators up
to ``10**12``, quadratic (``a + b*sqrt(2)``, ``a + b*sqrt(5)``) and cubic (in
``Q(2**(1/3))``); a quarter of the permutations are reducible (two invariant blocks);
prefixes are random fractions of the total and random label ends.

A word too long to replay within the example's budget of ``T`` evaluations is checked on
its first letters (the orbit stays out of the prefix and visits those labels) and by its
translation (``fold`` of the shifts is the induced shift).  Kac's lemma is checked on
every induced map: the orbit pieces ``λ_a * return_time(a)`` never cover more than
``T``'s interval.
"""

from __future__ import annotations

from fractions import Fraction
from typing import Any
from unittest.mock import patch

import sympy
from gmpy2 import mpq
from hypothesis import given, settings
from hypothesis import strategies as st

from solver.engine.induction import iet as iet_module
from solver.engine.induction.iet import IET, Induced, induce
from solver.numbers.exact import from_sympy, quadratic_number
from tests.budget import examples

BUDGET = 3000
"""``T`` evaluations per example for the brute force; longer words are checked on a prefix."""

PARTIAL = 40
"""Letters checked of a word too long to replay in full."""


def brute_return(t: IET, ell: Any, x: Any, cap: int) -> tuple[Any, list[int]] | list[int]:
    """Iterate ``t`` from ``x`` until the orbit is back in ``[0, ell)``: (image, labels).

    After ``cap`` steps without a return, only the labels seen so far (a list)."""
    labels: list[int] = []
    y = x
    for _ in range(cap):
        a = t.locate(y)[0]
        labels.append(a)
        y = t(y)
        if y < ell:
            return y, labels
    return labels


def check_induced(t: IET, ell: Any, ind: Induced, fractions: list[Any]) -> None:
    """``ind`` is the first return of ``t`` to ``[0, ell)`` at ``fractions`` of each label."""
    u = ind.iet
    assert u.total == ell
    assert len(u.lengths) <= len(t.lengths) + 1
    assert u.top == tuple(range(len(u.lengths)))
    covered = sum((u.lengths[a] * ind.words[a].length for a in u.top), mpq(0) * t.total)
    assert covered <= t.total  # Kac: the orbit pieces are disjoint
    budget = BUDGET
    start = 0 * t.total
    for a in u.top:
        word = ind.words[a]
        assert u.shift(a) == word.fold(t.shift) == t.translation(word)
        for f in fractions:
            x = start + u.lengths[a] * f
            assert u.locate(x) == (a, x - start, True)
            if word.length <= max(budget, PARTIAL):
                seen = brute_return(t, ell, x, word.length)
                budget -= word.length
                assert isinstance(seen, tuple), (a, x, "no return within the word's length")
                assert seen == (u(x), list(word.letters())), (a, x)
            else:
                head = []
                for letter in word.letters():
                    head.append(letter)
                    if len(head) == PARTIAL:
                        break
                assert brute_return(t, ell, x, PARTIAL) == head
        start = start + u.lengths[a]


_CUBE_ROOT = from_sympy(sympy.Integer(2) ** sympy.Rational(1, 3))[0]
_SQRT = {f"sqrt{d}": quadratic_number(mpq(0), mpq(1), d)[0] for d in (2, 5)}


@st.composite
def lengths_of(draw: Any, kind: str, n: int) -> tuple[Any, ...]:
    """``n`` positive exact lengths of one kind."""
    if kind == "tiny":
        return tuple(mpq(draw(st.integers(1, 3)), draw(st.integers(1, 2))) for _ in range(n))
    if kind == "small":
        den = draw(st.integers(1, 12))
        return tuple(mpq(draw(st.integers(1, 3 * den)), den) for _ in range(n))
    if kind == "large":
        den = draw(st.integers(10**6, 10**12))
        return tuple(mpq(draw(st.integers(1, 3 * den)), den) for _ in range(n))
    if kind in ("sqrt2", "sqrt5"):
        root = _SQRT[kind]
        return tuple(mpq(draw(st.integers(5, 15)), 5) + mpq(draw(st.integers(-2, 2)), 7) * root
                     for _ in range(n))
    c = _CUBE_ROOT
    return tuple(mpq(draw(st.integers(4, 8)), 2) + mpq(draw(st.integers(-2, 2)), 4) * c
                 + mpq(draw(st.integers(-2, 2)), 4) * c * c for _ in range(n))


@st.composite
def cases(draw: Any, kind: str, most: int = 40) -> tuple[IET, Any, list[Any]]:
    """A random exchange, a prefix length and the fractions of each label to test."""
    n = draw(st.integers(2, most))
    lengths = draw(lengths_of(kind, n))
    top = tuple(draw(st.permutations(range(n))))
    bottom = tuple(draw(st.permutations(range(n))))
    if draw(st.integers(0, 3)) == 0:  # reducible: two invariant blocks
        cut = draw(st.integers(1, n - 1))
        bottom = (tuple(draw(st.permutations(top[:cut])))
                  + tuple(draw(st.permutations(top[cut:]))))
    t = IET(lengths, top, bottom)
    if draw(st.booleans()):
        k = draw(st.integers(1, n))
        ell = sum((lengths[a] for a in top[:k]), 0 * t.total)
    else:
        ell = t.total * mpq(draw(st.integers(1, 64)), 64)
    f = draw(st.fractions(0, 1, max_denominator=97).filter(lambda f: 0 < f < 1))
    return t, ell, [mpq(1, 2), mpq(f.numerator, f.denominator)]


def _check(case: tuple[IET, Any, list[Any]]) -> None:
    t, ell, fractions = case
    check_induced(t, ell, induce(t, ell), fractions)


@settings(max_examples=examples(600, fast=20), deadline=None)
@given(cases("small"))
def test_small_denominators(case: tuple[IET, Any, list[Any]]) -> None:
    _check(case)


@settings(max_examples=examples(800, fast=30), deadline=None)
@given(cases("tiny", 8))
def test_tiny_exchanges(case: tuple[IET, Any, list[Any]]) -> None:
    """Few labels of lengths 1/2 .. 3: connections, fixed labels and invariant parts."""
    _check(case)


@settings(max_examples=examples(300, fast=20), deadline=None)
@given(cases("large"))
def test_large_denominators(case: tuple[IET, Any, list[Any]]) -> None:
    _check(case)


@settings(max_examples=examples(120, fast=6), deadline=None)
@given(st.sampled_from(["sqrt2", "sqrt5"]).flatmap(lambda kind: cases(kind, 20)))
def test_quadratic_lengths(case: tuple[IET, Any, list[Any]]) -> None:
    _check(case)


@settings(max_examples=examples(50, fast=4), deadline=None)
@given(cases("cubic", 12))
def test_cubic_lengths(case: tuple[IET, Any, list[Any]]) -> None:
    _check(case)


def _same_word(u: Any, v: Any, t: IET) -> None:
    assert (u.length, u.first, u.last) == (v.length, v.first, v.last)
    assert u.fold(t.shift) == v.fold(t.shift)
    assert u.fold(lambda a: 3 ** a) == v.fold(lambda a: 3 ** a)
    if u.length <= 2000:
        assert list(u.letters()) == list(v.letters())


@settings(max_examples=examples(300, fast=30), deadline=None)
@given(st.sampled_from(["tiny", "small", "large", "sqrt2", "cubic"])
       .flatmap(lambda kind: cases(kind, 40 if kind in ("small", "large") else 12)))
def test_the_trees_induce_what_the_lists_do(case: tuple[IET, Any, list[Any]]) -> None:
    """The rows as trees (rows.TreeRows, here from the first batch on: the switch made
    unconditional) give the lists' induced map, batches, Rauzy steps and words, and the
    brute force agrees with them."""
    t, ell, fractions = case
    lists = induce(t, ell)
    with patch.object(iet_module, "SWITCH", -10**9):
        trees = induce(t, ell)
    assert (trees.iet, trees.steps, trees.rauzy) == (lists.iet, lists.steps, lists.rauzy)
    for u, v in zip(trees.words, lists.words):
        _same_word(u, v, t)
    check_induced(t, ell, trees, fractions)


def test_fraction_helper_is_exact() -> None:
    """The strategies' fractions are exact (a float would make the brute force lie)."""
    assert mpq(Fraction(1, 3).numerator, Fraction(1, 3).denominator) * 3 == 1
