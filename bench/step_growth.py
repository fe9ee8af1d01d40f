"""How the accelerated engine's exact steps grow with the slope's height (issue 12).

Issue 12's goal is a number of exact steps close to ``O(k * log(max(p, q) * G))``.  This
measures, for families of chains and slopes, the exact steps against that scale:

* ``H``, the height: ``max(p, q) * G`` for a rational slope ``p/q``, where ``G`` is the
  lcm of the denominators of the lengths and of ``y0`` (the ``G`` of
  :func:`~solver.engine.run.crossing_bound`); for an algebraic slope ``s`` the same with
  ``ceil(max(s, 1/s))`` for ``max(p, q)`` (``g/10**e`` has height about ``10**e``);
* ``k_visited``, the segments the run visits (the largest segment of its itinerary, read
  from the runs without expanding them: the robot moves between neighbouring segments, so
  it visits ``1 .. k_visited``);
* ``ratio = steps / (k_visited * log2(H))``: bounded over a family exactly when the steps
  stay within ``O(k * log(H))`` there.

Two counts of exact steps per row (both deterministic):

* ``steps``: ``run(chain, start, stats=st)["steps"]``, the engine as served.  Crossings
  walked in integers (the scaled walk's first crossings and the stretches given back to it,
  the walk on pairs) are no exact steps: this count leaves them out;
* ``pure``: :func:`~solver.engine.accelerate.run_accelerated` from the entrance with
  ``events=`` (no walk first, nothing given back): what the jumps alone achieve.  The
  ratio is taken on ``pure`` (``ratio``) and on ``steps`` (``served_ratio``).

Sections (``bench/results/step_growth_*.json``):

* ``rational``: chain A, staircases, zigzags and seeded random chains at ``1/10**e``,
  Fibonacci ratios (bounded partial quotients), ``[0; 1, 2, 3, ..]`` and ``[0; 10, 100,
  ..]`` (growing partial quotients);
* ``algebraic``: ``g/10**e`` for ``g`` in ``sqrt(2)``, ``1+sqrt(2)``, ``2**(1/3)``,
  ``tan(pi/7)`` on staircases and zigzags;
* ``answer``: chain A at ``1/10**e``, the answer's JSON size, its legs and runs, and the
  CPU time of writing it (``json_s``: ``json.dumps(decision_json(d))``) per ``q``, against
  the decision's time (``served_s``): issue 12's 3x growth criterion at low ``q``;
* ``worst``: the worst specs of the hunt (``WORST``, found by ``--hunt``), re-run at
  ``q`` times 10, 100 and 1000;
* ``diagnosis``: the events of the worst families (:func:`diagnose`).

The findings (and what is proved) are stated in :mod:`solver.engine.accelerate`'s
docstring, "The step count".

``python -m bench step_growth`` runs the bounded sweep (about two minutes of CPU); ``--full``
the big one; ``--hunt [SECONDS]`` the adversarial search (random specs, then hill
climbing on ``pure / log2(H)`` and ``pure / (k_visited * log2(H))``), written to
``step_growth_hunt.json``.  Times are CPU seconds (``time.process_time``).
"""

from __future__ import annotations

import json
import math
import random
import signal
import sys
import time
from collections import Counter
from collections.abc import Iterator
from fractions import Fraction
from typing import Any

import sympy
from gmpy2 import mpq

from bench.common import RESULTS, report
from solver.answer import decision_json
from solver.engine import DEFAULT_BUDGET, EntranceStart, run
from solver.engine.accelerate import run_accelerated
from solver.engine.accelerate.step import _split
from solver.engine.itinerary import Itinerary, Run
from solver.errors import InvalidChain
from solver.geometry import Chain
from solver.numbers.exact import as_number, from_sympy

Spec = dict[str, Any]
"""``{"lengths": [...], "turns": [...], "k": k, "y0": "1/2", "slope": "1/1000"}``: the
lengths and turns repeated cyclically to ``k`` segments (``k - 1`` turns), exit at the end;
numbers as exact text (the slope may be a closed form such as ``tan(pi/7)/10**4``)."""

CHAIN_A: Spec = {"lengths": ["4", "20", "22/7", "5", "6"],
                 "turns": ["right", "right", "left", "right"], "k": 5, "y0": "63/1000"}
