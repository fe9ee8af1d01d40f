"""The accelerated engine against the step-by-step engine: the same answer, field by field.

Small slopes (and their inverses) make the robot repeat crossings, so most draws
here take jumps; :func:`test_jumps_are_taken` makes sure that stays so.
"""

from __future__ import annotations

import itertools
import json
from fractions import Fraction

import pytest
import sympy
from gmpy2 import mpq
from hypothesis import given, settings
from hypothesis import strategies as st

from solver.answer import decision_json
from solver.engine import EntranceStart, FreeStart, Outcome, run
from solver.engine.accelerate import run_accelerated
from solver.engine.itinerary import Itinerary, ItineraryBuilder, _drop_first
from solver.errors import SelfIntersection
from solver.geometry import Chain
from solver.numbers.exact import as_number, from_sympy
from tests.budget import examples
from tests.chains import SURDS, chains, surd_expr

JUMPS = {"specs": 0, "jumps": 0, "rerun": 0, "both_undecided": 0}


def assert_same(chain, start, budget=100_000):
    """The accelerated answer is the reference's, field by field.

    The budget counts each engine's own exact steps (docs/model.md, "The budget"): a
    junction crossing for the reference, a live step, jump or learnt-map step (each at
    least one crossing) for the accelerated engine.  So the accelerated engine decides
    whatever the reference decides at the same budget; where only it decides, the
    reference is run again with a budget just above the accelerated crossing count,
    which then decides too, and the two answers must agree.
    """
    ref = run(chain, start, budget=budget, accelerate=False)
    stats: dict[str, int] = {}
    got = run_accelerated(chain, start, budget=budget, trace_cap=None, stats=stats)
    JUMPS["specs"] += 1
    JUMPS["jumps"] += stats.get("jumps", 0)
    assert stats["work"] <= got.crossings + 1     # the last step may end without a crossing
    if got.outcome is Outcome.UNDECIDED:
        assert ref.outcome is Outcome.UNDECIDED   # never undecided where the reference decides
        assert got.budget == {"steps": budget}
        assert got.at is None
        assert got.crossings >= ref.crossings
        JUMPS["both_undecided"] += 1
        return got, stats
    if ref.outcome is Outcome.UNDECIDED:
        JUMPS["rerun"] += 1
        ref = run(chain, start, budget=got.crossings + 1, accelerate=False)
        assert ref.outcome is not Outcome.UNDECIDED
    assert got.outcome == ref.outcome
    assert type(got.bounces) is int
    assert type(got.crossings) is int
    assert got.bounces == ref.bounces
    assert got.at == ref.at
    assert got.crossings == ref.crossings
    assert got.period == ref.period
    assert got.budget == ref.budget
    assert len(got.itinerary) == len(ref.itinerary)
    assert tuple(got.itinerary) == ref.itinerary
    if isinstance(got.itinerary, Itinerary):
        # the served form: the nested runs of the JSON answer expand to the same legs
        answer = decision_json(got)
        runs, rules = answer["itinerary_runs"], answer.get("itinerary_rules", [])
        assert [tuple(leg) for leg in expand_json(runs, rules=rules)] == list(ref.itinerary)
    return got, stats


@st.composite
def repeating_slopes(draw):
    """A slope that makes long repetitions: 1/q or q/1 (rational), or a small surd."""
    kind = draw(st.integers(0, 3))
    if kind == 3:
        a, b, d = draw(st.sampled_from(SURDS))
        scale = draw(st.sampled_from([1, 10, 100]))
        expr = surd_expr(a, b, d) / scale
        if draw(st.booleans()):
            expr = 1 / expr
        return sympy.nsimplify(expr) if expr.is_Rational else expr
    q = draw(st.integers(1, 300))
    p = draw(st.integers(1, 3))
    r = sympy.Rational(p, q)
    return r if kind else 1 / r


@settings(max_examples=examples(1500, fast=25), deadline=None)
@given(chains(), repeating_slopes(), st.fractions(0, 1, max_denominator=40),
       st.sampled_from(["up", "down"]), st.sampled_from([100_000, 50, 7]))
def test_entrance_starts_agree(chain, slope_expr, y0, heading, budget):
    if not 0 < y0 < 1:
        return
    slope, field = from_sympy(slope_expr)
    assert_same(chain, EntranceStart(as_number(mpq(y0), field), slope, heading), budget)


