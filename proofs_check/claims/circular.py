"""Section 4.5 (Bouncing within a Circular Pipe): sec:circular/theorem, on the joints engine."""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import z3
from gmpy2 import mpq

from proofs_check.registry import Found
from proofs_check.toolkit.classes import GRID_JOINTS, grid
from proofs_check.toolkit.replay import pipe_spec, replay
from proofs_check.toolkit.trajectory import point_text, text_of
from proofs_check.toolkit.z3query import proved_if_unsat, query_json
from proofs_check.verdicts import Check, Reading, Repair
from solver.verdicts import Verdict

# -- sec:circular/theorem ---------------------------------------------------------------------


def _circle_queries() -> list[dict[str, Any]]:
    px, py, vx, vy = z3.Reals("px py vx vy")
    pp = px * px + py * py
    k = 2 * (vx * px + vy * py)
    # reflected velocity times |p|^2, to stay polynomial: v' |p|^2 = v |p|^2 - k p
    wx, wy = vx * pp - k * px, vy * pp - k * py
    out = []
    sol = z3.Solver()
    sol.add(pp > 0, px * wy - py * wx != (px * vy - py * vx) * pp)
    out.append(
        query_json(
            "angular momentum",
            sol,
            "QF_NRA",
            "reflection off a circle centred at the origin keeps p x v",
        )
    )
    sol = z3.Solver()
    tx, ty = -py, px
    sol.add(pp > 0, wx * tx + wy * ty != (vx * tx + vy * ty) * pp)
    out.append(
        query_json(
            "tangential component",
            sol,
            "QF_NRA",
            "reflection keeps the velocity's component along the tangent, so the angle "
            "with the tangent is unchanged",
        )
    )
    return out


def _lemma_queries() -> list[dict[str, Any]]:
    """The joint lemma (the repair), for a quarter annulus of any inner radius ``r >= 0``.

    Canonical coordinates of a joint (docs/joints.md, ``solver/joints/annulus.py``): the
    centre is the origin, the annulus is ``r^2 <= x^2 + y^2 <= (r+1)^2`` with ``x, y >= 0``,
    the entry mouth is ``y = 0, r <= x <= r+1`` and the far mouth ``x = 0, r <= y <= r+1``.
    ``L = x vy - y vx`` is the angular momentum about the centre.  Each query asserts the
    negation of one step, so ``unsat`` proves the step for every real ``r >= 0`` (hence for
    every joint of every chain), every point and every velocity:

    1. a reflection off the inner wall (``|p| = r > 0``) or the outer wall
       (``|p| = r + 1``) keeps the sign of ``L`` (the reflected velocity, times ``|p|^2``
       to stay polynomial, is ``v |p|^2 - 2 (v . p) p``);
    2. free flight keeps ``L`` (``(p + t v) x v = p x v``);
    3. ``L > 0`` at the entry mouth for a robot moving in (``vy > 0``, ``x > 0``: the point
       ``x = 0`` exists only for ``r = 0`` and is the centre, a corner), and ``L < 0`` at
       the far mouth for one moving in backwards (``vx > 0``, ``y > 0``);
    4. a robot at the mouth it came in by, moving out through it, has the opposite sign;
    5. with ``L != 0`` the line never meets the centre (the corner of a joint of radius 0).

    With 1-2, ``L`` keeps the sign it had at the mouth (3) for the whole crossing, so by 4
    the robot never leaves by the mouth it entered, and by 5 meets no corner inside.  Its
    polar angle moves monotonically (``d theta / dt = L / |p|^2``, at least
    ``|L| / (r+1)^2`` in size), so it leaves by the other mouth within
    ``(pi/2) (r+1)^2 / |L|``: a circular joint never sends the robot back.
    """
    r, x, y, vx, vy, t = z3.Reals("r x y vx vy t")
    mom = x * vy - y * vx
    pp = x * x + y * y
    k = 2 * (vx * x + vy * y)
    wx, wy = vx * pp - k * x, vy * pp - k * y          # reflected velocity times |p|^2
    reflected = x * wy - y * wx
    out = []

    def negation(name: str, meaning: str, *facts: Any) -> None:
        """``facts``: the hypotheses, then the negated conclusion.  The hypotheses alone
        must be satisfiable (the step is not vacuous), and are checked to be."""
        sol = z3.Solver()
        sol.add(*facts)
        q = query_json(name, sol, "QF_NRA", meaning)
        hyp = z3.Solver()
        hyp.add(*facts[:-1])
        q["hypotheses"] = query_json(f"{name}: hypotheses", hyp, "QF_NRA",
                                     "the hypotheses alone (expected sat)")["status"]
        out.append(q)

    negation("inner wall keeps the sign",
             "a reflection off the inner wall |p| = r > 0 keeps the sign of L = x vy - y vx",
             r > 0, pp == r * r, mom != 0, mom * reflected <= 0)
    negation("outer wall keeps the sign",
             "a reflection off the outer wall |p| = r + 1 (r >= 0) keeps the sign of L",
             r >= 0, pp == (r + 1) * (r + 1), mom != 0, mom * reflected <= 0)
    negation("free flight keeps it", "between bounces L is constant: (p + t v) x v = p x v",
             (x + t * vx) * vy - (y + t * vy) * vx != mom)
    negation("nonzero at the entry mouth",
             "entering by y = 0, r <= x <= r + 1, x > 0, with vy > 0: L > 0",
             r >= 0, y == 0, x >= r, x <= r + 1, x > 0, vy > 0, mom <= 0)
    negation("nonzero at the far mouth",
             "entering backwards by x = 0, r <= y <= r + 1, y > 0, with vx > 0: L < 0",
             r >= 0, x == 0, y >= r, y <= r + 1, y > 0, vx > 0, mom >= 0)
    negation("not out by the entry mouth",
             "with L > 0 a robot on the entry mouth (y = 0, x > 0) cannot move out (vy < 0)",
             y == 0, x > 0, vy < 0, mom > 0)
    negation("not out by the far mouth",
             "with L < 0 a robot on the far mouth (x = 0, y > 0) cannot move out (vx < 0)",
             x == 0, y > 0, vx < 0, mom < 0)
    negation("the line avoids the centre",
             "with L != 0 the robot's line never passes through the centre",
             mom != 0, x + t * vx == 0, y + t * vy == 0)
    return out


