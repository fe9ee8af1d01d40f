"""Steps that jump (format ``/3``): a block of steps checked once for all its repetitions,
moved by a constant in its segment or moved along a periodic chain.

A ``/3`` entry's compressed steps are those of ``/2`` (:mod:`certcheck.steps`: steps,
runs ``[items, m]``, rule references) plus one more item, the *jump*
``{"repeat": items, "times": m}``: the block ``items`` followed ``m >= 1`` times, each
repetition starting where the one before ended, moved by a constant.  Runs and rule
references are replayed as they read (every step is walked); a jump is checked without
walking its repetitions:

1. The block is replayed once from the state ``S`` before the jump.  It must not reach
   an outcome, and it must end in the segment, direction and part (corridor or square)
   it started in, with ``u`` and ``w`` moved by constants ``delta = (du, dw)`` (forms with
   no ``y0`` and no index of an enclosing jump), else :class:`Reject`.
2. The block is replayed again from ``S + t*delta``, with the repetition index ``t`` a
   new variable of the forms (:class:`certcheck.replay.Aff`) ranging over ``0..m-1``:
   every sign condition of the replay is checked at ``t = 0`` and ``t = m-1`` (for each
   end of the piece in ``y0``, open or a point as ever).  An affine function of ``t``
   that has a sign at both ends has it between, so for every height of the piece and
   every ``t`` in ``0..m-1`` the block takes the same branches from ``S + t*delta``, with
   the same bounces ``b``.  Its end must be ``S + (t+1)*delta`` (the same discrete part,
   ``u`` and ``w`` exactly ``delta`` further, as forms).
3. By induction on ``t``, repetition ``t`` starts at ``S + t*delta`` and takes the
   block's branches: after the jump the state is ``S + m*delta`` and the bounces went up
   by ``m*b``.  The replay goes on from there.

A jump may give its delta, ``{"repeat": items, "times": m, "by": [du, dw]}`` (two numbers
of the certificate's field, written as its slope is).  Then step 1 is not replayed: step
2 replays the block from ``S + t*delta`` with that delta, and its checks at ``t = 0``
are step 1's (``S + 0*delta`` is ``S``), its end test ``S + (t+1)*delta`` is the one
step 1's delta would have to pass.  A wrong ``by`` fails that test (the end, less the
start, is a form whose constant is the block's true delta), so nothing is taken on
trust, and step 3 follows as before.  The block is replayed once instead of twice: a
nest of ``d`` jumps that all give ``by`` replays its innermost block once, not ``2**d``
times.  (The producer gives ``by`` at irrational slopes, where a replay costs most.)

A jump inside a jumped block is checked by the same rule with one more index (the
block's forms carry the outer indices; the inner ``delta`` must not depend on them):
at most ``MAX_LEVELS`` levels, so a sign check looks at ``2**MAX_LEVELS`` corners at most
and a block at depth ``d`` is replayed ``2**d`` times.

A *shifted jump* ``{"repeat": items, "times": m, "shift": p}`` (``p`` a non-zero integer)
is the block followed ``m`` times, each repetition starting where the one before ended,
``p`` segments further along the chain, in the same local state:

4. The block is replayed once from the state ``S`` before the jump (segment ``i``).  It
   must not reach an outcome, and must end in segment ``i + p`` with the same ``u``,
   ``w`` (the same forms, in ``y0`` and any enclosing jump's indices), ``sigma``, ``tau``
   and part.  Let ``lo..hi`` be the segments it took steps in (a shifted jump inside it
   counts with all its repetitions).
5. What a step taken in segment ``j`` reads of the chain is the data of segments
   ``j-2 .. j+2`` (:func:`_segment`: length, turn side, first, last, the slope's ratio in
   the segment's frame): its own length, ratio, side and end, the frames of ``j +- 1``
   (its portals: their lengths and turns), and the corners in the closed segment ``j``,
   which belong to segments that touch it, ``j-2 .. j+2`` (the chain is rebuilt so:
   others may not touch).  Each segment's corners in its own frame are fixed by its
   data, and the frames of ``j-2 .. j+2`` relative to ``j``'s by their lengths and turns.
   So where segments ``j-2 .. j+2`` are alike to ``j+q-2 .. j+q+2``, a rigid motion maps
   the one window onto the other, walls, portals and corners, and a step from a local
   state in ``j`` makes the same comparisons of the same forms as the step from that
   state in ``j+q``, with the same result moved by ``q``.  The checker verifies that
   every segment of ``lo-2 .. hi+2`` and its images under the ``m-1`` shifts (the union
   ``[min(lo, lo+(m-1)p) - 2, max(hi, hi+(m-1)p) + 2]``) is alike to the one ``|p|`` on,
   wherever both lie in that range (outside the chain nothing is alike to a segment):
   ``O(hi - lo + m*|p|)`` comparisons of rationals and sides, no step walked.
6. By induction on ``t``: repetition ``t`` starts in ``S`` moved ``t*p`` segments on,
   over segments alike to repetition 0's, so it takes the block's steps with the same
   branches (the inner jumps' checks read the same forms and, through 5, the same
   chain data), reaches no outcome, and ends in ``S`` moved ``(t+1)*p``.  After the jump
   the state is the block's end moved ``(m-1)*p`` segments, the bounces ``m*b`` more.

No index is added: a shifted jump may sit in any block (a translation's, whose indices
its forms then carry pointwise, or another shifted one's, whose range then holds its
own whole range), and any jump may sit in its block; the translation levels are capped
as above, and every block is replayed once per replay of the block around it.  The
checker's work is the steps it replays and the segments it compares, capped at
``MAX_WORK`` per certificate; the claimed ``length`` is the number of steps the items
stand for (a jump's block times ``m``), counted, not walked.
"""

