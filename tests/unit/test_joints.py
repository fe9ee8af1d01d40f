"""Circular joints: the spec field, validation, the annulus crossing, routing (docs/joints.md)."""

from __future__ import annotations

import json
from pathlib import Path

import pytest
from flint import arb
from gmpy2 import mpq

from solver.answer import decision_json
from solver.decide import decide
from solver.engine import EntranceStart, Outcome
from solver.errors import InvalidChain, InvalidStart
from solver.geometry import Chain
from solver.joints import JointChain, JointDecision, annulus, run_joints
from solver.joints.balls import ball
from solver.query import parse_query

DATA = Path(__file__).resolve().parents[1] / "data" / "decide.jsonl"
EXAMPLE = {"chain": {"lengths": ["5", "3"], "turns": ["right"],
                     "joints": [{"inner_radius": "1/2"}], "exit": "end"},
           "start": {"y0": "1/3", "slope": "sqrt(2)", "heading": "up"}}


def test_exported_members():
    import solver.joints

    assert set(solver.joints.__all__) == {"MAX_PREC", "JointChain", "JointDecision",
                                          "joint_decision_json", "parse_joints", "run_joints"}


def _specs(n: int) -> list[dict]:
    out = []
    with DATA.open() as f:
        for line in f:
            obj = json.loads(line)
            spec = obj.get("spec", obj)
            if "chain" in spec and "y0" in spec.get("start", {}):
                out.append(spec)
            if len(out) >= n:
                break
    return out


def test_square_joints_give_the_same_bytes():
    specs = _specs(60)
    assert specs
    for spec in specs:
        plain = json.dumps(decision_json(decide(spec)), sort_keys=True)
        k = len(spec["chain"]["lengths"])
        squared = {**spec, "chain": {**spec["chain"], "joints": ["square"] * (k - 1)}}
        assert json.dumps(decision_json(decide(squared)), sort_keys=True) == plain


def test_worked_example_is_pinned():
    d = decide(EXAMPLE)
    assert isinstance(d, JointDecision)
    assert (d.outcome, d.bounces, d.crossings, d.at_exact) == (Outcome.EXIT, 5, 1, False)
    out = decision_json(d)
    assert out["at"][1] == "-3"          # a ball of radius 0: exact
    assert float(out["at_radius"][0]) < 1e-15


def test_canonical_spec_keeps_the_joints():
    q = parse_query(EXAMPLE, kind="decide")
    assert q.spec.canonical()["chain"]["joints"] == [{"inner_radius": "1/2"}]


@pytest.mark.parametrize(("joints", "field"), [
    ([{"inner_radius": "-1"}], "chain.joints[0].inner_radius"),
    ([{"radius": "1"}], "chain.joints[0]"),
    (["round"], "chain.joints[0]"),
    ("square", "chain.joints"),
    ([{"inner_radius": "5"}], "chain.lengths[0]"),
    (["square", "square"], "chain.joints"),
])
def test_validation_names_the_field(joints, field):
    spec = {**EXAMPLE, "chain": {**EXAMPLE["chain"], "joints": joints}}
    with pytest.raises(InvalidChain) as e:
        parse_query(spec, kind="decide")
    assert e.value.field == field


def test_a_joint_that_reaches_another_segment_is_rejected():
    chain = Chain.build([mpq(x) for x in ("7/2", "13/3", "4", "6", "9")], ["right"] * 4)
    with pytest.raises(InvalidChain) as e:
        JointChain.build(chain, [None, mpq(0), mpq(0), mpq(5)])
    assert e.value.field == "chain.joints[3]"


def test_other_queries_refuse_circular_joints():
    spec = {**EXAMPLE, "start": {"slope": "sqrt(2)"}}
    with pytest.raises(InvalidChain) as e:
        parse_query(spec, kind="partition")
    assert e.value.field == "chain.joints"


def test_a_free_start_in_or_beside_a_joint_is_refused():
    # segment 1's straight part ends at u = 5 - 1 - 1/2; beyond it is the joint
    for point in (["4", "1/2"], ["9/2", "1/10"]):
        spec = {**EXAMPLE, "start": {"point": point, "velocity": ["1", "1"]}}
        with pytest.raises(InvalidStart) as e:
            parse_query(spec, kind="decide")
        assert e.value.field == "start.point"
        assert "circular joint" in e.value.message


