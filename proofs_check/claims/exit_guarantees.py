"""Section 4.3 (Exit Guarantees): thm:pi4_chain, lem:dichotomy, the irrational and rational
results and the single pass.
"""

from __future__ import annotations

from collections.abc import Callable
from functools import lru_cache
from typing import Any

from gmpy2 import mpq

from proofs_check.claims.angle_propagation import frame_algebra
from proofs_check.registry import Found
from proofs_check.toolkit.classes import (
    GRID_SEARCH,
    GRID_TRACES,
    HALVES,
    INTEGERS,
    Y0S,
    ChainClass,
    Slope,
    chains,
    grid,
    klass,
    rel_slope,
    slope,
    texts,
)
from proofs_check.toolkit.passes import eb_never_misses, fp_check, rem
from proofs_check.toolkit.pieces import Piece, fail_json, pieces, replayed, sample_height, witness
from proofs_check.toolkit.slope_atlas import RangeScan, range_scan, range_witness
from proofs_check.toolkit.slope_sweeps import decidable, irr_checks
from proofs_check.toolkit.trajectory import (
    crossings,
    forward_failures,
    path,
    point_text,
    segments,
    single_pass,
)
from proofs_check.verdicts import Check, Reading, Repair
from solver.engine import EntranceStart, run
from solver.errors import ReplayMismatch
from solver.geometry import Chain
from solver.numbers.exact import Number, to_text
from solver.verdicts import Verdict

BELOW = ("1/2", "1/3", "2/3", "3/4")  # slopes alpha < pi/4


ABOVE = ("2", "3", "3/2", "4/3")  # slopes alpha > pi/4


# == slope 1: Theorem pi4_chain, Table 2 row 1 ==========================================


@lru_cache(maxsize=None)
def _slope_one(ks: tuple[int, ...], values: tuple[mpq, ...]) -> dict[str, Any]:
    s = slope("1")
    cls = chains(ks, values)
    fails, n = [], 0
    for c in cls:
        for p in pieces(c, s):
            n += 1
            if all(single_pass(p.outcome, it, c.k) for it in p.itineraries):
                continue
            back = p.outcome == "returned" or any(
                segments(it) != tuple(range(1, len(segments(it)) + 1)) for it in p.itineraries
            )
            fails.append((c, p, back))
    return {"chains": len(cls), "pieces": n, "fails": fails, "class": klass(ks, values, ["1"])}


def _single_pass_bad(k: int) -> Callable[[Any], bool]:
    return lambda d: not single_pass(d.outcome.value, d.itinerary, k)


def _pi4_witness(c: Chain, p: Piece) -> dict[str, Any]:
    """A replayed height of ``p`` that is not a single-pass exit."""
    s = slope("1")
    y = sample_height(c, s, p, "up", _single_pass_bad(c.k))
    if y is None:
        raise ReplayMismatch(f"no height of {p.as_json()} replays the failure")
    d = run(c, EntranceStart(y, s.value))
    why = (
        "slope 1, but the robot stops at a corner: no exit"
        if d.outcome.value == "corner"
        else f"slope 1, outcome {d.outcome.value} with the itinerary {list(d.itinerary)}: "
        "not a single pass"
    )
    return replayed(c, s, y, why=why)