from __future__ import annotations

from typing import Any

from certcheck.numbers import Field
from certcheck.replay import Aff, Reject, State, Walk
from certcheck.steps import MAX_DEPTH

__all__ = ["MAX_LEVELS", "MAX_WORK", "Jumps"]

MAX_LEVELS = 4
"""Jumps nested in jumps (each level is one more repetition index)."""

_TRANSLATIONS = ({"repeat", "times"}, {"repeat", "times", "by"})

MAX_WORK = 10_000_000
"""Steps the checker replays for one certificate (runs expanded, translations' blocks
twice, or once with ``by``), plus the segments it compares for the shifted jumps."""


class Jumps:
    """Replays entries' items (module docstring) on a :class:`Walk`; ``work`` is what is
    left of the certificate's ``MAX_WORK``."""

    def __init__(self, field: Field | None = None) -> None:
        self.field = field
        self.work = MAX_WORK
        self.seen: list[int] | None = None     # segments stepped in, inside a shifted jump

    def replay(self, walk: Walk, steps: Any) -> tuple[str, int]:
        """The outcome and bounces of an entry's steps (a plain list or compressed)."""
        if isinstance(steps, list):
            self._items(walk, steps, [], 0, 0)
            return walk.result()
        if not isinstance(steps, dict) or not isinstance(steps.get("rules"), list):
            raise Reject("steps must be a list or {length, items, rules}")
        length, rules = steps["length"], steps["rules"]
        if type(length) is not int or length < 1:
            raise Reject("compressed steps: length must be an integer >= 1")
        n = self._items(walk, steps["items"], rules, len(rules), 0)
        if n != length:
            raise Reject(f"compressed steps stand for {n} steps, not their length {length}")
        return walk.result()

    def _items(self, walk: Walk, items: Any, rules: list[Any], below: int, depth: int) -> int:
        """Replay ``items`` (rule references ``< below``); the steps they stand for."""
        if depth > MAX_DEPTH:
            raise Reject(f"steps nested deeper than {MAX_DEPTH}")
        if not isinstance(items, list) or not items:
            raise Reject("a list of steps must be a non-empty list")
        n = 0
        for item in items:
            if isinstance(item, str):
                self._spend(1)
                seen = self.seen
                if seen is not None:
                    seen[0], seen[1] = min(seen[0], walk.i), max(seen[1], walk.i)
                walk.step(item)
                n += 1
            elif type(item) is int:
                if not 0 <= item < below:
                    raise Reject(f"rule {item} is not an earlier rule (below {below})")
                n += self._items(walk, rules[item], rules, item, depth + 1)
            elif isinstance(item, list) and len(item) == 2 and type(item[1]) is int \
                    and item[1] >= 1:
                for _ in range(item[1]):
                    n += self._items(walk, item[0], rules, below, depth + 1)
            elif isinstance(item, dict) and set(item) in _TRANSLATIONS:
                by = self._delta(item["by"]) if "by" in item else None
                n += self._jump(walk, item["repeat"], item["times"], by, rules, below,
                                depth + 1)
            elif isinstance(item, dict) and set(item) == {"repeat", "times", "shift"}:
                n += self._shifted(walk, item["repeat"], item["times"], item["shift"], rules,
                                   below, depth + 1)
            else:
                raise Reject(f"bad step item {item!r:.60}")
        return n

    def _jump(self, walk: Walk, block: Any, m: Any, by: tuple[Any, Any] | None,
              rules: list[Any], below: int, depth: int) -> int:
        """``m`` repetitions of ``block`` from the walk's state, each moved by ``by`` (or, with
        no ``by``, by the constant that one replay of the block finds) (module docstring,
        1-3)."""
        if type(m) is not int or m < 1:
            raise Reject(f"a jump's times must be an integer >= 1, not {m!r:.20}")
        levels = walk.dom.levels
        if len(levels) >= MAX_LEVELS:
            raise Reject(f"jumps nested deeper than {MAX_LEVELS}")
        start, before = walk.state(), walk.bounces
        if by is None:
            n = self._items(walk, block, rules, below, depth)
            _open(walk)
            if m == 1:
                return n
            du, dw = _moved_by(start, walk.state(), "a jump's block")
        else:
            du, dw = by
        t = Aff(0, 0, (0,) * len(levels) + (1,))
        levels.append(m - 1)
        first = _moved(start, t.scale(du), t.scale(dw))
        walk.restore(first)
        walk.bounces = 0
        n = self._items(walk, block, rules, below, depth)
        _open(walk)
        if _moved_by(first, walk.state(), "a jump's repetition") != (du, dw):
            raise Reject("a jump's repetition is not moved by its first one's delta")
        levels.pop()
        each = walk.bounces
        walk.restore(_moved(start, du * m, dw * m))
        walk.bounces = before + m * each
        return n * m

    def _delta(self, by: Any) -> tuple[Any, Any]:
        """A jump's ``by``: two numbers of the certificate's field (``du``, ``dw``)."""
        if self.field is None or not isinstance(by, list) or len(by) != 2:
            raise Reject(f"a jump's by must be two numbers, not {by!r:.40}")
        try:
            du, dw = (self.field.num(x) for x in by)
        except (ValueError, TypeError) as exc:
            raise Reject(f"a jump's by: {exc}") from None
        return du, dw

    def _shifted(self, walk: Walk, block: Any, m: Any, p: Any, rules: list[Any], below: int,
                 depth: int) -> int:
        """``m`` repetitions of ``block``, each ``p`` segments on (module docstring, 4-6)."""
        if type(m) is not int or m < 1:
            raise Reject(f"a jump's times must be an integer >= 1, not {m!r:.20}")
        if type(p) is not int or p == 0:
            raise Reject(f"a jump's shift must be a non-zero integer, not {p!r:.20}")
        start, before, outer = walk.state(), walk.bounces, self.seen
        self.seen = [start[0], start[0]]
        n = self._items(walk, block, rules, below, depth)
        _open(walk)
        end, (lo, hi) = walk.state(), self.seen
        if end[0] != start[0] + p or _moved_by(start, (start[0], *end[1:]),
                                                "a shifted jump's block") != (0, 0):
            raise Reject(f"a shifted jump's block does not end {p} segments on in the "
                         "state it started in")
        reach = (m - 1) * p
        lo, hi = min(lo, lo + reach), max(hi, hi + reach)
        if m > 1:
            self._periodic(walk, lo - 2, hi + 2, abs(p))
            walk.restore((end[0] + reach, *end[1:]))
            walk.bounces = before + m * (walk.bounces - before)
        if outer is not None:
            lo, hi = min(lo, outer[0]), max(hi, outer[1])
        self.seen = None if outer is None else [lo, hi]
        return n * m

    def _periodic(self, walk: Walk, a: int, b: int, p: int) -> None:
        """Segments ``a..b`` alike to those ``p`` on, as far as both lie in ``a..b``
        (:func:`_segment`), else :class:`Reject`."""
        self._spend(max(0, b - a + 1 - p))
        for y in range(a, b - p + 1):
            if _segment(walk, y) != _segment(walk, y + p):
                raise Reject(f"a shifted jump: segment {y + 1} is not alike to segment "
                             f"{y + p + 1} (the chain is not periodic over {a + 1}..{b + 1})")

    def _spend(self, work: int) -> None:
        self.work -= work
        if self.work < 0:
            raise Reject(f"the check replays more than {MAX_WORK} steps and segments")


