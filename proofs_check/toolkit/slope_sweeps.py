"""The slope sweeps Sections 4.3 and 4.4 share: every height of a finite class of chains at
irrational slopes (thm:irrational_chain, cor:irrational_chain, thm:eventual, Table 2 row 4)
and at rational slopes with the crossing bound (cor:rational_chain, Table 2 row 5).
"""

from __future__ import annotations

from collections import Counter
from functools import lru_cache
from typing import Any

from gmpy2 import mpq

from proofs_check.toolkit.classes import (
    BUDGET,
    GRID_BOUND,
    Slope,
    chains,
    grid,
    klass,
    slope,
    texts,
)
from proofs_check.toolkit.pieces import Piece, pieces, replayed, witness
from proofs_check.toolkit.slope_atlas import OpeningScan, opening_scan
from proofs_check.toolkit.trajectory import (
    segments,
)
from proofs_check.verdicts import Check
from solver.engine import EntranceStart, crossing_bound, run
from solver.geometry import Chain
from solver.numbers import is_rational
from solver.numbers.exact import Number, to_text
from solver.verdicts import Verdict

SURDS = ("sqrt(6)", "sqrt(37)")  # the catalogue's irrational slopes


# == irrational slopes: Theorems irrational_chain and eventual, Corollary, row 4 =========

IRR_VALUES = (mpq(2), mpq(5, 2), mpq(3))
IRR_RANGE = ("2", "7")   # the atlas's slope range: it holds both SURDS and every slope between

IRR_GRID_WHY = (
    "the counterexamples are exact runs at these irrational slopes in Q(sqrt d): a "
    "refutation needs one replayed start at an irrational slope, and an atlas element's "
    "replayable point has a rational slope; the positive reading ('leaves through an "
    f"opening') is read off the atlas over every slope of [{IRR_RANGE[0]}, {IRR_RANGE[1]}], "
    "these two included"
)


def _is_irrational(x: Number) -> bool:
    return not is_rational(x)


@lru_cache(maxsize=None)
def _irrational() -> dict[str, Any]:
    rows = []
    for c in chains((1, 2), IRR_VALUES):
        for text in SURDS:
            s = slope(text)
            rows.append((c, s, pieces(c, s, budget=BUDGET)))
    every = [(c, s, p) for c, s, ps in rows for p in ps]
    nonexit = [(c, s, p) for c, s, p in every if p.rational and p.outcome in ("returned", "corner")]
    return {
        "class": klass((1, 2), IRR_VALUES, SURDS) + f", crossing budget {BUDGET}",
        "partitions": len(rows),
        "pieces": len(every),
        "nonexit": nonexit,
        "returned": [x for x in nonexit if x[2].outcome == "returned"],
        "end_exit": [x for x in nonexit if x[0].k == 2 and x[0].exit == "end"],
        "rational_corners": [x for x in every if x[2].rational and x[2].outcome == "corner"],
        "undecided": [x for x in every if x[2].outcome == "undecided"],
        "exits": [x for x in every if x[2].outcome == "exit"],
        "no_exit": [(c, s) for c, s, ps in rows if not any(p.outcome == "exit" for p in ps)],
        "outcomes": dict(
            Counter(f"{p.outcome} {'interval' if p.bounds else 'point'}" for _, _, p in every)
        ),
    }


def _irr_witness(c: Chain, s: Slope, p: Piece, why: str) -> dict[str, Any]:
    hyp = [to_text(1 / (s.value * length)) for length in c.lengths]
    if not all(_is_irrational(1 / (s.value * length)) for length in c.lengths):
        raise AssertionError("the hypothesis cot(alpha_i)/L_i not in Q must hold")
    return witness(
        c, s, p, why=why, hypothesis={"cot(alpha_i)/L_i = 1/(s_i L_i)": hyp, "irrational": True}
    )