STAIR = {"lengths": ["3/2", "3"], "turns": ["left", "right"], "y0": "1/2"}
STAIR2 = {"lengths": ["2"], "turns": ["left", "right"], "y0": "1/3"}
ZIGZAG = {"lengths": ["2"], "turns": ["left", "left", "right", "right"], "y0": "1/2"}
ALGEBRAIC = ["sqrt(2)", "1+sqrt(2)", "2**(1/3)", "tan(pi/7)"]
GOLDEN = "(sqrt(5)-1)/2"     # all partial quotients 1: the Sturmian worst case


def random_chain(k: int, seed: int) -> Spec:
    """A seeded random chain that never heads down: lengths ``a/b`` in [1, 12] (vertical
    ones in [2, 12]) with ``b`` in 1, 2, 3, 5, 7; a horizontal segment turns up, a
    vertical one left or right at random (so staircases and zigzags mixed), a length
    drawn again where the pipe would touch itself."""
    rng = random.Random(seed)
    lengths: list[str] = []
    turns: list[str] = []
    heading = "E"
    for j in range(k):
        if j < k - 1:
            turn = {"E": "left", "W": "right"}.get(heading) or rng.choice(("left", "right"))
        for _attempt in range(50):
            b = rng.choice((1, 2, 3, 5, 7))
            low = 2 * b if heading == "N" else b     # a U-turn needs 2 between its arms
            length = str(Fraction(rng.randint(low, 12 * b), b))
            try:
                Chain.build([mpq(x) for x in [*lengths, length]], turns, "end")
            except InvalidChain:
                continue
            break
        else:
            raise InvalidChain(f"no simple random chain of {k} segments from seed {seed}",
                               field="chain.lengths")
        lengths.append(length)
        if j < k - 1:
            turns.append(turn)
            heading = "N" if heading != "N" else ("W" if turn == "left" else "E")
    return {"lengths": lengths, "turns": turns, "k": k, "y0": "1/2"}


def _with(base: Spec, **kw: Any) -> Spec:
    spec = dict(base)
    spec.update(kw)
    return spec


def chain_of(spec: Spec) -> Chain:
    k, lengths, turns = spec["k"], spec["lengths"], spec["turns"]
    return Chain.build([mpq(lengths[j % len(lengths)]) for j in range(k)],
                       [turns[j % len(turns)] for j in range(k - 1)], "end")


def start_of(spec: Spec) -> EntranceStart:
    text = spec["slope"]
    if all(c in "0123456789/" for c in text):
        return EntranceStart(mpq(spec["y0"]), mpq(text), spec.get("heading", "up"))
    s, field = from_sympy(sympy.sympify(text))   # the bench's own closed forms, never user text
    return EntranceStart(as_number(mpq(spec["y0"]), field), s, spec.get("heading", "up"))


def height(spec: Spec) -> int:
    """``H = max(p, q) * G`` (module docstring), exactly."""
    chain = chain_of(spec)
    g = math.lcm(chain.denominator_lcm, int(mpq(spec["y0"]).denominator))
    text = spec["slope"]
    if all(c in "0123456789/" for c in text):
        q = mpq(text)
        return max(int(q.numerator), int(q.denominator)) * g
    s = sympy.sympify(text)
    return int(sympy.ceiling(sympy.Max(s, 1 / s))) * g


def _top(item: Any) -> int:
    """The largest segment of a leg or a run, without expanding it."""
    if type(item) is tuple:
        return int(item[0])
    run_: Run = item
    best = max(_top(i) for i in run_.items)
    return best + max(0, (run_.m - 1) * run_.shift)


def visited(itinerary: Any) -> int:
    """The segments a run visits (``1 .. k_visited``: neighbours only, module docstring)."""
    if isinstance(itinerary, Itinerary):
        return max(_top(r) for r in itinerary.runs)
    return max(seg for seg, _way in itinerary)


def answer_items(itinerary: Any) -> int:
    """Legs and runs the answer's itinerary holds (its structural size)."""
    def count(item: Any) -> int:
        return 1 if type(item) is tuple else 1 + sum(count(i) for i in item.items)
    if isinstance(itinerary, Itinerary):
        return sum(count(r) for r in itinerary.runs)
    return len(itinerary)


