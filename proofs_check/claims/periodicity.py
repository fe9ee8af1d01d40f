"""Section 3.2 (Periodicity and Density): lem:periodic, the period-b remark,
rmk:aperiodic_dense and lemma:shallow.
"""

from __future__ import annotations

import functools
import math
from collections.abc import Callable
from typing import Any

import sympy
import z3
from gmpy2 import mpq

from proofs_check.registry import Found
from proofs_check.toolkit.atlases import certified_atlas, elements_with_points
from proofs_check.toolkit.classes import GRID_RECTANGLE, GRID_SEARCH, grid
from proofs_check.toolkit.endblock import Path, check_implies, eb_events
from proofs_check.toolkit.pipes import PIPE_L, first_bad, pipe, search_pipes, single_pipes
from proofs_check.toolkit.rectangle import (
    CONTACTS,
    SMALL_L,
    SMALL_Y0,
    Periods,
    Rect,
    all_proved,
    delta,
    floor_of,
    number_text,
    periods,
    proof_evidence,
    proof_status,
    rational,
    rationals,
    rect_json,
    rotation_proofs,
    small_rects,
)
from proofs_check.toolkit.replay import pipe_spec, replay
from proofs_check.toolkit.slope_atlas import opening_scan
from proofs_check.toolkit.z3query import proof_verdict
from proofs_check.verdicts import Check, Reading, Repair
from solver.engine import Outcome
from solver.errors import InvalidChain
from solver.numbers import is_rational
from solver.numbers.exact import Number, as_number, from_sympy, to_text
from solver.partition import partition
from solver.verdicts import Verdict

# -- lem:periodic -------------------------------------------------------------------------


def _routes_agree() -> tuple[bool, dict[str, Any]]:
    """Both closed-rectangle routes on small rational and irrational data; the period is
    ``denominator(H s / L)`` whenever no corner is met, and no state repeats otherwise."""
    rows, bad = 0, []
    irr = [from_sympy(sympy.sqrt(2))[0], from_sympy((1 + sympy.sqrt(5)) / 2)[0]]
    for L in SMALL_L[:4]:
        for y0 in SMALL_Y0[:3]:
            for s in [*rationals(3), *irr]:
                r = Rect(
                    as_number(L, getattr(s, "field", None)),
                    as_number(1, getattr(s, "field", None)),
                    as_number(y0, getattr(s, "field", None)),
                    s,
                )
                p = periods(r)
                rows += 1
                d = delta(r)
                if p.corner is not None:
                    expect_ok = p.agree
                elif is_rational(d):
                    expect_ok = p.agree and p.state == rational(d).denominator
                else:
                    expect_ok = p.agree and p.state is None and len(set(p.contacts)) == CONTACTS
                if not expect_ok:
                    bad.append(rect_json(r, p))
    return not bad, {"rectangles": rows, "contacts_each": CONTACTS, "disagreements": bad[:3],
                     "grid": grid([*rationals(3), "sqrt(2)", "(1+sqrt(5))/2"], GRID_RECTANGLE)}


def _irrational_length_cex() -> dict[str, Any] | None:
    """A rectangle with H = 1 and an algebraic L where the tan and cot criteria differ."""
    for d in (2, 3, 5):
        for a, b in ((0, 1), (1, 1), (2, 1), (1, 2)):
            L, field = from_sympy(sympy.Integer(a) + b * sympy.sqrt(d))
            one = as_number(1, field)
            for s in (L, 2 * L, L / 2, one / L):
                tan_form = s / L  # H tan(alpha) / L
                cot_form = one / (s * L)  # H cot(alpha) / L, the lemma's criterion
                if is_rational(tan_form) == is_rational(cot_form):
                    continue
                r = Rect(L, one, one / 2, s)
                p = periods(r)
                if p.corner is not None or not p.agree:
                    continue
                periodic = p.state is not None
                if periodic == is_rational(cot_form):
                    continue
                return {
                    **rect_json(r, p),
                    "H_cot_over_L": number_text(cot_form),
                    "H_tan_over_L": number_text(tan_form),
                    "cot_criterion_rational": is_rational(cot_form),
                    "contacts_periodic": periodic,
                    "why": (
                        "the contacts are periodic but H cot(alpha)/L is irrational"
                        if periodic
                        else "H cot(alpha)/L is rational but no contact "
                        "state repeats (and the Z3 'period' query excludes any period)"
                    ),
                }
    return None


