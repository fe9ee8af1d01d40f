"""The two rows of an interval exchange under induction: linked lists, or balanced trees.

:class:`ListRows` keeps each row as a doubly linked list and walks a batch's cycle;
:class:`TreeRows` keeps it as a tree with sums, for long cycles.  Both have one interface
(``tails``, ``batch``, ``connect``, ``final_cut``, ``drop_suffix``, ``invariant_suffix``,
``result``) and do the same steps, so :func:`~solver.engine.induction.iet.induce` starts
on lists and moves to trees (:meth:`ListRows.trees`, ``O(n)``) once the walks average
:data:`SWITCH` labels a batch.

A Zorich batch (:mod:`~solver.engine.induction.iet`, "Zorich acceleration") needs, of the
row ``r`` that its winner ``w`` does not end: the sum ``C`` and the number ``k`` of the
labels after ``w`` (the cycle), the longest suffix whose sum stays under a bound, a move
of that suffix to just after ``w``, and one word more for every label of the cycle (a
power) and of the suffix.  On a linked list the first two walk the cycle: ``O(k)`` per
batch, and the cycles of a long window hold thousands of labels, one batch after the
other.  Here each row is a *treap* (a binary search tree over the row's order, heap
ordered by a random priority per label, so its depth is ``O(log n)`` in expectation),
whose nodes keep their subtree's size and length sum:

* the sum and count after a label: one walk from its node to the root;
* the longest suffix under a bound: one walk from the root down (the suffix sums grow
  along the row, the lengths being positive);
* moving a row's part: two splits and two merges.

Words come as *tags*.  In a batch every label of one part gains the same word, on the
right (top wins: the cycle is in the bottom row) or on the left (bottom wins: in the top
row).  So a node of the bottom tree holds a word that is still to be appended to every
label of its subtree, and a node of the top tree a word still to be prepended.  A tag is
pushed to a node's children (and into the node's own word) before the node's children
change, so a node's tag is newer than every tag below it: a label's word is the top
tags of its ancestors (the highest first), its own word, then the bottom tags of its
ancestors (the lowest first).  Prepending and appending commute, so the two trees' tags
never need to be ordered against each other.  A batch then makes ``O(log n)`` word
nodes, not ``O(k)``.

Every length comparison is the caller's exact one (:class:`~solver.engine.induction.
coordinates.Frame` values); the priorities only shape the trees, from a seeded generator,
so the induction is deterministic.  The arrays hold ints, words and lengths: the rows add no
reference cycles.  A node's sum is computed when a query reads it (:meth:`_Tree._total`),
so the splits and merges of one batch add each sum once.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from random import Random
from typing import Any

from solver.engine.induction.words import Word

__all__ = ["ListRows", "TreeRows", "whole_cycles"]

_SEED = 0x1DE7
"""The priorities' seed: any fixed value (they shape the trees, not the result)."""


