"""``pipechain decide``: input forms, one line per spec, errors on their line, exit 2."""

from __future__ import annotations

import json
import subprocess
import sys

SPEC = {"chain": {"lengths": ["5"], "turns": [], "exit": "right"},
        "start": {"y0": "1/2", "slope": "1", "heading": "up"}}
BAD = {"chain": {"lengths": ["5"], "turns": [], "exit": "right"},
       "start": {"y0": "__import__('os')", "slope": "1"}}


def _run(text, *args):
    proc = subprocess.run([sys.executable, "-m", "solver.cli", "decide", "-", *args],
                          input=text, capture_output=True, text=True, timeout=120, check=False)
    return proc.returncode, [json.loads(line) for line in proc.stdout.splitlines()]


def test_one_object():
    rc, out = _run(json.dumps(SPEC))
    assert rc == 0
    assert out == [{"outcome": "exit", "bounces": 6, "at": ["9/2", "0"], "at_float": [4.5, 0.0],
                    "crossings": 0, "itinerary": [[1, "forward"], [1, "backward"]]}]


def test_array_and_json_lines_keep_order_and_report_errors_on_their_line():
    for text in (json.dumps([SPEC, BAD, SPEC]),
                 "\n".join(json.dumps(s) for s in (SPEC, BAD, SPEC)) + "\n"):
        rc, out = _run(text)
        assert rc == 2
        assert [("error" in o) for o in out] == [False, True, False]
        assert out[1]["error"]["field"] == "start.y0"
        assert out[1]["error"]["type"] == "InvalidNumber"


def test_a_line_that_is_not_json():
    rc, out = _run(json.dumps(SPEC) + "\n{oops\n")
    assert rc == 2
    assert out[1]["error"]["type"] == "InvalidJSON"


def test_trace_adds_bounce_points():
    rc, out = _run(json.dumps(SPEC), "--trace")
    assert rc == 0
    assert out[0]["trace"][:2] == [["1/2", "1"], ["3/2", "0"]]
    assert len(out[0]["trace"]) == 6
