"""Words and Rauzy–Zorich induction: rotations (Euclid), degenerate prefixes, connections,
periodic and invariant parts, the batch limit, bad input."""

from __future__ import annotations

import doctest
import math
import pickle
import random

import pytest
import sympy
from gmpy2 import mpq

from solver.engine.induction import iet as iet_module
from solver.engine.induction import rows
from solver.engine.induction.crossing_map import crossing_map
from solver.engine.induction.iet import IET, induce
from solver.engine.induction.words import Word
from solver.errors import InvalidInput, LimitReached
from solver.geometry import Chain
from solver.numbers.exact import from_sympy, quadratic_number
from tests.budget import examples
from tests.property.test_iet import check_induced

HALF = [mpq(1, 2), mpq(1, 3)]
SQRT2 = quadratic_number(mpq(0), mpq(1), 2)[0]


# -- words ---------------------------------------------------------------------------------

def test_word_expansion_length_first_last() -> None:
    a, b, c = Word.letter(0), Word.letter(1), Word.letter(2)
    w = (a + b * 3) * 2 + c
    assert list(w.letters()) == [0, 1, 1, 1, 0, 1, 1, 1, 2]
    assert (w.length, w.first, w.last) == (9, 0, 2)
    assert w.fold(lambda x: [1, 10, 100][x]) == 162
    assert a * 1 is a


def test_huge_powers_fold_in_nodes_not_length() -> None:
    w, c = Word.letter(0) + Word.letter(1), Word.letter(2)
    for _ in range(200):
        w = (w * (10**12) + c) * 3
    assert w.length > 10**2000
    assert len(w.nodes()) == 4 + 3 * 200
    assert w.fold(lambda x: mpq(x, 7)) == mpq(w.fold(lambda x: x), 7)
    assert w.fold(lambda x: 1) == w.length


def test_deep_words_have_no_recursion_limit() -> None:
    w = Word.letter(0)
    for i in range(20_000):
        w = w + Word.letter(i % 3)
    assert w.length == 20_001
    assert len(w.nodes()) == 40_001
    assert sum(1 for _ in w.letters()) == 20_001
    rest = w.without_last()
    assert rest is not None
    assert rest.length == 20_000
    assert rest.last == (20_000 - 2) % 3
    assert w.fold(lambda x: x) == sum(i % 3 for i in range(20_000))


def test_words_pickle_flat_and_shared() -> None:
    """A deep, shared DAG pickles without recursion and comes back with its sharing."""
    w = Word.letter(0)
    for i in range(5_000):
        w = (w + Word.letter(i % 2)) * 2 if i % 1000 == 0 else w + Word.letter(i % 2)
    shared = w * 3 + w
    back = pickle.loads(pickle.dumps(shared))
    assert back.length == shared.length
    assert len(back.nodes()) == len(shared.nodes())
    assert back.fold(lambda x: x + 1) == shared.fold(lambda x: x + 1)
    assert list(back.letters())[:50] == list(shared.letters())[:50]


def test_without_last_matches_the_expansion() -> None:
    rng = random.Random(5)
    for _ in range(examples(300)):
        words = [Word.letter(i) for i in range(3)]
        for _ in range(rng.randint(1, 12)):
            u, v = rng.choice(words), rng.choice(words)
            words.append(u * rng.randint(1, 3) if rng.random() < 0.4 else u + v)
        w = words[-1]
        rest = w.without_last()
        expansion = list(w.letters())
        assert (list(rest.letters()) if rest is not None else []) == expansion[:-1]
        assert (w.first, w.last, w.length) == (expansion[0], expansion[-1], len(expansion))
    assert Word.letter(4).without_last() is None


