"""Claims over slope ranges read the certified atlas, not a grid of slopes."""

from __future__ import annotations

from gmpy2 import mpq

import proofs_check.claims.periodicity as periodicity
from proofs_check.toolkit.atlases import certified_atlas
from proofs_check.toolkit.pipes import pipe
from proofs_check.toolkit.slope_sweeps import irr_checks
from solver.verdicts import Verdict


def test_the_shallow_repair_holds_on_every_slope_of_the_atlas_range():
    check = periodicity._shallow_second_route([])
    assert check.verdict is Verdict.CHECKED   # every slope of [1/8, 1], finitely many pipes
    assert check.evidence["slopes"] == ["1/8", "1"]
    assert "certcheck.atlas" in check.reason


def test_a_wrong_corner_line_is_refuted_with_a_replayed_start(monkeypatch):
    monkeypatch.setattr(periodicity, "_corner_lines", lambda L: ((mpq(1), L - 1, False),))
    check = periodicity._shallow_second_route([])
    assert check.verdict is Verdict.REFUTED
    cex = check.counterexample
    assert cex["outcome"] == cex["replayed"]["outcome"] == "corner"
    assert cex["expected"] == "exit"


def test_the_irrational_counterexample_holds_on_a_slope_interval():
    around = irr_checks()["not_returned"].evidence["atlas_around_the_counterexample"]
    assert around["cell_outcome"] == "returned"
    lo, hi = (mpq(x) for x in around["every_slope_in"])
    assert lo < hi
    assert lo * lo < 6 < hi * hi
    assert around["certificate"].startswith("4 cells")


def test_an_incomplete_atlas_is_not_certified():
    cert = certified_atlas(pipe(mpq(3)), "up", mpq(1, 8), mpq(1), budget=2)
    assert not cert.decided
    assert "incomplete" in cert.reason


def test_guaranteed_segments_over_a_slope_interval_fail_only_at_single_heights():
    from proofs_check.toolkit.classes import HALVES
    from proofs_check.toolkit.slope_atlas import range_scan, range_witness

    scan = range_scan((1,), HALVES, "1/4", "1", 1)   # odd segments, every s in [1/4, 1]
    assert scan.complete
    assert scan.chains == 15
    assert scan.fails
    assert not any(el.spread for _, el, _ in scan.fails)
    assert all(how == "corner" for _, _, bad in scan.fails for _, how in bad)
    c, el, bad = scan.fails[0]
    cex = range_witness(c, el, bad, why="test")
    assert cex["outcome"] == "corner"
    assert cex["segment"] == 1


def test_a_segment_steeper_than_one_fails_on_whole_cells_of_the_atlas():
    from proofs_check.toolkit.classes import HALVES
    from proofs_check.toolkit.slope_atlas import range_scan, range_witness

    scan = range_scan((1,), HALVES, "2", "3", 1)     # relative slope s > 1: no guarantee
    spread = [(c, el, bad) for c, el, bad in scan.fails if el.kind == "cell"]
    assert spread
    cex = range_witness(*spread[0], why="test")
    assert cex["outcome"] == "returned"


def test_the_guaranteed_segment_grids_keep_only_the_slopes_no_atlas_interval_covers():
    from proofs_check.claims.exit_guarantees import (
        ABOVE,
        BELOW,
        EVEN_RANGES,
        ODD_RANGES,
        _grid_rows,
    )

    # k = 1 below pi/4 and k = 2 on [1, 2] are the atlas's alone
    assert _grid_rows(BELOW, (1, 2), ODD_RANGES) == ((2, BELOW),)
    assert _grid_rows(ABOVE, (2,), EVEN_RANGES) == ((2, ("3",)),)
    assert _grid_rows(("1",), (1, 2), ODD_RANGES) == ()