def _segment(walk: Walk, j: int) -> Any:
    """What a step reads of segment ``j`` (None outside the chain): its length, its turn's
    side (the exit's for the last one), whether it is the first or the last, and the
    ratio of the slope in its frame (``s`` or ``1/s``, by its orientation)."""
    ch = walk.ch
    if not 0 <= j < ch.k:
        return None
    return ch.lengths[j], ch.sides[j], j == 0, j == ch.k - 1, walk.rs[j]


def _open(walk: Walk) -> None:
    if walk.outcome is not None:
        raise Reject(f"a jump's block reaches the outcome {walk.outcome}")


def _moved_by(a: State, b: State, what: str) -> tuple[Any, Any]:
    """``(du, dw)`` with ``b = a + (du, dw)``, both constants, the discrete part kept."""
    if (a[0], a[3], a[4], a[5]) != (b[0], b[3], b[4], b[5]):
        raise Reject(f"{what} does not come back to its segment, direction and part")
    du, dw = (b[1] - a[1]).const(), (b[2] - a[2]).const()
    if du is None or dw is None:
        raise Reject(f"{what} is not moved by a constant")
    return du, dw


def _moved(st: State, du: Any, dw: Any) -> State:
    i, u, w, sigma, tau, corridor = st
    return i, u + du, w + dw, sigma, tau, corridor
