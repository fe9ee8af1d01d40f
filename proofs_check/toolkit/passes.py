"""One forward pass through a chain segment's End Block, exactly, and the checks built on it."""

from __future__ import annotations

import math
from collections import Counter
from dataclasses import dataclass
from functools import lru_cache
from typing import Any

from gmpy2 import mpq

from proofs_check.toolkit.classes import chains, klass, rel_slope, slope, texts
from proofs_check.toolkit.endblock import check_implies
from proofs_check.toolkit.pieces import replayed
from proofs_check.toolkit.trajectory import crossings, full_path, single_pass
from proofs_check.verdicts import Check
from solver.geometry import Chain, side_of
from solver.numbers.exact import to_text
from solver.verdicts import Verdict

# -- one forward pass through an End Block -----------------------------------------------


def rem(a: mpq, b: mpq) -> mpq:
    """The paper's Rem(a, b) = a - b floor(a / b)."""
    return a - b * math.floor(a / b)


def fold(z: mpq) -> mpq:
    """``1 - |(z mod 2) - 1|``: the unfolded across coordinate folded into [0, 1]."""
    return 1 - abs(rem(z, mpq(2)) - 1)


@dataclass(frozen=True)
class Pass:
    """A forward exit from an End Block: Table 1's case, the window offset, the direction.

    ``off`` is the crossing's distance from the junction's start ``u = L - 1`` (also its
    distance from the reflex corner); ``sigma`` is the along-direction when it crosses.
    """

    case: str
    off: mpq
    sigma: int


def end_block(
    length: mpq, r: mpq, w: mpq, tau: int, open_side: int, *, junction: bool
) -> Pass | None:
    """The forward pass through the last unit square of a segment, entered at ``(0, w)``.

    Computed from SPEC's geometry (nothing from the paper's conditions): ``None`` when the
    robot misses the window (goes back) or touches a corner.  In the frame mirrored so
    that the window is on ``w = 0``: ``eps_B = Rem(l0 + y r, 2r)`` heading away from it,
    ``Rem(l0 - y r, 2r)`` heading toward it, with ``l0 = L - 1``.  A junction's far end
    ``(L, o)`` lies on a straight wall, so reaching it reflects the robot into the next
    segment; for a side exit it is a corner.
    """
    y, up = (w, tau > 0) if open_side == 0 else (1 - w, tau < 0)
    l0 = length - 1
    e = rem(l0 + y * r if up else l0 - y * r, 2 * r)
    if e == 0:
        return None  # the reflex corner (l0, o)
    if e < r:  # bottom entry
        if r >= 1 + e:
            return None  # (L, 1) or the side first: miss
        down = 2 * r - e  # top, then down to the window line
        if down < 1:
            return Pass("1", down, 1)
        if down == 1:
            return Pass("1/2", mpq(1), -1) if junction else None
        off = 2 + e - 2 * r
        return Pass("2", off, -1) if off > 0 else None
    t = e - r  # top entry, eps_T = eps_B - s
    down = r - t
    if down < 1:
        return Pass("9", down, 1)
    if down == 1:
        return Pass("9/8", mpq(1), -1) if junction else None
    off = 2 + t - r
    return Pass("8", off, -1) if off > 0 else None


@dataclass(frozen=True)
class FirstPass:
    """The first pass predicted from :func:`end_block`: entry states and the passes.

    ``entries[i]`` is ``(w, tau)`` at R_(i+1)'s start; ``failed`` is the 1-based segment
    whose End Block (or exit face) is not left forward, or None for a single pass.
    """

    entries: tuple[tuple[mpq, int], ...]
    passes: tuple[Pass, ...]
    failed: int | None


def first_pass(chain: Chain, y0: mpq, s: mpq, heading: str = "up") -> FirstPass:
    """Follow the repaired propagation map segment by segment (rational slope)."""
    w, tau = mpq(y0), 1 if heading == "up" else -1
    entries: list[tuple[Any, int]] = [(w, tau)]
    passes: list[Any] = []
    k = chain.k
    for i in range(1, k + 1):
        r, length = rel_slope(s, i), chain.lengths[i - 1]
        if i == k and chain.exit == "end":
            z = w + length / r if tau > 0 else w - length / r
            ok = z != math.floor(z)  # not an end of the exit face
            return FirstPass(tuple(entries), tuple(passes), None if ok else i)
        side = side_of(chain.turns[i - 1]) if i < k else side_of(chain.exit)
        p = end_block(length, r, w, tau, side, junction=i < k)
        if p is None:
            return FirstPass(tuple(entries), tuple(passes), i)
        passes.append(p)
        if i == k:
            return FirstPass(tuple(entries), tuple(passes), None)
        if chain.turns[i - 1] == "right":
            w, tau = p.off, p.sigma
        else:
            w, tau = 1 - p.off, -p.sigma
        entries.append((w, tau))
    raise AssertionError("unreachable")  # pragma: no cover