class _Tree:
    """One row as a treap over label ids (module docstring); ``prepend`` says on which
    side its tags go."""

    def __init__(self, order: Sequence[int], rows: TreeRows, prepend: bool) -> None:
        self.rows = rows
        self.prepend = prepend
        n = len(rows.lam)
        self.prio = [rows.random.getrandbits(32) for _ in range(n)]
        self.lc = [-1] * n
        self.rc = [-1] * n
        self.par = [-1] * n
        self.cnt = [1] * n
        self.sm: list[Any] = [None] * n     # subtree sums, None where not yet computed
        self.tag: list[Word | None] = [None] * n
        self.root = self._build(order)

    def _build(self, order: Sequence[int]) -> int:
        """The Cartesian tree of ``order`` by priority (a stack of the right spine), then
        its sizes and sums bottom-up."""
        prio, lc, rc = self.prio, self.lc, self.rc
        stack: list[int] = []
        for x in order:
            last = -1
            while stack and prio[stack[-1]] < prio[x]:
                last = stack.pop()
            lc[x] = last
            if stack:
                rc[stack[-1]] = x
            stack.append(x)
        root = stack[0] if stack else -1
        post: list[int] = []
        todo = [root] if root >= 0 else []
        while todo:
            x = todo.pop()
            post.append(x)
            todo += [c for c in (lc[x], rc[x]) if c >= 0]
        for x in reversed(post):
            self._pull(x)
        return root

    def grow(self, x: int) -> None:
        """Room for the new label ``x`` (not yet in the row)."""
        self.lc.append(-1)
        self.rc.append(-1)
        self.par.append(-1)
        self.cnt.append(1)
        self.sm.append(None)
        self.tag.append(None)
        self.prio.append(self.rows.random.getrandbits(32))

    def _pull(self, x: int) -> None:
        """``x``'s children have changed: its size follows, its sum is left to
        :meth:`_total` (a node without a sum has none above it either)."""
        lc, rc, par, cnt = self.lc, self.rc, self.par, self.cnt
        left, right = lc[x], rc[x]
        c = 1
        if left >= 0:
            c += cnt[left]
            par[left] = x
        if right >= 0:
            c += cnt[right]
            par[right] = x
        cnt[x] = c
        self.sm[x] = None

    def _total(self, x: int) -> Any:
        """The length sum of ``x``'s subtree, computed where :meth:`_pull` left it out."""
        sm = self.sm
        if sm[x] is not None:
            return sm[x]
        lc, rc, lam = self.lc, self.rc, self.rows.lam
        stack = [x]
        while stack:
            y = stack[-1]
            left, right = lc[y], rc[y]
            if left >= 0 and sm[left] is None:
                stack.append(left)
            elif right >= 0 and sm[right] is None:
                stack.append(right)
            else:
                stack.pop()
                t = lam[y]
                if left >= 0:
                    t = sm[left] + t
                if right >= 0:
                    t = t + sm[right]
                sm[y] = t
        return sm[x]

    def _push(self, x: int) -> None:
        t = self.tag[x]
        if t is None:
            return
        self.tag[x] = None
        word = self.rows.word
        word[x] = t + word[x] if self.prepend else word[x] + t
        for c in (self.lc[x], self.rc[x]):
            if c >= 0:
                self.mark(c, t)

    def mark(self, x: int, t: Word) -> None:
        """Give every label of ``x``'s subtree the word ``t`` (on the tree's side)."""
        old = self.tag[x]
        if old is None:
            self.tag[x] = t
        else:
            self.tag[x] = t + old if self.prepend else old + t

    def _split(self, x: int, k: int) -> tuple[int, int]:
        """``x``'s subtree cut after its first ``k`` labels (roots; parents not reset)."""
        if x < 0:
            return -1, -1
        self._push(x)
        left = self.lc[x]
        below = self.cnt[left] if left >= 0 else 0
        if k <= below:
            a, b = self._split(left, k)
            self.lc[x] = b
            self._pull(x)
            return a, x
        a, b = self._split(self.rc[x], k - below - 1)
        self.rc[x] = a
        self._pull(x)
        return x, b

    def split(self, x: int, k: int) -> tuple[int, int]:
        a, b = self._split(x, k)
        for y in (a, b):
            if y >= 0:
                self.par[y] = -1
        return a, b

    def _merge(self, a: int, b: int) -> int:
        if a < 0:
            return b
        if b < 0:
            return a
        if self.prio[a] > self.prio[b]:
            self._push(a)
            self.rc[a] = self._merge(self.rc[a], b)
            self._pull(a)
            return a
        self._push(b)
        self.lc[b] = self._merge(a, self.lc[b])
        self._pull(b)
        return b

    def merge(self, *parts: int) -> int:
        root = -1
        for p in parts:
            root = self._merge(root, p)
        if root >= 0:
            self.par[root] = -1
        return root

    def size(self) -> int:
        return self.cnt[self.root] if self.root >= 0 else 0

    def last(self) -> int:
        x, rc = self.root, self.rc
        while rc[x] >= 0:
            x = rc[x]
        return x

    def after(self, x: int) -> tuple[int, Any]:
        """The number and the length sum of the labels after ``x`` in the row."""
        lc, rc, par, cnt, lam = self.lc, self.rc, self.par, self.cnt, self.rows.lam
        total = self._total
        right = rc[x]
        k, s = (cnt[right], total(right)) if right >= 0 else (0, self.rows.zero)
        p = par[x]
        while p >= 0:
            if lc[p] == x:
                right = rc[p]
                k += 1
                s = s + lam[p]
                if right >= 0:
                    k += cnt[right]
                    s = s + total(right)
            x, p = p, par[p]
        return k, s

    def fitting(self, fits: Callable[[Any], bool]) -> tuple[int, Any]:
        """The longest suffix of the row whose sum ``S`` ``fits``, given that the property
        holds of every smaller sum: its number of labels and ``S``."""
        lc, rc, cnt, lam, total = self.lc, self.rc, self.cnt, self.rows.lam, self._total
        j, acc = 0, self.rows.zero
        y = self.root
        while y >= 0:
            right = rc[y]
            if right >= 0:
                t = acc + total(right)
                if not fits(t):
                    y = right
                    continue
                j, acc = j + cnt[right], t
            t = acc + lam[y]
            if not fits(t):
                break
            j, acc = j + 1, t
            y = lc[y]
        return j, acc

    def shifted(self, x: int, delta: Any) -> None:
        """``x``'s length has changed by ``delta``: the sums above it follow."""
        sm, par = self.sm, self.par
        while x >= 0 and sm[x] is not None:
            sm[x] = sm[x] + delta
            x = par[x]

    def rank(self, x: int) -> int:
        """``x``'s place in the row, from 1."""
        return self.size() - self.after(x)[0]

    def insert_after(self, x: int, y: int) -> None:
        """Put the new label ``x`` just after ``y`` (``y = -1``: first)."""
        a, b = self.split(self.root, 0 if y < 0 else self.rank(y))
        self.root = self.merge(a, x, b)

    def drop_last(self) -> int:
        """Take the row's last label out; returns it.  Its own tag goes to the subtree
        that takes its place, and into its word (which lacks its ancestors' tags: a
        caller that keeps the label has read its word before)."""
        x = self.last()
        self._push(x)
        left, p = self.lc[x], self.par[x]
        if p < 0:
            self.root = left
        else:
            self.rc[p] = left
        if left >= 0:
            self.par[left] = p
        lost = self.rows.lam[x]
        cnt, sm, par = self.cnt, self.sm, self.par
        while p >= 0:
            cnt[p] -= 1
            if sm[p] is not None:
                sm[p] = sm[p] - lost
            p = par[p]
        return x

    def take_place(self, new: int, old: int) -> None:
        """``new`` (not in the row, of ``old``'s length) takes ``old``'s place, with no
        pending tag; ``old`` leaves the row."""
        self.settle(old)
        lc, rc, par = self.lc, self.rc, self.par
        for table in (lc, rc, par, self.cnt, self.sm, self.prio):
            table[new] = table[old]
        self.tag[new] = None
        p = par[old]
        if p < 0:
            self.root = new
        elif lc[p] == old:
            lc[p] = new
        else:
            rc[p] = new
        for c in (lc[old], rc[old]):
            if c >= 0:
                par[c] = new

    def mark_after(self, x: int, t: Word) -> None:
        """Give every label after ``x`` the word ``t``, the tree unchanged: the path to
        ``x`` settled, ``t`` goes to the right subtrees along it and into the words of the
        ancestors that ``x`` lies left of."""
        self.settle(x)
        lc, rc, par, word = self.lc, self.rc, self.par, self.rows.word
        if rc[x] >= 0:
            self.mark(rc[x], t)
        p = par[x]
        while p >= 0:
            if lc[p] == x:
                word[p] = t + word[p] if self.prepend else word[p] + t
                if rc[p] >= 0:
                    self.mark(rc[p], t)
            x, p = p, par[p]

    def settle(self, x: int) -> None:
        """Push the tags above ``x`` down to it and into its word."""
        path = []
        while x >= 0:
            path.append(x)
            x = self.par[x]
        for y in reversed(path):
            self._push(y)

    def before(self, x: int) -> int:
        """The label before ``x`` in the row, or -1."""
        lc, rc, par = self.lc, self.rc, self.par
        if lc[x] >= 0:
            x = lc[x]
            while rc[x] >= 0:
                x = rc[x]
            return x
        p = par[x]
        while p >= 0 and lc[p] == x:
            x, p = p, par[p]
        return p

    def order(self) -> list[int]:
        """The row, in order, every tag pushed into the words."""
        out: list[int] = []
        stack: list[int] = []
        x = self.root
        while stack or x >= 0:
            while x >= 0:
                self._push(x)
                stack.append(x)
                x = self.lc[x]
            x = stack.pop()
            out.append(x)
            x = self.rc[x]
        return out