class _Late(BaseException):
    """A run past its CPU allowance (the hunt and the sweep skip it)."""


def _alarm(_signum: int, _frame: Any) -> None:
    raise _Late


def _limited(seconds: float | None, fn: Any) -> Any:
    if seconds is None:
        return fn()
    old = signal.signal(signal.SIGPROF, _alarm)
    signal.setitimer(signal.ITIMER_PROF, seconds)
    try:
        return fn()
    finally:
        signal.setitimer(signal.ITIMER_PROF, 0)
        signal.signal(signal.SIGPROF, old)


def measure(spec: Spec, *, served: bool = True, seconds: float | None = None,
            events: list[Any] | None = None) -> dict[str, Any]:
    """One row: crossings, exact steps (served and pure), ``k_visited``, ``H``, ratios,
    CPU seconds and the answer's size; ``{"late": True}`` past ``seconds`` of CPU."""
    chain, start = chain_of(spec), start_of(spec)
    chain.local_vertices  # noqa: B018  (geometry set-up, cached, not the engine's cost)
    ev: list[Any] = [] if events is None else events
    pure: dict[str, int] = {}
    row: dict[str, Any] = {"slope": spec["slope"], "k": spec["k"]}
    try:
        t0 = time.process_time()
        d = _limited(seconds, lambda: run_accelerated(chain, start, budget=DEFAULT_BUDGET,
                                                      trace_cap=None, stats=pure, events=ev))
        pure_s = time.process_time() - t0
        st: dict[str, int] = {}
        served_s = None
        if served:
            t0 = time.process_time()
            d2 = _limited(seconds, lambda: run(chain, start, stats=st))
            served_s = time.process_time() - t0
            assert (d2.outcome, d2.crossings, d2.bounces) == (d.outcome, d.crossings, d.bounces)
    except _Late:
        row.update(outcome=f"late (> {seconds:g} s)", late=True)
        return row
    h = height(spec)
    kv = visited(d.itinerary)
    steps = st.get("steps", 0)
    row.update(outcome=d.outcome.value, crossings=d.crossings, k_visited=kv, H=h,
               pure=pure["steps"], jumps=pure.get("jumps", 0),
               ratio=pure["steps"] / (kv * math.log2(h)),
               pure_s=pure_s)
    if served:
        row.update(steps=steps, served_ratio=steps / (kv * math.log2(h)), served_s=served_s)
    row["answer_bytes"] = len(json.dumps(decision_json(d)))
    return row


# --- slopes -------------------------------------------------------------------------------

def _cf_value(quotients: list[int]) -> Fraction:
    """``[0; a1, a2, ...]``."""
    x = Fraction(0)
    for a in reversed(quotients):
        x = 1 / (a + x)
    return x


def fibonacci(top: int) -> Iterator[tuple[str, str]]:
    """``F_n / (100 F_{n+1})``: a small slope whose continued fraction ends in ones (the
    plain ratios ``F_n / F_{n+1}`` return after two crossings on every chain here)."""
    a, b, want = 1, 1, 10
    while 100 * b <= top:
        a, b = b, a + b
        if b >= want:
            yield f"F{b}/100", str(Fraction(a, 100 * b))
            want *= 10


def growing_quotients(top: int) -> Iterator[tuple[str, str]]:
    """``[0; 100, 1, 2, 3, .., n]`` (slowly growing partial quotients), ``[0; 100, 2, 2, ..]``
    (bounded) and ``[0; 10, 100, 1000, ..]`` (fast), up to ``top``."""
    families = (("cf 100,1,2,3..", lambda j: 100 if j == 0 else j),
                ("cf 100,2,2..", lambda j: 100 if j == 0 else 2),
                ("cf 10,100..", lambda j: 10 ** (j + 1)))
    for name, quotient in families:
        n, want = 2, 100
        while True:
            x = _cf_value([quotient(j) for j in range(n)])
            if x.denominator > top:
                break
            if x.denominator >= want:       # the first in each decade of q
                yield f"{name} n={n}", f"{x.numerator}/{x.denominator}"
                want = 10 ** len(str(x.denominator))
            n += 1


