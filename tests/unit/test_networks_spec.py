"""The network spec (solver/networks/spec.py) through parse_query and ``pipechain decide``."""

from __future__ import annotations

import io
import json

import pytest

from cli.main import main
from solver.answer import answer_json
from solver.errors import InvalidInput
from solver.query import NetworkDecideQuery, parse_query

T_DOWN = {"network": {"t_junction": {"bar": "5", "stem": "2", "at": "2"}},
          "start": {"opening": "west", "offset": "1/2", "slope": "1", "heading": "down"}}
CHAIN = {"network": {"chain": {"lengths": ["5", "3"], "turns": ["right"]}},
         "start": {"opening": "entrance", "offset": "1/3", "slope": "sqrt(2)"}}


def test_a_t_junction_through_parse_query():
    query = parse_query(T_DOWN, kind="network")
    assert isinstance(query, NetworkDecideQuery)
    assert answer_json(query) == {"outcome": "exit", "opening": "south", "bounces": 4,
                                  "at": ["5/2", "-2"], "at_float": [2.5, -2.0],
                                  "crossings": 1, "itinerary": [2, 1]}


def test_the_model_example_as_a_network():
    """docs/model.md's decision example: 8 bounces, out at (14 - 20 sqrt(2)/3, -3)."""
    got = answer_json(parse_query(CHAIN, kind="network"))
    assert (got["outcome"], got["opening"], got["bounces"]) == ("exit", "exit", 8)
    assert got["at"] == ["14 - 20*sqrt(2)/3", "-3"]


def test_rectangles_openings_and_free_starts():
    spec = {"network": {"rectangles": [[0, 0, 4, 1], [0, 3, 4, 4], [0, 1, 1, 3], [3, 1, 4, 3]]},
            "start": {"point": ["1/2", "1/2"], "velocity": [1, -1]}}
    got = answer_json(parse_query(spec, kind="network"))
    assert (got["outcome"], got["period"], got["at"]) == ("trapped", 12, ["1", "0"])


@pytest.mark.parametrize(("spec", "field"), [
    ({"network": {}, "start": {}}, "network"),
    ({"network": {"ring": {"width": 4}}, "start": {}}, "network.ring.height"),
    ({"network": {"ring": {"width": 4, "height": 4, "ports": [{"name": "p", "side": "south",
                                                               "offset": "x", "size": 1}]}},
      "start": {}}, "network.ring.ports[0].offset"),
    ({"network": {"chain": {"lengths": ["5", "0"], "turns": ["right"]}}, "start": {}},
     "network.chain.lengths[1]"),
    ({"network": {"rectangles": [[0, 0, 3, 1]], "openings": [
        {"name": "a", "from": [1, 0], "to": [1, 1]}]}, "start": {}}, "network.openings[0]"),
    ({"network": {"rectangles": [[0, 0, 3]]}, "start": {}}, "network.rectangles[0]"),
    ({**T_DOWN, "start": {"opening": "up", "offset": "1/2", "slope": "1"}}, "start.opening"),
    ({**T_DOWN, "start": {"opening": "west", "offset": "2", "slope": "1"}}, "start.offset"),
    ({**T_DOWN, "start": {"opening": "west", "offset": "1/2", "slope": "-1"}}, "start.slope"),
    ({**T_DOWN, "start": {"point": [9, 9], "velocity": [1, 1]}}, "start.point"),
    ({**T_DOWN, "start": {"point": [1, "1/2"], "velocity": [0, 1]}}, "start.velocity[0]"),
    ({**T_DOWN, "start": {"opening": "west", "offset": "__import__('os')", "slope": "1"}},
     "start.offset"),
])
def test_bad_network_specs_name_the_field(spec, field):
    with pytest.raises(InvalidInput) as err:
        parse_query(spec, kind="network")
    assert err.value.field == field


def test_the_trace_and_no_network_in_a_chain_decision():
    got = answer_json(parse_query(T_DOWN, kind="network", options={"trace": 3}))
    # (1/2, 0), (3/2, 1), then in the stem (3, -1/2): the first three of four bounces
    assert got["trace"] == [["1/2", "0"], ["3/2", "1"], ["3", "-1/2"]]
    with pytest.raises(InvalidInput) as err:   # the HTTP route's kind: not yet (no schema)
        parse_query(T_DOWN, kind="decide")
    assert err.value.field == "network"


def test_pipechain_decide_reads_networks(monkeypatch, capsys):
    bad = {**T_DOWN, "start": {"opening": "up", "offset": "1/2", "slope": "1"}}
    text = "\n".join(json.dumps(s) for s in (T_DOWN, bad, CHAIN))
    monkeypatch.setattr("sys.stdin", io.StringIO(text))
    status = main(["decide", "-"])
    lines = [json.loads(x) for x in capsys.readouterr().out.splitlines()]
    assert status == 2
    assert lines[0]["opening"] == "south"
    assert lines[1]["error"]["field"] == "start.opening"
    assert lines[2]["bounces"] == 8


def test_a_long_itinerary_keeps_its_head(monkeypatch):
    """An irrational free start round a closed ring, with the cap lowered to 10 legs (and
    the walk itself: the proof that a sealed component traps it is turned off)."""
    monkeypatch.setattr("solver.networks.engine.ITINERARY_CAP", 10)
    monkeypatch.setattr("solver.networks.engine.sealed_trap", lambda *args: None)
    spec = {"network": {"ring": {"width": 5, "height": 4}},
            "start": {"point": ["1/2", "1/3"], "velocity": [1, "sqrt(2)"]}}
    got = answer_json(parse_query(spec, kind="network", options={"budget": 200}))
    assert got["outcome"] == "undecided"
    assert got["budget"] == {"events": 200}
    assert got["itinerary"] is None
    assert got["itinerary_length"] == got["crossings"] + 1 > 10
    assert got["itinerary_head"] == [1, 2, 4, 3, 1, 3, 4, 2, 1, 3]


def test_a_spec_without_its_network_names_it():
    with pytest.raises(InvalidInput) as info:
        parse_query({"start": {"opening": "west", "offset": "1/2", "slope": "1"}}, kind="network")
    assert info.value.field == "network"
    assert info.value.message == "is required"