def lemma_smtlib() -> str:
    """The lemma's SMT-LIB, one query after another (``docs/claims/`` keeps a copy)."""
    parts = [f"; --- {q['query']}: {q['meaning']} (expected: unsat)\n{q['smtlib']}"
             for q in _lemma_queries()]
    return "\n".join(parts)


def _circle_instance() -> dict[str, Any]:
    """The proof's 'strictly larger angle with the tangent', at a rational point of a circle."""
    p = (mpq(3, 5), mpq(4, 5))
    v = (mpq(-1), mpq(-1, 2))  # incoming, towards the inner wall
    k = 2 * (v[0] * p[0] + v[1] * p[1]) / (p[0] ** 2 + p[1] ** 2)
    w = (v[0] - k * p[0], v[1] - k * p[1])
    t = (-p[1], p[0])

    def cos2(a: tuple[mpq, mpq]) -> mpq:
        dot = a[0] * t[0] + a[1] * t[1]
        return dot * dot / ((a[0] ** 2 + a[1] ** 2) * (t[0] ** 2 + t[1] ** 2))

    return {
        "point": point_text(p),
        "incoming": point_text(v),
        "reflected": point_text(w),
        "cos2_angle_with_tangent": [text_of(cos2(v)), text_of(cos2(w))],
        "equal": cos2(v) == cos2(w),
        "why": "the reflected ray makes the same angle with the tangent as the incident ray, "
        "not a strictly larger one",
    }


def _all_circular_class() -> Check:
    """The joints engine over a finite class of all-circular chains: exit or corner only."""
    import itertools

    from solver.engine import EntranceStart, Outcome
    from solver.geometry import Chain
    from solver.joints import JointChain, run_joints

    radii = (mpq(0), mpq(1, 2), mpq(1))
    slopes = (mpq(1, 3), mpq(1), mpq(5, 2))
    heights = (mpq(1, 5), mpq(3, 4))
    runs, outcomes, bad = 0, {"exit": 0, "corner": 0}, None
    for k in (2, 3):
        for turns in itertools.product(("left", "right"), repeat=k - 1):
            for rs in itertools.product(radii, repeat=k - 1):
                lengths = [(rs[i - 1] if i else 0) + (rs[i] + 1 if i < k - 1 else 0)
                           + mpq(3, 2) for i in range(k)]
                jc = JointChain.build(Chain.build(lengths, list(turns)), list(rs))
                for s, y0, heading in itertools.product(slopes, heights, ("up", "down")):
                    d = run_joints(jc, EntranceStart(y0, s, heading))
                    runs += 1
                    if d.outcome in (Outcome.EXIT, Outcome.CORNER):
                        outcomes[d.outcome.value] += 1
                    elif bad is None:
                        bad = {"lengths": [text_of(x) for x in lengths], "turns": list(turns),
                               "radii": [text_of(r) for r in rs], "y0": text_of(y0),
                               "slope": text_of(s), "outcome": d.outcome.value}
    what = ("all-circular chains (k <= 3, radii 0, 1/2, 1, straight parts 3/2, exit end) "
            "x slopes 1/3, 1, 5/2 x y0 1/5, 3/4 x both headings")
    if bad is not None:
        return Check(Verdict.REFUTED, "engine-search: the circular-joint engine", "a start "
                     "neither exits nor stops at a corner", bad)
    return Check(Verdict.CHECKED, "engine-exhaustive: the circular-joint engine (certified)",
                 f"checked over the class {what}: {runs} runs, every one exits or stops at a "
                 f"corner ({outcomes['exit']} exit, {outcomes['corner']} corner)",
                 None, {"runs": runs, "outcomes": outcomes, "grid": grid(slopes, GRID_JOINTS)})