@settings(max_examples=examples(1000, fast=40), deadline=None)
@given(chains(coarse=True), st.sampled_from([1, 2, 3, 5]), st.integers(1, 120),
       st.sampled_from([Fraction(1, 2), Fraction(1, 3), Fraction(2, 3), Fraction(1, 4),
                        Fraction(3, 4), Fraction(1, 6)]),
       st.sampled_from(["up", "down"]), st.booleans())
def test_corner_rich_chains_agree(chain, p, q, y0, heading, invert):
    """Integer lengths and simple heights: corner hits and exact wall landings abound."""
    slope = mpq(q, p) if invert else mpq(p, q)
    assert_same(chain, EntranceStart(mpq(y0), slope, heading))


@settings(max_examples=examples(1000, fast=20), deadline=None)
@given(chains(), st.integers(1, 200), st.integers(1, 3), st.booleans(),
       st.integers(1, 12), st.integers(1, 12),
       st.sampled_from([(1, 1), (1, -1), (-1, 1), (-1, -1)]))
def test_free_starts_agree(chain, q, p, invert, fu13, fw13, signs):
    """Free starts anywhere in the chain, trapped orbits included."""
    fu, fw = Fraction(fu13, 13), Fraction(fw13, 13)
    i = min(chain.k - 1, int(fu * chain.k))
    x, y = chain.frames[i].to_global(mpq(fu) * chain.lengths[i], mpq(fw))
    s = mpq(q, p) if invert else mpq(p, q)
    assert_same(chain, FreeStart((x, y), (signs[0] * s, mpq(signs[1]))))


@settings(max_examples=examples(200), deadline=None)
@given(st.integers(2, 12), st.sampled_from([(2,), (3, 2), (5, 2), (3, 4), (2, 5, 3)]),
       st.integers(20, 400), st.integers(1, 39), st.sampled_from(["up", "down"]))
def test_staircases_agree(k, pattern, q, y40, heading):
    lengths = [mpq(pattern[j % len(pattern)]) for j in range(k)]
    turns = ["left" if j % 2 == 0 else "right" for j in range(k - 1)]
    chain = Chain.build(lengths, turns, "end")
    assert_same(chain, EntranceStart(mpq(y40, 40), mpq(1, q), heading))


def test_jumps_are_taken():
    """The comparisons above are worth something only if the jumps happen."""
    chain = Chain.build([mpq(2)] * 10, ["left" if j % 2 == 0 else "right" for j in range(9)],
                        "end")
    got, stats = assert_same(chain, EntranceStart(mpq(1, 3), mpq(1, 500), "up"))
    assert stats["jumps"] >= 3
    assert stats["steps"] < got.crossings / 10


CHAIN_A = ([mpq(4), mpq(20), mpq(22, 7), mpq(5), mpq(6)], ["right", "right", "left", "right"])


def test_known_patterns_are_jumped_again():
    """Chain A at 1/1000 comes back to the same two patterns at segment 0 after every
    boundary: the later jumps over them are tried at once (accelerate.known._known_jump)."""
    chain = Chain.build(*CHAIN_A, "end")
    got, stats = assert_same(chain, EntranceStart(mpq(63, 1000), mpq(1, 1000), "up"))
    assert stats.get("known", 0) >= 10
    assert stats["steps"] < got.crossings / 5
    # and where a start lies between starts proved in the pattern's set before, without
    # the replay of repetition 0 (_Known.proved)
    assert stats.get("proved", 0) >= 3


def test_known_patterns_are_placed_along_a_staircase():
    """Along a periodic staircase a pattern jumped over at one segment is tried again two
    segments further on, where the geometry window is alike (legs moved along)."""
    chain = Chain.build([mpq(2)] * 100, ["left" if j % 2 == 0 else "right" for j in range(99)],
                        "end")
    _got, stats = assert_same(chain, EntranceStart(mpq(1, 3), mpq(1, 1000), "up"))
    assert stats.get("known", 0) >= 5


@settings(max_examples=examples(150), deadline=None)
@given(st.permutations(CHAIN_A[0]), st.lists(st.sampled_from(["left", "right"]), min_size=4,
                                            max_size=4),
       st.integers(20, 2000), st.integers(1, 999), st.sampled_from(["up", "down"]),
       st.booleans())
