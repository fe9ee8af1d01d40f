"""The exact escape map: one polygon per atlas cell, in its outcome's colour, at its vertices."""

from __future__ import annotations

import json
import xml.etree.ElementTree as ET

from gmpy2 import mpq

from solver.atlas import atlas, guarantee
from solver.engine import EntranceStart, run
from solver.geometry import Chain
from solver.numbers.parse import parse_rational
from solver.render import COLOURS
from solver.render_atlas import atlas_svg, itinerary_text, slope_ticks

SVG = "{http://www.w3.org/2000/svg}"
CHAIN = Chain.build([mpq(5), mpq(3), mpq(4)], ["right", "left"])


def _polygons(root, cls):
    return [p for p in root.iter(f"{SVG}polygon") if p.get("class", "").split()[0] == cls]


def test_one_polygon_per_cell_in_its_outcome_colour_with_a_start_inside_it():
    at = atlas(CHAIN, "up", slopes=("1", "4"))
    root = ET.fromstring(atlas_svg(at, guarantee(CHAIN, "up", slopes=("1", "4"), atlas_=at)))
    cells = _polygons(root, "cell")
    assert sorted(int(p.get("data-cell")) for p in cells) == [c.id for c in at.cells]
    by_id = {c.id: c for c in at.cells}
    for p in cells:
        c = by_id[int(p.get("data-cell"))]
        assert p.get("data-outcome") == c.outcome.value
        assert p.get("fill") == COLOURS[c.outcome.value]
        assert len(p.get("points").split()) == len(c.polygon)
        assert p.get("data-itinerary") == itinerary_text(c.itinerary)
    # the start a viewer replays on a click is inside its cell: the engine agrees
    for p in cells[:12]:
        y0, s = (mpq(parse_rational(p.get(k), field=k)) for k in ("data-y0", "data-slope"))
        d = run(CHAIN, EntranceStart(y0, s, "up"))
        assert (d.outcome.value, d.bounces) == (p.get("data-outcome"),
                                                int(p.get("data-bounces")))
    assert not _polygons(root, "undecided")


def test_the_vertices_are_placed_on_an_axis_linear_in_u():
    at = atlas(Chain.build([mpq(2)], []), "up", slopes=("1/2", "2"))
    root = ET.fromstring(atlas_svg(at, width=420, height=300))
    xs = sorted({float(pt.split(",")[0]) for p in _polygons(root, "cell")
                 for pt in p.get("points").split()})
    # u runs from 1/B (right) to 1/A (left) across the 420 - 48 - 16 pixels of the plot
    assert (xs[0], xs[-1]) == (48.0, 404.0)
    ticks = [t.text for t in root.iter(f"{SVG}text") if t.get("class") == "tick"]
    assert ticks[0] == "1/2"
    assert ticks[-1] == "2"
    assert "1" in ticks


def test_guaranteed_slopes_are_marked_with_their_exact_ends():
    at = atlas(CHAIN, "up", slopes=("1", "4"))
    g = guarantee(CHAIN, "up", slopes=("1", "4"), atlas_=at)
    root = ET.fromstring(atlas_svg(at, g))
    marks = [e for e in root.iter() if e.get("class") == "guarantee"]
    assert [(m.tag[len(SVG):], m.get("data-from"), m.get("data-to")) for m in marks] == [
        ("circle", "1", "1"), ("rect", "4/3", "3/2")]
    assert all(m.get("fill") == COLOURS["exit"] for m in marks)


def test_an_incomplete_atlas_draws_its_undecided_regions():
    at = atlas(CHAIN, "up", slopes=("1", "2"), budget=3)
    root = ET.fromstring(atlas_svg(at))
    assert len(_polygons(root, "cell")) == 3
    assert len(_polygons(root, "undecided")) == len(at.undecided) > 0
    assert root.get("data-complete") == "false"


def test_ticks_and_itineraries():
    assert slope_ticks(mpq(1), mpq(4))[0] == 1
    assert slope_ticks(mpq(1), mpq(4))[-1] == 4
    assert itinerary_text([(1, "forward"), (1, "backward")]) == "R1→ R1←"
    assert itinerary_text([(1, "forward")] * 3, limit=2) == "R1→ R1→ … (3 legs)"


def test_cli_map_over_a_range_is_the_exact_map(tmp_path, capsys):
    from cli.main import main

    spec = tmp_path / "spec.json"
    spec.write_text(json.dumps({"chain": {"lengths": ["5", "3", "4"],
                                          "turns": ["right", "left"]},
                                "start": {"heading": "up"}}))
    out = tmp_path / "map.svg"
    assert main(["map", str(spec), "--slopes", "1:4", "-o", str(out)]) == 0
    summary = json.loads(capsys.readouterr().out)
    assert summary["cells"] == 50
    assert summary["complete"] is True
    assert [iv["from"] for iv in summary["exit_slopes"]] == ["1", "4/3"]
    root = ET.fromstring(out.read_text())
    assert len(_polygons(root, "cell")) == 50
    assert main(["map", str(spec), "--slopes", "1:4", "-o", str(tmp_path / "m.png")]) == 2
    assert json.loads(capsys.readouterr().out)["error"]["field"] == "format"
