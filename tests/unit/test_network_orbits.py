"""The complete orbit search of a network (solver/networks/orbits.py, docs/networks.md
"Orbits"): its orbits replay in the brute-force reference, every trapped free start drawn
at random has a period the search found, and bad input names its field."""

from __future__ import annotations

import random
from fractions import Fraction

import pytest
from gmpy2 import mpq

from solver.engine import FreeStart, Outcome
from solver.errors import PipeError
from solver.networks import run_network
from solver.networks.constructors import ring, t_junction
from solver.networks.orbits import candidates, network_orbits
from solver.query import parse_query
from solver.verdicts import Verdict
from tests.budget import FAST
from tests.networks_random import draw
from tests.networks_reference import Table, simulate

RING = {"ring": {"width": "5", "height": "4", "thickness": "1",
                 "ports": [{"name": "in", "side": "south", "offset": "1", "size": "1"}]}}


def _search(net, slope, period=64, budget=100_000):
    return network_orbits(net, mpq(slope), period, budget=budget, spec_json=net.as_json())


def test_a_ring_has_trapped_orbits_that_replay_in_the_reference():
    net = ring(mpq(5), mpq(4), ports=[("in", "south", mpq(1), mpq(1))])
    got = _search(net, "3/2")
    assert got.verdict is Verdict.REFUTED
    assert got.complete
    assert got.periods == (16, 18)
    table = Table(net.rectangles, [(o.name, o.a, o.b) for o in net.openings])
    for orbit in got.orbits:
        point = tuple(Fraction(c) for c in orbit["point"])
        velocity = tuple(Fraction(c) for c in orbit["velocity"])
        want = simulate(table, point, velocity, free=True)
        assert (want.outcome, want.period) == ("trapped", orbit["period"]), orbit
    assert got.as_json()["orbit"] == got.orbits[0]
    assert got.orbits[0]["period"] == 16


def test_the_period_bound_and_the_budget():
    net = ring(mpq(5), mpq(4), ports=[("in", "south", mpq(1), mpq(1))])
    below = _search(net, "3/2", period=15)
    assert below.verdict is Verdict.PROVED
    assert below.orbits == ()
    assert below.periods == (16, 18)   # found, above the bound
    short = _search(net, "1", budget=2)
    assert short.verdict in (Verdict.UNKNOWN, Verdict.REFUTED)
    assert not short.complete
    assert short.runs == 2


def test_a_t_junction_traps_nothing():
    net = t_junction(mpq(5), mpq(2), at=mpq(2))
    for slope in ("1", "3/2", "2/5"):
        got = _search(net, slope)
        assert got.verdict is Verdict.PROVED
        assert got.runs == len(candidates(net, mpq(slope)))


# seed 0: 15 networks in make test, the first 4 under make test-fast (the 4th traps)
@pytest.mark.parametrize(("seed", "draws"), [
    (0, 4 if FAST else 15), pytest.param(1, 80, marks=pytest.mark.slow),
    pytest.param(2, 80, marks=pytest.mark.slow)])
def test_every_trapped_random_start_has_a_period_the_search_found(seed, draws):
    """Free starts drawn at random (not on the candidates' lattice): when the engine
    answers trapped, the search over the candidates found that period."""
    rng = random.Random(seed)
    trapped = 0
    for _ in range(draws):
        _, net, _ = draw(rng)
        slope = mpq(rng.randint(1, 4), rng.randint(1, 3))
        got = _search(net, slope)
        assert got.complete
        for _ in range(5):
            x0, y0, x1, y1 = rng.choice(net.rectangles)
            point = (x0 + (x1 - x0) * mpq(rng.randint(1, 96), 97),
                     y0 + (y1 - y0) * mpq(rng.randint(1, 96), 97))
            if not net.contains_interior(*point):
                continue
            sx, sy = rng.choice((1, -1)), rng.choice((1, -1))
            d = run_network(net, FreeStart(point, (sx * slope, mpq(sy))))
            if d.outcome is Outcome.TRAPPED:
                trapped += 1
                assert d.period in got.periods, (net.as_json(), slope, point)
    assert trapped > 0


