"""Exact interval exchanges and their first return to a prefix, by Rauzy–Zorich induction.

An interval exchange ``T`` (:class:`IET`) on ``[0, L)`` cuts the interval into labelled
pieces, lying in the order ``top`` in the domain and ``bottom`` in the image, and
translates each piece.  Pieces are **half-open** ``[start, start + length)`` in the domain
and in the image.  :func:`induce` computes the first-return map of ``T`` to a prefix
``J = [0, ℓ)``, itself an interval exchange, together with the *word* of each of its
labels: the original labels that a point of that label visits at times ``0 .. r-1``
(``r`` the return time), as a :class:`~solver.engine.induction.words.Word`.

The first return
----------------
Right Rauzy induction replaces ``T`` on ``[0, L)`` by its first return to ``[0, L - c)``
for a cut ``c``; composed, these give the first return to ``[0, ℓ)`` (the first return
to ``K ⊂ J`` of the first return to ``J`` is the first return to ``K``, and words
concatenate).  Write ``α`` for the top-last label (its domain is ``[L - λα, L)``) and
``β`` for the bottom-last one (its image is ``[L - λβ, L)``); ``R = L - ℓ`` is what is
left to cut.  One elementary step, with ``α != β``:

* **top wins** (``λβ < λα``, ``λβ <= R``), cut ``c = λβ``: the points leaving ``[0, L -
  λβ)`` are exactly ``β``'s (its image is the cut-off piece); that piece lies inside
  ``α``'s domain, at ``α``'s offsets ``[λα - λβ, λα)``, and ``α`` sends it into ``α``'s
  image at those offsets, which is inside ``[0, L - λβ)`` (``α``'s image is not last).  So
  ``β`` now takes its image there: in ``bottom``, ``β`` moves to just after ``α``;
  ``λα -= λβ``; ``word(β) = word(β) + word(α)``.
* **bottom wins** (``λα < λβ``, ``λα <= R``), cut ``c = λα``: the points of ``β``'s last
  ``λα`` leave through ``α``'s domain and come back by ``α``'s image.  That part of ``β``
  becomes the new ``α``: in ``top``, ``α`` moves to just after ``β``; ``λβ -= λα``;
  ``word(α) = word(β) + word(α)``.
* **connection** (``λα == λβ <= R``): all of ``β`` leaves through all of ``α``: ``β``
  takes ``α``'s image slot, ``word(β) = word(β) + word(α)``, and the label ``α``
  disappears (a connection of ``T``: rational lengths make them common).
* **final cut** (``R < λα``, ``R < λβ``), cut ``c = R``: ``β``'s last ``R`` goes through
  ``α``'s last ``R`` and back into ``α``'s image; it becomes a new label ``γ`` (just after
  ``β`` in ``top``, just after ``α`` in ``bottom``), of length ``R`` and word
  ``word(β) + word(α)``; ``λα`` and ``λβ`` lose ``R``.  This is the one label the
  induction can add: the induced map of an ``n``-label exchange on a prefix has at most
  ``n + 1`` labels.

When ``α == β`` the last piece is fixed (``T`` is the identity there): it is the
smallest case of an *invariant suffix*, a set of labels that ends both rows
(``top[k:]`` and ``bottom[k:]`` hold the same labels), so ``[S, L)`` (``S`` the length of
``top[:k]``) is invariant.  If ``S >= ℓ`` no point of ``J`` ever goes there and the
suffix is dropped; if ``S < ℓ``, the shortest such suffix is an *irreducible* block
(a shorter invariant suffix would be a smaller block), and every step above uses only
labels of that block.  If the block is the single fixed label, the final cut shortens it
(still the identity).  Rauzy steps keep a block irreducible; only a connection (a
label gone) can split it.  The suffix is examined (``O(n)``) at the start, and after a
connection once ``live // 4`` more batches have passed since (``live`` the labels left),
so that the examinations cost ``O(batches + n)`` in all.  Until then the steps above are
still first returns (their argument uses only ``α != β``, not irreducibility), a fixed
last label is dropped or cut at once, and what the delay costs is at most ``live // 4``
batches spent inside a suffix that is then dropped.

Zorich acceleration
-------------------
While top wins, ``α`` stays top-last and the bottom labels after ``α``, ``b_1 .. b_k``,
are taken from the end one by one (``b_k`` first) and put just after ``α``: after ``k``
steps the bottom row is back as it was, ``λα`` has lost ``C = λb_1 + .. + λb_k``, and
each ``b_i``'s word has gained one ``word(α)`` (which does not change while top wins).
So ``m`` whole cycles are one division: ``m`` is the largest integer with ``m C < λα``
(strict: ``m C = λα`` would end on a connection) and ``m C <= R``; then ``λα -= m C``,
``R -= m C`` and ``word(b_i) += word(α) * m`` (one shared power node).  The elementary
steps of the last, partial cycle (fewer than ``k``: by the choice of ``m`` the winner
changes or the cut ends within the cycle) take the last ``j`` labels while their sum
``S`` keeps ``S < λα`` and ``S <= R``; taken one by one, each put just after ``α``, they
end up just after ``α`` in their order, so they are one move of the row's end, ``λα -=
S``, ``R -= S`` and one ``word(α)`` more for each.  Bottom wins is the mirror image: the
top labels after ``β`` cycle, ``λβ -= m C`` and ``word(a_i) = word(β) * m + word(a_i)``.
Such a maximal run of one winner is one *batch*
(:meth:`~solver.engine.induction.rows.ListRows.batch`).  The rows start as linked lists
(:class:`~solver.engine.induction.rows.ListRows`), so moving a row's end is ``O(1)``; the
cycle is walked from the end only while a whole cycle could still fit, so a batch costs
``O(k)`` when it divides (and stands for at least ``k`` steps) and its elementary steps
otherwise (one addition, two comparisons and one word node each).  On a long window the
cycles hold thousands of labels, batch after batch (the ``tan(pi/7)/100`` staircase at
``k = 1000``: 50 million Rauzy steps in 35,471 batches, each walked), so once the walks
average more than :data:`~solver.engine.induction.rows.SWITCH` labels a batch, the rows
become balanced trees with length sums and word tags
(:class:`~solver.engine.induction.rows.TreeRows`): a batch is then ``O(log n)`` operations
and word nodes whatever its cycle.  Both do the same steps in the same order, so the
batches, the induced map and the words' expansions do not depend on the switch.

The arithmetic.  Every length is a sum, difference or integer multiple of the others, so
:func:`induce` works in a :class:`~solver.engine.induction.coordinates.Frame`: integers
(the lengths times a common denominator) for rational lengths, else integer coordinates
over a basis of the lengths' span, whose signs an integer shadow decides (exact fallback
where it cannot); the lengths go back to numbers at the end.

:attr:`Induced.steps` counts the batches (top or bottom runs, connections, the final
cut, and dropped invariant suffixes); :attr:`Induced.rauzy` the elementary Rauzy steps
they stand for (``m k`` per division, plus the partial steps and the connections).

Termination and the step count
------------------------------
Each batch cuts a positive amount (``λβ``, ``λα`` or ``R``), and the induction stops when
``R = 0``.  With rational lengths of common denominator ``D`` every elementary step cuts
at least ``1/D``, so there are at most ``D R`` elementary steps, hence batches: this is
proved.  With irrational lengths it rests on the classical theory, recalled and not
re-proved here: on an irreducible block without a connection the right Rauzy–Veech
algorithm runs forever and the block's length goes to 0 (Keane; Yoccoz's lecture notes
on interval exchanges, §4), so it shrinks below ``ℓ`` after finitely many steps; a
connection met as ``λα = λβ`` is handled above (the block is then examined again).  That
every connection of an irreducible block is eventually met this way is recalled from
the same notes, not argued here, and ``limit`` caps the batches as the safety net:
:class:`~solver.errors.LimitReached` with ``limit={"batches": limit}``.

The number of batches is **measured, not proved**, beyond this: for a rotation (two
labels) a batch is one step of Euclid's algorithm on the two lengths, so at most about
``log_φ(q) + 2`` batches for lengths with denominator ``q`` (the tests check ``2 log2 q +
3``; Fibonacci neighbours, the slowest, take ``1.43 log2 q``).  For more labels
``bench/iet.py`` measures about ``0.45 n log2(total / ℓ)`` batches on random exchanges of
10 and 100 labels (rational to ``10**12`` and ``Q(sqrt 2)``, ``total / ℓ`` up to
``10**12``), and at most ``0.33 n log2(D total / ℓ)`` over 2,000 random small ones.
No bound of the batches by ``O(n log(D total / ℓ))`` is proved here: Zorich batches
follow a multidimensional continued fraction, whose steps are not bounded by ``log D``
in general.
"""

