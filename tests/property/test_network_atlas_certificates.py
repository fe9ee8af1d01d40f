"""The independent network atlas checker (certcheck/network_atlas.py) on random networks.

Every complete random network atlas's certificate (solver/networks/atlas_certificate.py)
is accepted, directly and through ``certcheck.check`` (the entry point of
``/v1/certify``), and its claims hold at random exact points (the engine agrees).  Each
corruption is rejected: a cell's vertex moved, a cell dropped, an edge piece dropped, a
vertex moved off its place, an element's outcome, opening or bounce count changed, the
claim's verdict made wrong, and a network wall moved where the paths of a cell bounce
(a notch at its first bounce point).  Soundness demands each rejection (none is
hard-coded to a known network): a moved vertex or a dropped cell breaks the tiling, a
dropped piece or vertex the skeleton, a changed claim the replay, and the notch splits
the cell's starts between two first pieces.
"""

from __future__ import annotations

import copy
import random
from fractions import Fraction

from gmpy2 import mpq

import certcheck
from certcheck.network_atlas import check_network_atlas
from solver.networks import OpeningStart, run_network
from solver.networks.atlas import network_atlas
from solver.networks.atlas_certificate import network_atlas_certificate
from tests.budget import FAST, examples
from tests.networks_random import KINDS, draw

CASES = examples(40, fast=5)
CELLS = 8 if FAST else 30
"""The cells an atlas may find; an atlas that stops there is incomplete (built, then
skipped where complete ones are wanted): 8 under make test-fast."""
WORDS = ["corner", "exit", "returned"]


def _q(x: Fraction) -> mpq:
    return mpq(x.numerator, x.denominator)


def _f(x) -> Fraction:
    return Fraction(int(x.numerator), int(x.denominator))


def _atlases(seed: int, n: int, *, complete: bool = True):
    """``n`` random atlases (complete ones only, unless ``complete`` is False) with the
    certificate of "for all starts, an outcome word", proved or unknown."""
    rng = random.Random(seed)
    made = tried = 0
    while made < n:
        _, net, _ = draw(rng, KINDS[tried % len(KINDS)])
        tried += 1
        if not net.openings:
            continue
        name = rng.choice(net.openings).name
        a = mpq(rng.randint(2, 12), 4)
        at = network_atlas(net, name, rng.choice(("up", "down")),
                           slopes=(a, a + mpq(rng.randint(1, 6), 12)), budget=CELLS,
                           comparisons=50_000)
        decided = all(pc.outcome.value != "undecided" for e in at.edges for pc in e.pieces)
        if (complete and not at.complete) or (at.complete and not decided):
            continue   # (an undecided edge piece in a complete tiling: a skeleton's gap)
        made += 1
        verdict = "proved" if at.complete else "unknown"
        yield at, network_atlas_certificate(at, {"quantifier": "for-all", "outcomes": WORDS,
                                                 "verdict": verdict})


def _elements(cert):
    return [(kind, j) for kind in ("cells", "edges", "vertices")
            for j in range(len(cert[kind]))]


def _mean(pts):
    return (sum(Fraction(p[0]) for p in pts) / len(pts),
            sum(Fraction(p[1]) for p in pts) / len(pts))


def _run(at, offset: Fraction, u: Fraction, trace: int | None = None):
    return run_network(at.network, OpeningStart(at.opening, _q(offset), _q(1 / u), at.heading),
                       trace_cap=trace)


def _rejected(cert) -> bool:
    accepted, reason = check_network_atlas(cert)
    return not accepted and reason.startswith("rejected")


def test_atlases_are_accepted_and_agree_with_the_engine():
    rng = random.Random(51)
    checked = 0
    for at, cert in _atlases(5100, CASES, complete=False):
        accepted, reason = check_network_atlas(cert)
        assert accepted, (reason, at.network.as_json(), at.opening, at.slopes)
        assert certcheck.check({"certificate": cert}).accepted
        # the accepted claims hold at a random point of a random cell and edge piece
        c = rng.choice(cert["cells"])
        ws = [rng.randint(1, 100) for _ in c["vertices"]]
        pt = tuple(sum(w * Fraction(v[k]) for w, v in zip(ws, c["vertices"])) / sum(ws)
                   for k in (0, 1))
        d = _run(at, *pt)
        assert (d.outcome.value, d.opening, d.bounces) == (c["outcome"], c["opening"],
                                                            c["bounces"])
        e = rng.choice(cert["edges"])
        w = Fraction(rng.randint(1, 99), 100)
        p, q = (tuple(map(Fraction, e[k])) for k in ("from", "to"))
        d = _run(at, p[0] + w * (q[0] - p[0]), p[1] + w * (q[1] - p[1]))
        assert (d.outcome.value, d.opening, d.bounces) == (e["outcome"], e["opening"],
                                                            e["bounces"])
        checked += 1
        if not at.complete:
            # nothing undecided may be claimed proved
            bad = copy.deepcopy(cert)
            bad["claim"]["verdict"] = "proved"
            assert _rejected(bad)
    assert checked == CASES


