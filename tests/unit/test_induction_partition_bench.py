"""The partition bench's functions (bench/induction_partition.py): a row holds both
sides' counts, and its ``equal`` catches a difference in an interval, a point or an
itinerary."""

from __future__ import annotations

import dataclasses

from gmpy2 import mpq

from bench import induction_partition as ipb
from bench import step_growth as sg
from solver.engine.induction.partition import induced_partition
from solver.partition import partition


def test_a_row_holds_both_sides_and_agrees() -> None:
    spec = sg._with(sg.CHAIN_A, slope="1/1000")
    row = ipb.row("chain A 1/10^3", spec, 30.0)
    assert row["induced"] == "yes"
    assert row["equal"] is True
    assert (row["pieces"], row["induced_pieces"], row["intervals"], row["points"]) == (3, 3, 3, 2)
    assert row["windows"] == 1
    assert row["batches"] > 0
    assert all(isinstance(row[k], float) for k in ("partition_s", "induced_s"))


def test_agree_catches_a_changed_interval_point_or_itinerary() -> None:
    chain, slope = sg.chain_of(sg.CHAIN_A), mpq(1, 97)
    ref, got = partition(chain, slope, induction=False), induced_partition(chain, slope)
    assert got is not None
    assert ipb.agree(ref, got) is True
    first = got.intervals[0]
    bounced = dataclasses.replace(first, bounces=(first.bounces[0] + 1, first.bounces[1]))
    assert ipb.agree(ref, dataclasses.replace(got, intervals=(bounced, *got.intervals[1:]))) \
        is False
    legs = tuple(first.itineraries[0])
    moved = ((legs[0][0] + 1, legs[0][1]), *legs[1:])
    other = dataclasses.replace(first, itineraries=(moved,))
    assert ipb.agree(ref, dataclasses.replace(got, intervals=(other, *got.intervals[1:]))) \
        is False
    assert ipb.agree(ref, dataclasses.replace(got, points=got.points[1:])) is False


def test_long_itineraries_are_sampled(monkeypatch) -> None:
    legs = tuple((1 + j % 3, "forward") for j in range(300))
    assert ipb._same(legs, legs)
    monkeypatch.setattr(ipb, "EXACT_LEGS", 10)
    assert ipb._same(legs, tuple(legs))
    assert not ipb._same(legs, (*legs[:-1], (9, "forward")))   # the last 50 are read