def convergents(text: str, top: int) -> Iterator[tuple[str, str]]:
    """The continued fraction convergents ``p/q`` of a closed form (``tan(pi/7)/10**4``),
    ``q <= top``: rational slopes that follow an irrational one's motion further and
    further.  The closed form is evaluated to 80 digits, far more than ``top`` needs
    (the slopes are test inputs: any rational would be exact)."""
    x = Fraction(str(sympy.N(sympy.sympify(text), 80)))
    h0, h1, k0, k1 = 0, 1, 1, 0         # convergents p/q: h/k
    while True:
        a = x.numerator // x.denominator
        h0, h1, k0, k1 = h1, a * h1 + h0, k1, a * k1 + k0
        if k1 > top:
            return
        if k1 >= 10:
            yield f"conv q~10^{len(str(k1)) - 1}", f"{h1}/{k1}"
        if x == a:
            return
        x = 1 / (x - a)


def _inverse_powers(lo: int, hi: int) -> Iterator[tuple[str, str]]:
    for e in range(lo, hi + 1):
        yield f"1/10^{e}", f"1/{10 ** e}"


# --- sections -----------------------------------------------------------------------------

def _families(full: bool) -> list[tuple[str, Spec]]:
    fams = [("chain A", CHAIN_A),
            ("staircase 3/2,3 k=100", _with(STAIR, k=100)),
            ("staircase 3/2,3 k=1000", _with(STAIR, k=1000)),
            ("staircase 2 k=1000", _with(STAIR2, k=1000)),
            ("zigzag llrr k=1000", _with(ZIGZAG, k=1000)),
            ("random k=10 seed 1", random_chain(10, 1)),
            ("random k=100 seed 2", random_chain(100, 2))]
    if full:
        fams += [("staircase 3/2,3 k=8000", _with(STAIR, k=8000)),
                 ("zigzag llrr k=8000", _with(ZIGZAG, k=8000)),
                 ("random k=10 seed 3", random_chain(10, 3)),
                 ("random k=1000 seed 4", random_chain(1000, 4))]
    return fams


def _rows(name: str, spec: Spec, slopes: list[tuple[str, str]], seconds: float,
          served: bool = True) -> list[dict[str, Any]]:
    rows = []
    for label, slope in slopes:
        row = measure(_with(spec, slope=slope), served=served, seconds=seconds)
        rows.append({"family": name, "label": label, **row})
        print(json.dumps(rows[-1], default=str), flush=True)
        if row.get("late"):
            break           # larger heights of this family would be later still
    return rows


def rational_rows(full: bool) -> list[dict[str, Any]]:
    top = 10 ** 12 if full else 10 ** 9
    rows: list[dict[str, Any]] = []
    for name, spec in _families(full):
        slopes = list(_inverse_powers(1, 12 if full else 9)) + list(fibonacci(top)) + \
            list(growing_quotients(top))
        rows += _rows(name, spec, slopes, 60.0 if full else 8.0)
    # the worst algebraic families, followed by their rational convergents
    for name, spec, text in CONVERGED:
        rows += _rows(f"{name}, {text}", spec, list(convergents(text, top)),
                      60.0 if full else 8.0)
    return rows


CONVERGED: list[tuple[str, Spec, str]] = [
    ("staircase 3/2,3 k=1000", _with(STAIR, k=1000), "tan(pi/7)/10**4"),
    ("zigzag llrr k=1000", _with(ZIGZAG, k=1000), "tan(pi/7)/10**4"),
    ("staircase 3/2,3 k=1000", _with(STAIR, k=1000), "sqrt(2)/10**2"),
    ("chain A", CHAIN_A, "tan(pi/7)/10**4"),
]


def algebraic_rows(full: bool) -> list[dict[str, Any]]:
    fams = [("staircase 3/2,3 k=1000", _with(STAIR, k=1000)),
            ("zigzag llrr k=1000", _with(ZIGZAG, k=1000)),
            ("chain A", CHAIN_A)]
    if full:
        fams += [("staircase 3/2,3 k=8000", _with(STAIR, k=8000)),
                 ("zigzag llrr k=8000", _with(ZIGZAG, k=8000)),
                 ("staircase 3/2,3 k=10", _with(STAIR, k=10)),
                 ("random k=100 seed 2", random_chain(100, 2))]
    rows: list[dict[str, Any]] = []
    for name, spec in fams:
        for g in [*ALGEBRAIC, GOLDEN]:
            slopes = [(f"{g}/10^{e}", f"({g})/10**{e}") for e in range(1, 10 if full else 6)]
            rows += _rows(name, spec, slopes, 60.0 if full else 6.0, served=full)
    return rows