def _open_pipe_finite() -> tuple[dict[str, Any] | None, int]:
    """In the paper's open pipe a rational slope gives a finite contact sequence."""
    tried = 0
    for L, s in single_pipes(rationals(3), PIPE_L):
        tried += 1
        got = replay(pipe_spec([L], [], "right", mpq(1, 2), s), trace=1000)
        bottoms = [p for p in got.pop("trace") if p[1] == "0"]
        if got["outcome"] in ("exit", "returned", "corner") and len(bottoms) >= 2:
            return {
                **got,
                "bottom_contacts": bottoms,
                "why": f"slope {to_text(s)} is rational, yet the sequence of bottom contacts "
                f"has {len(bottoms)} terms and ends ({got['outcome']})",
            }, tried
    return None, tried


def _corner_rect() -> tuple[dict[str, Any] | None, int]:
    """A rational closed-rectangle ray that meets a corner; its contact sequence is finite."""
    tried = 0
    for r in small_rects():
        tried += 1
        p = periods(r)
        if p.corner is None or not p.agree or len(p.contacts) < 2:
            continue
        out = {
            **rect_json(r, p),
            "why": "s is rational but the ray stops at a corner, so the contact sequence "
            "is finite, not periodic",
        }
        # the engine agrees up to the corner: the paper's pipe with an opening the ray
        # does not reach before it (its trace must be the rectangle's)
        for exit_ in ("right", "left", "end"):
            try:
                spec = pipe_spec([r.L], [], exit_, r.y0, r.s)
                got = replay(spec, trace=200)
            except InvalidChain:
                continue
            bottoms = [x for x, y in got.pop("trace") if y == "0"]
            if (
                got["outcome"] == "corner"
                and got["at"] == [number_text(c) for c in p.corner]
                and bottoms == [number_text(x) for x, _ in p.contacts]
            ):
                out.update(
                    {
                        "spec": spec,
                        "outcome": got["outcome"],
                        "bounces": got["bounces"],
                        "at": got["at"],
                        "engine_proxy": f"the same start in the open pipe with exit "
                        f"{exit_!r} makes the same bottom contacts and "
                        "reaches the same corner first",
                    }
                )
                break
        return out, tried
    return None, tried