class TreeRows:
    """The top (domain) and bottom (image) rows of an exchange under induction: labels'
    lengths ``lam`` (in a frame's working values), their words, and the two trees."""

    def __init__(self, top: Sequence[int], bottom: Sequence[int], lam: list[Any],
                 zero: Any, word: list[Word]) -> None:
        self.lam = lam
        self.zero = zero
        self.word = word
        self.random = Random(_SEED)
        self.trees = (_Tree(top, self, True), _Tree(bottom, self, False))

    def tails(self) -> tuple[int, int]:
        return self.trees[0].last(), self.trees[1].last()

    def final_cut(self, a: int, b: int, rest: Any) -> None:
        """The top-last ``a`` and the bottom-last ``b`` both longer than ``rest``: their
        last ``rest`` becomes a new label (the iet module's "final cut")."""
        g = self.new_label(rest, self.word_of(b) + self.word_of(a))
        self.set_length(a, self.lam[a] - rest)
        self.set_length(b, self.lam[b] - rest)
        self.trees[0].insert_after(g, b)
        self.trees[1].insert_after(g, a)

    def word_of(self, x: int) -> Word:
        """``x``'s word: the tags above it pushed down into it first, so that, until a new
        tag reaches ``x``, its word stays one node (as the lists' ``word[x]`` does: the
        powers of later batches then share their base, which :mod:`~solver.engine.
        induction.decide` writes out once per base)."""
        for tree in self.trees:
            tree.settle(x)
        return self.word[x]

    def set_length(self, x: int, length: Any) -> None:
        delta = length - self.lam[x]
        self.lam[x] = length
        for tree in self.trees:
            tree.shifted(x, delta)

    def new_label(self, length: Any, word: Word) -> int:
        x = len(self.lam)
        self.lam.append(length)
        self.word.append(word)
        for tree in self.trees:
            tree.grow(x)
        return x

    def drop_suffix(self, n: int) -> None:
        """Drop the last ``n`` labels of both rows (the same labels: an invariant suffix)."""
        for tree in self.trees:
            if n == 1:
                tree.drop_last()
            else:
                tree.root = tree.split(tree.root, tree.size() - n)[0]

    def connect(self, a: int, b: int) -> None:
        """A connection of the top-last ``a`` and the bottom-last ``b`` (``λa = λb``):
        ``b`` gains ``a``'s word and takes ``a``'s image slot; ``a`` is gone."""
        w = self.word_of(b) + self.word_of(a)   # b settled in both trees
        top, bottom = self.trees
        bottom.drop_last()
        self.word[b] = w
        bottom.take_place(b, a)
        top.drop_last()

    def invariant_suffix(self) -> tuple[int, Any] | None:
        """The shortest proper invariant suffix (its number of labels and total length),
        if any: ``top[k:]`` and ``bottom[k:]`` hold the same labels."""
        top, bottom = self.trees
        return _invariant_suffix((top.last(), bottom.last()),
                                 lambda r, z: self.trees[r].before(z), self.lam, self.zero)

    def batch(self, winner: int, r: int, rest: Any) -> tuple[Any, int]:
        """One Zorich batch of ``winner`` against row ``r``'s labels after it, as
        :meth:`ListRows.batch` (the iet module's "Zorich acceleration" gives the argument):
        ``m`` whole cycles when the cycle's sum fits, then the longest suffix that still
        fits, moved to just after ``winner``.  Returns what is left to cut and the
        elementary steps done."""
        tree = self.trees[r]
        k, cycle = tree.after(winner)
        strict, bound = _bound(self.lam[winner], rest)
        fits = bound.__gt__ if strict else bound.__ge__
        w = self.word_of(winner)
        m = whole_cycles(rest, self.lam[winner], cycle) if fits(cycle) else 0
        count = 0
        if m:
            cut = cycle * m
            self.set_length(winner, self.lam[winner] - cut)
            rest = rest - cut
            count = m * k
            strict, bound = _bound(self.lam[winner], rest)
            fits = bound.__gt__ if strict else bound.__ge__
        j, moved = tree.fitting(fits)
        if not j:   # whole cycles only (m >= 1: a batch takes at least one step)
            if m:
                tree.mark_after(winner, w * m)
            return rest, count
        head, tail = tree.split(tree.root, tree.size() - k)
        if m:
            tree.mark(tail, w * m)
        stay, move = tree.split(tail, k - j)
        tree.mark(move, w)
        tree.root = tree.merge(head, move, stay)
        self.set_length(winner, self.lam[winner] - moved)
        return rest - moved, count + j

    def result(self) -> tuple[list[int], list[int], list[Word]]:
        """The two rows in order, and the words (every tag settled)."""
        top, bottom = self.trees[0].order(), self.trees[1].order()
        return top, bottom, self.word