def test_corruptions_are_rejected():
    rng = random.Random(52)
    seen = {"outcome": 0, "opening": 0, "bounces": 0, "cell vertex": 0, "cell dropped": 0,
            "edge dropped": 0, "vertex moved": 0, "verdict": 0}
    for at, cert in _atlases(5200, CASES):
        names = [o.name for o in at.network.openings]
        kind, j = rng.choice(_elements(cert))
        bad = copy.deepcopy(cert)
        e = bad[kind][j]
        if e["outcome"] == "corner":
            e.update(outcome="exit", opening=names[0])
        else:
            e.update(outcome="corner", opening=None)
        assert _rejected(bad), (kind, j, e)
        seen["outcome"] += 1
        reaching = [(k, i) for k, i in _elements(cert) if cert[k][i]["opening"] is not None]
        if len(names) > 1 and reaching:
            k, i = rng.choice(reaching)
            bad = copy.deepcopy(cert)
            bad[k][i]["opening"] = rng.choice([n for n in names if n != cert[k][i]["opening"]])
            assert _rejected(bad), (k, i)
            seen["opening"] += 1
        bad = copy.deepcopy(cert)
        bad[kind][j]["bounces"] += rng.choice((1, -1)) if cert[kind][j]["bounces"] else 1
        assert _rejected(bad)
        seen["bounces"] += 1
        # a cell's vertex moved by a small nonzero step
        bad = copy.deepcopy(cert)
        poly = rng.choice(bad["cells"])["vertices"]
        i = rng.randrange(len(poly))
        step = [Fraction(rng.randint(-3, 3), 1000) for _ in range(2)]
        if step == [0, 0]:
            step[0] = Fraction(1, 1000)
        poly[i] = [str(Fraction(poly[i][k]) + step[k]) for k in (0, 1)]
        assert _rejected(bad), (poly, i, step)
        seen["cell vertex"] += 1
        for what, key in (("cell dropped", "cells"), ("edge dropped", "edges")):
            bad = copy.deepcopy(cert)
            del bad[key][rng.randrange(len(bad[key]))]
            assert _rejected(bad), what
            seen[what] += 1
        if cert["vertices"]:
            bad = copy.deepcopy(cert)
            v = rng.choice(bad["vertices"])
            v["point"] = [str(Fraction(v["point"][0]) + Fraction(1, 997)), v["point"][1]]
            assert _rejected(bad)
            seen["vertex moved"] += 1
        bad = copy.deepcopy(cert)
        bad["claim"]["verdict"] = "refuted"
        assert _rejected(bad)
        met = {cert[k][i]["outcome"] for k, i in _elements(cert)}
        never = [o for o in WORDS if o not in met]
        if never:
            bad["claim"] = {"quantifier": "exists", "outcomes": never, "verdict": "proved"}
            assert _rejected(bad)
        bad["claim"] = {"quantifier": "for-all", "outcomes": sorted(met)[1:] or ["x"],
                        "verdict": "proved"}
        assert _rejected(bad)
        seen["verdict"] += 1
    assert min(seen.values()) >= CASES // 5, seen


def test_a_wall_moved_where_a_cell_bounces_is_rejected():
    """A small square notch on the wall at the first bounce point of a cell's middle start:
    the cell's starts near it now meet the notch first, the others the old wall (the notch
    is narrower than the stretch of wall their first bounces cover), so no single
    replay holds on the cell."""
    notched = 0
    for at, cert in _atlases(5300, CASES):
        cells = [c for c in cert["cells"] if c["bounces"] > 0]
        if not cells:
            continue
        c = max(cells, key=lambda c: len(c["vertices"]))
        poly = [tuple(map(Fraction, v)) for v in c["vertices"]]
        mid = _mean(poly)
        hit = _run(at, *mid, trace=1).trace[0]
        # the first bounces of starts nearer the vertices: the wall they cover
        near = [_run(at, *(mid[k] + (v[k] - mid[k]) * Fraction(9, 10) for k in (0, 1)),
                     trace=1).trace[0] for v in poly]
        spread = [min(_f(h) - min(_f(n[k]) for n in near), max(_f(n[k]) for n in near) - _f(h))
                  for k, h in enumerate(hit)]
        rho = min(x for x in spread if x > 0)
        eps = rho / 2
        bad = copy.deepcopy(cert)
        hx, hy = _f(hit[0]), _f(hit[1])
        bad["network"]["rectangles"].append([str(hx - eps), str(hy - eps), str(hx + eps),
                                             str(hy + eps)])
        assert _rejected(bad), (at.network.as_json(), c, hit, eps)
        notched += 1
    assert notched >= CASES // 2
