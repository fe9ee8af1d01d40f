"""Networks: the model's validation, the slab decomposition, hand-checked trajectories,
and chains built as networks against the chain engine on every case of decide.jsonl."""

from __future__ import annotations

import json
from pathlib import Path

import pytest
import sympy
from gmpy2 import mpq, mpz

from solver.engine import EntranceStart, FreeStart, Outcome, run
from solver.errors import InvalidInput
from solver.geometry import Chain
from solver.networks import Network, OpeningStart, run_network
from solver.networks.cells import decompose
from solver.networks.constructors import (
    chain_start,
    cross,
    from_chain,
    ring,
    t_junction,
    variable_width_chain,
)
from solver.numbers.exact import from_sympy
from solver.query import parse_query
from tests.chains import WORKED
from tests.networks_random import reference_start
from tests.networks_reference import Table, simulate

CASES = [json.loads(line) for line in
         (Path(__file__).parent.parent / "data" / "decide.jsonl").read_text().splitlines()]
Q = mpq


def _chain_case(spec):
    query = parse_query(spec, kind="decide")
    return query.spec.chain, query.spec.start


@pytest.mark.parametrize("n", range(len(CASES)))
def test_every_chain_of_decide_jsonl_as_a_network(n):
    """Outcome, bounces and the exact final point are the chain engine's (and the file's)."""
    chain, start = _chain_case(CASES[n]["spec"])
    want = run(chain, start)
    got = run_network(from_chain(chain), chain_start(start))
    assert (got.outcome, got.bounces, got.at) == (want.outcome, want.bounces, want.at)
    assert got.outcome.value == CASES[n]["expect"]["outcome"]
    assert got.bounces == CASES[n]["expect"]["bounces"]
    assert got.opening == {"exit": "exit", "returned": "entrance", "corner": None}[
        got.outcome.value]


@pytest.mark.parametrize("case", WORKED, ids=lambda c: f"{c[0]}-{c[3]}-{c[4]}")
def test_worked_cases_of_the_model(case):
    lengths, turns, exit_, y0, slope, heading, outcome, bounces, _at = case
    spec = {"chain": {"lengths": lengths, "turns": turns, "exit": exit_},
            "start": {"y0": y0, "slope": slope, "heading": heading}}
    chain, start = _chain_case(spec)
    got = run_network(from_chain(chain), chain_start(start))
    assert (got.outcome.value, got.bounces) == (outcome, bounces)


def test_a_long_straight_pipe_costs_one_fold():
    chain = Chain.build([Q(10) ** 30 + Q(1, 3)], [], "end")
    start = EntranceStart(Q(1, 3), Q(3, 7), "up")
    got = run_network(from_chain(chain), chain_start(start))
    assert (got.outcome, got.bounces, got.at) == (run(chain, start).outcome,
                                                 run(chain, start).bounces, run(chain, start).at)
    assert got.crossings == 0


def test_t_junction_through_and_down():
    t = t_junction(5, 2, at=2)
    through = run_network(t, OpeningStart("west", Q(1, 2), Q(1), "up"))
    assert (through.outcome, through.opening, through.bounces, through.at) == (
        Outcome.EXIT, "east", 5, (5, Q(1, 2)))
    down = run_network(t, OpeningStart("west", Q(1, 2), Q(1), "down"))
    # (1/2, 0), (3/2, 1), into the stem at (5/2, 0), then (3, -1/2), (2, -3/2)
    assert (down.outcome, down.opening, down.bounces, down.at) == (
        Outcome.EXIT, "south", 4, (Q(5, 2), -2))
    assert down.crossings == 1


def test_returned_names_the_opening_it_came_in_by():
    """A ring's only port: the robot comes back out of it (and the reference agrees)."""
    r = ring(4, 4, ports=[("in", "south", 1, 1)])
    start = OpeningStart("in", Q(1, 2), Q(1, 2), "up")
    got = run_network(r, start)
    assert (got.outcome, got.opening, got.at) == (Outcome.RETURNED, "in", (Q(3, 2), 0))
    table = Table(r.rectangles, [(o.name, o.a, o.b) for o in r.openings])
    want = simulate(table, *reference_start(r, start))
    assert (want.outcome, want.opening, want.bounces) == ("exit", "in", got.bounces)
    assert got.itinerary[0] == got.itinerary[-1]


def test_a_free_orbit_around_a_ring_is_trapped():
    """Twelve bounces around the hole of a closed 4 x 4 ring, back at (1, 0)."""
    r = ring(4, 4)
    got = run_network(r, FreeStart((Q(1, 2), Q(1, 2)), (Q(1), Q(-1))))
    assert (got.outcome, got.period, got.bounces, got.at) == (Outcome.TRAPPED, 12, 12, (1, 0))


def test_integer_velocities_stay_exact():
    """gmpy2's mpz / mpz is a float (mpfr): a free start turns integers into rationals, so
    integer velocities give the same answer as rational ones, with an exact slope."""
    r = ring(4, 4)
    with_ints = FreeStart((Q(1, 2), Q(1, 3)), (mpz(3), mpz(-7)))
    assert type(with_ints.slope) is type(Q(3, 7))
    assert with_ints.slope == Q(3, 7)
    assert run_network(r, with_ints) == run_network(r, FreeStart((Q(1, 2), Q(1, 3)),
                                                                 (Q(3), Q(-7))))