def test_known_jumps_agree(lengths, turns, q, y1000, heading, invert):
    """Short chains of long segments at slopes 1/q and q: the robot crosses back and forth,
    coming back to patterns jumped over before, so the known jumps are taken often."""
    try:
        chain = Chain.build(list(lengths), turns, "end")
    except SelfIntersection:      # the chain meets itself
        return
    slope = mpq(q) if invert else mpq(1, q)
    assert_same(chain, EntranceStart(mpq(y1000, 1000), slope, heading))


@settings(max_examples=examples(25), deadline=None)
@given(st.permutations(CHAIN_A[0]), st.lists(st.sampled_from(["left", "right"]), min_size=4,
                                            max_size=4),
       st.integers(2000, 20000), st.integers(1, 999), st.sampled_from(["up", "down"]))
def test_proved_known_jumps_agree(lengths, turns, q, y1000, heading):
    """Smaller slopes on the same chains: most known jumps start (and many end) inside
    intervals proved in their pattern's set by earlier jumps, so they skip the replay of
    repetition 0 and often the probe (accelerate.known._known_jump); the answer is the same."""
    try:
        chain = Chain.build(list(lengths), turns, "end")
    except SelfIntersection:
        return
    assert_same(chain, EntranceStart(mpq(y1000, 1000), mpq(1, q), heading))


def test_long_itinerary_is_run_length():
    chain = Chain.build([mpq(2)] * 100, ["left" if j % 2 == 0 else "right" for j in range(99)],
                        "end")
    got = run(chain, EntranceStart(mpq(1, 3), mpq(1, 10**6), "up"))
    assert isinstance(got.itinerary, Itinerary)
    assert len(got.itinerary.runs) < 2000 < len(got.itinerary)
    assert got.itinerary[0] == (1, "forward")
    assert got.itinerary[-1] == (100, "forward")
    answer = decision_json(got)
    assert answer["itinerary"] is None
    assert answer["itinerary_length"] == len(got.itinerary)
    assert len(json.dumps(answer)) < 200_000
    flat = expand_json(answer["itinerary_runs"])   # lazily: it has 10**8 legs
    assert list(itertools.islice(flat, 50)) == [list(leg) for leg in got.itinerary[:50]]


def expand_json(runs, off=0, rules=()):
    """The plain legs of ``itinerary_runs`` as docs/model.md defines them (nested runs,
    and references ``{"rule": i, "shift": s}`` to ``itinerary_rules``)."""
    for items, m, shift in runs:
        for j in range(m):
            at = off + j * shift
            for item in items:
                if isinstance(item, dict):
                    yield from expand_json([[rules[item["rule"]], 1, 0]],
                                           at + item["shift"], rules)
                elif isinstance(item[0], int):
                    yield [item[0] + at, item[1]]
                else:
                    yield from expand_json([item], at, rules)


def test_nested_itinerary_stays_small():
    """A k=1000 zigzag at slope 1/10**6: 8 * 10**8 crossings, a nested answer of a few KB
    whose JSON expansion is the itinerary (checked at both ends and by its length)."""
    chain = Chain.build([mpq(2)] * 1000, ["left" if j % 2 == 0 else "right"
                                          for j in range(999)], "end")
    got = run(chain, EntranceStart(mpq(1, 3), mpq(1, 10**6), "up"))
    answer = decision_json(got)
    assert len(json.dumps(answer)) < 50_000
    runs = answer["itinerary_runs"]
    assert sum(1 for _ in itertools.islice(expand_json(runs), 10**5)) == 10**5
    assert [list(leg) for leg in got.itinerary[:200]] == \
        list(itertools.islice(expand_json(runs), 200))
    assert [list(got.itinerary[j]) for j in (-3, -2, -1)] == [[998, "forward"],
                                                              [999, "forward"],
                                                              [1000, "forward"]]


def test_short_itinerary_json_is_unchanged():
    chain = Chain.build([mpq(5), mpq(3)], ["right"], "end")
    answer = decision_json(run(chain, EntranceStart(mpq(1, 3), mpq(1, 2), "up")))
    assert answer["itinerary"] == [[1, "forward"], [2, "forward"]]
    assert "itinerary_runs" not in answer


def test_builder_merges_like_the_engine():
    raw = [(1, "forward"), (2, "forward"), (2, "backward"), (2, "backward"), (1, "forward")]
    b = ItineraryBuilder()
    b.visit((1, "forward"))
    b.repeat(raw, 4)
    flat: list[tuple[int, str]] = [(1, "forward")]
    for leg in raw * 4:
        if flat[-1] != leg:
            flat.append(leg)
    assert tuple(b.build()) == tuple(flat)
    assert b.build()[3:6] == tuple(flat[3:6])