@lru_cache(maxsize=None)
def pi4_checks() -> dict[str, Check]:
    s = slope("1")
    half = _slope_one((1, 2), HALVES)
    ints = _slope_one((1, 2, 3), INTEGERS)
    eb = eb_never_misses("=1")
    out: dict[str, Check] = {}
    fails = half["fails"]
    ev = {
        "class": half["class"],
        "chains": half["chains"],
        "pieces": half["pieces"],
        "failing_pieces": len(fails),
        "failing_examples": [fail_json(c, s, p) for c, p, _ in fails[:6]],
    }
    if fails:
        c, p, _ = fails[0]
        cex = _pi4_witness(c, p)
        two = next(((c2, p2) for c2, p2, _ in fails if c2.k == 2 and c2.exit == "end"), None)
        if two is not None:
            ev["with_a_junction"] = _pi4_witness(*two)
        corners = sum(1 for _, p, _ in fails if p.bounds is None and p.outcome == "corner")
        kinds = (
            "all are single corner heights"
            if corners == len(fails)
            else f"{corners} are single corner heights"
        )
        out["main"] = Check(
            Verdict.REFUTED,
            "engine-search",
            f"{len(fails)} of {half['pieces']} partition pieces of the class "
            f"are not a single-pass exit; {kinds}",
            cex,
            ev,
        )
        corner_cex = cex
    else:
        out["main"] = Check(
            Verdict.UNKNOWN,
            "engine-search",
            f"no counterexample among {half['chains']} chains ({half['class']})",
            None,
            ev,
        )
        corner_cex = None
    backs = [(c, p) for c, p, back in fails if back]
    ev_nr = {"class": half["class"], "endblock_z3": eb.as_json()}
    if backs:
        c, p = backs[0]
        out["not_returned"] = Check(
            Verdict.REFUTED,
            "engine-exhaustive",
            "a backward crossing or a return at slope 1",
            _pi4_witness(c, p),
            ev_nr,
        )
    else:
        out["not_returned"] = Check(
            Verdict.PROVED if eb.verdict.holds else Verdict.UNKNOWN,
            "engine-exhaustive",
            f"checked over the class ({half['class']}): no height returns or crosses a "
            "junction backward; corners are the only failures. Beyond the class, Z3 over "
            f"the End Block paths: at relative slope 1 no visit misses ({eb.verdict.value})",
            None,
            ev_nr,
        )
    interval_fails = [(c, p) for c, p, _ in fails if p.bounds is not None]
    if interval_fails:
        c, p = interval_fails[0]
        out["no_corners"] = Check(
            Verdict.REFUTED,
            "engine-exhaustive",
            "an interval of heights fails",
            _pi4_witness(c, p),
            {"class": half["class"]},
        )
    else:
        out["no_corners"] = Check(
            Verdict.PROVED,
            "engine-exhaustive",
            f"checked over the class ({half['class']}): every "
            "open interval of the partition is a single-pass exit; the failures are "
            f"{len(fails)} single heights",
            None,
            {"class": half["class"]},
        )
    if corner_cex is not None:
        out["opening"] = Check(
            Verdict.REFUTED,
            "engine-search",
            "a corner stops the robot: it leaves through neither opening",
            corner_cex,
            {"class": half["class"]},
        )
    else:
        out["opening"] = out["main"]
    rep_ok = not ints["fails"]
    rep_ev = {
        "class": ints["class"],
        "chains": ints["chains"],
        "pieces": ints["pieces"],
        "endblock_z3": eb.as_json(),
    }
    if rep_ok:
        out["repair"] = Check(
            Verdict.PROVED,
            "engine-exhaustive",
            f"checked over the class ({ints['class']}): {ints['pieces']} partition pieces, all "
            "single-pass exits. Beyond the class, Z3 proves that no End Block visit at "
            f"relative slope 1 misses ({eb.verdict.value}); that no corner is met for integer "
            "lengths is the lattice argument (corners are integer points, every trajectory "
            "line is x -+ y = -y0 mod 1), not computed here",
            None,
            rep_ev,
        )
    else:
        c, p, _ = ints["fails"][0]
        out["repair"] = Check(
            Verdict.REFUTED,
            "engine-exhaustive",
            "an integer chain fails",
            _pi4_witness(c, p),
            rep_ev,
        )
    return out


PI4_REPAIR = (
    "If every L_i is an integer (more generally: if no corner lies on the "
    "trajectory), then at alpha = pi/4 the robot traverses the chain in a single "
    "pass for every y0 in (0,1): R_1, ..., R_k in order, never back, to the exit"
)


def pi4_chain() -> Found:
    c = pi4_checks()
    return Found(
        c["main"],
        Repair(PI4_REPAIR, c["repair"]),
        (
            Reading("'exits' = not returned (corner counts)", c["not_returned"]),
            Reading(
                "corners ignored (all heights but the finitely many corner heights)",
                c["no_corners"],
            ),
            Reading(
                "'first pass' = no backward junction crossing before the exit (SPEC corners)",
                c["main"],
            ),
        ),
    )


# == guaranteed and conditional segments: Lemma dichotomy, rows 2 and 3 =================


def _guaranteed_of(s: Slope) -> Callable[[int], bool]:
    return lambda j: rel_slope(s.value, j) <= 1