def answer_rows() -> list[dict[str, Any]]:
    """Chain A at ``1/10**e``: the answer's size against ``q`` (issue 12's 3x criterion)."""
    rows: list[dict[str, Any]] = []
    chain = chain_of(CHAIN_A)
    for e in range(1, 13):
        spec = _with(CHAIN_A, slope=f"1/{10 ** e}")
        start = start_of(spec)
        st: dict[str, int] = {}
        runs, t0 = 0, time.process_time()
        while runs < 20 and (runs == 0 or time.process_time() - t0 < 0.2):
            d = run(chain, start)
            runs += 1
        seconds = (time.process_time() - t0) / runs
        run(chain, start, stats=st)
        size = len(json.dumps(decision_json(d)))
        t0 = time.process_time()
        for _ in range(50):
            json.dumps(decision_json(d))
        json_s = (time.process_time() - t0) / 50
        rows.append({"q": f"10^{e}", "crossings": d.crossings, "steps": st.get("steps", 0),
                     "served_s": seconds, "json_s": json_s, "answer_bytes": size,
                     "answer_items": answer_items(d.itinerary),
                     "bytes_ratio": size / rows[e - 4]["answer_bytes"] if e > 3 else None,
                     "time_ratio": seconds / rows[e - 4]["served_s"] if e > 3 else None})
    return rows


# --- the hunt -----------------------------------------------------------------------------

WORST: list[Spec] = [
    # the worst of the sweep: a golden-tailed small slope on the staircase (3/2, 3)
    {"lengths": ["3/2", "3"], "turns": ["left", "right"], "k": 1000, "y0": "1/2",
     "slope": "(sqrt(5)-1)/200"},
    # the hunt's (``--hunt 600``, seed 12: 13,842 specs), exactly as it found them
    {"lengths": ["7", "22/5", "6", "10", "26/7", "28/5", "2", "67/7", "13/3", "4", "11/7",
                 "10", "19/3", "43/5", "29/3", "7/2", "7", "10/3", "61/7", "11"],
     "turns": ["left", "left", "right", "left", "right", "right", "left", "right", "left",
               "right", "left", "right", "left", "right", "left", "left", "right", "left",
               "right"], "k": 20, "y0": "531/1000", "slope": "(tan(pi/7))/10**2"},
    {"lengths": ["3/2", "24/5", "15/2", "11", "45/7", "39/5", "38/7", "13/2", "11", "80/7",
                 "7/3", "15/2"],
     "turns": ["left", "left", "right", "left", "right", "right", "left", "right", "left",
               "left", "right"], "k": 12, "y0": "151/200", "slope": "(2**(1/3))/10**2"},
    {"lengths": ["14/3", "55/7", "11", "57/7", "4", "11/3", "9", "13/2", "6", "24/5", "18/5",
                 "10", "5/3", "50/7", "9/2", "32/7", "32/3", "10", "68/7", "29/7"],
     "turns": ["left", "right", "left", "left", "right", "left", "right", "left", "right",
               "right", "left", "right", "left", "right", "left", "left", "right", "right",
               "left"], "k": 20, "y0": "917/1000", "slope": "((sqrt(5)-1)/2)/10**2"},
    # the hunt's (``--hunt 600 13``: 16,553 specs)
    {"lengths": ["31/3", "4", "35/3", "17/2", "72/7", "27/5", "4", "6", "9", "5/2", "31/3",
                 "11", "8", "4", "69/7", "18/5", "5", "5", "39/5", "5"],
     "turns": ["left", "right", "left", "left", "right", "right", "left", "right", "left",
               "left", "right", "left", "right", "left", "right", "right", "left", "right",
               "left"], "k": 20, "y0": "199/250", "slope": "(sqrt(2))/10**3"},
]
"""The worst specs found (the sweep's, then the hunt's ``--hunt``), re-run by
``worst_rows`` at ``q`` times 10, 100 and 1000 and diagnosed."""