from __future__ import annotations

import gc
from bisect import bisect_right
from collections.abc import Iterator
from contextlib import contextmanager
from dataclasses import dataclass
from functools import cached_property
from typing import Any

from solver.engine.induction.coordinates import Frame
from solver.engine.induction.rows import SWITCH, ListRows, TreeRows
from solver.engine.induction.words import Word
from solver.errors import InvalidInput, LimitReached

__all__ = ["IET", "Induced", "Number", "induce"]

Number = Any
"""An ``mpq`` or a :class:`~solver.numbers.exact.Algebraic` (quadratic or cubic field):
``+``, ``-``, ``*``, ``/``, comparisons and ``math.floor``, all exact."""


@dataclass(frozen=True)
class IET:
    """An interval exchange on [0, total): label a has length lengths[a] > 0; the labels lie
    in the order `top` in the domain and in the order `bottom` in the image; x in label a,
    at offset o from a's start in the domain, goes to a's start in the image plus o.

    Pieces are half-open ``[start, start + length)``.

    >>> from gmpy2 import mpq
    >>> t = IET((mpq(2), mpq(1)), (0, 1), (1, 0))  # the rotation by 1 on [0, 3)
    >>> t.total, t.shift(0), t.shift(1), t(mpq(1, 2)), t.locate(mpq(2))
    (mpq(3,1), mpq(1,1), mpq(-2,1), mpq(3,2), (1, mpq(0,1), False))
    """

    lengths: tuple[Number, ...]
    top: tuple[int, ...]
    bottom: tuple[int, ...]

    def __post_init__(self) -> None:
        n = len(self.lengths)
        if n == 0:
            raise InvalidInput("an interval exchange has at least one label", field="lengths")
        for name in ("top", "bottom"):
            if sorted(getattr(self, name)) != list(range(n)):
                raise InvalidInput(f"{name} must order the labels 0..{n - 1}", field=name)
        for a, length in enumerate(self.lengths):
            if not length > 0:
                raise InvalidInput(f"a label's length must be > 0, not {length}",
                                   field=f"lengths[{a}]")

    @cached_property
    def total(self) -> Number:
        """The length of the interval, ``sum(lengths)``."""
        return _sum(self.lengths)

    @cached_property
    def _starts(self) -> tuple[list[Number], list[Number], list[Number]]:
        """Domain starts in top order, and domain and image starts by label."""
        domain: list[Number] = [0] * len(self.lengths)
        image: list[Number] = [0] * len(self.lengths)
        ordered: list[Number] = []
        for row, starts in ((self.top, domain), (self.bottom, image)):
            at: Number = 0
            for a in row:
                starts[a] = at
                at = at + self.lengths[a]
        ordered = [domain[a] for a in self.top]
        return ordered, domain, image

    def shift(self, a: int) -> Number:
        """The translation of label ``a``: its image start minus its domain start."""
        _ordered, domain, image = self._starts
        return image[a] - domain[a]

    def translation(self, word: Word) -> Number:
        """``word.fold(self.shift)``, the sum of its letters' translations, summed in
        integer coordinates (:class:`~solver.engine.induction.coordinates.Frame`: the
        shifts are integer combinations of the lengths) and turned into a number once."""
        frame, shifts = self._shifts
        return frame.leave(word.fold(shifts.__getitem__))

    def entered(self, length: Number) -> tuple[Frame, list[Any]]:
        """A frame of the lengths and ``length`` (:func:`induce`'s prefix), and the
        lengths in it; the last one made is kept for :meth:`translation`."""
        frame = Frame([*self.lengths, length])
        got = frame, [frame.enter(x) for x in self.lengths]
        self.__dict__["_entered"] = got
        return got

    @cached_property
    def _shifts(self) -> tuple[Frame, list[Any]]:
        """A frame of the lengths, and every label's shift in it."""
        frame, lam = self.__dict__.get("_entered") or self.entered(self.lengths[0])
        starts: tuple[list[Any], list[Any]] = ([frame.zero] * len(lam), [frame.zero] * len(lam))
        for row, at in zip((self.top, self.bottom), starts):
            total = frame.zero
            for a in row:
                at[a] = total
                total = total + lam[a]
        return frame, [image - domain for domain, image in zip(*starts)]

    def locate(self, x: Number) -> tuple[int, Number, bool]:
        """``(label, offset, inside)`` for ``x`` in ``[0, total)``; ``inside`` is False when
        ``x`` is an endpoint (the start) of a label's domain."""
        if not (0 <= x < self.total):
            raise InvalidInput(f"{x} is not in [0, {self.total})", field="x")
        ordered, domain, _image = self._starts
        a = self.top[bisect_right(ordered, x) - 1]
        offset = x - domain[a]
        return a, offset, offset != 0

    def __call__(self, x: Number) -> Number:
        return x + self.shift(self.locate(x)[0])


