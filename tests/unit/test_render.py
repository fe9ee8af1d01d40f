"""Pictures are well-formed SVG / PNG and show what was computed."""

from __future__ import annotations

import json
import xml.etree.ElementTree as ET

from gmpy2 import mpq

from cli.main import main
from solver.engine import EntranceStart, run
from solver.geometry import Chain
from solver.partition import partition
from solver.render import COLOURS, escape_map_svg, partition_svg, trajectory_svg

SVG = "{http://www.w3.org/2000/svg}"


def test_trajectory_svg_marks_walls_openings_bounces_and_outcome():
    chain = Chain.build([mpq(6), mpq(3), mpq(4)], ["left", "right"], "end")
    d = run(chain, EntranceStart(mpq(1, 3), mpq(3, 2), "up"), trace_cap=100)
    root = ET.fromstring(trajectory_svg(chain, d, start=(0, mpq(1, 3))))
    assert len(root.findall(f"{SVG}polygon")) == 1
    assert len(root.findall(f"{SVG}line")) == 2  # the two openings
    circles = root.findall(f"{SVG}circle")
    # a dot per polygon vertex, a dot per bounce, a ring at the final event
    assert len(circles) == len(chain.polygon) + d.bounces + 1
    assert d.outcome.value in "".join(root.itertext())


def test_partition_strip_has_a_bar_per_interval():
    chain = Chain.build([mpq(5)], [], "right")
    p = partition(chain, mpq(5, 2))
    root = ET.fromstring(partition_svg(p))
    bars = [r for r in root.findall(f"{SVG}rect") if r.get("fill") in COLOURS.values()]
    assert len(bars) == len(p.intervals) == 2


def test_escape_map_svg_and_png(tmp_path):
    chain = Chain.build([mpq(5)], [], "right")
    cols = [(s, partition(chain, s)) for s in (mpq(1), mpq(2), mpq(3))]
    ET.fromstring(escape_map_svg(cols))
    spec = tmp_path / "c.json"
    spec.write_text(json.dumps({"chain": chain.as_json(), "start": {"heading": "up"}}))
    out = tmp_path / "map.png"
    assert main(["map", str(spec), "--slopes", "1:3:5", "-o", str(out)]) == 0
    assert out.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
