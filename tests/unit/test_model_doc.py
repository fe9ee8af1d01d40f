"""docs/model.md is the project's contract: its worked cases are decided as it says."""

from __future__ import annotations

import re
from pathlib import Path

import pytest

from solver import decide
from solver.numbers.exact import to_text

MODEL = Path(__file__).resolve().parents[2] / "docs" / "model.md"
ROW = re.compile(r"^\| \[([^\]]*)\] \| \[([^\]]*)\] \| (\w+) \| (\S+) \| (\S+) \| (\w+) \| "
                 r"(\w+) \| (\d+) \| \(([^,]+), ([^)]+)\) \|$")


def worked_cases() -> list[tuple[str, ...]]:
    rows = [ROW.match(line) for line in MODEL.read_text(encoding="utf-8").splitlines()]
    return [m.groups() for m in rows if m]


def test_the_model_has_its_worked_cases() -> None:
    assert len(worked_cases()) >= 5


@pytest.mark.parametrize("case", worked_cases(), ids=lambda c: f"L{c[0]}-y{c[3]}-s{c[4]}")
def test_worked_case(case: tuple[str, ...]) -> None:
    lengths, turns, exit_, y0, slope, heading, outcome, bounces, x, y = case
    spec = {
        "chain": {"lengths": [t.strip() for t in lengths.split(",")],
                  "turns": [t.strip() for t in turns.split(",") if t.strip()],
                  "exit": exit_},
        "start": {"y0": y0, "slope": slope, "heading": heading},
    }
    d = decide(spec)
    assert d.outcome.value == outcome
    assert d.bounces == int(bounces)
    assert d.at is not None
    assert [to_text(d.at[0]), to_text(d.at[1])] == [x.strip(), y.strip()]