@dataclass(frozen=True)
class Induced:
    """The first return of an :class:`IET` ``T`` to a prefix ``[0, length)``.

    ``iet``'s labels are numbered in their domain order (``iet.top == (0, 1, ..)``);
    ``words[a]`` is the sequence of ``T``'s labels that a point of induced label ``a``
    visits at times ``0 .. r-1`` (so ``words[a].length`` is its return time and
    ``words[a].fold(T.shift)`` its translation).
    """

    iet: IET
    words: tuple[Word, ...]
    steps: int
    rauzy: int


def _sum(values: Any) -> Number:
    total: Number = 0
    for v in values:
        total = total + v
    return total


def induce(iet: IET, length: Number, *, limit: int = 10**6) -> Induced:
    """The first return of ``iet`` to ``[0, length)``, ``0 < length <= iet.total``.

    Right Rauzy induction with Zorich acceleration (the module docstring gives the
    argument).  Raises :class:`~solver.errors.LimitReached` (``limit={"batches":
    limit}``) when more than ``limit`` batches would be needed.

    >>> from gmpy2 import mpq
    >>> ind = induce(IET((mpq(2), mpq(1)), (0, 1), (1, 0)), mpq(2))
    >>> ind.iet, [list(w.letters()) for w in ind.words]
    (IET(lengths=(mpq(1,1), mpq(1,1)), top=(0, 1), bottom=(1, 0)), [[0], [0, 1]])
    """
    if not (0 < length <= iet.total):
        raise InvalidInput(f"the prefix must have a length in (0, {iet.total}], not {length}",
                           field="length")
    with _collector_paused():
        return _induce(iet, length, limit)