def periodic() -> Found:
    proofs = rotation_proofs()
    status = proof_status(proofs, ("shift", "period"))
    agree, brute = _routes_agree()
    evidence = {
        **proof_evidence(proofs, ("shift", "period")),
        "second_route": brute,
        "spec_reduction": "H = 1 and L rational: H s/L in Q <=> s in Q <=> 1/s = "
        "cot(alpha) in Q <=> H cot(alpha)/L in Q <=> tan(alpha) = "
        "(H/L)(q/p), p, q > 0 coprime (Q is a field)",
    }
    method = "chain-z3: closed rectangle unfolded, QF_LIRA"
    if proof_verdict([status], agree=agree) is Verdict.PROVED:
        main = Check(
            Verdict.PROVED,
            method,
            "Z3: the bottom contacts dist(x0/2L + n Hs/L, Z) repeat iff Hs/L is "
            "rational (shift and period queries UNSAT); with H = 1 and rational L "
            "that is s rational, i.e. the lemma's cot and tan forms (trajectories "
            "that touch no corner); bounce-by-bounce simulation agrees",
            None,
            evidence,
        )
    else:
        main = Check(
            Verdict.UNKNOWN, method, f"Z3 status {status}, routes agree: {agree}", None, evidence
        )
    cex = _irrational_length_cex()
    literal = (
        Check(
            Verdict.REFUTED,
            "chain-z3: exact closed rectangle in Q(sqrt d)",
            "with an irrational L the cot criterion is not the periodicity criterion",
            cex,
        )
        if cex
        else Check(
            Verdict.UNKNOWN, "chain-z3", "no algebraic L among those tried separates the criteria"
        )
    )
    pipe, tried = _open_pipe_finite()
    open_pipe = (
        Check(
            Verdict.REFUTED,
            "engine-search: open single pipe",
            "in the open pipe every run ends, so the contact sequence is finite",
            pipe,
            {"tried": tried},
        )
        if pipe
        else Check(Verdict.UNKNOWN, "engine-search", f"no run ended among {tried}")
    )
    corner, tried = _corner_rect()
    corners = (
        Check(
            Verdict.REFUTED,
            "chain-z3: exact closed rectangle",
            "a rational slope whose ray meets a corner has a finite contact sequence",
            corner,
            {"tried": tried},
        )
        if corner
        else Check(Verdict.UNKNOWN, "chain-z3", f"no corner ray among {tried} rectangles")
    )
    rep_status = proof_verdict([status], agree=agree)
    repair = Repair(
        "Closed rectangle [0,L]x[0,H], any L, H > 0, s = tan(alpha): the bottom-contact sequence "
        "of a ray that touches no corner is periodic iff H tan(alpha)/L is rational, with least "
        "state period denominator(H s/L); the lemma's H cot(alpha)/L form is equivalent only "
        "when (L/H)^2 is rational (e.g. SPEC's H = 1, L rational); a ray through a corner has a "
        "finite sequence",
        Check(
            rep_status,
            "chain-z3: QF_LIRA",
            "Z3 shift, period and state queries UNSAT (they hold for every real delta = Hs/L)"
            if rep_status is Verdict.PROVED
            else "a query was not UNSAT",
            None,
            {
                **proof_evidence(proofs, ("shift", "period", "state")),
                "arithmetic": "both criteria hold => their product (H/L)^2 is rational; if "
                "(H/L)^2 = r is rational, H cot/L = r / (H tan/L), so the forms "
                "agree for every alpha iff (L/H)^2 is rational",
                "separating_example": cex,
            },
        ),
    )
    return Found(
        main,
        repair,
        (
            Reading("paper literal with arbitrary real L (cot form)", literal),
            Reading("applied to the open pipe (entrance and exit open)", open_pipe),
            Reading("trajectories through a corner terminate", corners),
        ),
    )


# -- sec:rect/remark ----------------------------------------------------------------------


def _hole_missed(p: Periods, b: int, length: Number) -> dict[str, Any] | None:
    """A bottom opening that holds a contact but none of the first ``b`` contacts."""
    xs = [x for x, _ in p.contacts]
    firsts = set(xs[:b])
    for j, x in enumerate(xs):
        if x in firsts:
            continue
        others = [abs(x - y) for y in set(xs) if y != x] + [x, length - x]
        r = min(others) / 2
        lo, hi = x - r, x + r
        return {
            "opening": [number_text(lo), number_text(hi)],
            "first_b_contacts": [number_text(y) for y in xs[:b]],
            "reached_at_contact": j + 1,
            "contact": number_text(x),
        }
    return None