@lru_cache(maxsize=None)
def _guaranteed(slopes: tuple[str, ...], ks: tuple[int, ...]) -> dict[str, Any]:
    """Forward entries into segments with r_j <= 1 that are not left forward."""
    fails, n = [], 0
    for c in chains(ks, HALVES):
        for text in slopes:
            s = slope(text)
            for p in pieces(c, s):
                n += 1
                bad = sorted(
                    {
                        f
                        for it in p.itineraries
                        for f in forward_failures(p.outcome, it, c.k, _guaranteed_of(s))
                    }
                )
                if bad:
                    fails.append((c, s, p, bad))
    return {"pieces": n, "fails": fails, "class": klass(ks, HALVES, slopes)}


def _guaranteed_witness(c: Chain, s: Slope, p: Piece, bad: list[tuple[int, str]]) -> dict[str, Any]:
    def fails(d: Any) -> bool:
        return bool(forward_failures(d.outcome.value, d.itinerary, c.k, _guaranteed_of(s)))

    y = sample_height(c, s, p, "up", fails)
    if y is None:
        raise ReplayMismatch(f"no height of {p.as_json()} replays the failure")
    seg, how = bad[0]
    what = "stops at a corner in it" if how == "corner" else "leaves it backward"
    return replayed(
        c,
        s,
        y,
        segment=seg,
        relative_slope=to_text(rel_slope(s.value, seg)),
        why=f"R_{seg} has relative slope <= 1 (a guaranteed segment) and is "
        f"entered forward, but the robot {what}",
    )


# Slope intervals the exact atlas covers for the guaranteed segments: (k, A, B).  Below
# slope 1 the atlas of a k = 2 chain accumulates cells from about s = 5/6 down (slopes with
# trapped trajectories), so the k = 2 interval stops at 9/10; every atlas here is complete.
ODD_RANGES = ((1, "1/4", "1"), (2, "9/10", "1"))
EVEN_RANGES = ((2, "1", "2"),)
# Where the grid BELOW / ABOVE still reads slopes one by one (only those no interval covers)
ODD_GRID_WHY = ("the claim is over every s < 1, down to 0, where crossing counts are "
                "unbounded; for k = 2 below 9/10 the atlas does not complete within its cell "
                "budget (cells accumulate near slopes with trapped trajectories, from about "
                "5/6 down), so those slopes are exact partitions at single slopes")
EVEN_GRID_WHY = ("the claim is over every s > 1, an unbounded range; the atlas covers [1, 2] "
                 "(a k = 2 atlas of [2, 3] is complete too, but costs 64 s, about the whole "
                 "claims run), so s = 3 is an exact partition at a single slope")


def _range_scans(ranges: tuple[tuple[int, str, str], ...], parity: str) -> list[RangeScan]:
    return [range_scan((k,), HALVES, lo, hi, 1 if parity == "odd" else 0)
            for k, lo, hi in ranges]


def _range_text(scans: list[RangeScan]) -> str:
    """What the atlas scans covered, for a reason: chains, slope intervals, elements."""
    parts = [f"{r.chains} chains with k = {r.data['k'][0]} over every slope in "
             f"[{r.data['slopes'][0]}, {r.data['slopes'][1]}] ({r.elements} atlas elements, "
             f"{len(r.fails)} failing, {len(r.incomplete)} atlases incomplete)" for r in scans]
    return "; ".join(parts)


def _grid_rows(slopes: tuple[str, ...], ks: tuple[int, ...],
               ranges: tuple[tuple[int, str, str], ...]) -> tuple[tuple[int, tuple[str, ...]], ...]:
    """For each k, the slopes of ``slopes`` that no atlas interval of that k covers."""
    def covered(k: int, text: str) -> bool:
        return any(k == kk and mpq(lo) <= mpq(text) <= mpq(hi) for kk, lo, hi in ranges)

    rows = ((k, tuple(t for t in slopes if not covered(k, t))) for k in ks)
    return tuple((k, row) for k, row in rows if row)


def _guaranteed_grid(rows: tuple[tuple[int, tuple[str, ...]], ...]) -> dict[str, Any]:
    parts = [_guaranteed(row, (k,)) for k, row in rows]
    return {"pieces": sum(g["pieces"] for g in parts),
            "fails": [f for g in parts for f in g["fails"]],
            "class": "; ".join(g["class"] for g in parts) or "no slope outside the atlas"}


