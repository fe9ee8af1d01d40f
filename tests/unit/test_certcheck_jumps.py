"""The jump's sign rule (certcheck.jumps, certcheck.replay.Domain): a form affine in ``y0``
and the repetition indices has a sign on the whole piece and every repetition iff it has
it at the two ends in ``y0`` at every corner of the indices' box.  So a block whose last
repetition reaches a wall or a corner (a form that vanishes only at ``t = m - 1``) is
rejected, and a form in an index no jump is checking is never taken for a constant."""

from __future__ import annotations

from fractions import Fraction

import pytest

from certcheck.replay import Aff, Domain, Reject

F = Fraction


def _ok(dom: Domain, f: Aff, want: str) -> bool:
    try:
        dom.sign(f, want, "test")
    except Reject:
        return False
    return True


def test_a_form_that_vanishes_at_the_last_repetition_only():
    dom = Domain(F(0), F(1), point=False)
    dom.levels.append(4)                      # t in 0..4
    f = Aff(F(4), 0, (F(-1),))                # 4 - t: 0 at t = 4 only
    assert _ok(dom, f, ">=")
    assert not _ok(dom, f, ">")               # the last repetition meets the line
    assert _ok(dom, Aff(F(5), 0, (F(-1),)), ">")
    assert not _ok(dom, Aff(F(0), 0, (F(1),)), "=")   # t is 0 at one end only


def test_y0_and_the_index_together():
    dom = Domain(F(0), F(1), point=False)
    dom.levels.append(5)
    # y0 - t/10 + 1/2 on (0, 1) x 0..5: its least value, at y0 -> 0 and t = 5, is 0
    f = Aff(F(1, 2), F(1), (F(-1, 10),))
    assert _ok(dom, f, ">")                   # > 0 on the open piece: 0 only at its end
    assert not _ok(dom, f - F(1, 100), ">")
    point = Domain(F(1, 3), F(1, 3), point=True)
    point.levels += [2, 3]                    # two levels: t0 in 0..2, t1 in 0..3
    g = Aff(F(1), F(0), (F(1, 3), F(-1, 3)))  # 1 + t0/3 - t1/3: 0 at (0, 3)
    assert _ok(point, g, ">=")
    assert not _ok(point, g, ">")
    assert _ok(point, g + F(1, 1000), ">")


def test_a_form_in_an_index_left_behind_is_rejected_not_read_as_constant():
    f = Aff(F(1), 0, (F(0), F(2)))
    assert f.const() is None
    assert Aff(F(1), 0, (F(0),)).const() == 1
    dom = Domain(F(0), F(1), point=False)
    dom.levels.append(3)
    with pytest.raises(Reject, match="index of a jump already left"):
        dom.sign(f, ">", "test")