def whole_cycles(budget: Any, strict: Any, cycle: Any) -> int:
    """The largest ``m >= 0`` with ``m * cycle < strict`` and ``m * cycle <= budget``."""
    m1 = strict // cycle
    if m1 * cycle == strict:
        m1 -= 1
    return max(0, min(m1, budget // cycle))


def _bound(strict: Any, budget: Any) -> tuple[bool, Any]:
    """``S < strict and S <= budget`` as one comparison: ``(True, strict)`` (``S <
    strict``) when ``strict <= budget``, else ``(False, budget)`` (``S <= budget``)."""
    return (True, strict) if strict <= budget else (False, budget)


SWITCH = 16
"""Labels walked per batch, on average, past which :class:`ListRows` hands over to
:class:`TreeRows` (a tree batch costs about as much as a walk of that many labels)."""


class ListRows:
    """The two rows as doubly linked lists over label ids, with lengths and words.

    A batch walks its cycle from the end while a whole cycle could still fit (the iet
    module's "Zorich acceleration"): cheap when cycles are short, ``O(k)`` when they are
    long.  :attr:`walked` counts the labels walked, so the induction can move to
    :class:`TreeRows` (:meth:`trees`) when the walks grow long.
    """

    def __init__(self, top: Sequence[int], bottom: Sequence[int], lam: list[Any],
                 zero: Any) -> None:
        n = len(lam)
        self.lam = lam
        self.zero = zero
        self.walked = 0
        self.word: list[Word] = [Word.letter(a) for a in range(n)]
        # next/prev by row: 0 is top, 1 is bottom; -1 ends a row
        self.nxt: tuple[list[int], list[int]] = ([-1] * n, [-1] * n)
        self.prv: tuple[list[int], list[int]] = ([-1] * n, [-1] * n)
        self.head = [top[0], bottom[0]]
        self.tail = [top[-1], bottom[-1]]
        for r, row in enumerate((top, bottom)):
            for i in range(1, n):
                self.nxt[r][row[i - 1]] = row[i]
                self.prv[r][row[i]] = row[i - 1]

    def trees(self) -> TreeRows:
        """The same rows, lengths and words as :class:`TreeRows`."""
        return TreeRows(self.row(0), self.row(1), self.lam, self.zero, self.word)

    def tails(self) -> tuple[int, int]:
        return self.tail[0], self.tail[1]

    def set_length(self, x: int, length: Any) -> None:
        self.lam[x] = length

    def final_cut(self, a: int, b: int, rest: Any) -> None:
        """:meth:`TreeRows.final_cut`."""
        g = len(self.lam)
        self.lam.append(rest)
        self.word.append(self.word[b] + self.word[a])
        for r in (0, 1):
            self.nxt[r].append(-1)
            self.prv[r].append(-1)
        self.lam[a], self.lam[b] = self.lam[a] - rest, self.lam[b] - rest
        self._insert_after(0, g, b)
        self._insert_after(1, g, a)

    def connect(self, a: int, b: int) -> None:
        """:meth:`TreeRows.connect`."""
        self.word[b] = self.word[b] + self.word[a]
        self._remove(1, b)
        self._replace(1, a, b)
        self._remove(0, a)

    def drop_suffix(self, n: int) -> None:
        """:meth:`TreeRows.drop_suffix`."""
        for r in (0, 1):
            for _ in range(n):
                self._remove(r, self.tail[r])

    def _remove(self, r: int, x: int) -> None:
        nxt, prv = self.nxt[r], self.prv[r]
        p, q = prv[x], nxt[x]
        if p == -1:
            self.head[r] = q
        else:
            nxt[p] = q
        if q == -1:
            self.tail[r] = p
        else:
            prv[q] = p
        nxt[x] = prv[x] = -1

    def _insert_after(self, r: int, x: int, y: int) -> None:
        """Put ``x`` (not in row ``r``) just after ``y`` in row ``r``."""
        nxt, prv = self.nxt[r], self.prv[r]
        q = nxt[y]
        nxt[y], prv[x], nxt[x] = x, y, q
        if q == -1:
            self.tail[r] = x
        else:
            prv[q] = x

    def _move_suffix_after(self, r: int, x: int, y: int) -> None:
        """Move row ``r``'s end from ``x`` on (in its order) to just after ``y``, which
        lies before ``x``."""
        nxt, prv = self.nxt[r], self.prv[r]
        p = prv[x]
        if p == y:
            return
        last, q = self.tail[r], nxt[y]
        nxt[p] = -1
        self.tail[r] = p
        nxt[y], prv[x] = x, y
        nxt[last], prv[q] = q, last

    def _replace(self, r: int, old: int, new: int) -> None:
        """``new`` (not in row ``r``) takes ``old``'s place in row ``r``."""
        p = self.prv[r][old]
        self._remove(r, old)
        if p == -1:
            q = self.head[r]
            self.head[r] = new
            self.prv[r][new], self.nxt[r][new] = -1, q
            if q == -1:
                self.tail[r] = new
            else:
                self.prv[r][q] = new
        else:
            self._insert_after(r, new, p)

    def row(self, r: int) -> list[int]:
        out: list[int] = []
        x = self.head[r]
        while x != -1:
            out.append(x)
            x = self.nxt[r][x]
        return out

    def result(self) -> tuple[list[int], list[int], list[Word]]:
        """:meth:`TreeRows.result`."""
        return self.row(0), self.row(1), self.word

    def invariant_suffix(self) -> tuple[int, Any] | None:
        """:meth:`TreeRows.invariant_suffix`."""
        return _invariant_suffix(self.tail, lambda r, z: self.prv[r][z], self.lam, self.zero)

    def batch(self, winner: int, r: int, rest: Any) -> tuple[Any, int]:
        """One batch: ``winner`` ends the other row and wins against the last labels of
        row ``r`` (``r = 1``: top wins, ``r = 0``: bottom wins) until it no longer does.

        The cycle (row ``r`` after ``winner``) is walked from the end only as long as a
        whole cycle could still fit, so a batch without a whole cycle costs its elementary
        steps, not the cycle's length.  Returns what is left to cut and the elementary
        steps done.
        """
        lam, word = self.lam, self.word
        cycle: list[int] = []
        total = before = self.zero
        x = self.tail[r]
        strict, bound = _bound(lam[winner], rest)
        while x != winner and (total < bound if strict else total <= bound):
            cycle.append(x)
            before, total = total, total + lam[x]
            x = self.prv[r][x]
        self.walked += len(cycle)
        count = 0
        m = whole_cycles(rest, lam[winner], total) if x == winner else 0
        if m:
            cut = m * total
            power = word[winner] * m
            for y in cycle:
                word[y] = word[y] + power if r else power + word[y]
            lam[winner] -= cut
            rest -= cut
            count = m * len(cycle)
            cycle, before = self._fitting(winner, r, rest)
        else:  # the walk's prefix sums fit up to its last label, which does not
            cycle.pop()
        if cycle:  # the elementary steps of the partial cycle, as one move of the row's end
            self._move_suffix_after(r, cycle[-1], winner)
            w = word[winner]
            for y in cycle:
                word[y] = word[y] + w if r else w + word[y]
            lam[winner] -= before
            rest -= before
        return rest, count + len(cycle)

    def _fitting(self, winner: int, r: int, rest: Any) -> tuple[list[int], Any]:
        """The last labels of row ``r`` (from the end) that ``winner`` still wins against
        one by one: while their sum ``S`` keeps ``S < λ(winner)`` and ``S <= rest``; and
        ``S``.

        Taking them one by one (the last first, each put just after ``winner``) leaves
        them in their order just after ``winner``: one move of the row's end."""
        lam, prv = self.lam, self.prv[r]
        labels: list[int] = []
        total = self.zero
        y = self.tail[r]
        strict, bound = _bound(lam[winner], rest)
        while y != winner:
            after = total + lam[y]
            if not (after < bound if strict else after <= bound):
                break
            labels.append(y)
            total = after
            y = prv[y]
        self.walked += len(labels)
        return labels, total


def _invariant_suffix(tails: Sequence[int], before: Any, lam: Any, zero: Any
                      ) -> tuple[int, Any] | None:
    """The shortest proper invariant suffix of two rows, walked from their ends ``tails``
    (``before(r, z)``: the label before ``z`` in row ``r``, -1 at the start): its number
    of labels and total length, or None."""
    seen: tuple[set[int], set[int]] = (set(), set())
    unmatched = count = 0
    x, y = tails
    length = zero
    while x != -1:
        for r, z in ((0, x), (1, y)):
            if z in seen[1 - r]:
                unmatched -= 1
            else:
                seen[r].add(z)
                unmatched += 1
        count += 1
        length = length + lam[x]
        x, y = before(0, x), before(1, y)
        if unmatched == 0:
            return (count, length) if x != -1 else None
    return None  # pragma: no cover - the whole row is always an invariant suffix