def _guaranteed_checks(
    slopes: tuple[str, ...], ks: tuple[int, ...], parity: str,
    ranges: tuple[tuple[int, str, str], ...], grid_why: str,
) -> dict[str, Check]:
    """The slope intervals by exact atlases, and a grid of slopes by exact partitions
    only where no interval reaches (``grid_why`` says why not).

    The atlas scans cover every slope of their intervals (and every height) for their
    chains; the grid adds the slopes of ``slopes`` outside them, for each k.  Both are
    finite classes of chains.
    """
    rows = _grid_rows(slopes, ks, ranges)
    g = _guaranteed_grid(rows)
    scans = _range_scans(ranges, parity)
    eb = eb_never_misses("<=1")
    out: dict[str, Check] = {}
    fails = g["fails"]
    rfails = [(c, el, bad) for r in scans for c, el, bad in r.fails]
    covered = _range_text(scans)
    ev = {
        "class": g["class"],
        "pieces": g["pieces"],
        "failing_pieces": len(fails),
        "failing_examples": [fail_json(c, s, p, failures=bad) for c, s, p, bad in fails[:6]],
        "slope_ranges": [r.as_json() for r in scans],
        "grid": {"slopes_by_k": {str(k): list(row) for k, row in rows}, "why": grid_why},
    }
    why = f"R_j with j {parity} has relative slope <= 1 (a guaranteed segment)"
    if fails:
        out["main"] = Check(
            Verdict.REFUTED,
            "engine-search",
            f"{len(fails)} pieces of the class enter a guaranteed ({parity}) "
            "segment forward and do not leave it forward; over slope intervals by the "
            f"exact atlas: {covered}",
            _guaranteed_witness(*fails[0]),
            ev,
        )
    elif rfails:
        out["main"] = Check(
            Verdict.REFUTED,
            "atlas",
            f"{len(rfails)} atlas elements enter a guaranteed ({parity}) segment forward and "
            f"do not leave it forward: {covered}",
            range_witness(*rfails[0], why=why),
            ev,
        )
    else:
        out["main"] = Check(
            Verdict.CHECKED, "atlas + engine-search",
            f"no counterexample over {covered}, nor in {g['class']} (the slopes no atlas "
            f"interval reaches: {grid_why})", None, ev
        )
    backs = [(c, s, p, bad) for c, s, p, bad in fails if any(h == "back" for _, h in bad)]
    rbacks = [f for f in rfails if any(h == "back" for _, h in f[2])]
    if rbacks:
        out["corner_ok"] = Check(
            Verdict.REFUTED,
            "atlas",
            "a guaranteed segment is left backward (exact atlas)",
            range_witness(*rbacks[0], why=why),
            ev,
        )
    elif backs:
        out["corner_ok"] = Check(
            Verdict.REFUTED,
            "engine-exhaustive",
            "a guaranteed segment is left backward",
            _guaranteed_witness(*backs[0]),
            ev,
        )
    else:
        out["corner_ok"] = Check(
            Verdict.PROVED if eb.verdict.holds else Verdict.UNKNOWN,
            "engine-exhaustive + endblock-z3",
            f"Z3 over every End Block path: with relative slope <= 1 no visit misses "
            f"({eb.verdict.value}); and over the class ({g['class']}) no forward entry into "
            f"a guaranteed segment is followed by leaving it backward ({g['pieces']} pieces); "
            f"nor over whole slope intervals by the exact atlas: {covered}",
            None,
            {"class": g["class"], "grid": ev["grid"], "endblock_z3": eb.as_json(),
             "slope_ranges": [r.as_json() for r in scans]},
        )
    intervals = [f for f in fails if f[2].bounds is not None]
    rintervals = [f for f in rfails if f[1].spread]
    if intervals:
        out["no_corners"] = Check(
            Verdict.REFUTED,
            "engine-exhaustive",
            "an interval of heights fails",
            _guaranteed_witness(*intervals[0]),
            ev,
        )
    elif rintervals:
        out["no_corners"] = Check(
            Verdict.REFUTED,
            "atlas",
            "an interval of heights fails at one slope, or a cell of the atlas fails",
            range_witness(*rintervals[0], why=why),
            ev,
        )
    else:
        out["no_corners"] = Check(
            Verdict.PROVED,
            "engine-exhaustive + atlas",
            f"checked over the class "
            f"({g['class']}): all {len(fails)} failures are single "
            "heights, every open interval leaves its guaranteed segments "
            f"forward; and over whole slope intervals by the exact atlas ({covered}): every "
            "failing element is a single height at its slope (an edge across the slopes or "
            "a vertex), no cell and no interval of heights at one slope fails",
            None,
            {"class": g["class"], "grid": ev["grid"], "slope_ranges": [r.as_json() for r in scans]},
        )
    corners = [f for f in fails if any(h == "corner" for _, h in f[3])]
    out["opening"] = (
        Check(
            Verdict.REFUTED,
            "engine-search",
            "a corner stops the robot inside a guaranteed segment: it leaves through no opening",
            _guaranteed_witness(*corners[0]),
            ev,
        )
        if corners
        else out["corner_ok"]
    )
    return out