def circular() -> Found:
    queries = _circle_queries()
    inst = _circle_instance()
    # circular joints are in the model now (docs/joints.md): the joints engine decides
    # with certified ball arithmetic, and finds a start that stops at the exit face's end
    spec = pipe_spec([mpq(7, 2), mpq(1)], ["right"], "end", mpq(1, 3), mpq(3, 4))
    spec["chain"]["joints"] = [{"inner_radius": "1/2"}]
    corner = replay(spec, expect={"corner"})
    main = Check(
        Verdict.REFUTED,
        "engine-search: the circular-joint engine (solver/joints)",
        "with one circular joint of inner radius 1/2 the robot meets the end (7/2, -1) of "
        "the exit face exactly and stops there (corner), so it does not 'definitely exit'; "
        "the joint itself never sends it back (the repair), and such starts are isolated",
        {k: corner[k] for k in ("spec", "outcome", "bounces", "at")},
        {"proof_step": inst},
    )
    step = (
        Check(
            Verdict.REFUTED,
            "definition: exact rational reflection",
            "the proof's 'strictly larger angle with the tangent' fails: the angles are "
            "equal (Z3 proves it for every reflection)",
            inst,
            {"z3": [q for q in queries if q["query"] == "tangential component"]},
        )
        if inst["equal"]
        else Check(Verdict.UNKNOWN, "definition", "the instance's angles differ")
    )
    case7 = replay(pipe_spec([mpq(5)], [], "right", mpq(1, 2), mpq(9, 2)))
    window = Check(
        Verdict.UNKNOWN,
        "definition: outside SPEC's model",
        "with a side-window exit the last straight pipe is an End Block that can "
        f"send the robot back (SPEC run: {case7['outcome']}); whether some circular "
        "joint feeds such a start is not computable here",
        None,
        {"last_pipe_alone": {k: case7[k] for k in ("spec", "outcome", "bounces", "at")}},
    )
    engine = _all_circular_class()
    lemma = _lemma_queries()
    rep = proved_if_unsat(
        [*lemma, *queries],
        "definition: Z3 QF_NRA",
        "Z3 proves the joint lemma for a symbolic inner radius r >= 0, so for every joint "
        "of every chain: the angular momentum about the centre is nonzero at either mouth, "
        "keeps its sign in free flight and through every reflection off either wall, and "
        "would have the opposite sign for a robot leaving by the mouth it entered; its line "
        "avoids the centre.  The polar angle then moves monotonically, so the robot leaves "
        "by the other mouth in finite time (each step's hypotheses are satisfiable: none is "
        "vacuous).  In the straight pipes a reflection flips only the across component, "
        "so from the entrance the robot only moves forward and reaches the "
        "exit face, where it exits or meets one of its ends.  Second route: the engine's "
        "class check (no start there is returned or trapped)",
        {"artifacts": [{"name": "sec-circular-theorem-lemma.smt2",
                        "what": "the joint lemma's SMT-LIB (each query expected unsat)",
                        "text": lemma_smtlib()}]},
        agree=engine.verdict is Verdict.CHECKED and all(q["hypotheses"] == "sat"
                                                         for q in lemma),
    )
    return Found(
        main,
        Repair(
            "With every turn a circular joint (any inner radii r >= 0 that the lengths carry) "
            "and the exit at the end face, every start from the entrance exits or stops at a "
            "corner: an end of the exit face, or the centre of a joint of radius 0 (finitely "
            "many heights per slope).  The reason is the joint lemma: a circular joint never "
            "sends the robot back, since the angular momentum about its centre is nonzero at "
            "the mouth and keeps its sign through every reflection off either wall",
            rep,
        ),
        (
            Reading(
                "proof step: after every reflection the ray makes a strictly larger angle "
                "with the tangent",
                step,
            ),
            Reading("terminal exit = side window of the last unit with a closed end face", window),
            Reading("corners ignored: every start from the entrance exits or stops at a corner",
                    engine),
        ),
    )


CHECKS: dict[str, Callable[[], Found]] = {
    "sec:circular/theorem": circular,
}