def scaled(spec: Spec, factor: int) -> Spec:
    """The spec with its slope's height times ``factor`` (``p/q -> p/(q*factor)`` below 1)."""
    text = spec["slope"]
    if all(c in "0123456789/" for c in text):
        q = mpq(text)
        return _with(spec, slope=str(q / factor) if q < 1 else str(q * factor))
    return _with(spec, slope=f"({text})/{factor}")


def worst_rows(full: bool) -> list[dict[str, Any]]:
    rows = []
    for n, spec in enumerate(WORST):
        for factor in (1, 10, 100, 1000):
            row = measure(scaled(spec, factor), served=False, seconds=60.0 if full else 10.0)
            rows.append({"spec": n, "factor": factor, **row})
            print(json.dumps(rows[-1], default=str), flush=True)
    return rows


def _random_spec(rng: random.Random) -> Spec:
    """A random chain (3 to 20 segments) and start; the slope ``1/q``, ``[0; a1, a2, ..]``
    with a large first quotient and a tail of small ones (the Sturmian motions where
    observed repetitions nest least), a random ``p/q``, or an algebraic ``g/10**e``."""
    k = rng.choice((3, 4, 5, 6, 8, 12, 20))
    spec = random_chain(k, rng.randrange(10 ** 9))
    spec["y0"] = str(Fraction(rng.randint(1, 999), 1000))
    kind = rng.randrange(4)
    if kind == 0:
        spec["slope"] = f"1/{rng.randint(10 ** 3, 10 ** 6)}"
    elif kind == 1:
        quotients = [rng.randint(10, 3000)] + [rng.randint(1, 3) for _ in range(rng.randint(2, 14))]
        spec["slope"] = str(_cf_value(quotients))
    elif kind == 2:
        q = rng.randint(10 ** 3, 10 ** 6)
        spec["slope"] = str(Fraction(rng.randint(1, q), q))
    else:
        spec["slope"] = f"({rng.choice([*ALGEBRAIC, GOLDEN])})/10**{rng.randint(1, 4)}"
    return spec


def _mutate(spec: Spec, rng: random.Random) -> Spec:
    spec = json.loads(json.dumps(spec))
    what = rng.randrange(5)
    if what == 0:
        j = rng.randrange(len(spec["lengths"]))
        b = rng.choice((1, 2, 3, 5, 7))
        spec["lengths"][j] = str(Fraction(rng.randint(b, 12 * b), b))
    elif what == 1 and spec["turns"]:
        j = rng.randrange(len(spec["turns"]))
        spec["turns"][j] = "left" if spec["turns"][j] == "right" else "right"
    elif what == 2:
        spec["y0"] = str(Fraction(rng.randint(1, 999), 1000))
    elif what == 3 and all(c in "0123456789/" for c in spec["slope"]):
        q = Fraction(spec["slope"])
        spec["slope"] = str(Fraction(q.numerator + rng.randint(-3, 3) or 1,
                                     q.denominator + rng.randint(-50, 50)))
    elif what == 3:
        g = rng.choice([*ALGEBRAIC, GOLDEN])
        spec["slope"] = f"({g})/10**{rng.randint(1, 4)}"
    else:
        k = max(2, spec["k"] + rng.choice((-1, 1)))
        spec["k"] = k
        spec["lengths"] = [spec["lengths"][j % len(spec["lengths"])] for j in range(k)]
        spec["turns"] = [spec["turns"][j % len(spec["turns"])] for j in range(k - 1)]
    return spec


def _score(row: dict[str, Any]) -> float:
    if row.get("late"):
        return -1.0
    return float(row["ratio"])