def test_builder_shifts_segments():
    raw = [(3, "forward"), (3, "backward"), (4, "forward"), (5, "forward")]
    b = ItineraryBuilder()
    b.visit((2, "forward"))
    b.repeat(raw, 5, 2)
    flat: list[tuple[int, str]] = [(2, "forward")]
    for j in range(5):
        for seg, way in raw:
            if flat[-1] != (seg + 2 * j, way):
                flat.append((seg + 2 * j, way))
    it = b.build()
    assert tuple(it) == tuple(flat)
    assert [it[j] for j in range(len(it))] == flat
    assert b.last == flat[-1]


def test_shifted_jumps_on_an_irrational_staircase():
    """A sqrt-free cubic slope marches up a periodic staircase: jumps move the segment."""
    s, field = from_sympy(sympy.sympify("2**(1/3)"))
    chain = Chain.build([mpq(5, 2) if j % 2 == 0 else mpq(3, 2) for j in range(120)],
                        ["left" if j % 2 == 0 else "right" for j in range(119)], "end")
    _got, stats = assert_same(chain, EntranceStart(as_number(mpq(1, 2), field), s, "up"))
    # 139 crossings: the back-off's check every 32 recorded steps (accelerate/loop.py,
    # "Back-off") goes quiet after 4 jumps here (9 with a check every 256)
    assert stats["jumps"] >= 3


def test_nested_jumps_on_staircases():
    """Patterns of jumps repeat along a periodic chain: nested jumps, the same answer."""
    for k, q, y0 in [(100, 1000, mpq(1, 3)), (60, 700, mpq(1, 3))]:
        chain = Chain.build([mpq(2)] * k, ["left" if j % 2 == 0 else "right"
                                            for j in range(k - 1)], "end")
        got, stats = assert_same(chain, EntranceStart(y0, mpq(1, q), "up"))
        assert stats.get("nested", 0) >= 1, (k, q, stats)
        assert stats["steps"] < got.crossings / 100


@settings(max_examples=examples(150, fast=8), deadline=None)
@given(st.integers(6, 40), st.sampled_from([(2,), (3, 2), (2, 2, 3, 3), (5, 2)]),
       st.integers(50, 600), st.integers(1, 39), st.sampled_from(["up", "down"]),
       st.booleans(), st.integers(0, 60), st.sampled_from([3, 5, 7]))
def test_long_staircases_agree(k, pattern, q, y40, heading, zigzag, defect, defect_len):
    """Long periodic chains where nested jumps happen (the chain's ends and one segment of
    another length break the periodicity)."""
    lengths = [mpq(pattern[j % len(pattern)]) for j in range(k)]
    if defect < k:
        lengths[defect] = mpq(defect_len)
    turns = ["left" if (j % 2 == 0) != (zigzag and j % 4 >= 2) else "right"
             for j in range(k - 1)]
    try:
        chain = Chain.build(lengths, turns, "end")
    except ValueError:
        return
    assert_same(chain, EntranceStart(mpq(y40, 40), mpq(1, q), heading))


@pytest.mark.slow
def test_back_off_keeps_the_answer():
    """An irrational staircase where jumps rarely pay: quiet stretches, the same answer."""
    s, field = from_sympy(sympy.sympify("2**(1/3)"))
    chain = Chain.build([mpq(5, 2) if j % 2 == 0 else mpq(3, 2) for j in range(400)],
                        ["left" if j % 2 == 0 else "right" for j in range(399)], "end")
    assert_same(chain, EntranceStart(as_number(mpq(1, 2), field), s, "up"), budget=20_000)


legs_st = st.tuples(st.integers(1, 4), st.sampled_from(["forward", "backward"]))


@st.composite
def builder_ops(draw, depth=2):
    """Random visits and (nested) repeats, as the accelerated engine issues them."""
    ops = []
    for _ in range(draw(st.integers(1, 5))):
        kind = draw(st.integers(0, 3 if depth else 1))
        if kind == 0:
            ops.append(("v", draw(legs_st)))
        elif kind == 1:
            ops.append(("r", draw(st.lists(legs_st, min_size=1, max_size=4)),
                        draw(st.integers(1, 4)), draw(st.integers(-2, 2))))
        else:   # "d": the inner legs without their first (items that start with a run)
            ops.append(("n" if kind == 2 else "d", draw(builder_ops(depth=depth - 1)),
                        draw(st.integers(1, 4)), draw(st.integers(-2, 2))))
    return ops


