"""schemathesis against the golden ``openapi.json``, in-process (ASGI), with bounded examples.

Budgets are low (a small rlimit, short Z3 and wall-clock limits, ten examples per
operation) so that every query ends quickly and the module fits in ``make test``.  Two
expectations are widened, each for a stated reason:

* ``positive_data_acceptance`` also accepts 422: a number text's pattern is looser than
  the parser's grammar (balanced parentheses, say), and a schema says nothing of a number's
  value (``0 < y0 < 1``, a length's sign, an exponent within MAX_POWER, the depth of its
  syntax tree), nor of rules between members (k - 1 turns for k
  lengths, a simple polygon, a free start's point inside the pipe, ``0 < A < B``), so data
  that fits the schema can still be invalid, and then it is a 422 that names the field
  (bench/schemathesis_strict.py measures how often, with nothing widened);
* ``positive_data_acceptance`` and ``not_a_server_error`` also accept 504: a synchronous
  call that runs out of its wall clock answers 504 on purpose (documented on those
  routes).  It is never a 500.

Each operation's test is built when it first runs, not at collection (:func:`_built_when_run`):
building it draws the coverage phase's cases, about 45 s of CPU for the 26 operations, and
every pytest-xdist worker collects every module, so each paid it though one runs the module.
(The public lazy form, ``schemathesis.pytest.from_fixture``, runs every operation inside one
test, and under pytest 9 it fails: schemathesis 4.32.5 sets ``Node._nodeid``, which pytest 9
no longer has.)  A definition schemathesis cannot build a test for is then an error of that
operation's test when it runs, rather than an error item at collection.
"""

from __future__ import annotations

import functools
import os
import shutil
import tempfile
from collections.abc import Callable
from pathlib import Path
from typing import Any

import pytest
import schemathesis
from hypothesis import HealthCheck, settings
from schemathesis.core.marks import METADATA_ATTR
from schemathesis.pytest import _test_builder
from schemathesis.python import asgi

from service.app import create_app
from service.config import Settings

pytestmark = pytest.mark.processes  # service workers / servers / subprocesses

OPENAPI = Path(__file__).resolve().parents[2] / "openapi.json"
# created by the server at its start, removed after the module's tests
DATA = Path(tempfile.gettempdir()) / f"pipechain-schemathesis-{os.getpid()}"

CONFIG = schemathesis.Config.from_dict({
    "checks": {
        "positive_data_acceptance": {"expected-statuses": ["2xx", "404", "422", "504"]},
        "not_a_server_error": {"expected-statuses": ["2xx", "3xx", "4xx", "504"]},
    },
    "generation": {"max-examples": 10, "deterministic": True, "database": "none"},
    # the coverage phase keeps its negative cases (each constraint broken in turn) and
    # leaves positive data to the fuzzing phase: its positive cases are strings that match
    # the number-text patterns (lookaheads, lengths 1..256), which hypothesis can only
    # draw by filtering, and building them took about 200 s of CPU at collection for
    # one route (/v1/decide), most of the module's time (34 s with negatives only)
    "phases": {"coverage": {"generation": {"mode": "negative"}}},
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


def _built_when_run(build: Callable[..., Callable[[], None]]) -> Callable[..., Callable[[], None]]:
    """schemathesis's per-operation test builder, deferred: the item's function builds the
    operation's hypothesis test (and its coverage cases) on its first call, and takes the
    built test's schemathesis marks (the operation, for schemathesis's error reports) before
    running it.  The items, their ids and what each runs are the same as with ``build``; the
    item asks for no fixture, as the built test (``case`` is drawn) asks for none."""

    @functools.wraps(build)
    def deferred(**kwargs: Any) -> Callable[[], None]:
        @functools.cache
        def built() -> Callable[[], None]:
            test = build(**kwargs)
            setattr(run, METADATA_ATTR, getattr(test, METADATA_ATTR, None))
            return test

        def run() -> None:
            built()()

        return run

    return deferred


# schemathesis's collector looks the builder up on each call (4.32.5)
_test_builder.build_operation_test = _built_when_run(_test_builder.build_operation_test)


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
