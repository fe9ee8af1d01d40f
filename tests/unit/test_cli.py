"""``pipechain`` in this process: input forms, one line per spec, errors, exits, ``-o -``."""

from __future__ import annotations

import io
import json
import xml.etree.ElementTree as ET

import click
import pytest

from cli.main import main, pipechain

SPEC = {"chain": {"lengths": ["5"], "turns": [], "exit": "right"},
        "start": {"y0": "1/2", "slope": "1", "heading": "up"}}
BAD = {"chain": {"lengths": ["5"], "turns": [], "exit": "right"},
       "start": {"y0": "__import__('os')", "slope": "1"}}
CHAIN = {"chain": {"lengths": ["5"], "turns": [], "exit": "right"}}


@pytest.fixture
def run(monkeypatch, capsys):
    """``run(stdin, *argv)`` -> (status, stdout lines, stderr)."""

    def go(text, *argv):
        monkeypatch.setattr("sys.stdin", io.StringIO(text))
        status = main(list(argv))
        out = capsys.readouterr()
        return status, out.out.splitlines(), out.err

    return go


def _json(lines):
    return [json.loads(line) for line in lines]


def test_one_object(run):
    rc, out, _ = run(json.dumps(SPEC), "decide", "-")
    assert rc == 0
    assert _json(out) == [{"outcome": "exit", "bounces": 6, "at": ["9/2", "0"],
                           "at_float": [4.5, 0.0], "crossings": 0,
                           "itinerary": [[1, "forward"], [1, "backward"]]}]


def test_array_and_json_lines_keep_order_and_report_errors_on_their_line(run):
    for text in (json.dumps([SPEC, BAD, SPEC]),
                 "\n".join(json.dumps(s) for s in (SPEC, BAD, SPEC)) + "\n"):
        rc, lines, _ = run(text, "decide", "-")
        out = _json(lines)
        assert rc == 2
        assert [("error" in o) for o in out] == [False, True, False]
        assert out[1]["error"]["field"] == "start.y0"
        assert out[1]["error"]["type"] == "InvalidNumber"


def test_a_line_that_is_not_json(run):
    rc, out, _ = run(json.dumps(SPEC) + "\n{oops\n", "decide", "-")
    assert rc == 2
    assert _json(out)[1]["error"]["type"] == "InvalidJSON"


def test_trace_adds_bounce_points(run):
    rc, out, _ = run(json.dumps(SPEC), "decide", "-", "--trace")
    assert rc == 0
    trace = _json(out)[0]["trace"]
    assert trace[:2] == [["1/2", "1"], ["3/2", "0"]]
    assert len(trace) == 6


def test_partition(run):
    rc, out, _ = run(json.dumps({**CHAIN, "start": {"slope": "5/2"}}), "partition", "-")
    assert rc == 0
    assert _json(out)[0]["measure"] == {"exit": "2/5", "returned": "3/5"}


def test_a_missing_file_is_status_1(run, tmp_path):
    rc, out, err = run("", "decide", str(tmp_path / "nope.json"))
    assert (rc, out) == (1, [])
    assert "nope.json" in err


def test_a_usage_error_is_clicks_on_stderr_status_2(run):
    rc, out, err = run("", "decide")
    assert (rc, out) == (2, [])
    assert "Missing argument 'FILE'" in err
    rc, out, err = run("", "prove", "-")  # neither --for-all nor --exists
    assert (rc, out) == (2, [])
    assert "--for-all" in err


def test_version(run):
    from importlib.metadata import version

    rc, out, _ = run("", "--version")
    assert (rc, out) == (0, [f"pipechain {version('pipechain')}"])