def test_a_free_start_crosses_the_joint():
    """From a straight part through the joint: the same answer as the reference's."""
    from fractions import Fraction

    from tests.joints_reference import simulate

    spec = {**EXAMPLE, "start": {"point": ["1", "1/2"], "velocity": ["3", "-1"]}}
    d = decide(spec)
    assert isinstance(d, JointDecision)
    jc = parse_query(spec, kind="decide").spec.joints  # type: ignore[union-attr]
    ref = simulate(jc.chain, [Fraction(1, 2)], Fraction(0), Fraction(1), "up",
                   free=((Fraction(1), Fraction(1, 2)), (Fraction(3), Fraction(-1))))
    assert (d.outcome.value, d.bounces) == ref
    assert d.outcome is Outcome.EXIT


def test_a_periodic_free_orbit_beside_a_joint_is_trapped():
    """Between two square turns, away from the circular joint after them: trapped with
    the period and first bounce point the square chain's engine finds there."""
    chain = {"lengths": ["2", "3", "19/6", "3"], "turns": ["right", "right", "left"],
             "exit": "right"}
    start = {"point": ["7/6", "-3/4"], "velocity": ["-2", "4"]}
    joints = ["square", "square", {"inner_radius": "1/2"}]
    got = decision_json(decide({"chain": {**chain, "joints": joints}, "start": start}))
    square = decision_json(decide({"chain": chain, "start": start}))
    assert got["outcome"] == square["outcome"] == "trapped"
    assert got["period"] == square["period"] == got["bounces"] == 6
    assert got["at"] == square["at"] == ["1", "-5/12"]
    assert got["at_exact"] is True


def test_lengths_carry_the_joint_footprint():
    chain = Chain.build([mpq(3), mpq(3), mpq(2)], ["left", "left"])
    jc = JointChain.build(chain, [mpq(1), mpq(1)])
    assert jc.straight(0) == (0, 1)
    assert jc.straight(1) == (1, 1)
    assert jc.straight(2) == (1, 2)


def test_straight_through_a_joint_is_exact():
    out = annulus.cross(mpq(1), mpq(3, 2), mpq(-1), mpq(1), 64)
    assert (out.bounces, out.exact, out.y) == (0, True, mpq(3, 2))


def test_crossing_keeps_angular_momentum():
    r = mpq(1, 2)
    rho0, vx, vy = mpq(1), mpq(1, 3), mpq(1)
    out = annulus.cross(r, rho0, vx, vy, 128)
    assert out.bounces >= 1
    speed = (arb(1) / 9 + 1).sqrt()
    before = arb(1) * 1 / speed                       # |x * vy - y * vx| / |v| at entry
    y, vxe, vye = (ball(c, 128) for c in (out.y, out.vx, out.vy))
    after = (0 * vye - y * vxe) / (vxe * vxe + vye * vye).sqrt()
    assert (before - after).contains(0)
    assert after > 0


def test_pythagorean_tie_is_decided_exactly():
    chain = Chain.build([mpq(3), mpq(2)], ["right"])
    d = run_joints(JointChain.build(chain, [mpq(0)]), EntranceStart(mpq(1, 3), mpq(3), "down"))
    assert (d.outcome, d.bounces, d.at, d.at_exact) == (Outcome.CORNER, 3, (3, -2), True)


def test_exit_at_an_opening_end_on_the_mouth_is_a_corner():
    chain = Chain.build([mpq(17, 6), mpq(1, 2)], ["right"])
    d = run_joints(JointChain.build(chain, [mpq(1, 2)]),
                   EntranceStart(mpq(11, 12), mpq(2), "down"))
    assert (d.outcome, d.bounces, d.at) == (Outcome.CORNER, 0, (mpq(17, 6), mpq(-1, 2)))


def test_all_circular_chain_exits():
    chain = Chain.build([mpq(4), mpq(5), mpq(4), mpq(5)], ["left", "right", "right"])
    jc = JointChain.build(chain, [mpq(1), mpq(1, 2), mpq(0)])
    for y0 in (mpq(1, 7), mpq(1, 2), mpq(5, 6)):
        for slope in (mpq(1, 5), mpq(1), mpq(7, 2)):
            d = run_joints(jc, EntranceStart(y0, slope, "up"))
            assert d.outcome == Outcome.EXIT


def test_a_circular_chain_can_end_at_a_corner():
    """The paper's theorem says 'always exits'; an exact corner hit at the exit face's end
    (measure zero) is the exception, confirmed by the reference."""
    from fractions import Fraction

    from tests.joints_reference import simulate

    chain = Chain.build([mpq(7, 2), mpq(1)], ["right"])
    d = run_joints(JointChain.build(chain, [mpq(1, 2)]), EntranceStart(mpq(1, 3), mpq(3, 4)))
    assert (d.outcome, d.bounces, d.at, d.at_exact) == (Outcome.CORNER, 3, (mpq(7, 2), -1), True)
    assert simulate(chain, [Fraction(1, 2)], Fraction(1, 3), Fraction(3, 4), "up") == ("corner", 3)