def _bracket(s: Slope, den: int = 64) -> tuple[mpq, mpq] | None:
    """Rationals ``lo < s < hi`` at most ``2/den`` apart; the float only proposes them, the
    exact comparison decides."""
    from fractions import Fraction

    guess = mpq(Fraction(float(s.value)).limit_denominator(den))
    lo, hi = guess - mpq(1, den), guess + mpq(1, den)
    return (lo, hi) if 0 < lo < s.value < hi else None


def _irr_atlas(c: Chain, s: Slope, y0: Number) -> dict[str, Any] | None:
    """The atlas cell around a counterexample ``(y0, s)`` at an irrational slope, over a
    rational bracket of ``s`` (certificate checked): every slope of the cell's range,
    rational or not, has an open interval of heights with the cell's outcome."""
    from proofs_check.toolkit.atlases import certified_atlas
    from solver.atlas.prove import _inside

    bracket = _bracket(s)
    if bracket is None or not is_rational(y0):
        return None
    cert = certified_atlas(c, "up", *bracket)
    if not cert.decided:
        return None
    pt = (y0, 1 / s.value)
    for cell in cert.atlas.cells:
        if _inside(cell.polygon, pt):
            us = [v[1] for v in cell.polygon]
            return {"chain": c.as_json(), "slopes": [to_text(x) for x in bracket],
                    "cell_outcome": cell.outcome.value,
                    "cell_vertices_y0_u": [[to_text(a), to_text(b)] for a, b in cell.polygon],
                    "every_slope_in": [to_text(1 / max(us)), to_text(1 / min(us))],
                    "certificate": cert.reason,
                    "means": f"every slope in the open interval, irrational ones included, "
                             f"has an open interval of heights that {cell.outcome.value}: the "
                             f"counterexample is not one isolated slope ({s.text})"}
    return None


@lru_cache(maxsize=None)
def irr_checks() -> dict[str, Check]:
    d = _irrational()
    ev = {
        "class": d["class"],
        "partitions": d["partitions"],
        "pieces": d["pieces"],
        "outcomes": d["outcomes"],
        "undecided": len(d["undecided"]),
    }
    out: dict[str, Check] = {}
    if d["nonexit"]:
        c, s, p = d["nonexit"][0]
        cex = _irr_witness(
            c,
            s,
            p,
            f"the robot {p.outcome} after finitely many bounces: its "
            "bounce points in R_1 are finite, not dense, and it never reaches "
            "the exit",
        )
        if d["end_exit"]:
            c2, s2, p2 = d["end_exit"][0]
            ev["with_the_default_end_exit"] = _irr_witness(
                c2, s2, p2, "R_1 misses its junction window"
            )
        out["main"] = Check(
            Verdict.REFUTED,
            "engine-search",
            f"exact runs in Q(sqrt d): {len(d['nonexit'])} pieces of rational "
            "heights in the class do not exit (decided, not undecided)",
            cex,
            ev,
        )
    else:
        out["main"] = Check(
            Verdict.CHECKED, "engine-search", f"no counterexample in {d['class']}", None, ev
        )
    if d["returned"]:
        c, s, p = d["returned"][0]
        around = _irr_atlas(c, s, p.y0)
        if around is not None:
            ev["atlas_around_the_counterexample"] = around
        out["not_returned"] = Check(
            Verdict.REFUTED,
            "engine-search",
            "the counterexample returns through the entrance"
            + ("" if around is None else
               f"; the atlas over slopes [{around['slopes'][0]}, {around['slopes'][1]}] "
               f"(certificate checked) shows that every slope in "
               f"({around['every_slope_in'][0]}, {around['every_slope_in'][1]}) has "
               f"returning heights"),
            _irr_witness(c, s, p, "returned: not even the weak reading holds"),
            ev,
        )
    else:
        out["not_returned"] = Check(
            Verdict.UNKNOWN, "engine-search", "no returned height found", None, ev
        )
    scan = opening_scan((1, 2), IRR_VALUES, *IRR_RANGE)
    ev["slope_range"] = scan.as_json()
    ev["grid"] = {"slopes": list(SURDS), "why": IRR_GRID_WHY}
    out["opening"] = _opening(d, scan, ev)
    if d["no_exit"]:
        c, s = d["no_exit"][0]
        ps = pieces(c, s, budget=BUDGET)
        first = next(p for p in ps if p.bounds is not None)
        out["interval"] = Check(
            Verdict.REFUTED,
            "engine-search",
            "a conditional segment with an irrational slope that no entry "
            "height exits: the set of exiting heights is empty",
            _irr_witness(
                c,
                s,
                first,
                "no height exits",
            )
            | {"partition": [p.as_json() for p in ps]},
            ev,
        )
    else:
        out["interval"] = Check(
            Verdict.UNKNOWN,
            "engine-search",
            "every chain of the class has an exiting height",
            None,
            ev,
        )
    both = bool(d["exits"]) and bool(d["returned"])
    out["repair"] = Check(
        Verdict.PROVED if out["opening"].verdict.holds and both else Verdict.UNKNOWN,
        out["opening"].method,
        out["opening"].reason + f"; both outcomes occur ({len(d['exits'])} exiting and "
        f"{len(d['returned'])} returning pieces at sqrt(6) and sqrt(37); "
        f"{scan.outcomes.get('exit', 0)} exiting and {scan.outcomes.get('returned', 0)} "
        "returning atlas cells)",
        None,
        ev,
    )
    lengths = sorted({c.lengths[0] for c, _, _ in d["nonexit"][:1]}) or [mpq(2)]
    s6 = slope(SURDS[0])
    rot = s6.value / lengths[0]
    out["closed"] = Check(
        Verdict.UNKNOWN,
        "definition",
        f"the closed rectangle is not SPEC's open segment, so the engine cannot run it; the "
        f"rotation number cot(alpha)/L = 1/(sL) = {to_text(1 / (s6.value * lengths[0]))} is "
        f"irrational (exact), and density then is Kronecker's theorem, not a computation",
        None,
        {"s/L": to_text(rot)},
    )
    return out