@lru_cache(maxsize=None)
def odd_checks() -> dict[str, Check]:
    return _guaranteed_checks(BELOW, (1, 2), "odd", ODD_RANGES, ODD_GRID_WHY)


@lru_cache(maxsize=None)
def even_checks() -> dict[str, Check]:
    return _guaranteed_checks(ABOVE, (2,), "even", EVEN_RANGES, EVEN_GRID_WHY)


@lru_cache(maxsize=None)
def _no_dependence() -> Check:
    """Part (ii) as an existence claim: a conditional segment that no height exits."""
    n, tried = 0, ("2", "3", "4", "5", "6")
    for c in chains((1,), HALVES, exits=("right", "left")):
        for text in tried:
            s = slope(text)
            ps = pieces(c, s)
            n += 1
            if not any(p.outcome == "exit" for p in ps):
                first = next(p for p in ps if p.bounds is not None)
                measure: dict[str, Number] = {}
                for p in ps:
                    if p.bounds is not None:
                        measure[p.outcome] = measure.get(p.outcome, 0) + p.bounds[1] - p.bounds[0]
                cex = witness(
                    c,
                    s,
                    first,
                    partition=[p.as_json() for p in ps],
                    measure={k: to_text(v) for k, v in measure.items()},
                    why="relative slope > 1 (conditional) but no entry height "
                    "exits: the outcome does not depend on y_1",
                )
                end = next(c2 for c2 in chains((1,), HALVES, exits=("end",)))
                always = pieces(end, slope("2"))
                return Check(
                    Verdict.REFUTED,
                    "engine-search",
                    "a conditional segment that no entry height exits (exact "
                    "partition): whether it is exited does not depend on y_1",
                    cex,
                    {
                        "searched": n,
                        "grid": grid(tried, GRID_SEARCH),
                        "last_segment_end_exit": {
                            "chain": end.as_json(),
                            "slope": "2",
                            "partition": [p.as_json() for p in always],
                            "every_interval_exits": all(
                                p.outcome == "exit" for p in always if p.bounds is not None
                            ),
                        },
                    },
                )
    return Check(Verdict.CHECKED, "engine-search", f"no counterexample among {n} chains", None,
                 {"grid": grid(tried, GRID_SEARCH)})


DICHOTOMY_REPAIR = (
    "(i') A segment with relative slope r_i <= 1 (alpha_i <= pi/4) is never left backward "
    "after a forward entry: the robot leaves it forward or stops at a corner, which happens "
    "only at finitely many entry heights; (ii') a segment with r_i > 1 gives no guarantee "
    "either way (some are missed from every entry height, a last segment with an end exit "
    "is left forward from every one); (iii) as stated: r_i = s for odd i, 1/s for even i"
)


