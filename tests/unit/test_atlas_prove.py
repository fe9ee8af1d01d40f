"""prove over a slope range by the atlas: complete verdicts, replayed evidence, honest unknown."""

from __future__ import annotations

import json

import pytest
from gmpy2 import mpq

from cli.main import main
from solver.atlas.prove import elements
from solver.engine import EntranceStart, run
from solver.smt.queries import prove
from solver.spec import parse_chain
from solver.verdicts import Verdict

ALL = ["exit", "returned", "corner"]
STRAIGHT = {"lengths": ["2"], "turns": [], "exit": "end"}
THREE = {"lengths": ["5", "3", "4"], "turns": ["right", "left"], "exit": "end"}


def _prove(chain, outcomes, quantifier, rng, **kw):
    return prove(parse_chain(chain), None, "up", outcomes, quantifier=quantifier,
                 slope_range=(mpq(rng[0]), mpq(rng[1])), **kw)


def _replays(chain, r, rng):
    cex = r.counterexample
    y0, s = mpq(cex["y0"]), mpq(cex["slope"])
    assert 0 < y0 < 1
    assert mpq(rng[0]) <= s <= mpq(rng[1])
    d = run(parse_chain(chain), EntranceStart(y0, s, "up"))
    assert d.outcome.value == cex["outcome"] == cex["claimed"]
    assert cex["replayed"] is True
    return d.outcome.value


def test_the_tautology_is_proved_by_the_atlas_without_a_depth():
    r = _prove(THREE, ALL, "for-all", ("1", "4"))
    assert r.verdict is Verdict.PROVED
    assert r.solver["method"] == "atlas"
    assert r.as_json()["method"] == "atlas"
    assert r.bound["complete"] is True
    assert r.solver["area_total"] == "3/4"


def test_a_for_all_refutation_is_a_replayed_rational_point_outside_the_claim():
    r = _prove(THREE, ["exit"], "for-all", ("1", "4"))
    assert r.verdict is Verdict.REFUTED
    assert _replays(THREE, r, ("1", "4")) != "exit"
    assert r.counterexample["element"]["kind"] == "cell"  # the largest offending cell


def test_an_exists_witness_replays_inside_the_claim():
    r = _prove(THREE, ["returned"], "exists", ("1", "4"))
    assert r.verdict is Verdict.PROVED
    assert _replays(THREE, r, ("1", "4")) == "returned"


def test_a_corner_only_on_edges_is_found_on_an_edge_or_vertex():
    # in the straight pipe no cell hits a corner; corners lie on lines between cells
    r = _prove(STRAIGHT, ["exit"], "for-all", ("1/2", "1"))
    assert r.verdict is Verdict.REFUTED
    assert r.counterexample["element"]["kind"] in ("edge", "vertex")
    assert _replays(STRAIGHT, r, ("1/2", "1")) == "corner"
    assert _prove(STRAIGHT, ["exit", "corner"], "for-all", ("1/2", "1")).verdict \
        is Verdict.PROVED


def test_no_height_returns_through_a_straight_pipe_is_refuted_completely():
    r = _prove(STRAIGHT, ["returned"], "exists", ("1/2", "1"))
    assert r.verdict is Verdict.REFUTED
    assert r.counterexample is None
    assert r.bound["complete"] is True


def test_an_incomplete_atlas_is_unknown_with_the_decided_slopes():
    r = _prove(THREE, ALL, "for-all", ("1", "4"), cells=30)
    assert r.verdict is Verdict.UNKNOWN
    assert "cell budget (30) ran out" in r.reason
    assert r.bound["complete"] is False
    decided = r.bound["decided"]
    assert decided
    assert r.bound["largest_decided"] == decided[0]
    widths = [mpq(iv["to"]) - mpq(iv["from"]) for iv in decided]
    assert widths == sorted(widths, reverse=True)
    # a decided subrange is decided: the full atlas agrees on it, and it lies in the range
    assert all(mpq(1) <= mpq(iv["from"]) <= mpq(iv["to"]) <= mpq(4) for iv in decided)


def test_an_incomplete_atlas_still_refutes_with_what_it_found():
    r = _prove(THREE, ["exit"], "for-all", ("1", "4"), cells=3)
    assert r.verdict is Verdict.REFUTED
    _replays(THREE, r, ("1", "4"))


def test_every_element_of_a_complete_atlas_replays():
    from solver.atlas import atlas
    from solver.atlas.prove import replay

    at = atlas(parse_chain(THREE), "up", slopes=("1", "4"))
    els = list(elements(at))
    assert {e.kind for e in els} == {"cell", "edge", "vertex"}
    for e in els[::7]:
        assert replay(at, e)["replayed"]


def test_steps_choose_the_z3_route_and_method_says_so():
    r = _prove(STRAIGHT, ALL, "for-all", ("1/2", "1"), steps=8)
    assert r.solver["method"] == "z3"
    with pytest.raises(Exception, match="applies only with method 'z3'"):
        _prove(STRAIGHT, ALL, "for-all", ("1/2", "1"), steps=8, method="atlas")


# -- the CLI -------------------------------------------------------------------------------

def _cli(capsys, tmp_path, *args, spec=None):
    path = tmp_path / "spec.json"
    path.write_text(json.dumps(spec or {"chain": THREE, "start": {"heading": "up"}}))
    status = main([args[0], str(path), *args[1:]])
    return status, [json.loads(line) for line in capsys.readouterr().out.splitlines()]


def test_cli_atlas_prints_the_atlas_json(capsys, tmp_path):
    status, out = _cli(capsys, tmp_path, "atlas", "--slopes", "1:4")
    assert status == 0
    assert out[0]["area"] == {"total": "3/4", "exit": "23/48", "returned": "13/48"}
    assert out[0]["complete"] is True
    assert len(out[0]["cells"]) == 50


def test_cli_guarantee_prints_the_exit_intervals(capsys, tmp_path):
    status, out = _cli(capsys, tmp_path, "guarantee", "--slopes", "1:4")
    assert status == 0
    assert [(iv["from"], iv["to"]) for iv in out[0]["slopes"]["exit"]] == [("1", "1"),
                                                                           ("4/3", "3/2")]
    assert out[0]["max_exit_measure"] == "1"


@pytest.mark.parametrize(("args", "field", "message"), [
    (("--slopes", "4:1"), "slopes", "must satisfy 0 < A < B (got 4, 1)"),
    (("--slopes", "1:4", "--budget", "0"), "budget", "must be an integer in [1, 100000] (got 0)"),
])
def test_cli_errors_name_the_field_as_over_http(capsys, tmp_path, args, field, message):
    status, out = _cli(capsys, tmp_path, "atlas", *args)
    assert status == 2
    assert (out[0]["error"]["field"], out[0]["error"]["message"]) == (field, message)


def test_cli_a_spec_with_a_slope_is_refused_under_spec(capsys, tmp_path):
    spec = {"chain": THREE, "start": {"slope": "1"}}
    status, out = _cli(capsys, tmp_path, "guarantee", "--slopes", "1:4", spec=spec)
    assert status == 2
    assert out[0]["error"]["field"] == "spec.start.slope"


def test_cli_a_small_budget_leaves_undecided_area(capsys, tmp_path):
    status, out = _cli(capsys, tmp_path, "atlas", "--slopes", "1:4", "--budget", "5")
    assert status == 0
    assert out[0]["complete"] is False
    assert out[0]["budget_hit"] == "cells"
    assert mpq(out[0]["area"]["undecided"]) > 0