@pytest.mark.parametrize(("argv", "field"), [
    (["prove", "-", "--exists", "corner", "--slope-range", "1:x"], "slope_range[1]"),
    (["prove", "-", "--exists", "corner", "--slope-range", "1:cbrt(2)"], "slope_range[1]"),
    (["prove", "-", "--exists", "corner", "--slope-range", "sqrt(2):sqrt(3)"],
     "slope_range"),
    (["prove", "-", "--exists", "corner", "--slope-range", "1:sqrt(2)", "--steps", "4",
      "--method", "z3"], "steps"),
    (["prove", "-", "--exists", "corner", "--slope-range", "2:1"], "slope_range"),
    (["prove", "-", "--exists", "corner", "--slope-range", "1:2:3"], "slope_range"),
    (["map", "-", "--slopes", "1:2:3:4", "-o", "-"], "slopes"),
    (["map", "-", "--slopes", "2:1", "-o", "-"], "slopes"),
    (["map", "-", "--slopes", "1:2:1", "-o", "-"], "slopes[2]"),
    (["search", "--target", "all-y0:exit", "--k", "1:2.5", "--tasks", "1"], "k"),
    (["search", "--target", "all-y0:exit", "--lengths", "1:", "--tasks", "1"], "lengths"),
    (["search", "--target", "all-y0:exit", "--slopes", "grid:1:2:0", "--tasks", "1"], "slopes"),
])
def test_bad_ranges_are_json_errors_naming_the_option(run, argv, field):
    rc, out, _ = run(json.dumps(CHAIN), *argv)
    assert rc == 2
    [error] = _json(out)
    assert error["error"]["field"] == field


@pytest.mark.parametrize(("argv", "field"), [
    (["decide", "-", "--budget", "0"], "budget"),
    (["decide", "-", "--trace", "--trace-cap", "-1"], "trace"),
    (["prove", "-", "--exists", "exit", "--timeout-ms", "0"], "limits.timeout_ms"),
    (["prove", "-", "--exists", "exit", "--steps", "3"], "steps"),
    (["orbits", "-", "--period", "0"], "period"),
])
def test_a_bad_flag_is_one_error_line_whatever_the_number_of_specs(run, argv, field):
    spec = {**CHAIN, "start": {"slope": "1"}} if argv[0] != "decide" else SPEC
    rc, out, _ = run(json.dumps([spec, BAD, spec]), *argv)
    assert rc == 2
    [error] = _json(out)
    assert error["error"]["field"] == field


def test_render_to_stdout(run):
    rc, out, err = run(json.dumps(SPEC), "render", "-", "-o", "-")
    assert rc == 0
    svg = "\n".join(out)
    ET.fromstring(svg)
    assert json.loads(err) == {"written": "-", "bytes": len(svg)}


def test_render_to_a_file_reports_on_stdout(run, tmp_path):
    path = tmp_path / "out.svg"
    rc, out, _ = run(json.dumps(SPEC), "render", "-", "-o", str(path))
    assert rc == 0
    assert _json(out) == [{"written": str(path), "bytes": len(path.read_text())}]


def test_map_to_stdout(run):
    rc, out, err = run(json.dumps({**CHAIN, "start": {}}), "map", "-", "--slopes", "1:3:3",
                       "-o", "-")
    assert rc == 0
    ET.fromstring("\n".join(out))
    assert json.loads(err)["columns"] == 3


def test_search_to_stdout_is_the_default(run):
    argv = ["search", "--target", "y0:1/2:exit", "--k", "1", "--lengths", "5", "--exits",
            "right", "--slopes", "1", "--tasks", "1", "--workers", "0", "--progress", "never"]
    rc, out, err = run("", *argv, "-o", "-")
    assert rc == 0
    assert [r["task"] for r in _json(out)] == [0]
    assert json.loads(err.strip().splitlines()[-1])["stop"] in ("tasks", "exhausted")
    assert run("", *argv)[1] == out


def _options(command):
    return [p for p in command.params if isinstance(p, click.Option)]


def test_every_option_and_argument_has_help():
    for name, command in pipechain.commands.items():
        help_text = command.help or ""
        assert help_text, name
        for param in command.params:
            if isinstance(param, click.Argument):
                assert f"{param.metavar}:" in help_text, (name, param.name)
        for option in _options(command):
            assert option.help, (name, option.name)
    assert "Exit status" in (pipechain.epilog or "")