def dichotomy() -> Found:
    odd, even = odd_checks(), even_checks()
    two, parity = _no_dependence(), frame_algebra()
    ev = dict(odd["main"].evidence)
    ev["even_segment_example"] = even["main"].counterexample
    ev["part_ii"] = two.verdict.value
    ev["part_iii"] = parity.verdict.value
    parts = (odd["main"], even["main"], two, parity)
    verdict = (
        Verdict.REFUTED
        if any(c.verdict is Verdict.REFUTED for c in parts)
        else Verdict.PROVED
        if all(c.verdict.holds for c in parts)
        else Verdict.UNKNOWN
    )
    main = Check(
        verdict,
        odd["main"].method,
        f"part (i) under SPEC corners: {odd['main'].reason} (and for even segments "
        f"with s > 1: {even['main'].verdict.value}); part (ii) as an existence claim: "
        f"{two.verdict.value}; part (iii): {parity.verdict.value}",
        next((c.counterexample for c in parts if c.verdict is Verdict.REFUTED), None),
        ev,
    )
    both = (odd["corner_ok"], even["corner_ok"])
    corner_ok = Check(
        Verdict.PROVED
        if all(c.verdict.holds for c in both)
        else (
            Verdict.REFUTED if any(c.verdict is Verdict.REFUTED for c in both) else Verdict.UNKNOWN
        ),
        odd["corner_ok"].method,
        f"odd segments with s < 1: {odd['corner_ok'].reason}; even segments with s > 1: "
        f"{even['corner_ok'].verdict.value} over {even['corner_ok'].evidence['class']}",
        next((c.counterexample for c in both if c.counterexample), None),
        {"odd": odd["corner_ok"].evidence, "even": even["corner_ok"].evidence},
    )
    label = Check(
        Verdict.REFUTED
        if Verdict.REFUTED in (odd["main"].verdict, parity.verdict)
        else (
            Verdict.PROVED
            if parity.verdict.holds and odd["main"].verdict.holds
            else Verdict.UNKNOWN
        ),
        odd["main"].method,
        "parts (i) and (iii) only: " + odd["main"].reason,
        odd["main"].counterexample,
        {"part_iii": parity.verdict.value},
    )
    always = two.evidence.get("last_segment_end_exit", {}).get("every_interval_exits", False)
    rep_ok = (
        corner_ok.verdict.holds
        and odd["no_corners"].verdict.holds
        and even["no_corners"].verdict.holds
        and two.verdict is Verdict.REFUTED
        and always
        and parity.verdict.holds
    )
    rep = Check(
        Verdict.PROVED if rep_ok else Verdict.UNKNOWN,
        "engine-exhaustive + endblock-z3 + symbolic",
        f"(i'): {odd['corner_ok'].reason} (odd segments, s < 1) and the same for even "
        f"segments with s > 1 ({even['corner_ok'].verdict.value}); (ii'): witnessed "
        f"by the exact partitions of the part (ii) check; (iii): {parity.reason}",
        None,
        {
            "odd": odd["corner_ok"].evidence,
            "even": even["corner_ok"].evidence,
            "ii_witness": two.counterexample,
        },
    )
    return Found(
        main,
        Repair(DICHOTOMY_REPAIR, rep),
        (
            Reading("'exits' = not returned (corner counts): part (i)", corner_ok),
            Reading("'conditional' only a label: parts (i) and (iii) under SPEC corners", label),
            Reading("'depends on y_i' as an existence claim: part (ii)", two),
            Reading("part (iii), the parity of guaranteed segments", parity),
        ),
    )


# == Theorem single_pass ===============================================================


def _table_cases(length: mpq, t: mpq, y0: mpq) -> tuple[list[str], dict[str, Any]]:
    """Which of Table 1's exit conditions (Cases 1, 2, 8) hold, as the paper states them."""
    l0 = length - 1
    e = rem(y0 * t + l0, 2 * t)
    info: dict[str, Any] = {"eps_B": to_text(e)}
    cases = []
    if 0 < e < t:
        if t < 1 and 2 * t <= 1 + e:
            cases.append("1")
        if (1 + e) / 2 < t <= 1 + e:
            cases.append("2")
    elif e >= t:
        eps_t = {"a": e - t, "b": (e - t) / (2 * t), "c": 2 * t - e}
        info["eps_T (readings a, b, c)"] = {k: to_text(v) for k, v in eps_t.items()}
        if all(2 * t > 1 + v for v in eps_t.values()):
            cases.append("8")
    return cases, info


SP_SLOPES = ("3/2", "2", "5/2", "3", "4")