def period_b() -> Found:
    proofs = rotation_proofs()
    tried, main = 0, None
    for r in small_rects():
        tried += 1
        p = periods(r)
        if p.corner is not None or p.state is None or p.xs is None or not p.agree:
            continue
        b_lit = int(rational(2 * r.H / r.s / (2 * r.L)).denominator)  # sigma = 2H cot(alpha)
        if p.state == b_lit or p.xs <= b_lit:
            continue
        hole = _hole_missed(p, b_lit, r.L)
        main = {
            **rect_json(r, p),
            "sigma": number_text(2 * r.H / r.s),
            "sigma_over_2L": number_text(2 * r.H / r.s / (2 * r.L)),
            "b": b_lit,
            "decision_procedure": hole,
            "why": f"b = {b_lit} but the trajectory's period is {p.state} (x-period "
            f"{p.xs}); checking the first b contacts misses an opening",
        }
        break
    method = "chain-z3: exact closed rectangle, two routes"
    literal = (
        Check(
            Verdict.REFUTED,
            method,
            "with sigma = 2H cot(alpha) the period is not b",
            main,
            {"tried": tried},
        )
        if main
        else Check(Verdict.CHECKED, method, f"no counterexample among {tried} rectangles")
    )
    # second route: every small corner-free rectangle has state and x-period b (sigma = 2Hs)
    checked, wrong = 0, []
    for r in small_rects():
        p = periods(r)
        if p.corner is not None:
            continue
        checked += 1
        b = int(rational(delta(r)).denominator)
        if not (p.agree and p.state == b and p.xs == b):
            wrong.append({**rect_json(r, p), "b": b})
    second = {
        "corner_free_rectangles": checked,
        "wrong": wrong[:3],
        "grid": grid(rationals(4), GRID_RECTANGLE),
        "class": "H = 1, L in " + str([to_text(x) for x in SMALL_L]) + ", s = p/q with "
        "p, q <= 4, y0 in " + str([to_text(x) for x in SMALL_Y0]),
    }
    arithmetic = (
        "delta = Hs/L = a/b in lowest terms; P delta in Z <=> b | P.  If P is a period "
        "with P delta not an integer, 'mirror' gives 2 delta in Z, so b = 2 and P is "
        "odd (an even P makes P delta = (P/2)(2 delta) an integer), so P delta - delta "
        "is an integer and 'mirror_corner' puts a corner on the ray"
    )
    x_names = ("shift", "mirror", "mirror_corner")
    s_names = ("shift", "state")

    def verdict_of(names: tuple[str, ...], what: str) -> Check:
        status = proof_status(proofs, names)
        ok = proof_verdict([status], agree=not wrong) is Verdict.PROVED
        ev = {**proof_evidence(proofs, names), "second_route": second, "arithmetic": arithmetic}
        return Check(
            Verdict.PROVED if ok else Verdict.UNKNOWN,
            "chain-z3: QF_LIRA",
            f"Z3 queries {', '.join(names)} UNSAT and the arithmetic: {what} has least "
            f"period exactly b for a ray that touches no corner; second route: {checked} "
            "small corner-free rectangles agree"
            if ok
            else f"Z3 {status}, {len(wrong)} mismatches in the second route",
            None,
            ev,
        )

    corrected = verdict_of(x_names, "the folded bottom-contact sequence")
    state_check = verdict_of(s_names, "the (position, direction) state at the bottom wall")
    both = all_proved(
        [corrected, state_check],
        "chain-z3: QF_LIRA",
        "Z3 queries shift, mirror, mirror_corner, state UNSAT plus the arithmetic; "
        f"second route: {checked} small corner-free rectangles agree",
    )
    repair = Repair(
        "With sigma = 2H tan(alpha) = 2Hs and sigma/(2L) = a/b in lowest terms, the bottom "
        "contacts of a ray that touches no corner (as positions, and as position and direction) "
        "have least period exactly b; so an opening of positive length on the bottom wall is "
        "reached iff one of the first b contacts lies in it. A ray through a corner stops",
        both,
    )
    return Found(
        literal,
        repair,
        (
            Reading(
                "corrected: sigma = 2H tan(alpha) = 2Hs (period of the folded x-sequence)",
                corrected,
            ),
            Reading("corrected sigma, period of the full state (position, direction)", state_check),
        ),
    )


# -- rmk:aperiodic_dense ------------------------------------------------------------------

SURD_D = tuple(d for d in range(2, 21) if math.isqrt(d) ** 2 != d)


DENSE_L = (mpq(2), mpq(3), mpq(4), mpq(5))


@functools.lru_cache(maxsize=None)
def _surd(d: int) -> tuple[Number, str]:
    return from_sympy(sympy.sqrt(d))[0], f"sqrt({d})"


DENSE_RANGE = ("1", "9/2")   # holds sqrt(2) .. sqrt(20) and every slope between


