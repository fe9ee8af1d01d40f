"""Section 4.5 (Bouncing within a Circular Pipe): sec:circular/theorem, on the joints engine."""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import z3
from gmpy2 import mpq

from proofs_check.registry import Found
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
                 None, {"runs": runs, "outcomes": outcomes})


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
    rep = proved_if_unsat(
        queries,
        "definition: Z3 QF_NRA",
        "Z3: reflection off either circle of a concentric annulus keeps the "
        "angular momentum about the centre and the tangential component of "
        "the velocity",
    )
    return Found(
        main,
        Repair(
            "In a concentric annular joint, specular reflection off either wall keeps the angular "
            "momentum about the joint's centre (and the velocity's tangential component), so a "
            "robot that enters with nonzero angular momentum advances monotonically through the "
            "joint and never reverses inside it",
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
                    _all_circular_class()),
        ),
    )


CHECKS: dict[str, Callable[[], Found]] = {
    "sec:circular/theorem": circular,
}