@lru_cache(maxsize=None)
def _single_pass_table() -> Check:
    """Single pipes whose End Block meets one of Table 1's exit conditions as stated.

    Preference: a plain miss under Case 8 (its condition is not shared with a miss case),
    then a miss under Case 2 (whose condition Table 1 shares with Case 3), then a corner.
    """
    n = 0
    found: dict[Any, Any] = {}
    described = klass((1,), HALVES, SP_SLOPES, exits="right", heights=f"y0 in {texts(Y0S)}")
    for c in chains((1,), HALVES, exits=("right",)):
        for text in SP_SLOPES:
            s = slope(text)
            for y0 in Y0S:
                n += 1
                cases, info = _table_cases(c.lengths[0], s.value, y0)
                if not cases:
                    continue
                d = run(c, EntranceStart(y0, s.value))
                if single_pass(d.outcome.value, d.itinerary, 1):
                    continue
                kind = ("8" if "8" in cases else "2") if d.outcome.value == "returned" else "corner"
                found.setdefault(kind, (c, s, y0, cases, info))
    ev: dict[str, Any] = {"searched": n, "class": described, "failing_kinds": sorted(found),
                          "grid": grid(SP_SLOPES, GRID_SEARCH)}
    for kind in ("8", "2", "corner"):
        if kind not in found:
            continue
        c, s, y0, cases, info = found[kind]
        case = "/".join(cases)
        fate = "returns" if kind != "corner" else "stops at a corner"
        cex = replayed(
            c,
            s,
            y0,
            premise={"cases": cases, **info},
            why=f"alpha_1 > pi/4 and Table 1's condition of Case {case} holds"
            + (
                " (under each eps_T reading)"
                if "8" in cases
                else " (Table 1 gives Case 3, a miss, the same condition)"
            )
            + f", yet the robot {fate}",
        )
        for other in ("2", "corner"):
            if other != kind and other in found:
                ev[f"also_case_{other}"] = replayed(*found[other][:3])
        return Check(
            Verdict.REFUTED,
            "engine-search",
            "a conditional segment meets a Table 1 exit "
            f"condition as stated (Case {case}) but the robot "
            f"{'misses the exit and returns' if kind != 'corner' else 'hits a corner'}",
            cex,
            ev,
        )
    return Check(Verdict.CHECKED, "engine-search", f"no counterexample among {n} cases", None, ev)


def single_pass_claim() -> Found:
    main = _single_pass_table()
    pattern = odd_checks()["main"]
    item1 = pi4_checks()["main"]
    rep = fp_check(
        "the robot traverses in a single pass exactly when the corrected End "
        "Block pass (Table 1's exit patterns with strict inequalities, evaluated "
        "at the true entry state) holds in every segment",
        "single_pass_mismatches",
    )
    return Found(
        main,
        Repair(
            "The robot traverses the chain in a single pass iff in every segment R_i the corrected "
            "Table 1 exit condition holds at the true entry state (y_i, h_i): bottom entry "
            "0 < eps_B < s_i with 2 s_i < 1 + eps_B (Case 1) or (1 + eps_B)/2 < s_i < 1 + eps_B/2 "
            "(Case 2), top entry with s_i < 1 + eps_T (Case 9) or 1 + eps_T < s_i < 2 + eps_T "
            "(Case 8), where a junction's boundary 2 s_i - eps_B = 1 (or s_i - eps_T = 1) also "
            "passes; the last segment with an end exit needs only to miss its two corners; "
            "(y_i, h_i) come from the corrected propagation map, not from T_i",
            rep,
        ),
        (
            Reading(
                "condition = the actual End Block pattern in R_i is 1, 2, 8 or 9 "
                "(guaranteed segments unconditioned)",
                pattern,
            ),
            Reading("item 1 literally: alpha_i <= pi/4 for all i, i.e. alpha = pi/4", item1),
        ),
    )


IRR_REPAIR = (
    "With an irrational slope and rational lengths, a robot started at a rational "
    "y0 never touches a corner and leaves the chain through the exit or back through "
    "the entrance; which one depends on y0 and the chain, and both occur: "
    "irrationality gives no exit guarantee (density plays no role: each visit of a "
    "segment is one pass)"
)


def irrational_chain() -> Found:
    c = irr_checks()
    return Found(
        c["main"],
        Repair(IRR_REPAIR, c["repair"]),
        (
            Reading("'exit' = any opening of R_i, including the way back", c["opening"]),
            Reading(
                "'exit' = not returned: still false (the counterexample returns)", c["not_returned"]
            ),
            Reading(
                "closed-rectangle reading (ignores that R_i is open at its start)", c["closed"]
            ),
        ),
    )