def hunt(seconds: float, seed: int = 12) -> dict[str, Any]:
    """Random specs for a quarter of ``seconds`` of CPU, then hill climbing from the four
    best, each for an equal share of the rest; each spec's run is cut at 3 s of CPU.
    Written to ``step_growth_hunt.json`` after each phase (and printed as it goes)."""
    rng = random.Random(seed)
    found: list[tuple[float, Spec, dict[str, Any]]] = []
    end = time.process_time() + seconds / 4
    tried = 0

    def save(climbed: list[tuple[float, Spec, dict[str, Any]]]) -> dict[str, Any]:
        got = {"tried": tried,
               "random_best": [{"score": s, "spec": sp, "row": r} for s, sp, r in found[:8]],
               "climbed": [{"score": s, "spec": sp, "row": r} for s, sp, r in climbed]}
        RESULTS.mkdir(exist_ok=True)
        (RESULTS / "step_growth_hunt.json").write_text(json.dumps(got, indent=2, default=str))
        return got

    while time.process_time() < end:
        spec = _random_spec(rng)
        try:
            row = measure(spec, served=False, seconds=3.0)
        except Exception as exc:            # an invalid random chain: say so, go on
            print("skip", exc, flush=True)
            continue
        tried += 1
        found.append((_score(row), spec, row))
        print("try", round(_score(row), 3), json.dumps(spec), flush=True)
    found.sort(key=lambda f: -f[0])
    save([])
    climbed: list[tuple[float, Spec, dict[str, Any]]] = []
    for score, spec, row in found[:4]:
        end = time.process_time() + 3 * seconds / 16
        while time.process_time() < end:
            cand = _mutate(spec, rng)
            try:
                crow = measure(cand, served=False, seconds=3.0)
            except Exception:
                continue
            tried += 1
            if _score(crow) > score:
                score, spec, row = _score(crow), cand, crow
                print("up", round(score, 3), json.dumps(spec), flush=True)
        climbed.append((score, spec, row))
        climbed.sort(key=lambda f: -f[0])
        save(climbed)
    return save(climbed)


# --- the diagnosis ------------------------------------------------------------------------

def _token(ev: tuple[Any, ...], before: int) -> tuple[Any, ...]:
    """An event with its counts left out, its segment relative to the event before."""
    if ev[0] == "S":
        disc, _x = _split(ev[1])
        return ("S", disc[0] - before, *disc[1:])
    if ev[0] == "M":
        disc, _x = _split(ev[2])
        return ("M", ev[1], disc[0] - before, *disc[1:])
    if ev[0] == "J":
        pattern = ev[1]
        disc, _x = _split(ev[3])
        return ("J", disc[0] - before, *disc[1:], len(pattern.records), pattern.shift,
                hash(tuple(map(repr, pattern.records))))
    return tuple(ev)


def _segment(ev: tuple[Any, ...]) -> int | None:
    st = {"S": 1, "M": 2, "J": 3}.get(ev[0])
    return None if st is None else int(ev[st][0])


def _cover(tokens: list[Any], costs: list[int]) -> tuple[list[Any], list[int], int, int]:
    """One level of the estimate (:func:`diagnose`): greedily, at each token the period
    ``P <= 64`` with the longest stretch of tokens repeating with period ``P`` (at least
    twice) becomes one token ``("R", block)`` (its count left out), costing one block's
    costs plus ``ceil(log2(repetitions))``.  Returns the new tokens, their costs, and how
    many stretches and tokens in stretches there were."""
    n = len(tokens)
    out, out_costs, i, stretches, covered = [], [], 0, 0, 0
    while i < n:
        best_p, best_len = 0, 0
        for p in range(1, 65):
            j = i
            while j + p < n and tokens[j] == tokens[j + p]:
                j += 1
            length = j - i + p          # the tokens i .. j + p - 1 repeat with period p
            if length >= 2 * p and length > best_len:
                best_p, best_len = p, length
        if best_p:
            reps = best_len // best_p
            stretches += 1
            covered += reps * best_p
            out.append(("R", tuple(tokens[i:i + best_p])))
            out_costs.append(sum(costs[i:i + best_p]) + math.ceil(math.log2(reps)))
            i += reps * best_p
        else:
            out.append(tokens[i])
            out_costs.append(costs[i])
            i += 1
    return out, out_costs, stretches, covered