def _opening(d: dict[str, Any], scan: OpeningScan, ev: dict[str, Any]) -> Check:
    """'Leaves through some opening' at rational heights: the runs at the two surds, then
    every irrational slope of ``IRR_RANGE`` by the atlas (:class:`OpeningScan`)."""
    if d["rational_corners"]:
        c, s, p = d["rational_corners"][0]
        return Check(Verdict.REFUTED, "engine-exhaustive", "a rational height stops at a corner",
                     _irr_witness(c, s, p, "corner"), ev)
    if d["undecided"]:
        return Check(Verdict.UNKNOWN, "engine-exhaustive",
                     f"{len(d['undecided'])} pieces still running after {BUDGET} crossings",
                     None, ev)
    if scan.fails:   # no replay at an irrational slope here: the elements are listed
        return Check(Verdict.UNKNOWN, "atlas",
                     f"{len(scan.fails)} atlas cells or one-height edges over slopes "
                     f"[{IRR_RANGE[0]}, {IRR_RANGE[1]}] end neither exit nor returned (not "
                     "replayed at an irrational slope)", None, ev)
    if not scan.complete:
        return Check(Verdict.UNKNOWN, "atlas",
                     f"{len(scan.incomplete)} atlases over slopes [{IRR_RANGE[0]}, "
                     f"{IRR_RANGE[1]}] ran out of budget or were rejected", None, ev)
    return Check(
        Verdict.PROVED,
        "atlas + engine-exhaustive",
        f"checked over the finite class ({scan.description}): every cell and every edge "
        f"piece on a line y0 = const of the {scan.chains} certified atlases exits or "
        "returns, and a rational y0 at an irrational slope lies in no vertex and on no "
        "other edge (there u would be rational), so every rational y0 at every "
        "irrational slope of the range leaves through an opening; the exact runs at "
        f"{', '.join(SURDS)} (every y0 in (0,1), {d['partitions']} partitions in "
        "Q(sqrt d)) agree, their corner heights irrational (as the unfolding argument "
        "says: corner images are rational points, and the line (s t, y0 + t) meets none "
        "for t > 0)",
        None,
        ev,
    )