@contextmanager
def _collector_paused() -> Iterator[None]:
    """Python's cyclic garbage collector paused (and restored as it was).

    The induction allocates word nodes and frame values (gc-tracked objects) by the
    million, and its only reference cycle is its frame's (:class:`Frame` and its
    values), collected later: words are a DAG, the rows lists of ints.  So the collector
    would find nothing during the run, but it would traverse every live object each time
    allocations pass its thresholds.  Measured with the trees (CPU, induce alone): the
    ``tan(pi/7)/100`` staircase at ``k = 1000`` 10.2 s paused, 15.0 s not; the zigzag at
    ``1/10**6`` 0.23 s and 0.31 s.  No local way keeps that gain: the objects are
    tracked because they are Python objects, and ``gc.freeze`` is process-wide too.  So
    the pause stays, as short as the induction: each caller restores what it saw, so the
    collector is enabled again when the induction that paused it ends (one that overlaps
    it, in another thread, may finish with the collector on)."""
    was = gc.isenabled()
    gc.disable()
    try:
        yield
    finally:
        if was:
            gc.enable()


def _induce(iet: IET, length: Number, limit: int) -> Induced:
    frame, entered = iet.entered(length)
    lam = list(entered)
    rows: ListRows | TreeRows = ListRows(iet.top, iet.bottom, lam, frame.zero)
    rest = frame.zero
    for x in lam:
        rest = rest + x
    rest = rest - frame.enter(length)
    steps = rauzy = 0
    live = len(iet.lengths)  # labels in the rows
    unexamined = -1  # batches since a connection made the rows worth examining, or -1

    def drop_invariant() -> None:
        nonlocal rest, steps, live
        while rest > 0:
            suffix = rows.invariant_suffix()
            if suffix is None or suffix[1] > rest:
                return
            rows.drop_suffix(suffix[0])
            live -= suffix[0]
            rest -= suffix[1]
            steps += 1

    drop_invariant()
    while rest > 0:
        if steps >= limit:
            raise LimitReached(f"the induction needs more than {limit} batches",
                               limit={"batches": limit})
        steps += 1
        unexamined += unexamined >= 0
        a, b = rows.tails()
        la, lb = lam[a], lam[b]
        if a == b and la <= rest:  # a fixed last label out of the prefix
            rows.drop_suffix(1)
            live -= 1
            rest -= la
        elif a == b:
            rows.set_length(a, la - rest)
            rest = 0
        elif rest < la and rest < lb:
            rows.final_cut(a, b, rest)
            rest = 0
        elif la == lb:
            rows.connect(a, b)
            live -= 1
            rest -= la
            rauzy += 1
            unexamined = max(unexamined, 0)
        else:
            rest, r = rows.batch(a, 1, rest) if lb < la else rows.batch(b, 0, rest)
            rauzy += r
            if type(rows) is ListRows and rows.walked > SWITCH * steps + 2 * live:
                rows = rows.trees()
        if unexamined >= live // 4:
            drop_invariant()
            unexamined = -1
    return _result(rows.result(), lam, frame, steps, rauzy)


def _result(rows: tuple[list[int], list[int], list[Word]], lam: list[Any], frame: Frame,
            steps: int, rauzy: int) -> Induced:
    """Renumber the surviving labels by their domain order."""
    top, bottom, word = rows
    index = {x: i for i, x in enumerate(top)}
    induced = IET(tuple(frame.leave(lam[x]) for x in top), tuple(range(len(top))),
                  tuple(index[x] for x in bottom))
    return Induced(induced, tuple(word[x] for x in top), steps, rauzy)