def test_words_are_immutable_and_checked() -> None:
    w = Word.letter(1)
    with pytest.raises(AttributeError):
        w.length = 3  # type: ignore[misc]
    for m in (0, -1, 2.0, True):
        with pytest.raises(InvalidInput) as info:
            w * m  # type: ignore[operator]
        assert info.value.field == "m"
    with pytest.raises(InvalidInput):
        Word.letter("a")  # type: ignore[arg-type]
    assert w != Word.letter(1)  # identity, not expansion (documented)


# -- the exchange --------------------------------------------------------------------------

def test_iet_checks_its_input() -> None:
    with pytest.raises(InvalidInput) as info:
        IET((mpq(1), mpq(0)), (0, 1), (1, 0))
    assert info.value.field == "lengths[1]"
    with pytest.raises(InvalidInput) as info:
        IET((mpq(1), mpq(2)), (0, 0), (1, 0))
    assert info.value.field == "top"
    with pytest.raises(InvalidInput):
        IET((), (), ())
    t = IET((mpq(1), mpq(2)), (0, 1), (1, 0))
    with pytest.raises(InvalidInput) as info:
        t.locate(mpq(3))
    assert info.value.field == "x"
    for bad in (mpq(0), mpq(4), mpq(-1)):
        with pytest.raises(InvalidInput) as info:
            induce(t, bad)
        assert info.value.field == "length"


def test_locate_and_shift() -> None:
    t = IET((mpq(1), mpq(2), mpq(3)), (2, 0, 1), (0, 1, 2))
    assert t.total == 6
    assert [t.shift(a) for a in range(3)] == [-3, -3, 3]
    assert t.locate(mpq(3)) == (0, 0, False)
    assert t.locate(mpq(7, 2)) == (0, mpq(1, 2), True)
    assert t(mpq(1)) == 4
    assert t(mpq(5)) == 2


# -- rotations: a batch is a step of Euclid --------------------------------------------------

ROTATION_C = 2
"""The batches of a rotation with lengths ``(q - p, p)`` are at most ``2 log2(q) + 3``
(Euclid's divisions are at most ``log_phi(q) + 1 ≈ 1.44 log2(q) + 1``, plus the final cut
and a connection)."""


def rotation(q: int, p: int) -> IET:
    return IET((mpq(q - p), mpq(p)), (0, 1), (1, 0))


def test_rotation_batches_are_logarithmic() -> None:
    rng = random.Random(12)
    worst = 0.0
    for _ in range(examples(400)):
        q = rng.randint(3, 10**rng.randint(2, 15))
        p = rng.randint(1, q - 1)
        t = rotation(q, p)
        ell = mpq(rng.randint(1, q))
        if rng.random() < 0.3:
            ell = mpq(1)  # the deepest prefix: the whole Euclid descent
        ind = induce(t, ell)
        assert ind.steps <= ROTATION_C * math.log2(q) + 3, (q, p, ell, ind.steps)
        worst = max(worst, ind.steps / math.log2(q))
        check_induced(t, ell, ind, HALF)
    assert worst > 0.5  # the bound is met by real descents, not by trivial ones


def test_fibonacci_rotation_is_the_slow_euclid() -> None:
    """Consecutive Fibonacci numbers: every partial quotient is 1, so one division per
    batch, and no elementary step is saved (rauzy == the elementary steps)."""
    f = [1, 2]
    while len(f) < 60:
        f.append(f[-1] + f[-2])
    t = rotation(f[-1], f[-2])
    ind = induce(t, mpq(1))
    assert ind.steps <= ROTATION_C * math.log2(f[-1]) + 3
    assert ind.steps >= 55
    check_induced(t, mpq(1), ind, HALF)


def test_rotation_by_a_huge_quotient_is_one_division() -> None:
    t = rotation(10**30 + 1, 1)
    ind = induce(t, mpq(1))
    assert ind.steps <= 3
    assert ind.rauzy >= 10**30 - 1
    assert ind.words[0].length + ind.words[-1].length >= 10**30
    assert ind.iet.shift(0) == ind.words[0].fold(t.shift)


# -- degenerate cases ------------------------------------------------------------------------