# == Z3 and symbolic lemmas shared by several claims ====================================


@lru_cache(maxsize=None)
def eb_never_misses(premise: str) -> Check:
    """Z3 over every End Block path: with relative slope ``= 1`` or ``<= 1`` it never misses."""
    cond = {"=1": lambda eb: eb.s == 1, "<=1": lambda eb: eb.s <= 1}[premise]
    return check_implies(cond, lambda p: p.end in ("exit", "corner"))


# == the End Block pass in a chain: first-pass verification ===========================

FP_CLASSES = (
    (
        (1, 2),
        (mpq(2), mpq(5, 2), mpq(3)),
        ("1/2", "2/3", "3/2", "2", "3"),
        (mpq(1, 3), mpq(1, 2), mpq(3, 4)),
        ("up", "down"),
    ),
    ((3,), (mpq(2), mpq(5, 2)), ("1/2", "3/2", "3"), (mpq(1, 3), mpq(1, 2), mpq(3, 4)), ("up",)),
)


def fp_class_text() -> str:
    return "; ".join(
        klass(ks, vals, slopes, heights=f"y0 in {texts(ys)}, heading {'/'.join(hs)}")
        for ks, vals, slopes, ys, hs in FP_CLASSES
    )


@lru_cache(maxsize=None)
def first_pass_verification() -> dict[str, Any]:
    """The corrected End Block pass (:func:`first_pass`) against the engine, case by case."""
    runs = compared = 0
    mism: list[tuple[Any, ...]] = []
    sp_mism: list[tuple[Any, ...]] = []
    cases: Counter[str] = Counter()
    for ks, vals, slopes, ys, hs in FP_CLASSES:
        for c in chains(ks, vals):
            for text in slopes:
                s = slope(text)
                for y0 in ys:
                    for h in hs:
                        run_ = full_path(c, y0, s.value, h)
                        d = run_.decision
                        cr = crossings(run_)
                        fp = first_pass(c, y0, s.value, h)
                        runs += 1
                        cases.update(p.case for p in fp.passes)
                        forward = 0
                        while (
                            forward < len(cr)
                            and cr[forward].forward
                            and cr[forward].junction == forward + 1
                        ):
                            forward += 1
                        predicted = len(fp.entries) - 1
                        for j in range(1, predicted + 1):
                            compared += 1
                            got = (cr[j - 1].y, cr[j - 1].heading) if j <= forward else None
                            if got != fp.entries[j]:
                                w, tau = fp.entries[j]
                                mism.append(
                                    (
                                        c,
                                        s,
                                        y0,
                                        h,
                                        {
                                            "junction": j,
                                            "predicted": [to_text(w), tau],
                                            "engine": None
                                            if got is None
                                            else [to_text(got[0]), got[1]],
                                        },
                                    )
                                )
                        if fp.failed is not None and fp.failed < c.k and forward >= fp.failed:
                            mism.append((c, s, y0, h, {"predicted_no_pass_at": fp.failed}))
                        if single_pass(d.outcome.value, d.itinerary, c.k) != (fp.failed is None):
                            sp_mism.append((c, s, y0, h, {"predicted_failure_at": fp.failed}))
    return {
        "class": fp_class_text(),
        "runs": runs,
        "compared": compared,
        "mismatches": mism,
        "single_pass_mismatches": sp_mism,
        "cases": dict(cases),
    }


def fp_check(what: str, key: str) -> Check:
    v = first_pass_verification()
    ev = {
        "class": v["class"],
        "runs": v["runs"],
        "crossings_compared": v["compared"],
        "end_block_cases_seen": v["cases"],
    }
    if v[key]:
        c, s, y0, h, detail = v[key][0]
        return Check(
            Verdict.REFUTED,
            "engine-exhaustive",
            f"{len(v[key])} cases disagree",
            replayed(c, s, y0, h, **detail),
            ev,
        )
    return Check(
        Verdict.PROVED,
        "engine-exhaustive",
        f"checked over the finite class ({v['class']}): {what} in all {v['runs']} runs "
        f"({v['compared']} junction crossings compared exactly)",
        None,
        ev,
    )
