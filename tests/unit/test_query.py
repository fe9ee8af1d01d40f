"""parse_query: every kind's table of good and bad requests (tests/query_cases.py)."""

from __future__ import annotations

import pytest

from solver.budgets import Bounds, Budgets
from solver.errors import InvalidInput
from solver.query import KINDS, parse_query
from tests.query_cases import CASES, NO_Y0, Case


@pytest.mark.parametrize("case", CASES, ids=lambda c: c.id)
def test_each_case_parses_or_names_its_field(case: Case):
    if case.error is None:
        query = parse_query(case.body, kind=case.kind, options=case.options)
        assert case.check is not None
        assert case.check(query)
        return
    with pytest.raises(InvalidInput) as info:
        parse_query(case.body, kind=case.kind, options=case.options)
    assert (info.value.field, info.value.message) == case.error


def test_every_kind_has_good_and_bad_cases():
    for kind in KINDS:
        mine = [c for c in CASES if c.kind == kind]
        assert any(c.error is None for c in mine), kind
        assert any(c.error is not None for c in mine), kind


def test_an_unknown_kind_is_named():
    with pytest.raises(InvalidInput) as info:
        parse_query(NO_Y0, kind="guess")
    assert info.value.field == "kind"


def test_where_prefixes_the_body_but_not_the_options():
    body = {"chain": NO_Y0["chain"], "start": {"slope": "1", "heading": "sideways"}}
    with pytest.raises(InvalidInput) as info:
        parse_query(body, kind="partition", where="spec")
    assert info.value.field == "spec.start.heading"
    with pytest.raises(InvalidInput) as info:
        parse_query(NO_Y0, kind="partition", options={"budget": 0}, where="spec")
    assert info.value.field == "budget"


def test_budgets_are_layered_defaults_env_request_and_capped():
    body = {"spec": NO_Y0, "quantifier": "exists", "outcomes": ["exit"]}
    bounds = Bounds.from_env({"PIPECHAIN_TIMEOUT_MS": "1234", "PIPECHAIN_RLIMIT": "50",
                              "PIPECHAIN_MAX_RLIMIT": "99"})
    q = parse_query(body, kind="prove", bounds=bounds)
    assert q.budgets == Budgets(timeout_ms=1234, rlimit=50)
    q = parse_query({**body, "limits": {"rlimit": 99}}, kind="prove", bounds=bounds)
    assert q.budgets == Budgets(timeout_ms=1234, rlimit=99)
    with pytest.raises(InvalidInput) as info:
        parse_query({**body, "limits": {"rlimit": 100}}, kind="prove", bounds=bounds)
    assert info.value.field == "limits.rlimit"
    assert parse_query(body, kind="prove").budgets == Budgets()


def test_the_cli_and_the_server_start_from_the_same_z3_budgets():
    from solver.cli import _parser

    from service.config import Settings, load_settings
    from solver.budgets import DEFAULT_BUDGETS

    args = _parser().parse_args(["prove", "-", "--exists", "exit"])
    assert Budgets(args.timeout_ms, args.rlimit) == DEFAULT_BUDGETS
    assert Settings().bounds.budgets == DEFAULT_BUDGETS == load_settings({}).bounds.budgets
    env = {"PIPECHAIN_TIMEOUT_MS": "777"}
    assert load_settings(env).bounds.budgets == Bounds.from_env(env).budgets


def test_an_env_default_above_its_maximum_is_refused():
    with pytest.raises(ValueError, match=r"rlimit \(100\) is above max_rlimit \(99\)"):
        Bounds.from_env({"PIPECHAIN_RLIMIT": "100", "PIPECHAIN_MAX_RLIMIT": "99"})
    with pytest.raises(ValueError, match="PIPECHAIN_CROSSINGS must be an integer"):
        Bounds.from_env({"PIPECHAIN_CROSSINGS": "many"})