def _dense_leaves(tried: int, corner_rational: list[dict[str, Any]]) -> Check:
    """Every rational y0 leaves through an opening: the exact partitions at the surds, and
    every irrational slope of ``DENSE_RANGE`` by certified atlases (:class:`OpeningScan`)."""
    scan = opening_scan((1,), DENSE_L, *DENSE_RANGE)
    ev = {
        "pipes": tried,
        "slope_range": scan.as_json(),
        "grid": {"slopes": [f"sqrt({d})" for d in SURD_D],
                 "why": "the counterexample searches (exit, return) need replayed starts at "
                        "irrational slopes, which atlas points (rational slopes) are not; "
                        f"the atlas over [{DENSE_RANGE[0]}, {DENSE_RANGE[1]}] holds them all"},
        "general_argument_not_machine_checked": "all corners are rational points and the "
        "unfolded ray through (0, y0) with irrational slope meets no rational point other "
        "than on x = 0",
    }
    method = "atlas + engine-exhaustive: certified atlases and exact partitions over all y0"
    if corner_rational:
        return Check(Verdict.REFUTED, method, "a rational y0 hits a corner", corner_rational[0],
                     ev)
    if scan.fails or not scan.complete:
        return Check(Verdict.UNKNOWN, method,
                     f"{len(scan.fails)} atlas cells or one-height edges end neither exit nor "
                     f"returned; {len(scan.incomplete)} atlases incomplete or rejected", None, ev)
    return Check(
        Verdict.PROVED, method,
        f"checked over the finite class ({scan.description}): every cell and every edge piece "
        f"on a line y0 = const of the {scan.chains} certified atlases exits or returns, and a "
        "rational y0 at an irrational slope lies in no other element, so every rational y0 "
        "exits or returns; the exact partitions at slopes sqrt(d), "
        f"d in {SURD_D[0]}..{SURD_D[-1]} non-square ({tried} pipes with exit right, every y0 at "
        "once) agree: their corner heights are irrational",
        None, ev)


def aperiodic_dense() -> Found:
    method = "engine-search: exact partition, irrational slopes in Q(sqrt d)"
    found, all_return, tried = None, None, 0
    corner_rational: list[dict[str, Any]] = []
    summary = []
    for L in DENSE_L:
        for d in SURD_D:
            s, text = _surd(d)
            part = partition(pipe(L), s)
            tried += 1
            summary.append((L, d, part))
            bad = first_bad(part, {Outcome.EXIT})
            if bad is not None and found is None:
                y0, outcome = bad
                found = replay(pipe_spec([L], [], "right", y0, text), expect={outcome})
                found["why"] = (
                    f"slope {text} is irrational, yet y0 = {to_text(y0)} "
                    f"{outcome} instead of exiting"
                )
            exit_measure = part.measure.get("exit")
            if all_return is None and (exit_measure is None or exit_measure == 0):
                all_return = {
                    "lengths": [to_text(L)],
                    "slope": text,
                    "measure": {k: to_text(v) for k, v in part.measure.items()},
                    "meaning": "no y0 in (0,1) exits",
                }
            corner_rational += [
                {"lengths": [to_text(L)], "slope": text, "y0": to_text(pt.y0)}
                for pt in part.points
                if pt.decision.outcome is Outcome.CORNER and is_rational(pt.y0)
            ]
    ev = {"pipes": tried, "all_y0_fail": all_return,
          "grid": {"slopes": [f"sqrt({d})" for d in SURD_D],
                   "why": "a refutation needs one replayed start at an irrational slope; the "
                          "positive reading (leaves through an opening) is read off the atlas "
                          f"over every slope of [{DENSE_RANGE[0]}, {DENSE_RANGE[1]}]"}}
    main = (
        Check(
            Verdict.REFUTED,
            method,
            "an irrational slope does not guarantee exit from the open pipe",
            found,
            ev,
        )
        if found
        else Check(Verdict.UNKNOWN, method, f"every y0 exited in all {tried} pipes", None, ev)
    )
    not_returned = None
    for L, d, part in summary:
        bad = first_bad(part, {Outcome.EXIT, Outcome.CORNER})
        if bad is not None:
            not_returned = replay(
                pipe_spec([L], [], "right", bad[0], f"sqrt({d})"), expect={"returned"}
            )
            break
    reading2 = (
        Check(Verdict.REFUTED, method, "the robot returns through the entrance", not_returned)
        if not_returned
        else Check(Verdict.CHECKED, method, f"no return among {tried} pipes")
    )
    # closed rectangle with a hole: density is Kronecker's theorem, not computed here
    proofs = rotation_proofs()
    closed = Check(
        Verdict.UNKNOWN,
        "definition: Kronecker's theorem",
        "aperiodicity is proved (Z3 'period' query: a period forces H s/L rational), "
        "but density of an irrational rotation is Kronecker's theorem, which no "
        "finite exact computation here decides",
        None,
        proof_evidence(proofs, ("period",)),
    )
    # leaving through some opening: corners only at irrational heights
    leaves = _dense_leaves(tried, corner_rational)
    reading4 = Check(
        Verdict.CHECKED if leaves.verdict.holds else Verdict.REFUTED,
        leaves.method,
        f"no counterexample among {tried} pipes (all y0 each); the claim is for all pipes"
        if leaves.verdict.holds
        else leaves.reason,
        leaves.counterexample,
        leaves.evidence,
    )
    repair = Repair(
        f"In the paper's open single pipe an irrational slope only guarantees that "
        f"the robot leaves through an opening (exit or return, never a corner for "
        f"rational y0), not that it exits: checked for the single pipes with L in "
        f"{[to_text(x) for x in DENSE_L]} and every irrational slope of "
        f"[{DENSE_RANGE[0]}, {DENSE_RANGE[1]}]",
        leaves,
    )
    return Found(
        main,
        repair,
        (
            Reading("'reached' = not returned", reading2),
            Reading("closed rectangle with one hole of positive length", closed),
            Reading("'reached' = leaves through some opening (exit or entrance)", reading4),
        ),
    )