@pytest.mark.parametrize(("body", "field"), [
    ({"spec": {"network": RING, "start": {"slope": "sqrt(2)"}}, "period": 4},
     "spec.start.slope"),
    ({"spec": {"network": RING, "start": {"slope": "-1"}}, "period": 4}, "spec.start.slope"),
    ({"spec": {"network": RING, "start": {"slope": "1", "heading": "up"}}, "period": 4},
     "spec.start.heading"),
    ({"spec": {"network": RING, "start": {"slope": "1"}}, "period": 0}, "period"),
    ({"spec": {"network": RING, "start": {"slope": "1"}}, "period": 4, "budget": 0}, "budget"),
    ({"spec": {"network": RING}, "period": 4}, "spec.start"),
])
def test_bad_orbit_queries_name_the_field(body, field):
    with pytest.raises(PipeError) as info:
        parse_query(body, kind="network_orbits")
    assert info.value.field == field


def _decide(network, point, velocity):
    from solver.answer import answer_json

    return answer_json(parse_query({"network": network, "start": {"point": point,
                                                                   "velocity": velocity}},
                                   kind="network", options={"budget": 2000}))


SEALED_OFF = {"rectangles": [["0", "0", "2", "1"], ["5", "0", "6", "1"]],
              "openings": [{"name": "w", "from": ["0", "0"], "to": ["0", "1"]}]}


def test_an_irrational_free_start_with_no_reachable_opening_is_trapped_by_proof():
    sealed = _decide({"ring": {"width": "6", "height": "5"}}, ["1/4", "1/4"], ["sqrt(2)", 1])
    assert sealed["outcome"] == "trapped"
    assert sealed["periodic"] is False
    assert "period" not in sealed
    assert "no opening" in sealed["proof"]
    # the component of the start decides, not the network: the far piece has an opening
    far = _decide(SEALED_OFF, ["11/2", "1/2"], ["sqrt(3)", 1])
    assert far["outcome"] == "trapped"
    assert far["periodic"] is False
    near = _decide(SEALED_OFF, ["1/2", "1/2"], ["sqrt(3)", 1])
    assert (near["outcome"], near["opening"]) == ("exit", "w")
    # with a port the same start leaves; at a rational slope the ring's orbit is periodic
    port = {"ring": {"width": "6", "height": "5", "ports": [
        {"name": "in", "side": "south", "offset": "1", "size": "1"}]}}
    assert _decide(port, ["1/4", "1/4"], ["sqrt(2)", 1])["outcome"] == "exit"
    periodic = _decide({"ring": {"width": "6", "height": "5"}}, ["1/4", "1/4"], [3, 2])
    assert periodic["outcome"] == "trapped"
    assert "proof" not in periodic
    assert periodic["period"] > 0


def test_the_sealed_argument_needs_an_irrational_slope():
    """:func:`sealed_trap` proves nothing at a rational slope (there the orbit is
    periodic and the engine finds its period)."""
    from solver.networks.constructors import ring as make_ring
    from solver.networks.engine import sealed_trap
    from solver.numbers.exact import as_number, from_sympy
    from solver.numbers.parse import parse_algebraic

    net = make_ring(mpq(6), mpq(5))
    a, field = from_sympy(parse_algebraic("sqrt(2)", field="a"), where="a")
    cells = net.cells
    assert sealed_trap(cells, 0, as_number(mpq(1, 4), field), as_number(mpq(1, 4), field),
                       a) is not None
    assert sealed_trap(cells, 0, mpq(1, 4), mpq(1, 4), mpq(3, 2)) is None


@pytest.mark.parametrize("line", [27, 60])
def test_a_chains_orbits_replay_in_the_chain_engine(line):
    """Chains of tests/data/decide.jsonl built as networks: every orbit the search reports
    is trapped with the same period in the chain engine, which shares no code with the
    network engine's walk."""
    import json
    from pathlib import Path

    from solver.engine import run
    from solver.networks.constructors import from_chain
    from solver.spec import parse_chain

    text = (Path(__file__).parent.parent / "data" / "decide.jsonl").read_text()
    spec = json.loads(text.splitlines()[line])["spec"]
    chain = parse_chain(spec["chain"])
    got = _search(from_chain(chain), spec["start"]["slope"])
    assert got.verdict is Verdict.REFUTED
    for orbit in got.orbits:
        start = FreeStart(tuple(mpq(c) for c in orbit["point"]),
                          tuple(mpq(c) for c in orbit["velocity"]))
        d = run(chain, start)
        assert (d.outcome, d.period) == (Outcome.TRAPPED, orbit["period"]), orbit
