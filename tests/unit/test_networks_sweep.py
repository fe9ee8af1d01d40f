"""The first network sweep (sweeps/networks.py) on a small grid, its trapped orbits replayed
by the brute-force reference."""

from __future__ import annotations

from pathlib import Path

from gmpy2 import mpq

from solver.networks.constructors import ring, t_junction
from sweeps.networks import opening_by_slope, ring_free_orbits, slopes_up_to
from tests.networks_reference import Table, simulate


def test_slopes_up_to():
    assert slopes_up_to(2) == [mpq(1, 2), mpq(1), mpq(2)]


def test_every_t_junction_start_is_decided():
    rows = opening_by_slope(t_junction(5, 2, at=2), "west", slopes_up_to(3), offsets=5)
    for _, ends in rows:
        assert sum(ends.values()) == 10
        assert set(ends) <= {"east", "south", "west", "corner"}
    # at slope 1/3 every start falls into the stem: it cannot step over it
    assert dict(rows[0][1]) == {"south": 10}


def test_port_starts_are_never_trapped_and_free_orbits_replay():
    r = ring(6, 5, ports=[("in", "south", 1, 1), ("out", "north", 4, 1)])
    for _, ends in opening_by_slope(r, "in", slopes_up_to(3), offsets=3):
        assert set(ends) <= {"in", "out", "corner"}
    outcomes, periods, examples = ring_free_orbits(r, grid=2, speed=3)
    assert outcomes["trapped"] == sum(periods.values()) > 0
    table = Table(r.rectangles, [(o.name, o.a, o.b) for o in r.openings])
    for point, velocity, period in examples:
        want = simulate(table, point, velocity, free=True)
        assert (want.outcome, want.period) == ("trapped", period)


def test_pictures_are_svg_with_the_path(tmp_path):
    from xml.etree import ElementTree as ET

    from sweeps.networks import pictures

    paths = pictures(str(tmp_path))
    assert len(paths) == 3
    for path in paths:
        root = ET.parse(path).getroot()
        texts = " ".join(t.text or "" for t in root.iter("{http://www.w3.org/2000/svg}text"))
        assert root.find("{http://www.w3.org/2000/svg}polyline") is not None
        assert "bounces" in texts
    assert "trapped" in Path(paths[2]).read_text(encoding="utf-8")