# -- lemma:shallow and rmk:special_case ---------------------------------------------------


def ends_in(*ends: str, corners: tuple[tuple[int, int], ...] = ()) -> Any:
    def match(p: Path) -> bool:
        return p.end in ends or (p.end == "corner" and p.corner in corners)

    return match


EXIT_ENDS = ((0, 0), (1, 0))  # the exit window's end points (l0,0) and (L,0), EB coordinates


def _proof_step_case2() -> tuple[dict[str, Any] | None, int]:
    """A slope s < 1 whose End Block visit is Case 2 (Bot->Top->Side->Exit), not 1 or 9."""
    tried = 0
    for L, s in single_pipes(rationals(4, top=mpq(1)), PIPE_L):
        if s >= 1:
            continue
        for y0 in SMALL_Y0:
            tried += 1
            spec = pipe_spec([L], [], "right", y0, s)
            got = replay(spec, trace=200)
            seq = eb_events(spec, got.pop("trace"))
            if got["outcome"] == "exit" and seq == ("T", "S"):
                why = "alpha < pi/4 but the End Block visit is Top then Side (Case 2)"
                return {**got, "eb_bounces": list(seq), "case": 2, "why": why}, tried
    return None, tried


def eps_b_of(length: mpq, y0: mpq, s: mpq) -> mpq:
    a, m = length - 1 + y0 * s, 2 * s
    return a - m * floor_of(a / m)


SHALLOW_ATLAS = (mpq(1, 8), mpq(1))   # the slope range of the atlas route


def _corner_lines(length: mpq) -> tuple[tuple[mpq, mpq, bool], ...]:
    """The repair's corner lines in ``(y0, u)``, ``u = 1/s``, as ``(1, c, slope_gt_half)``:
    eps_B = 0 is ``y0 + (L-1) u`` even, eps_B = 2s - 1 (with s > 1/2) is ``y0 + L u`` even
    (eps_B = (L - 1 + y0 s) mod 2s)."""
    return ((mpq(1), length - 1, False), (mpq(1), length, True))


def _even_between(lo: mpq, hi: mpq) -> range:
    return range(math.ceil(lo / 2), math.floor(hi / 2) + 1)