def test_prefix_equal_to_the_total_is_the_map_itself() -> None:
    t = IET((mpq(1), mpq(2), mpq(3)), (2, 0, 1), (0, 1, 2))
    ind = induce(t, t.total)
    assert ind.steps == ind.rauzy == 0
    top = ind.iet.top
    assert [list(w.letters()) for w in ind.words] == [[2], [0], [1]]
    assert ind.iet.lengths == (3, 1, 2)
    assert top == (0, 1, 2)
    for a in top:
        assert ind.iet.shift(a) == t.shift(next(iter(ind.words[a].letters())))


def test_prefix_equal_to_one_label() -> None:
    t = IET((mpq(3), mpq(2), mpq(5), mpq(1)), (0, 1, 2, 3), (3, 2, 1, 0))
    ind = induce(t, mpq(3))
    check_induced(t, mpq(3), ind, [*HALF, mpq(1, 7)])


def test_connections_remove_labels() -> None:
    """Equal lengths: the rotation by 1/2 of [0, 1) has period 2; on [0, 1/2) it is the
    identity with the word (0, 1), and a 3-cycle of equal pieces likewise."""
    t = IET((mpq(1, 2), mpq(1, 2)), (0, 1), (1, 0))
    ind = induce(t, mpq(1, 2))
    assert ind.iet.lengths == (mpq(1, 2),)
    assert ind.iet.shift(0) == 0
    assert list(ind.words[0].letters()) == [0, 1]
    t = IET((mpq(1),) * 3, (0, 1, 2), (2, 0, 1))
    for ell in (mpq(1), mpq(1, 2), mpq(2), mpq(5, 2)):
        check_induced(t, ell, induce(t, ell), HALF)


def test_periodic_part_next_to_a_minimal_part() -> None:
    """A rational rotation (periodic) beside an irrational one (minimal), in either order:
    the induction ends whether the prefix lies in one or cuts the other, and an invariant
    irrational suffix out of the prefix is dropped (else Euclid would never end)."""
    one = mpq(1)
    periodic = [(mpq(2, 3), mpq(1, 3)), (0, 1), (1, 0)]
    minimal = [(SQRT2 - 1, 2 - SQRT2), (2, 3), (3, 2)]
    lengths = periodic[0] + minimal[0]
    t = IET(lengths, periodic[1] + minimal[1], periodic[2] + minimal[2])
    for ell in (mpq(1, 2), one, mpq(3, 2) + 0 * SQRT2, mpq(1) + (SQRT2 - 1) / 3):
        ind = induce(t, ell, limit=200)
        check_induced(t, ell, ind, HALF)
    t = IET(minimal[0] + periodic[0], (0, 1, 2, 3), (1, 0, 3, 2))
    for ell in (one / 3, one, mpq(3, 2) + 0 * SQRT2):
        check_induced(t, ell, induce(t, ell, limit=200), HALF)


def test_fixed_pieces() -> None:
    """The identity (every label fixed) and a fixed last label cut by the prefix."""
    t = IET((mpq(1), mpq(2), mpq(3)), (0, 1, 2), (0, 1, 2))
    for ell in (mpq(1, 2), mpq(1), mpq(2), mpq(4), mpq(6)):
        ind = induce(t, ell)
        assert all(ind.iet.shift(a) == 0 for a in ind.iet.top)
        check_induced(t, ell, ind, HALF)
    t = IET((mpq(1), mpq(2), SQRT2), (0, 1, 2), (1, 0, 2))
    check_induced(t, mpq(4), induce(t, mpq(4)), HALF)


def test_cubic_rotation() -> None:
    c = from_sympy(sympy.Integer(2) ** sympy.Rational(1, 3))[0]
    t = IET((c - 1, 2 - c, c * c - c), (0, 1, 2), (2, 1, 0))
    for ell in (c / 5, mpq(1, 3) + 0 * c, c - 1):
        check_induced(t, ell, induce(t, ell, limit=1000), HALF)


