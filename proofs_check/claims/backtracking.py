"""Section 4.4 (Backtracking Dynamics): the return map, the global state, thm:composite,
thm:eventual and Table 2.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from functools import lru_cache
from typing import Any

from gmpy2 import mpq

from proofs_check.claims.angle_propagation import frame_algebra
from proofs_check.claims.exit_guarantees import (
    IRR_REPAIR,
    PI4_REPAIR,
    RATIONAL_REPAIR,
    even_checks,
    odd_checks,
    pi4_checks,
)
from proofs_check.claims.transition_maps import (
    PAIR_SLOPES,
    TWO_CHAINS,
    events,
    heading_pair,
    second_step,
)
from proofs_check.registry import Found
from proofs_check.toolkit.atlases import certified_atlas
from proofs_check.toolkit.classes import (
    GRID_PAIRS,
    GRID_SEARCH,
    GRID_TRACES,
    GRID_Y0,
    Y0S,
    chains,
    grid,
    height,
    klass,
    rats,
    slope,
    texts,
)
from proofs_check.toolkit.passes import fp_check
from proofs_check.toolkit.pieces import replayed
from proofs_check.toolkit.replay import pipe_spec, replay
from proofs_check.toolkit.slope_atlas import range_elements
from proofs_check.toolkit.slope_sweeps import decidable, irr_checks
from proofs_check.toolkit.trajectory import (
    TRACE_CAP,
    crossings,
    full_path,
    point_text,
    text_of,
)
from proofs_check.verdicts import Check, Reading, Repair, refuted_or_unknown
from solver.decide import decide
from solver.engine import Outcome
from solver.geometry import Chain
from solver.numbers.exact import to_text
from solver.partition import partition
from solver.verdicts import Verdict


def row1() -> Found:
    c = pi4_checks()
    return Found(
        c["main"],
        Repair(PI4_REPAIR, c["repair"]),
        (
            Reading("'exits' = not returned (corner counts as success)", c["not_returned"]),
            Reading("'exits' = leaves through some opening", c["opening"]),
            Reading("corners ignored", c["no_corners"]),
        ),
    )


ROW2_REPAIR = (
    "alpha < pi/4: odd segments are never left backward after a forward entry "
    "(a corner stops the robot at finitely many entry heights); even segments "
    "have relative slope 1/s > 1 and give no guarantee"
)


ROW3_REPAIR = (
    "alpha > pi/4: even segments are never left backward after a forward entry "
    "(a corner stops the robot at finitely many entry heights); odd segments "
    "have relative slope s > 1 and give no guarantee"
)


def never_back(checks_: dict[str, Check], *, parity: bool) -> Check:
    """The repair of a guaranteed-segment claim: never back, corners only at single heights."""
    parts = [checks_["corner_ok"], checks_["no_corners"]] + ([frame_algebra()] if parity else [])
    ok = all(c.verdict.holds for c in parts)
    bad = next((c for c in parts if c.verdict is Verdict.REFUTED), None)
    return Check(
        Verdict.PROVED if ok else (Verdict.REFUTED if bad else Verdict.UNKNOWN),
        checks_["corner_ok"].method,
        "; ".join(c.reason for c in parts),
        bad.counterexample if bad else None,
        checks_["corner_ok"].evidence,
    )


def _row(checks_: dict[str, Check], text: str) -> Found:
    return Found(
        checks_["main"],
        Repair(text, never_back(checks_, parity=True)),
        (
            Reading("'exits' = not returned (corner counts as success)", checks_["corner_ok"]),
            Reading("'exits' = leaves the segment through some opening", checks_["opening"]),
            Reading("corners ignored", checks_["no_corners"]),
        ),
    )


def row2() -> Found:
    return _row(odd_checks(), ROW2_REPAIR)


def row3() -> Found:
    return _row(even_checks(), ROW3_REPAIR)


# == Theorem composite =================================================================

COMP_VALUES = (mpq(2), mpq(5, 2))


COMP_SLOPES = ("2/3", "1/2", "3/2", "2")


@lru_cache(maxsize=None)
def _composite() -> dict[str, Any]:
    conflict = None
    ext_conflicts, runs, states = [], 0, 0
    for c in chains((2,), COMP_VALUES):
        for text in COMP_SLOPES:
            s = slope(text)
            paper: dict[Any, tuple[Any, mpq, int]] = {}
            ext: dict[Any, tuple[Any, mpq]] = {}
            for y0 in Y0S:
                run_ = full_path(c, y0, s.value)
                d = run_.decision
                cr = crossings(run_)
                runs += 1
                for a, x in enumerate(cr):
                    states += 1
                    end = ("end", d.outcome.value)
                    nxt = cr[a + 1].state() if a + 1 < len(cr) else end
                    nxt_ext = (*cr[a + 1].state(), cr[a + 1].heading) if a + 1 < len(cr) else end
                    key, key_ext = x.state(), (*x.state(), x.heading)
                    old = paper.setdefault(key, (nxt, y0, x.heading))
                    if conflict is None and old[0] != nxt and "corner" not in (old[0][1], nxt[1]):
                        conflict = (c, s, key, old, (nxt, y0, x.heading))
                    old_ext = ext.setdefault(key_ext, (nxt_ext, y0))
                    if old_ext[0] != nxt_ext:
                        ext_conflicts.append(
                            {
                                "chain": c.as_json(),
                                "slope": text,
                                "y0": [to_text(old_ext[1]), to_text(y0)],
                            }
                        )
    return {
        "conflict": conflict,
        "ext_conflicts": ext_conflicts,
        "runs": runs,
        "states": states,
        "class": klass((2,), COMP_VALUES, COMP_SLOPES, heights=f"y0 in {texts(Y0S)}, heading up"),
    }


def _state_json(state: Any) -> Any:
    if state[0] == "end":
        return {"outcome": state[1]}
    return {"junction": state[0], "y": to_text(state[1]), "d": state[2]}


def composite() -> Found:
    data = _composite()
    ev = {"class": data["class"], "runs": data["runs"], "junction_states": data["states"],
          "grid": grid(COMP_SLOPES, GRID_PAIRS)}
    if data["conflict"] is not None:
        c, s, key, (nxt_a, ya, ta), (nxt_b, yb, tb) = data["conflict"]
        a = replayed(c, s, ya, successor=_state_json(nxt_a), heading_at_state=ta)
        b = replayed(c, s, yb, successor=_state_json(nxt_b), heading_at_state=tb)
        why = (
            "they cross with opposite across velocity (heading "
            f"{ta:+d} and {tb:+d} in R_2's frame), which (i, y, d) does not record"
            if ta != tb
            else "they cross with the same heading"
        )
        cex = {
            "spec": a["spec"],
            "outcome": a["outcome"],
            "bounces": a["bounces"],
            "at": a["at"],
            "state": _state_json(key),
            "first": a,
            "second": b,
            "why": "both trajectories are in the same state (i, y, d) at J_1, but their "
            f"next states differ: the successor is not a function of (i, y, d); "
            f"{why}",
        }
        main = Check(
            Verdict.REFUTED,
            "engine-search",
            "two trajectories share a state (i, y, d) and then part ways",
            cex,
            ev,
        )
    else:
        main = Check(
            Verdict.UNKNOWN, "engine-search", f"no conflict among {data['states']} states", None, ev
        )
    ext = (
        Check(
            Verdict.PROVED,
            "engine-exhaustive",
            f"checked over the finite class ({data['class']}): among {data['states']} "
            "junction crossings, equal extended states (i, y, d, heading) always have "
            "equal successors (as determinism of the billiard says)",
            None,
            ev,
        )
        if not data["ext_conflicts"]
        else Check(
            Verdict.REFUTED,
            "engine-exhaustive",
            "extended states conflict",
            data["ext_conflicts"][0],
            ev,
        )
    )
    rule = second_step(False)
    rule = Check(
        rule.verdict,
        rule.method,
        "rule 1 with the paper's T_(i+1): the forward "
        "successor of (1, y_2, +) is not (2, T_2(y_2), +): " + rule.reason,
        rule.counterexample,
        rule.evidence,
    )
    fp = fp_check(
        "forward successors of forward states follow the corrected End Block maps", "mismatches"
    )
    rep = Check(
        Verdict.PROVED if ext.verdict.holds and fp.verdict.holds else Verdict.UNKNOWN,
        "engine-exhaustive",
        f"{ext.reason}; and {fp.reason}",
        None,
        {"extended_states": ext.evidence, "maps": fp.evidence},
    )
    return Found(
        main,
        Repair(
            "With the heading h (the sign of the across velocity) added, (i, y, d, h) is a state: "
            "the motion is a deterministic map on {1..k-1} x (0,1) x {+,-} x {+,-} plus the "
            "terminal outcomes, whose forward steps from a forward state are the corrected End "
            "Block maps of thm:propagation's repair",
            rep,
        ),
        (
            Reading("state extended with the heading sign and terminal states", ext),
            Reading("T_i as the paper's formula vs the true crossing map", rule),
        ),
    )


def eventual() -> Found:
    c = irr_checks()
    return Found(
        c["main"],
        Repair(IRR_REPAIR, c["repair"]),
        (
            Reading("'exits' = not returned: still false", c["not_returned"]),
            Reading("'exits' = leaves through some opening", c["opening"]),
            Reading(
                "the proof's sub-claim: the entry heights of a conditional segment that exit "
                "forward form a non-degenerate interval",
                c["interval"],
            ),
        ),
    )


def row4() -> Found:
    c = irr_checks()
    corners_ignored = Check(
        c["not_returned"].verdict,
        c["not_returned"].method,
        "no corner is involved: " + c["not_returned"].reason,
        c["not_returned"].counterexample,
        c["not_returned"].evidence,
    )
    return Found(
        c["main"],
        Repair(IRR_REPAIR, c["repair"]),
        (
            Reading("'exits' = not returned (corner counts as success)", c["not_returned"]),
            Reading("'exits' = leaves through some opening", c["opening"]),
            Reading("corners ignored", corners_ignored),
        ),
    )


def row5() -> Found:
    c = decidable()
    return Found(c["main"], Repair(RATIONAL_REPAIR, c["main"]))


# -- def:return and def:global_state ----------------------------------------------------------


def _entrance_corner() -> tuple[dict[str, Any] | None, int]:
    """A single pipe whose robot misses the End Block and stops at an entrance corner."""
    tried = 0
    for length, s in sorted(
        ((L, s) for L in (mpq(2), mpq(5, 2), mpq(3), mpq(7, 2)) for s in rats(5)),
        key=lambda c: (height(c[0]) + height(c[1]), c),
    ):
        tried += 1
        part = partition(Chain.build([length], [], "right"), s)
        for pt in part.points:
            d = pt.decision
            if d.outcome is Outcome.CORNER and d.at is not None and d.at[0] == 0:
                got = replay(pipe_spec([length], [], "right", mpq(pt.y0), s), expect={"corner"})
                if [1, "backward"] not in got["itinerary"]:
                    continue
                return {
                    **got,
                    "why": "the robot missed the End Block and came back, but "
                    "stops at the entrance corner instead of returning "
                    "through J_0 (the entrance)",
                }, tried
    return None, tried


def _return_pair() -> dict[str, Any] | None:
    """A segment with its End Block (a single pipe, as R_k of a chain seen from J_(k-1))
    entered at the same y with either heading: both return, at different heights."""
    for length, s in sorted(
        ((L, s) for L in (mpq(2), mpq(5, 2), mpq(3)) for s in rats(3)),
        key=lambda c: (height(c[0]) + height(c[1]), c),
    ):
        for y0 in GRID_Y0:
            up, down = (replay(pipe_spec([length], [], "right", y0, s, h)) for h in ("up", "down"))
            if up["outcome"] == down["outcome"] == "returned" and up["at"] != down["at"]:
                return {
                    **{k: up[k] for k in ("spec", "outcome", "bounces", "at")},
                    "partner": {k: down[k] for k in ("spec", "outcome", "bounces", "at")},
                    "y_in": text_of(y0),
                    "y_ret": [up["at"][1], down["at"][1]],
                    "why": "R_i entered at the same y_i returns at two different heights, "
                    "so Tbar_i is not a function of y_i alone (the heading matters)",
                }
    return None


def _replays_from_state(
    chains: Sequence[Chain], limit: int = 60
) -> tuple[int, dict[str, Any] | None]:
    """Rebuild the robot from (i, y, d, h) and the slope alone and run it again.

    At a window crossing the quadruple fixes the point (y along J_i's window) and the
    velocity (|vx| = s, |vy| = 1 everywhere; d and h give its signs along and across
    R_(i+1)).  A free start just past the crossing with that velocity must reproduce the
    rest of the entrance run exactly: the same bounce points and the same end.
    """
    n = 0
    for ev in events(chains, PAIR_SLOPES[:3], GRID_Y0[::2]):
        if n >= limit:
            break
        run, c = ev.run, ev.cross
        chain = run.chain
        s = mpq(run.spec["start"]["slope"])
        g = chain.frames[c.junction]
        along, across = (1 if c.forward else -1), c.heading
        v = tuple(along * g.e_u[j] + across * g.e_w[j] for j in range(2))
        v = (v[0] * s, v[1] * 1)
        point = g.to_global(0, c.y)
        nxt = run.points[c.leg + 1]
        start = ((point[0] + nxt[0]) / 2, (point[1] + nxt[1]) / 2)
        spec = {
            "chain": chain.as_json(),
            "start": {"point": point_text(start), "velocity": point_text(v)},
        }
        d = decide(spec, trace=TRACE_CAP)
        rest = run.points[c.leg + 1 :]
        got = (*((mpq(x), mpq(y)) for x, y in d.trace or ()), tuple(map(mpq, d.at or ())))
        n += 1
        if d.outcome.value != run.outcome or got != rest:
            return n, {
                "spec": run.spec,
                "outcome": run.outcome,
                "state": [c.junction, text_of(c.y), "+" if c.forward else "-", c.heading],
                "rebuilt": spec,
                "rebuilt_outcome": d.outcome.value,
            }
    return n, None


RETURN_L = (mpq(2), mpq(5, 2), mpq(3), mpq(7, 2), mpq(5))
RETURN_RANGE = ("1/4", "4")


def _isolated_corners(pair: dict[str, Any] | None) -> Check:
    """Corner stops only at finitely many heights per slope: over every slope of
    ``RETURN_RANGE`` by certified atlases, both headings.  A corner on an interval of
    heights at one slope would be a corner cell or a corner edge piece on a line of
    constant ``u`` (``spread``); every other element meets each slope in one point.  The
    exact partitions at the slopes p/q, p, q <= 4 are the second route."""
    lo, hi = RETURN_RANGE
    n, cells, spread, incomplete = 0, 0, [], []
    for length in RETURN_L:
        for heading in ("up", "down"):
            n += 1
            cert = certified_atlas(Chain.build([length], [], "right"), heading, mpq(lo), mpq(hi))
            cells += len(cert.atlas.cells)
            if not cert.decided:
                incomplete.append({"lengths": [to_text(length)], "heading": heading})
            spread += [{"lengths": [to_text(length)], "heading": heading, "element": el.kind,
                        "point_y0_u": [to_text(x) for x in el.point]}
                       for el in range_elements(cert.atlas) if el.outcome == "corner" and el.spread]
    grid_intervals = [
        (length, s)
        for length in RETURN_L for s in rats(4) for heading in ("up", "down")
        for iv in partition(Chain.build([length], [], "right"), s, heading).intervals
        if iv.outcome is Outcome.CORNER]
    ok = not spread and not incomplete and not grid_intervals and pair is not None
    ev = {"pipes": n, "atlas_cells": cells, "slopes": [lo, hi], "heading_pair": pair,
          "corner_intervals": spread[:5], "incomplete_atlases": incomplete,
          "second_route": {"slopes": [to_text(s) for s in rats(4)],
                           "corner_intervals": len(grid_intervals)}}
    return Check(
        Verdict.PROVED if ok else Verdict.UNKNOWN,
        "atlas + engine-exhaustive: certified atlases and exact partitions",
        f"checked over {n} single pipes with a heading (L in 2, 5/2, 3, 7/2, 5; every slope "
        f"of [{lo}, {hi}] by certified atlases ({cells} cells), up and down), every y0: a "
        "miss ends in a return except at finitely many heights per slope (no corner cell, "
        "no corner edge along a slope); the exact partitions at slopes p/q, p, q <= 4 agree; "
        "the heading dependence is the replayed pair of the reading"
        if ok
        else "a corner on an interval of heights, an incomplete atlas, or no heading pair",
        None,
        ev,
    )


def return_map() -> Found:
    corner, tried = _entrance_corner()
    method = "engine-search: exact partition of single pipes"
    main = refuted_or_unknown(
        corner,
        method,
        "after a miss the robot can stop at a corner instead of returning through J_(i-1)",
        unknown=f"every miss returned in {tried} pipes",
        evidence={"tried": tried, "grid": grid(rats(5), GRID_SEARCH)},
    )
    pair = _return_pair()
    alone = refuted_or_unknown(
        pair,
        "engine-search: single pipes, both headings",
        "the same entry position with opposite headings returns at different positions",
        unknown="no such pair found",
        unknown_method="engine-search",
    )
    rep = _isolated_corners(pair)
    return Found(
        main,
        Repair(
            "If the robot misses the End Block of R_i it returns through J_(i-1), except at "
            "finitely many entry heights (for a given slope and heading) where it stops at a "
            "corner; the return position depends on the heading as well as on y_i, so the return "
            "map is Tbar_i(y_i, tau_i)",
            rep,
        ),
        (Reading("function of y_i alone (as written)", alone),),
    )


def global_state() -> Found:
    pair = heading_pair(TWO_CHAINS, PAIR_SLOPES, lambda ev: ev.run.outcome)
    method = "engine-search: junction crossings of entrance runs"
    main = refuted_or_unknown(
        pair,
        method,
        "two robots at the same (i, y, d) have different "
        "futures: the heading along the window is missing from the state",
        unknown="no such pair found",
        evidence={"grid": grid(PAIR_SLOPES, GRID_PAIRS)},
    )
    n, bad = _replays_from_state(TWO_CHAINS)
    rep = (
        Check(
            Verdict.PROVED,
            "engine-exhaustive: junction crossings replayed as free starts",
            f"checked over the first {n} junction crossings of entrance runs in two-segment "
            "chains (slopes 1/2, 2, 3/2; y0 = 1/12, 3/12, ..., 11/12): a robot rebuilt from "
            "(i, y, d, h) and the slope alone repeats the rest of the run exactly (bounce "
            "points and end)",
            None,
            {"crossings": n, "grid": grid(PAIR_SLOPES[:3], GRID_TRACES)},
        )
        if bad is None and n
        else Check(
            Verdict.REFUTED if bad else Verdict.UNKNOWN,
            "engine-exhaustive",
            "the quadruple does not determine the future" if bad else "no crossing to rebuild",
            bad,
        )
    )
    return Found(
        main,
        Repair(
            "The state at junction J_i is (i, y, d, h) with h the heading along the window (the "
            "sign of the velocity across R_(i+1)), together with the terminal states exit, "
            "returned and corner",
            rep,
        ),
    )


CHECKS: dict[str, Callable[[], Found]] = {
    "tab:chain_summary#row1": row1,
    "tab:chain_summary#row2": row2,
    "tab:chain_summary#row3": row3,
    "thm:composite": composite,
    "thm:eventual": eventual,
    "tab:chain_summary#row4": row4,
    "tab:chain_summary#row5": row5,
    "def:return": return_map,
    "def:global_state": global_state,
}