def _corner_hits(length: mpq, kind: str, pts: tuple[Any, ...]) -> tuple[bool, bool]:
    """Whether the element lies on a corner line (all of it), and whether a corner line
    meets its relative interior without containing it."""
    from solver.atlas.polygon import area, clip

    on = crosses = False
    for b, c, half in _corner_lines(length):
        vals = [b * y + c * u for y, u in pts]
        if kind == "cell":
            poly = clip(pts, mpq(2), mpq(0), mpq(-1)) if half else pts  # u <= 2: s >= 1/2
            if len(poly) < 3 or area(poly) == 0:
                continue
            vs = [b * y + c * u for y, u in poly]
            crosses |= any(min(vs) < 2 * n < max(vs) for n in _even_between(min(vs), max(vs)))
            continue
        for n in _even_between(min(vals), max(vals)):
            if all(v == 2 * n for v in vals):
                mid = tuple(sum(x) / len(pts) for x in zip(*pts, strict=True))
                on |= not half or mid[1] < 2
            elif kind == "edge" and min(vals) < 2 * n < max(vals):
                t = (2 * n - vals[0]) / (vals[1] - vals[0])
                u = pts[0][1] + t * (pts[1][1] - pts[0][1])
                crosses |= not half or u < 2
    return on, crosses


def _shallow_second_route(slopes: list[mpq]) -> Check:
    """The atlas of every small single pipe over slopes [1/8, 1] against the repair.

    Every start ``(y0, s)`` of ``(0, 1) x [1/8, 1]`` is in one cell, edge piece or vertex of
    the atlas, whose certificate the independent checker accepts; the repair holds there
    iff every cell exits, every element on a corner line is a corner, every other element
    exits, and no corner line crosses an exiting element.  (``slopes``, the old finite
    grid, is kept in the evidence as the slopes the atlas range contains.)
    """
    lo, hi = SHALLOW_ATLAS
    n, cells, wrong, unchecked = 0, 0, [], []
    for L in PIPE_L[:7]:
        n += 1
        cert = certified_atlas(pipe(L), "up", lo, hi)
        cells += len(cert.atlas.cells)
        if not cert.decided:
            unchecked.append({"lengths": [to_text(L)], "why": cert.reason})
            continue
        for outcome, kind, pts in elements_with_points(cert.atlas):
            on, crosses = _corner_hits(L, kind, pts)
            want = "corner" if on else "exit"
            if outcome != want or crosses:
                wrong.append({"lengths": [to_text(L)], "element": kind, "outcome": outcome,
                              "expected": want, "corner_line_crosses_it": crosses,
                              "points_y0_u": [[to_text(a), to_text(b)] for a, b in pts]})
    cls = (f"{n} single pipes (L in {[to_text(x) for x in PIPE_L[:7]]}), every start "
           f"(y0, s) in (0,1) x [{to_text(lo)}, {to_text(hi)}] by the exact atlas "
           f"({cells} cells, certificates checked by certcheck.atlas)")
    method = "engine-exhaustive: the exact atlas of each pipe over a slope range"
    ev = {"pipes": n, "cells": cells, "slopes": [to_text(lo), to_text(hi)],
          "grid_slopes_inside": [to_text(s) for s in slopes if lo <= s <= hi],
          "below_the_range": "slopes in (0, 1/8) are not in the atlas: u = 1/s is unbounded "
                             "as s -> 0 and the cells grow with the u range (144 cells on "
                             "[1/8, 1], 564 on [1/32, 1], measured); the first route, Z3 over "
                             "every End Block path, covers every s <= 1"}
    if wrong:
        first = wrong[0]
        corners = [[mpq(x) for x in p] for p in first["points_y0_u"]]
        y0, u = (sum(c) / len(corners) for c in zip(*corners, strict=True))  # inside it
        cex = {**first, "replayed": replay(pipe_spec([mpq(first["lengths"][0])], [], "right",
                                                     y0, 1 / u))}
        return Check(Verdict.REFUTED, method,
                     f"the atlas disagrees with the repair on {len(wrong)} elements", cex,
                     {**ev, "wrong": wrong[:5]})
    if unchecked:
        return Check(Verdict.UNKNOWN, method, f"{len(unchecked)} atlases not certified",
                     None, {**ev, "unchecked": unchecked})
    return Check(Verdict.PROVED, method,
                 f"{cls}: exit everywhere except corners exactly where eps_B is 0 or 2s - 1",
                 None, ev)


