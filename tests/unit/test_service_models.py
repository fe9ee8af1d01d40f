"""Request models, error paths, the error map and configuration: fast, no server."""

from __future__ import annotations

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from pydantic import TypeAdapter, ValidationError

import service
from service.config import Settings, load_settings
from service.errors import (
    BodyTooLarge,
    DeadlineExceeded,
    InvalidJSON,
    NotFound,
    WorkerCrashed,
    error_from_dict,
    field_path,
    from_validation,
    status_of,
)
from service.models import ALGEBRAIC_PATTERN, RATIONAL_PATTERN, DecideStart, entrance_slope_accepted
from service.models import SpecIn as Spec
from solver.errors import InvalidChain, ReplayMismatch, SelfIntersection, SolverFailure
from tests.budget import examples

SPEC = {"chain": {"lengths": ["5", "3"], "turns": ["right"], "exit": "end"},
        "start": {"y0": "1/3", "slope": "3/2", "heading": "up"}}


def _error(obj):
    with pytest.raises(ValidationError) as info:
        TypeAdapter(Spec).validate_python(obj)
    return from_validation(info.value.errors())


def test_the_exported_names_are_pinned_and_sorted():
    assert service.__all__ == sorted(service.__all__)
    assert service.__all__ == ["JobStore", "Settings", "WorkerPool", "app", "create_app",
                               "load_settings"]
    assert service.Settings is Settings


@pytest.mark.parametrize("value", ["1/3", "0.1", "-3", "1e-3", "(1/3+1/4)", "2**-3"])
def test_rationals_that_pass_the_shape_check(value):
    obj = {"chain": SPEC["chain"], "start": {**SPEC["start"], "y0": value}}
    assert Spec.model_validate(obj).start.y0 == value


@pytest.mark.parametrize(("value", "what"), [
    ("__import__('os')", "not the text"), ("", "empty"), ("1" * 257, "more than 256"),
    (0.5, "a number string"), (True, "a number string"), ([1], "a number string"),
    ("1/3; rm -rf /", "not the text"), ("sqrt(2)", "not the text"), (7, "a number string"),
    ("1", "not the text"),
])
def test_a_bad_number_names_its_field(value, what):
    exc = _error({"chain": SPEC["chain"], "start": {**SPEC["start"], "y0": value}})
    # the model names the branch of the start's union (the edge parser, which runs first
    # on every route, names start.y0)
    assert exc.field == "start.entrance-slope.y0"
    assert what in exc.message
    assert status_of(exc) == 422


def test_list_items_and_unknown_keys_are_named():
    assert _error({**SPEC, "chain": {"lengths": ["5", "x"]}}).field == "chain.lengths[1]"
    assert _error({**SPEC, "chain": {**SPEC["chain"], "turns": ["up"]}}).field == \
        "chain.turns[0]"
    assert _error({**SPEC, "extra": 1}).field == "extra"
    assert _error({"chain": SPEC["chain"]}).field == "start"


def test_patterns_are_whitelists():
    import re

    for text in ("__import__('os')", "lambda: 0", "x[0]", "a.b", "'1'", "1;2", "{1}"):
        assert not re.fullmatch(RATIONAL_PATTERN, text)
    for text in ("'1'", "x[0]", "1;2", "{1}", "a=1", "\\n"):
        assert not re.fullmatch(ALGEBRAIC_PATTERN, text)


def test_field_path():
    assert field_path(("body", "chain", "lengths", 2)) == "chain.lengths[2]"
    assert field_path(("query", "budget")) == "budget"
    assert field_path(("body", "prove", "spec", "start"), frozenset({"prove"})) == \
        "spec.start"


def test_one_map_from_error_to_status():
    assert status_of(InvalidJSON("x")) == 400
    assert status_of(NotFound("x")) == 404
    assert status_of(BodyTooLarge("x")) == 413
    assert status_of(SelfIntersection(1, 4)) == 422
    assert status_of(SolverFailure("x")) == 500
    assert status_of(ReplayMismatch("x")) == 500
    assert status_of(WorkerCrashed("x")) == 500
    assert status_of(DeadlineExceeded("x")) == 504


def test_errors_rebuilt_from_a_worker_keep_type_field_and_segments():
    exc = error_from_dict(SelfIntersection(2, 5).as_dict())
    assert isinstance(exc, SelfIntersection)
    assert isinstance(exc, InvalidChain)
    assert exc.segments == (2, 5)
    assert exc.as_dict()["segments"] == [2, 5]
    unknown = error_from_dict({"type": "Weird", "field": "", "message": "m"})
    assert status_of(unknown) == 500