def _naive(ops, out, off=0):
    """The legs visited one by one, merging a repeated leg (the engine's rule)."""
    for op in ops:
        if op[0] == "v":
            raws = [[op[1]]]
        elif op[0] == "r":
            raws = [[(g + j * op[3], w) for g, w in op[1]] for j in range(op[2])]
        elif op[0] == "d":
            inner = _naive(op[1], [])[1:]
            raws = [[(g + j * op[3], w) for g, w in inner] for j in range(op[2])]
        else:
            for j in range(op[2]):
                _naive(op[1], out, off + j * op[3])
            continue
        for raw in raws:
            for g, w in raw:
                if not out or out[-1] != (g + off, w):
                    out.append((g + off, w))
    return out


def _build(ops, b):
    for op in ops:
        if op[0] == "v":
            b.visit(op[1])
        elif op[0] == "r":
            b.repeat(op[1], op[2], op[3])
        else:
            sub = ItineraryBuilder()
            _build(op[1], sub)
            items = sub.items()
            b.repeat_items(items if op[0] == "n" else _drop_first(items), op[2], op[3])
    return b


@settings(max_examples=examples(200), deadline=None)
@given(st.lists(legs_st, max_size=2), builder_ops(depth=3))
def test_nested_itinerary_expands_like_the_engine(prefix, ops):
    """Nested runs (repeats of repeats, shifted) expand, index and serialise to the legs
    visited one by one with the engine's merging of a repeated leg."""
    b = ItineraryBuilder()
    for leg in prefix:
        b.visit(leg)
    _build(ops, b)
    want = _naive([("v", leg) for leg in prefix] + ops, [])
    it = b.build()
    assert list(it) == want
    assert len(it) == len(want) == len(b)
    assert [it[j] for j in range(len(it))] == want
    assert [tuple(leg) for leg in expand_json(it.runs_json())] == want
    assert b.last == (want[-1] if want else None)
    assert all(x != y for x, y in itertools.pairwise(want))


@pytest.mark.slow
@settings(max_examples=examples(12), deadline=None)
@given(st.sampled_from(["2**(1/3)", "1+sqrt(2)", "1/(1+sqrt(2))", "tan(pi/7)",
                        "sqrt(2)/100"]),
       st.sampled_from([(mpq(5, 2), mpq(3, 2)), (mpq(3, 2), mpq(3)), (mpq(2),)]),
       st.integers(300, 1500), st.sampled_from([mpq(1, 2), mpq(1, 3), mpq(2, 7)]),
       st.booleans())
def test_learnt_maps_agree(slope_text, pattern, k, y0, zigzag):
    """Long irrational staircases and zigzags, where the back-off's quiet stretches use
    learnt maps of a few crossings (solver/engine/memo.py): the same answer."""
    s, field = from_sympy(sympy.sympify(slope_text))
    turns = ["left" if (j % 2 == 0) != (zigzag and j % 4 >= 2) else "right"
             for j in range(k - 1)]
    chain = Chain.build([pattern[j % len(pattern)] for j in range(k)], turns, "end")
    assert_same(chain, EntranceStart(as_number(y0, field), s, "up"), budget=30_000)


def test_learnt_maps_are_used():
    s, field = from_sympy(sympy.sympify("2**(1/3)"))
    chain = Chain.build([mpq(5, 2) if j % 2 == 0 else mpq(3, 2) for j in range(300)],
                        ["left" if j % 2 == 0 else "right" for j in range(299)], "end")
    got, stats = assert_same(chain, EntranceStart(as_number(mpq(2, 7), field), s, "up"))
    assert stats.get("memo", 0) > 100
    assert stats["steps"] < got.crossings / 2


def _staircase(k, pattern):
    return Chain.build([mpq(pattern[j % len(pattern)]) for j in range(k)],
                       ["left" if j % 2 == 0 else "right" for j in range(k - 1)], "end")


def test_the_budget_counts_exact_steps():
    """8,501 crossings in 200 exact steps: a budget of 1,000 decides with the accelerated
    engine only, and the reference with a budget above 8,501 gives the same answer."""
    s, field = from_sympy(sympy.sympify("sqrt(2)/1000"))
    chain = _staircase(30, (mpq(5, 2), mpq(3, 2)))
    start = EntranceStart(as_number(mpq(1, 3), field), s, "up")
    assert run(chain, start, budget=1000, accelerate=False).outcome is Outcome.UNDECIDED
    reruns = JUMPS["rerun"]
    got, stats = assert_same(chain, start, budget=1000)
    assert JUMPS["rerun"] == reruns + 1            # the comparison past the budget was made
    assert got.outcome is Outcome.EXIT
    assert got.crossings > 1000 > stats["work"]


