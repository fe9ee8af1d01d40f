"""Pictures of chains with circular joints: SVG arcs for the rounded corners, and a trace
whose bounce points lie on the walls (the reference's own boundary, tests/joints_reference.py).
"""

from __future__ import annotations

import random
import re
import xml.etree.ElementTree as ET
from fractions import Fraction

from gmpy2 import mpq

from solver.answer import answer_json
from solver.engine import EntranceStart, Outcome
from solver.joints import run_joints
from solver.query import parse_query
from tests.budget import examples
from tests.joints_random import random_spec
from tests.joints_reference import boundary, simulate
from tests.reference import Surd

SVG = "{http://www.w3.org/2000/svg}"
SPEC = {"chain": {"lengths": ["6", "4", "5"], "turns": ["right", "left"],
                  "joints": [{"inner_radius": "1/2"}, {"inner_radius": "0"}], "exit": "end"},
        "start": {"y0": "1/3", "slope": "sqrt(2)", "heading": "up"}}


def test_render_draws_an_arc_per_rounded_corner_and_a_dot_per_bounce():
    q = parse_query(SPEC, kind="render")
    root = ET.fromstring(answer_json(q)["svg"])
    (outline,) = root.findall(f"{SVG}path")
    arcs = re.findall(r"A ([0-9.]+) ([0-9.]+) 0 0 ([01])", outline.get("d", ""))
    # radius 1/2: an outer arc (3/2) and an inner one (1/2); radius 0: the outer arc only
    assert len(arcs) == 3
    radii = sorted(float(a[0]) for a in arcs)
    # 1/2, 1 and 3/2, in the picture's scale
    assert abs(radii[1] / radii[0] - 2) < 0.01
    assert abs(radii[2] / radii[0] - 3) < 0.01
    d = run_joints(q.spec.joints, q.spec.start, trace_cap=10_000)
    circles = root.findall(f"{SVG}circle")
    corners = [v for v in q.spec.chain.polygon if tuple(v) not in q.spec.joints.rounded]
    assert len(circles) == len(corners) + d.bounces + 1
    assert f"{d.outcome.value}, {d.bounces} bounces" in "".join(root.itertext())


def test_a_joint_decision_carries_its_trace_on_request():
    body = {**SPEC, "start": {"y0": "1/3", "slope": "3/4"}}
    answer = answer_json(parse_query(body, kind="decide", options={"trace": 3}))
    assert len(answer["trace"]) == 3
    assert "trace" not in answer_json(parse_query(body, kind="decide"))


def _on_wall(p: tuple[float, float], bd) -> bool:
    eps = 1e-9
    for (ax, ay), (bx, by), _label in bd.lines:
        lo_x, hi_x = sorted((float(ax), float(bx)))
        lo_y, hi_y = sorted((float(ay), float(by)))
        if lo_x - eps <= p[0] <= hi_x + eps and lo_y - eps <= p[1] <= hi_y + eps:
            return True
    for (cx, cy), radius, (ax, ay), (bx, by) in bd.arcs:
        dist = ((p[0] - float(cx)) ** 2 + (p[1] - float(cy)) ** 2) ** 0.5
        lo_x, hi_x = sorted((float(ax), float(bx)))
        lo_y, hi_y = sorted((float(ay), float(by)))
        # a quarter arc between tangent points lies in the box they span
        if (abs(dist - float(radius)) < eps and lo_x - eps <= p[0] <= hi_x + eps
                and lo_y - eps <= p[1] <= hi_y + eps):
            return True
    return False


def test_every_traced_bounce_lies_on_a_wall_of_the_reference():
    rng = random.Random(7)
    n, checked = examples(300, fast=15), 0
    while checked < n:
        spec = random_spec(rng)
        if spec is None:
            continue
        jc, y0, slope, heading = spec
        d = run_joints(jc, EntranceStart(mpq(y0.numerator, y0.denominator),
                                         mpq(slope.numerator, slope.denominator), heading),
                       trace_cap=100_000)
        if d.outcome == Outcome.UNDECIDED:
            continue
        checked += 1
        assert d.trace is not None
        assert len(d.trace) == d.bounces, (jc, y0, slope, heading)
        bd = boundary(jc.chain, [None if r is None else Fraction(int(r.numerator),
                                                                 int(r.denominator))
                                 for r in jc.radii])
        for p in d.trace:
            xy = (float(p[0]), float(p[1]))
            assert _on_wall(xy, bd), (jc, y0, slope, heading, xy)
        # and they are the reference's own bounce points, in order
        radii = [None if r is None else Fraction(int(r.numerator), int(r.denominator))
                 for r in jc.radii]
        seen: list = []
        if simulate(jc.chain, radii, y0, slope, heading, points=seen)[0] == "undecided":
            continue
        assert len(seen) == len(d.trace)
        for p, q in zip(d.trace, seen, strict=True):
            for a, b in zip(p, q, strict=True):
                assert _close(a, b), (jc, y0, slope, heading, p, q)


def _close(a, b) -> bool:
    """Two coordinates agree: their difference is within both balls' radii (exact numbers
    have radius 0), and a hair for the float conversion."""
    def mid_rad(x) -> tuple[float, float]:
        if hasattr(x, "mid"):
            return float(x.mid()), float(x.rad())
        if isinstance(x, Surd):             # the reference's a + b sqrt(d)
            return float(x.a) + float(x.b) * float(x.d) ** 0.5, 1e-12
        return float(x), 0.0
    (ma, ra), (mb, rb) = mid_rad(a), mid_rad(b)
    return abs(ma - mb) <= ra + rb + 1e-9