def test_the_limit_is_a_limit_error() -> None:
    t = IET((SQRT2 - 1, 2 - SQRT2), (0, 1), (1, 0))
    with pytest.raises(LimitReached) as info:
        induce(t, (SQRT2 - 1) / 10**9, limit=5)
    assert info.value.limit == {"batches": 5}
    assert induce(t, (SQRT2 - 1) / 10**9).steps > 5


def test_a_connection_that_splits_off_an_irrational_rotation() -> None:
    """``(x q1 q2 α) / (α q2 q1 x)`` is irreducible; with ``λx = λα`` its first step is a
    connection, after which ``{q1, q2}`` is an invariant irrational rotation on ``[1, 2)``:
    out of a prefix ``[0, ℓ)`` with ``ℓ <= 1`` it must be dropped (Euclid would not end),
    and inside a longer prefix it is induced."""
    one = mpq(1) + 0 * SQRT2
    t = IET((one, SQRT2 - 1, 2 - SQRT2, one), (0, 1, 2, 3), (3, 2, 1, 0))
    for ell in (one / 2, one, one + (SQRT2 - 1) / 2, 2 * one, mpq(5, 2) + 0 * SQRT2):
        ind = induce(t, ell, limit=60)
        check_induced(t, ell, ind, HALF)


def test_a_dropped_suffix_that_ends_the_induction() -> None:
    """Connections, then an invariant suffix whose drop leaves nothing to cut: no label of
    length 0 may follow (a regression found by the brute force)."""
    t = IET(tuple(map(mpq, (1, 2, 3, 2, 1, 2, 1))), (0, 1, 2, 3, 5, 4, 6),
            (6, 0, 3, 5, 4, 1, 2))
    for ell in map(mpq, (1, 2, 3, 5, 12)):
        check_induced(t, ell, induce(t, ell), HALF)


def test_the_docstring_examples() -> None:
    from solver.engine.induction import iet, words

    for module in (iet, words):
        result = doctest.testmod(module)
        assert result.attempted > 0
        assert result.failed == 0


# -- the rows: lists, then trees -----------------------------------------------------------

def test_long_cycles_switch_to_trees_and_induce_the_same(monkeypatch) -> None:
    """The crossing map of 64 segments of the tan(pi/7)/100 staircase (768 labels): its
    batches walk cycles of hundreds of labels, so the rows become trees mid-run; the
    induced map, batches and words are those of the lists kept throughout."""
    chain = Chain.build([mpq(5, 2) if j % 2 == 0 else mpq(3, 2) for j in range(100)],
                        ["left" if j % 2 == 0 else "right" for j in range(99)], "end")
    slope = from_sympy(sympy.tan(sympy.pi / 7) / 100)[0]
    cm = crossing_map(chain, slope, 64)
    switched: list[int] = []
    trees = rows.ListRows.trees

    def recorded(self: rows.ListRows) -> rows.TreeRows:
        switched.append(self.walked)
        return trees(self)

    monkeypatch.setattr(rows.ListRows, "trees", recorded)
    served = induce(cm.iet, cm.prefix)
    assert len(switched) == 1
    monkeypatch.setattr(iet_module, "SWITCH", 10**9)
    lists = induce(cm.iet, cm.prefix)
    assert len(switched) == 1
    assert (served.iet, served.steps, served.rauzy) == (lists.iet, lists.steps, lists.rauzy)
    for n, (u, v) in enumerate(zip(served.words, lists.words)):
        assert (u.length, u.first, u.last) == (v.length, v.first, v.last)
        if n % 50 == 0:   # a fold walks the word's whole DAG: a sample
            assert cm.iet.translation(u) == v.fold(cm.iet.shift)
            assert u.fold(lambda a: 7 ** (a % 50)) == v.fold(lambda a: 7 ** (a % 50))