DEC_VALUES = (mpq(2), mpq(5, 2))


DEC_SLOPES = ("1/2", "2/3", "3/2", "3")


DEC_Y0 = (mpq(1, 3), mpq(1, 2), mpq(3, 4))


@lru_cache(maxsize=None)
def decidable() -> dict[str, Check]:
    cls = chains((1, 2, 3), DEC_VALUES)
    runs, n_pieces = 0, 0
    worst: tuple[float, Any] = (0.0, None)
    bad: list[Any] = []
    outcomes: Counter[str] = Counter()
    first_exit = None
    for c in cls:
        for text in DEC_SLOPES:
            s = slope(text)
            for p in pieces(c, s):
                n_pieces += 1
                outcomes[f"{p.outcome} ({'interval' if p.bounds else 'point'})"] += 1
                if p.outcome not in ("exit", "returned", "corner"):
                    bad.append({"chain": c.as_json(), "slope": text, **p.as_json()})
            for y0 in DEC_Y0:
                d = run(c, EntranceStart(y0, s.value))
                bound = crossing_bound(c, s.value, y0.denominator)
                runs += 1
                if d.outcome.value not in ("exit", "returned", "corner") or d.crossings > bound:
                    bad.append(replayed(c, s, y0, bound=bound, crossings=d.crossings))
                if bound and d.crossings / bound > worst[0]:
                    worst = (
                        d.crossings / bound,
                        {
                            "chain": c.as_json(),
                            "slope": text,
                            "y0": to_text(y0),
                            "crossings": d.crossings,
                            "bound": bound,
                        },
                    )
                if (
                    first_exit is None
                    and c.k >= 2
                    and d.outcome.value == "exit"
                    and segments(d.itinerary) == tuple(range(1, c.k + 1))
                ):
                    first_exit = (c, s, y0)
    described = klass(
        (1, 2, 3),
        DEC_VALUES,
        DEC_SLOPES,
        heights="every y0 in (0,1) by the "
        f"exact partition, and the grid y0 in {texts(DEC_Y0)} for the bound",
    )
    ev = {
        "class": described,
        "chains": len(cls),
        "pieces": n_pieces,
        "runs": runs,
        "outcomes": dict(outcomes),
        "largest_crossings_over_bound": worst[1],
        "grid": grid(DEC_SLOPES, GRID_BOUND),
    }
    out: dict[str, Check] = {}
    if bad:
        out["main"] = Check(
            Verdict.REFUTED,
            "engine-exhaustive",
            "a rational run was not decided within the documented bound",
            bad[0],
            ev,
        )
    else:
        out["main"] = Check(
            Verdict.PROVED,
            "engine-exhaustive",
            f"checked over the finite class ({described}): every height ends exit, returned or "
            f"corner, never undecided or trapped ({n_pieces} partition pieces), and every "
            f"grid run stays within crossing_bound = 4(k-1)N (largest ratio "
            f"{worst[0]:.3f}). Decidability for all rational chains is the argument in "
            "solver/engine/run.py's docstring (crossing positions on a finite lattice, an "
            "invertible map, the entrance state has no preimage); this computation checks "
            "the engine and the bound on the class, it does not replace that argument",
            None,
            ev,
        )
    if first_exit is not None:
        c, s, y0 = first_exit
        out["periodic"] = Check(
            Verdict.REFUTED,
            "engine-search",
            "the paper's argument: 'in each segment the trajectory is periodic' is false for "
            "open segments: this trajectory passes R_1 once and never comes back, so its "
            "bounce sequence in R_1 is finite; finiteness of the entry points comes from the "
            "lattice bound instead",
            replayed(c, s, y0, why="one pass through each segment, then the exit: not periodic"),
            {"class": described},
        )
    else:
        out["periodic"] = Check(
            Verdict.UNKNOWN,
            "engine-search",
            "no single-pass run in the class",
            None,
            {"class": described},
        )
    return out
