"""``pipechain search --target network:SHAPE[:FROM]`` (sweeps/networks.py): the rows by
slope agree with the module's own sweep, trapped free starts replay in the brute-force
reference, and what does not apply is refused naming it."""

from __future__ import annotations

import json

import pytest
from gmpy2 import mpq

from cli.main import main
from solver.networks.constructors import t_junction
from sweeps.networks import opening_by_slope
from tests.networks_reference import Table, simulate


@pytest.fixture
def run(capsys):
    """``run(*argv)`` -> (status, stdout lines, stderr)."""

    def go(*argv):
        status = main(list(argv))
        out = capsys.readouterr()
        return status, out.out.splitlines(), out.err

    return go


def test_rows_by_slope_are_the_sweeps_counts(run):
    status, lines, err = run("search", "--target", "network:t-junction", "--slopes",
                             "1/2,1,3", "--heading", "both")
    assert status == 0, err
    rows = [json.loads(line) for line in lines]
    want = opening_by_slope(t_junction(5, 2, at=2), "west", [mpq(1, 2), mpq(1), mpq(3)])
    assert [r["slope"] for r in rows] == ["1/2", "1", "3"]
    assert [r["ends"] for r in rows] == [dict(sorted(c.items())) for _, c in want]
    assert rows[1]["ends"] == {"east": 15, "south": 15}  # docs/networks.md's table
    assert json.loads(err.splitlines()[-1]) == {"target": "network:t-junction:west",
                                                "lines": 3, "kind": "by-slope"}


def test_an_irrational_slope_from_a_port_is_decided(run):
    status, lines, _ = run("search", "--target", "network:ring:in", "--slopes", "sqrt(2)")
    assert status == 0
    [row] = [json.loads(line) for line in lines]
    assert row["starts"] == 15
    assert set(row["ends"]) <= {"in", "out", "corner"}  # never trapped from a port


def test_trapped_free_starts_replay_in_the_reference(run, tmp_path):
    out = tmp_path / "hits.jsonl"
    status, lines, _ = run("search", "--target", "network:ring:free", "--hits", "4",
                           "-o", str(out))
    assert status == 0
    assert json.loads(lines[-1])["lines"] == 4
    hits = [json.loads(line) for line in out.read_text().splitlines()]
    assert len(hits) == 4
    ring = hits[0]["spec"]["network"]["ring"]
    ports = [(p["name"], p["side"], int(p["offset"]), int(p["size"])) for p in ring["ports"]]
    from solver.networks.constructors import ring as make_ring

    net = make_ring(int(ring["width"]), int(ring["height"]), ports=ports)
    table = Table(net.rectangles, [(o.name, o.a, o.b) for o in net.openings])
    for hit in hits:
        start = hit["spec"]["start"]
        point = tuple(mpq(c) for c in start["point"])
        want = simulate(table, point, tuple(mpq(v) for v in start["velocity"]), free=True)
        assert (want.outcome, want.period) == ("trapped", hit["period"])


@pytest.mark.parametrize(("argv", "needle"), [
    (["--target", "network:blob"], "unknown network 'blob'"),
    (["--target", "network:ring:nope"], "no opening 'nope'"),
])
def test_a_bad_network_target_names_the_target(run, argv, needle):
    status, lines, _ = run("search", *argv)
    assert status == 2
    error = json.loads(lines[0])["error"]
    assert error["field"] == "target"
    assert needle in error["message"]


def test_a_chain_option_is_refused_for_a_network_target(run):
    status, _, err = run("search", "--target", "network:ring", "--k", "2")
    assert status == 2
    assert "--k does not apply to a network target" in err