def shallow() -> Found:
    slopes = rationals(4, top=mpq(1))
    found, tried = search_pipes(slopes, {Outcome.EXIT})
    strict = None
    if found is not None and found["spec"]["start"]["slope"] == "1":
        strict, _ = search_pipes([s for s in slopes if s < 1], {Outcome.EXIT})
    method = "engine-search: exact partition of single pipes, slopes <= 1"
    main = (
        Check(
            Verdict.REFUTED,
            method,
            "a shallow slope stops at a corner",
            found,
            {"tried": tried, "also_alpha_below_pi_4": strict, "grid": grid(slopes, GRID_SEARCH)},
        )
        if found
        else Check(Verdict.UNKNOWN, method, f"every y0 exited in {tried} pipes")
    )
    shallow_s = lambda eb: eb.s <= 1  # noqa: E731
    not_ret = check_implies(shallow_s, ends_in("exit", "corner"))
    ignored = check_implies(shallow_s, ends_in("exit", corners=EXIT_ENDS))
    end_cex, end_tried = search_pipes(slopes, {Outcome.EXIT}, exit_="end")
    end_face = (
        Check(
            Verdict.REFUTED,
            method.replace("single pipes", "end-face pipes"),
            "with an end-face exit a corner still stops the robot",
            end_cex,
            {"tried": end_tried, "grid": grid(slopes, GRID_SEARCH)},
        )
        if end_cex
        else Check(Verdict.UNKNOWN, method, f"every y0 exited in {end_tried} pipes")
    )
    step, step_tried = _proof_step_case2()
    proof = (
        Check(
            Verdict.REFUTED,
            "engine-search: End Block bounces of replayed traces",
            "the proof's 'Case 1 or Case 9' fails for alpha < pi/4",
            step,
            {"tried": step_tried, "grid": grid(rationals(4, top=mpq(1)), GRID_SEARCH)},
        )
        if step
        else Check(Verdict.UNKNOWN, "engine-search", f"no Case 2 among {step_tried} runs")
    )
    exits_unless = check_implies(
        lambda eb: z3.And(eb.s <= 1, eb.e != 0, eb.e != 2 * eb.s - 1), ends_in("exit")
    )
    corner_l0 = check_implies(lambda eb: eb.e == 0, ends_in(corners=((0, 0),)))
    corner_L = check_implies(
        lambda eb: z3.And(eb.s <= 1, eb.e == 2 * eb.s - 1, eb.e > 0), ends_in(corners=((1, 0),))
    )
    second = _shallow_second_route(slopes)
    repair = Repair(
        "A single pipe with slope s = tan(alpha) <= 1 is exited, except that the robot stops at "
        "the corner (l0,0) when eps_B = 0 and at (L,0) when eps_B = 2s - 1; it never returns",
        all_proved(
            [exits_unless, corner_l0, corner_L, not_ret, second],
            "endblock-z3 + engine-exhaustive",
            "Z3 over every End Block path (all L, y0, s <= 1); second route: " + second.reason,
        ),
    )
    return Found(
        main,
        repair,
        (
            Reading("'exits' = not returned (corner also counts)", not_ret),
            Reading(
                "corners ignored: touching an end of the exit window counts as reaching it", ignored
            ),
            Reading("segment with an end-face exit", end_face),
            Reading("proof step: alpha < pi/4 puts the robot in Case 1 or Case 9", proof),
        ),
    )


CHECKS: dict[str, Callable[[], Found]] = {
    "lem:periodic": periodic,
    "sec:rect/remark": period_b,
    "rmk:aperiodic_dense": aperiodic_dense,
    "lemma:shallow": shallow,
}