def irrational_corollary() -> Found:
    c = irr_checks()
    return Found(
        c["main"],
        Repair(IRR_REPAIR, c["repair"]),
        (
            Reading(
                "'exit' = not returned: still false (the counterexamples return)", c["not_returned"]
            ),
            Reading("'exit' = leaves the chain through either opening", c["opening"]),
        ),
    )


# == rational slopes: Corollary rational_chain, row 5 ====================================

RATIONAL_REPAIR = (
    "For rational data the outcome (exit, returned or corner) is decidable, with a bound: "
    "every junction crossing lies on the lattice (1/(max(p, q) G)) Z of its portal, the "
    "billiard map is invertible and the entrance state has no preimage, so a run from the "
    "entrance ends after at most 4(k-1)N crossings, N = max(p, q) G + 1 (s = p/q, G the "
    "lcm of the denominators of the lengths and y0); not because the trajectory is periodic "
    "in each segment, which it never is from the entrance"
)


def rational_chain() -> Found:
    c = decidable()
    return Found(
        c["main"],
        Repair(RATIONAL_REPAIR, c["main"]),
        (
            Reading(
                "the paper's argument (periodic trajectory in each segment, finitely many "
                "entry points)",
                c["periodic"],
            ),
        ),
    )


# -- def:single_pass ---------------------------------------------------------------------


def single_pass_definition() -> Found:
    chains = list(ChainClass((1, 2, 3), (mpq(2), mpq(3)), ("end", "right")).chains())
    n = both = back = 0
    bad = None
    for chain in chains:
        for s in (mpq(1, 2), mpq(1), mpq(3, 2), mpq(5, 2)):
            for y0 in (mpq(1, 4), mpq(1, 2), mpq(3, 4)):
                run = path(chain, y0, s)
                if run is None:
                    continue
                n += 1
                cs = crossings(run)
                k = chain.k
                geometric = run.outcome == "exit" and [(c.junction, c.forward) for c in cs] == [
                    (i, True) for i in range(1, k)
                ]
                segments = [seg for seg, _ in run.itinerary]
                visited = [
                    seg for j, seg in enumerate(segments) if j == 0 or seg != segments[j - 1]
                ]
                itinerary = run.outcome == "exit" and visited == list(range(1, k + 1))
                counted = run.outcome == "exit" and run.crossings == k - 1
                if len({geometric, itinerary, counted}) != 1 and bad is None:
                    bad = {
                        "spec": run.spec,
                        "outcome": run.outcome,
                        "bounces": run.bounces,
                        "at": point_text(run.points[-1]),
                        "geometric": geometric,
                        "itinerary": itinerary,
                        "crossings": counted,
                    }
                both += geometric
                back += run.outcome == "exit" and not geometric
    method = "engine-exhaustive: path geometry vs itinerary vs crossing count"
    main = (
        Check(
            Verdict.PROVED,
            method,
            f"checked over the class {len(chains)} chains (k <= 3, lengths 2, 3, exits end "
            f"and right) x 4 slopes x 3 heights ({n} runs): 'crosses J_1, ..., J_(k-1) "
            "forward once each, in order, and exits' (path geometry) <=> the itinerary "
            "visits R_1, ..., R_k in order, none twice (turning back inside R_i's last "
            "unit is not a re-entry) <=> k-1 crossings and exit; both kinds occur "
            f"({both} single-pass exits, {back} exits after backtracking)",
            None,
            {"runs": n, "single_pass": both, "backtracking_exits": back,
             "grid": grid((mpq(1, 2), mpq(1), mpq(3, 2), mpq(5, 2)), GRID_TRACES)},
        )
        if bad is None and both and back
        else Check(
            Verdict.REFUTED if bad else Verdict.UNKNOWN,
            method,
            "the formulations disagree" if bad else "one kind of run never occurs",
            bad,
        )
    )
    return Found(main)


CHECKS: dict[str, Callable[[], Found]] = {
    "thm:pi4_chain": pi4_chain,
    "lem:dichotomy": dichotomy,
    "thm:single_pass": single_pass_claim,
    "thm:irrational_chain": irrational_chain,
    "cor:irrational_chain": irrational_corollary,
    "cor:rational_chain": rational_chain,
    "def:single_pass": single_pass_definition,
}