@settings(max_examples=examples(150), deadline=None)
@given(st.integers(3, 40), st.sampled_from([(2,), (mpq(3, 2), 3), (mpq(5, 2), mpq(3, 2))]),
       st.sampled_from(["sqrt(2)/1000", "sqrt(2)/100", "(1+sqrt(5))/200", "1/(100*sqrt(3))"]),
       st.integers(1, 39), st.sampled_from(["up", "down"]), st.integers(5, 400))
def test_decisions_past_the_reference_budget_agree(k, pattern, slope_text, y40, heading,
                                                   budget):
    """Small irrational slopes on staircases at small budgets: where the accelerated engine
    decides and the reference at the same budget does not, the rerun reference agrees."""
    s, field = from_sympy(sympy.sympify(slope_text))
    assert_same(_staircase(k, pattern),
                EntranceStart(as_number(mpq(y40, 40), field), s, heading), budget)


@pytest.mark.slow
def test_algebraic_slopes_formerly_undecided_are_decided():
    """The default budget decided neither of these when it counted crossings (>100,000
    of them); counting exact steps it does (docs/model.md, "The budget")."""
    zigzag = Chain.build([mpq(2)] * 1000, ["left" if j % 4 < 2 else "right"
                                           for j in range(999)], "end")
    for text, y0 in [("tan(pi/7)/100", mpq(1, 2)), ("(1+sqrt(2))/100", mpq(1, 2))]:
        s, field = from_sympy(sympy.sympify(text))
        stats: dict[str, int] = {}
        got = run_accelerated(zigzag, EntranceStart(as_number(y0, field), s, "up"),
                              budget=100_000, trace_cap=None, stats=stats)
        assert got.outcome is not Outcome.UNDECIDED, text
        assert got.crossings > 100_000 > stats["work"], (text, got.crossings, stats)


def test_moved_patterns_are_jumped_after_one_repetition():
    """A pattern that brings the state back to itself a period further along a periodic
    chain (``delta = 0``) is jumped after one observed repetition, with no probe, and the
    answer is the reference's (accelerate/moves.py, ``_moved_at``)."""
    chain = Chain.build([mpq(2)] * 100, ["left" if j % 2 == 0 else "right" for j in range(99)],
                        "end")
    _got, stats = assert_same(chain, EntranceStart(mpq(1, 3), mpq(1, 1000), "up"))
    assert stats.get("moved", 0) >= 1
    assert stats["steps"] < 100         # 130 when a move needed two repetitions and a probe


@settings(max_examples=examples(100), deadline=None)
@given(st.integers(8, 160), st.sampled_from([(2,), (3, 2), (2, 2, 3, 3), (5, 2), (2, 3, 4)]),
       st.integers(30, 900), st.integers(1, 39), st.sampled_from(["up", "down"]),
       st.sampled_from(["stair", "zigzag", "left"]), st.integers(0, 200),
       st.sampled_from([3, 5, 7]), st.booleans())
def test_moved_jumps_agree(k, pattern, q, y40, heading, kind, defect, defect_len, invert):
    """Periodic chains of periods 1 to 4 (staircases, zigzags, all-left spirals where they
    do not cross themselves), a defect anywhere or nowhere: moved jumps stop where the
    chain stops repeating, and the answer is the step-by-step engine's."""
    lengths = [mpq(pattern[j % len(pattern)]) for j in range(k)]
    if defect < k:
        lengths[defect] = mpq(defect_len)
    if kind == "stair":
        turns = ["left" if j % 2 == 0 else "right" for j in range(k - 1)]
    elif kind == "zigzag":
        turns = ["left" if j % 4 < 2 else "right" for j in range(k - 1)]
    else:
        turns = ["left" if j % 8 < 4 else "right" for j in range(k - 1)]
    try:
        chain = Chain.build(lengths, turns, "end")
    except (ValueError, SelfIntersection):
        return
    s = mpq(q) if invert else mpq(1, q)
    _got, stats = assert_same(chain, EntranceStart(mpq(y40, 40), s, heading))
    JUMPS["moved"] = JUMPS.get("moved", 0) + stats.get("moved", 0)
