"""schemathesis against the golden ``openapi.json``, in-process (ASGI), with bounded examples.

Budgets are low (a small rlimit, short Z3 and wall-clock limits, ten examples per
operation) so that every query ends quickly and the module fits in ``make test``.  Every
check runs, on a fixed seed.  No expected status is widened: the two checks that a
schema-valid body meets (``positive_data_acceptance``, ``not_a_server_error``) are run as
their narrower twins below, which accept a refusal only when it is one of the named rules
that a JSON Schema cannot state (each rule's description is in the schema), matched by the
exact field and message of the 422 that the server answers for it:

* :data:`RULES`: the k-1 turns and joints of k lengths, a simple polygon, a free start's
  point inside the pipe, 0 < y0 < 1, 0 < A < B, a value of a number (its sign or range, a
  division by zero, pi where it does not cancel: the patterns hold only the syntax),
  an opening the network names, a budget reached (LimitReached);
* a 504 whose error is ``DeadlineExceeded``: a synchronous call that runs out of its wall
  clock answers 504 on purpose (documented on those routes);
* a 416 from ``/v1/jobs/{job_id}/result``: a page past the result's end (documented).
"""

from __future__ import annotations

import os
import re
import shutil
import tempfile
from pathlib import Path
from typing import Any

import pytest
import schemathesis
from hypothesis import HealthCheck, settings
from schemathesis.python import asgi

from service.app import create_app
from service.config import Settings

pytestmark = pytest.mark.processes  # service workers / servers / subprocesses

OPENAPI = Path(__file__).resolve().parents[2] / "openapi.json"
# created by the server at its start, removed after the module's tests
DATA = Path(tempfile.gettempdir()) / f"pipechain-schemathesis-{os.getpid()}"

# rule: (the error's field, a pattern of its message); a 422 is a named rule's only when
# both match (re.fullmatch on the field, re.search on the message)
RULES: dict[str, tuple[str, str]] = {
    "k-1 turns": (r"(spec\.)?(chain|network)\.turns", r"needs \d+ turns"),
    "k-1 joints": (r"(spec\.)?chain\.joints", r"needs \d+ joints \(got \d+\)"),
    "joints need room": (r"(spec\.)?chain\.(joints|lengths)", r"room|overlap|>= 1 \+"),
    "circular joints, free start": (r"(spec\.)?chain\.joints", r"circular joints are"),
    "simple polygon": (r"(spec\.)?(chain|network)(\.[a-z_]+)*",
                       r"overlap|touch|simple polygon"),
    "lengths >= 1": (r"(spec\.)?chain\.lengths(\.\d+)?", r"must be >= 1"),
    "point inside the pipe": (r"(spec\.)?start\.point", r"inside the pipe"),
    "0 < y0 < 1": (r"(spec\.)?start\.y0", r"0 < y0 < 1"),
    "0 < A < B": (r"slopes|slope_range|spec\.slope_range", r"0 < A < B"),
    "an opening of the network": (r"start\.opening", r"must name an opening"),
}
# the value of a number: the type InvalidNumber with a message about a value, never one
# about syntax (which the patterns state)
_SYNTAX = re.compile(r"not a valid number expression|character|unknown (name|function)|"
                     r"runs into|digits|parts; the limit|nested more than|must be called")
_NUMBER_FIELD = re.compile(r"[a-z_.0-9]*(y0|slope|angle|point|velocity|lengths|inner_radius|"
                           r"slope_range|slopes|offset|width|height|size|widths|x|y)"
                           r"(\.\d+)?")


def named_rule(error: dict[str, Any]) -> str | None:
    """The named rule that a 422's ``error`` is, or None."""
    field, message, kind = (str(error.get(k, "")) for k in ("field", "message", "type"))
    for name, (fields, text) in RULES.items():
        if re.fullmatch(fields, field) and re.search(text, message):
            return name
    if kind == "InvalidNumber" and _NUMBER_FIELD.fullmatch(field) \
            and not _SYNTAX.search(message):
        return "the value of a number"
    if kind == "LimitReached":
        return "a budget reached"
    return None


def _error(response: Any) -> dict[str, Any]:
    try:
        body = response.json()
    except ValueError:
        return {}
    error = body.get("error") if isinstance(body, dict) else None
    return error if isinstance(error, dict) else {}


@schemathesis.check
def valid_data_is_accepted_but_for_a_named_rule(ctx: Any, response: Any, case: Any) -> None:
    """positive_data_acceptance, with its own statuses (2xx, 3xx, 401, 403, 404, 409, 429;
    5xx is the next check's), and a 422 of a named rule, or a 416 of a page past the end."""
    meta = case.meta
    if meta is None or not meta.generation.mode.is_positive:
        return
    status = response.status_code
    if status < 400 or status in (401, 403, 404, 409, 429) or status >= 500:
        return
    if status == 422 and named_rule(_error(response)) is not None:
        return
    if status == 416 and case.operation.path == "/v1/jobs/{job_id}/result":
        return
    raise AssertionError(f"valid data rejected: {status} {_error(response)}")


@schemathesis.check
def no_server_error_but_the_wall_clock(ctx: Any, response: Any, case: Any) -> None:
    """not_a_server_error, but for a 504 whose error is DeadlineExceeded."""
    status = response.status_code
    if status < 500:
        return
    if status == 504 and _error(response).get("type") == "DeadlineExceeded":
        return
    raise AssertionError(f"server error: {status} {_error(response)}")


CONFIG = schemathesis.Config.from_dict({
    "checks": {
        "positive_data_acceptance": {"enabled": False},
        "not_a_server_error": {"enabled": False},
    },
    "generation": {"max-examples": 10, "deterministic": True, "database": "none"},
    # a Z3 query may run into the 1 s wall clock (then its worker is killed and started
    # again); the coverage phase aims at the largest steps and periods, which always do
    "operations": [{"include-path-regex": "^/v1/(prove|orbits)$",
                    "phases": {"coverage": {"enabled": False}},
                    "generation": {"max-examples": 6}},
                   # a network body can hold 5,000 rectangles: the coverage phase builds the
                   # largest, and each is a parse that runs into its clock (a 422)
                   {"include-path-regex": "^/v1/network/",
                    "phases": {"coverage": {"enabled": False}},
                    "generation": {"max-examples": 6}}],
})

APP = create_app(Settings(data_dir=DATA, workers=2, job_concurrency=1, sync_wall_s=1.0,
                          job_wall_s=1.0, timeout_ms=1000, rlimit=200_000,
                          max_timeout_ms=2000, max_rlimit=1_000_000,
                          client_jobs=1_000_000))  # one client sends every request here
SCHEMA = schemathesis.openapi.from_path(OPENAPI, config=CONFIG)
SCHEMA.app = APP


@pytest.fixture(scope="module", autouse=True)
def _server():
    yield
    asgi.shutdown_lifespans()
    shutil.rmtree(DATA, ignore_errors=True)


@SCHEMA.parametrize()
@settings(max_examples=10, deadline=None, derandomize=True, database=None,
          suppress_health_check=list(HealthCheck))
def test_the_api_keeps_its_schema(case):
    case.call_and_validate()