def test_settings_defaults_env_overlay_and_validation(tmp_path):
    assert load_settings({}) == Settings()
    s = load_settings({"PIPECHAIN_DATA": str(tmp_path), "PIPECHAIN_WORKERS": "3",
                       "PIPECHAIN_SYNC_WALL_S": "2.5", "PIPECHAIN_MAX_BODY_BYTES": "10"})
    assert (s.data_dir, s.workers, s.sync_wall_s, s.max_body_bytes) == (tmp_path, 3, 2.5, 10)
    with pytest.raises(ValueError, match="PIPECHAIN_WORKERS must be an integer"):
        load_settings({"PIPECHAIN_WORKERS": "two"})
    with pytest.raises(ValueError, match="job_concurrency must be <= workers"):
        Settings(workers=1, job_concurrency=2)
    with pytest.raises(ValueError, match=r"rlimit \(10\) is above max_rlimit \(5\)"):
        load_settings({"PIPECHAIN_RLIMIT": "10", "PIPECHAIN_MAX_RLIMIT": "5"})


def test_every_documented_variable_sets_its_setting():
    """The variables of service.config's table are the settings' names in capitals (and
    PIPECHAIN_DATA); each sets its field, and a count or clock that is not positive is
    refused, naming the setting."""
    import re

    import service.config

    table = re.findall(r"``(PIPECHAIN_[A-Z_]+)``", service.config.__doc__ or "")
    budgets = {"PIPECHAIN_TIMEOUT_MS", "PIPECHAIN_MAX_TIMEOUT_MS", "PIPECHAIN_RLIMIT",
               "PIPECHAIN_MAX_RLIMIT", "PIPECHAIN_CROSSINGS"}  # solver.budgets' own
    names = {var: var.removeprefix("PIPECHAIN_").lower() for var in table if var not in budgets}
    names["PIPECHAIN_DATA"] = "data_dir"
    defaults = Settings()
    for var, name in names.items():
        value = getattr(defaults, name)
        if isinstance(value, (int, float)):
            text = "7" if name not in ("job_concurrency", "workers") else "2"
            assert getattr(load_settings({var: text}), name) == type(value)(text), var
            with pytest.raises(ValueError, match=f"setting {name} must be"):
                load_settings({var: "0"})


_START = TypeAdapter(DecideStart)
_TEXTS = st.one_of(
    st.sampled_from(["1/3", "0.5", "1", "0", "-1/3", "3/7", "1e-3", " 1/4 ", "", "1/0",
                     "sqrt(2)", "tan(pi/8)", "pi", "1 2", "1+", "x", "1" * 300, "2**-3"]),
    st.fractions(-2, 3, max_denominator=10**6).map(str), st.integers(-3, 3), st.none(),
    st.floats(0, 2), st.booleans(), st.text(max_size=8))


@settings(max_examples=examples(2000, fast=80), deadline=None)
@given(st.dictionaries(st.sampled_from(["y0", "slope", "heading", "angle", "point"]),
                       st.one_of(_TEXTS, st.sampled_from(["up", "down", "left", "UP"])),
                       max_size=4))
def test_the_entrance_start_check_accepts_only_what_the_model_accepts(start):
    """``entrance_slope_accepted`` (the quick path's check of a start without pydantic)
    never accepts what the body model refuses, and accepts the common starts."""
    try:
        _START.validate_python(start)
        accepted = True
    except ValidationError:
        accepted = False
    if entrance_slope_accepted(start):
        assert accepted
    if accepted and start.keys() <= {"y0", "slope", "heading"} and \
            isinstance(start.get("slope"), str) and isinstance(start.get("y0"), str):
        assert entrance_slope_accepted(start)


def test_the_common_starts_are_accepted_without_the_model():
    for start in ({"y0": "1/3", "slope": "3/7"}, {"y0": "17/99992", "slope": "3/7",
                                                  "heading": "down"},
                  {"y0": "1/3", "slope": 2, "heading": "up"}):
        assert entrance_slope_accepted(start)
        _START.validate_python(start)
    for start in ({"y0": "1/3", "slope": "3/7", "heading": None}, {"y0": 1, "slope": "1"},
                  {"y0": "1/3", "slope": "0"}, {"y0": "1/3"}, {"y0": "1/3", "slope": "1",
                                                                "angle": "pi/4"}):
        assert not entrance_slope_accepted(start)