def diagnose(events: list[Any]) -> dict[str, Any]:
    """What the events look like, and what nesting over varying counts could save.

    Tokens are the events with the repetition counts left out (:func:`_token`): a step's
    discrete part, a jump's pattern, each with its segment relative to the event before.
    A stretch of tokens that repeats with a period ``P`` is one that a jump over *varying*
    counts could take (the engine's own jumps need the counts to repeat too).  The
    estimate (:func:`_cover`) charges such a stretch one observed block plus
    ``ceil(log2(repetitions))`` exact steps, and applies itself again to the covered
    sequence (a stretch is a token, its count left out: the next level of the induction)
    until nothing repeats: ``estimate_steps`` is the sum, ``levels`` the stretches found
    per level.  It is optimistic (a jump over varying counts is charged as a jump over
    constant ones) and counts events, not probes.  ``sturmian`` is the share of the
    jumps' counts that are one of two neighbours ``m``, ``m + 1`` within each pattern.
    """
    tokens, before = [], 0
    for ev in events:
        tokens.append(_token(ev, before))
        seg = _segment(ev)
        if seg is not None:
            before = seg
    distinct = len(set(tokens))
    costs = [1] * len(tokens)
    levels = []
    while True:
        new, new_costs, stretches, covered = _cover(tokens, costs)
        if not stretches:
            break
        levels.append([stretches, covered])
        tokens, costs = new, new_costs
        if len(levels) >= 12:
            break
    by_pattern: dict[Any, list[int]] = {}
    for ev, tok in zip(events, (_token(e, 0) for e in events)):
        if ev[0] == "J":
            by_pattern.setdefault(tok[1:], []).append(int(ev[2]))
    jumps = sum(len(v) for v in by_pattern.values())
    paired = sum(len(v) for v in by_pattern.values() if _adjacent(v))
    counts = Counter(int(ev[2]) for ev in events if ev[0] == "J")
    return {"events": len(events), "kinds": dict(Counter(ev[0] for ev in events)),
            "distinct_tokens": distinct,
            "sturmian": round(paired / jumps, 3) if jumps else None,
            "levels": levels, "estimate_steps": sum(costs),
            "top_counts": counts.most_common(3)}


def _adjacent(values: list[Any]) -> bool:
    got = sorted(set(values))
    return len(got) <= 1 or (len(got) == 2 and got[1] - got[0] == 1)


DIAGNOSED: list[tuple[str, Spec]] = [
    ("staircase 3/2,3 k=1000 (sqrt(5)-1)/200", _with(STAIR, k=1000, slope="(sqrt(5)-1)/200")),
    ("staircase 3/2,3 k=1000 tan(pi/7)/10^4", _with(STAIR, k=1000, slope="tan(pi/7)/10**4")),
    ("zigzag llrr k=8000 tan(pi/7)/10^4", _with(ZIGZAG, k=8000, slope="tan(pi/7)/10**4")),
    ("chain A 1/10^9", _with(CHAIN_A, slope="1/1000000000")),
    ("staircase 3/2,3 k=1000 sqrt(2)/10^2", _with(STAIR, k=1000, slope="sqrt(2)/10**2")),
]


def diagnosis_rows() -> list[dict[str, Any]]:
    rows = []
    for name, spec in DIAGNOSED + [(f"worst {n}", s) for n, s in enumerate(WORST)]:
        ev: list[Any] = []
        row = measure(spec, served=False, seconds=30.0, events=ev)
        if row.get("late"):
            rows.append({"case": name, "late": True})
            continue
        rows.append({"case": name, "crossings": row["crossings"], "pure": row["pure"],
                     "ratio": row["ratio"], **diagnose(ev)})
        print(json.dumps(rows[-1], default=str), flush=True)
    return rows


def main(full: bool = False) -> None:
    full = full or "--full" in sys.argv
    if "--hunt" in sys.argv:
        at = sys.argv.index("--hunt")
        seconds = float(sys.argv[at + 1]) if len(sys.argv) > at + 1 else 600.0
        seed = int(sys.argv[at + 2]) if len(sys.argv) > at + 2 else 12
        got = hunt(seconds, seed)
        print(json.dumps(got["climbed"], default=str))
        return
    report("step_growth_answer", answer_rows())
    report("step_growth_rational", rational_rows(full))
    report("step_growth_algebraic", algebraic_rows(full))
    report("step_growth_worst", worst_rows(full))
    report("step_growth_diagnosis", diagnosis_rows())


if __name__ == "__main__":
    main()