def test_ring_cells():
    """A ring is four slabs: the bottom, the two sides of the hole, the top."""
    assert len(decompose(ring(4, 4, ports=[("in", "south", 1, 1)]))) == 4
    assert len(decompose(from_chain(Chain.build([Q(7)], [])))) == 1


def test_an_irrational_slope_exits_a_ring_or_names_its_budget():
    """From (5/3, 0) at slope sqrt(2): up the west side of the hole, out at the top port."""
    sqrt2, _ = from_sympy(sympy.sqrt(2))
    r = ring(5, 4, ports=[("in", "south", 1, 1), ("out", "north", 3, 1)])
    start = OpeningStart("in", Q(1, 3), sqrt2, "up")
    got = run_network(r, start)
    assert (got.outcome, got.opening, got.bounces) == (Outcome.EXIT, "out", 5)
    assert got.at == (4 * sqrt2 - Q(5, 3), 4)
    stopped = run_network(r, start, budget=2)
    assert stopped.outcome is Outcome.UNDECIDED
    assert stopped.budget == {"events": 2}
    assert stopped.at is None


def test_cross_and_variable_width_chain_build():
    c = cross(2, 3, 4, 5, width=Q(3, 2))
    assert {o.name for o in c.openings} == {"east", "north", "west", "south"}
    v = variable_width_chain([3, 4, 2], [1, 2, Q(1, 2)], ["left", "right"])
    assert [o.name for o in v.openings] == ["entrance", "exit"]
    unit = variable_width_chain([5, 3], [1, 1], ["right"])
    assert unit.rectangles == from_chain(Chain.build([Q(5), Q(3)], ["right"])).rectangles


@pytest.mark.parametrize(("build", "field"), [
    (lambda: Network.build([]), "network.rectangles"),
    (lambda: Network.build([(0, 0, 1, 1)] * 5001), "network.rectangles"),
    (lambda: Network.build([(0, 0, 1, 1)], [("a", (0, 0), (0, 1))] * 1001),
     "network.openings"),
    (lambda: Network.build([(0, 0, 0, 1)]), "network.rectangles[0]"),
    (lambda: Network.build([(0, 0, 1, 1), (1, 0, 2)]), "network.rectangles[1]"),
    (lambda: Network.build([(0, 0, 2, 1)], [("a", (1, 0), (1, 1))]), "network.openings[0]"),
    (lambda: Network.build([(0, 0, 2, 1)], [("a", (0, 0), (1, 1))]), "network.openings[0]"),
    (lambda: Network.build([(0, 0, 2, 1)], [("", (0, 0), (0, 1))]), "network.openings[0].name"),
    (lambda: Network.build([(0, 0, 2, 1)], [("a", (0, 0), (0, 1)), ("a", (2, 0), (2, 1))]),
     "network.openings[1].name"),
    (lambda: Network.build([(0, 0, 2, 1)], [("a", (0, 0), (1, 0)), ("b", (1, 0), (2, 0)),
                                            ("c", (Q(1, 2), 0), (Q(3, 2), 0))]),
     "network.openings[2]"),
    # an opening across a corner: the bottom of an L
    (lambda: Network.build([(0, 0, 2, 1), (0, 1, 1, 2)], [("a", (1, 1), (2, 1)),
                                                          ("b", (0, 1), (0, 2))]), None),
    (lambda: Network.build([(0, 0, 2, 1), (0, 1, 1, 2)], [("a", (0, 1), (2, 1))]),
     "network.openings[0]"),
    (lambda: t_junction(3, 1, at=Q(5, 2)), "network.t_junction.at"),
    (lambda: ring(2, 4), "network.ring.thickness"),
    (lambda: ring(4, 4, ports=[("p", "up", 0, 1)]), "network.ring.ports[0].side"),
    (lambda: variable_width_chain([1, 3], [1, 2], ["left"]), "network.lengths[0]"),
    (lambda: variable_width_chain([3, 3], [1, 1], ["up"]), "network.turns[0]"),
    (lambda: variable_width_chain([3, 3, 3, 3, 3], [1, 1, 1, 1, 1],
                                  ["left", "left", "left", "left"]), "network.lengths"),
])
def test_validation_names_the_field(build, field):
    if field is None:
        build()
        return
    with pytest.raises(InvalidInput) as err:
        build()
    assert err.value.field == field


def test_start_errors_name_the_field():
    t = t_junction(5, 2)
    with pytest.raises(InvalidInput) as err:
        run_network(t, OpeningStart("north", Q(1, 2), Q(1)))
    assert err.value.field == "start.opening"
    with pytest.raises(InvalidInput) as err:
        run_network(t, OpeningStart("west", Q(1), Q(1)))
    assert err.value.field == "start.offset"
    with pytest.raises(InvalidInput) as err:
        run_network(t, FreeStart((Q(1), Q(-1)), (Q(1), Q(1))))
    assert err.value.field == "start.point"
