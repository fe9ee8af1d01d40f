"""An independent checker for pipechain certificates (formats ``pipechain-cert/1``, ``/2``, ``/3``).

``check(answer)`` reads an answer (a ``partition`` or fixed-slope ``prove`` answer) that
holds the spec (``chain`` and ``start``, at the top level or under ``"spec"``) and a
``certificate``, and returns ``Result(accepted, reason)``.  It imports nothing from
``solver``: it rebuilds the chain from ``lengths``/``turns``/``exit`` (certcheck.replay),
reads exact numbers itself (certcheck.numbers, plain ``fractions.Fraction``) and reads
the spec's number text (its slope, a summary's ends) with its one reader of text,
:mod:`certcheck.expression` (rationals, ``+ - * /``, ``**``, roots, nested radicals,
``tan``/``sin``/``cos`` of rational multiples of ``pi``; never ``eval``).

What is checked, and why it suffices:

1. The certificate's slope equals the spec's slope, and its field is Q, a real
   quadratic field given by an irreducible minimal polynomial and an isolating interval,
   or Q(theta) for theta of degree 3 to 32, given by a squarefree polynomial with one
   root in the interval (:mod:`certcheck.fields`: exact signs without an irreducibility
   test).  The spec's text is evaluated in Q or Q(sqrt d) when its roots lie there, else
   in the checker's own field built from the text, the certificate's theta mapped into
   it (:mod:`certcheck.expression`).
2. ``cover`` alternates open pieces and points, ``(0, x1), x1, (x1, x2), ..., (xn, 1)``,
   with ``0 < x1 < ... < xn < 1``: every height in (0, 1) lies in exactly one entry.
3. Each entry's steps are replayed from the entrance with ``y0`` symbolic (points: ``y0``
   fixed).  Every branch of the motion (which line is reached first, how many walls a
   corridor crossing touches) is a sign condition on an affine form in ``y0``; it is
   checked at the piece's two ends (an affine form that is >= 0 at both closed ends and
   not 0 at both is > 0 on the open interval).  So every height of the piece follows the
   same walls to the same final event, and the outcome and bounce count the replay
   derives -- from the geometry, not from the certificate -- are the entry's claims.
4. If the answer carries a summary (``intervals``/``points``), it is the cover with
   neighbours of one outcome merged, maximal, with matching endpoints and outcomes.
5. A ``claim`` (a fixed-slope prove: for-all / exists over outcomes) has the verdict
   that the checked outcomes imply.

Format ``/2`` differs from ``/1`` only in that an entry's steps may be compressed (runs
and rules, :mod:`certcheck.steps`): they are expanded lazily, within the length the
entry claims, and replayed step by step as a plain list is.  Format ``/3`` adds jumps,
``{"repeat": items, "times": m}``: a block checked once for all its ``m`` repetitions,
with the repetition index a variable of the affine forms beside ``y0``
(:mod:`certcheck.jumps` states why that suffices: every sign condition affine in the
index, checked at its two ends; the block's end its start moved by a constant, so by
induction every repetition follows it), and shifted jumps ``{"repeat": items, "times":
m, "shift": p}``: each repetition ``p`` segments further on in the same local state,
checked by one replay and a comparison of the chain's segments over the range the
repetitions read (alike segments, alike steps).  The work is bounded per certificate
(``certcheck.jumps.MAX_WORK`` steps replayed and segments compared).

An atlas certificate (format ``pipechain-atlas-cert/1`` or ``/2``, the cells of a slope
range) is checked by :func:`certcheck.atlas.check_atlas`; a network partition's
(``pipechain-network-cert/1``, one opening's offsets at a rational slope) by
:func:`certcheck.network.check_network`; a network atlas's
(``pipechain-network-atlas-cert/1``, one opening's offsets over a slope range) by
:func:`certcheck.network_atlas.check_network_atlas`.

Not supported (``accepted: false``, reason ``unsupported: ...``): slopes of degree over
32, slope expressions outside the grammar, free starts, undecided pieces.
"""

from __future__ import annotations

from dataclasses import dataclass
from fractions import Fraction
from typing import Any

from certcheck.atlas import ATLAS_FORMATS, check_atlas
from certcheck.expression import Reader, UnsupportedText
from certcheck.jumps import Jumps
from certcheck.network import NETWORK_FORMAT, check_network
from certcheck.network_atlas import NETWORK_ATLAS_FORMAT, check_network_atlas
from certcheck.numbers import Field, Number, parse_rational, sign
from certcheck.replay import Chain, Domain, Reject, Walk, check_verdict, replay
from certcheck.steps import steps_of

__all__ = ["FORMAT", "FORMATS", "Result", "check"]

FORMAT = "pipechain-cert/3"
FORMATS = ("pipechain-cert/1", "pipechain-cert/2", FORMAT)
"""The formats read: ``/3`` may jump (:mod:`certcheck.jumps`), ``/2`` may compress steps,
``/1`` may not."""
OUTCOMES = ("exit", "returned", "corner")


@dataclass(frozen=True)
class Result:
    accepted: bool
    reason: str

    def as_json(self) -> dict[str, Any]:
        return {"accepted": self.accepted, "reason": self.reason}


class Unsupported(Exception):
    pass


def check(answer: dict[str, Any]) -> Result:
    """Accept the answer's certificate, or say why not (module docstring)."""
    cert = answer.get("certificate") if isinstance(answer, dict) else None
    if isinstance(cert, dict) and cert.get("format") == NETWORK_FORMAT:
        return Result(*check_network(cert))   # it holds its own network
    if isinstance(cert, dict) and cert.get("format") == NETWORK_ATLAS_FORMAT:
        return Result(*check_network_atlas(cert))
    try:
        return Result(True, _check(answer))
    except (Unsupported, UnsupportedText) as exc:
        return Result(False, f"unsupported: {exc}")
    except NotImplementedError as exc:
        return Result(False, str(exc))
    except Reject as exc:
        return Result(False, f"rejected: {exc}")
    except (KeyError, IndexError, TypeError, ValueError, ZeroDivisionError, AttributeError,
            RecursionError) as exc:
        return Result(False, f"rejected: malformed ({type(exc).__name__}: {exc})")


def _check(answer: dict[str, Any]) -> str:
    spec = answer.get("spec", answer)
    cert = answer["certificate"]
    if isinstance(cert, dict) and cert.get("format") in ATLAS_FORMATS:
        result = check_atlas(cert)   # an atlas's certificate holds its own chain
        if not result.accepted:
            raise Reject(result.reason.removeprefix("rejected: "))
        return result.reason
    if not isinstance(cert, dict) or cert.get("format") not in FORMATS:
        raise Reject(f"format must be one of {FORMATS!r}")
    compressed = cert["format"] != FORMATS[0]
    chain = spec["chain"]
    if any(j != "square" for j in chain.get("joints") or []):
        # a certificate covers the square chain only: never accept one for circular joints
        raise Unsupported("circular joints (chain.joints)")
    ch = Chain([parse_rational(x) for x in chain["lengths"]], list(chain.get("turns", [])),
               chain.get("exit", "end"))
    start = spec["start"]
    if "point" in start or "velocity" in start:
        raise Unsupported("free starts")
    heading = start.get("heading", "up")
    if heading not in ("up", "down") or cert["heading"] != heading:
        raise Reject("heading differs from the spec")
    field = Field(cert["field"])
    jumps = Jumps(field) if cert["format"] == FORMAT else None
    slope = field.num(cert["slope"])
    if sign(slope) <= 0:
        raise Reject("slope differs from the spec")
    try:   # the spec's text read for the certificate's field (certcheck.expression)
        reader = Reader(field, slope, str(start["slope"]))
    except ValueError as exc:
        raise Reject(f"slope differs from the spec ({exc})") from None
    cover = cert["cover"]
    if not isinstance(cover, list) or len(cover) % 2 != 1:
        raise Reject("cover must alternate pieces and points, starting and ending with a piece")
    for j, entry in enumerate(cover):   # before any replay: an undecided piece is no proof
        if isinstance(entry, dict) and entry.get("outcome", OUTCOMES[0]) not in OUTCOMES:
            raise Unsupported(f"cover[{j}] has outcome {entry['outcome']!r}")
    prev: Number = Fraction(0)
    outcomes = []
    for j, entry in enumerate(cover):
        if j % 2 == 0:
            lo, hi = field.num(entry["from"]), field.num(entry["to"])
            if lo != prev or not lo < hi:
                raise Reject(f"cover[{j}]: piece ({lo}, {hi}) does not continue at {prev}")
            dom, prev = Domain(lo, hi, point=False), hi
        else:
            y = field.num(entry["y0"])
            if y != prev:
                raise Reject(f"cover[{j}]: point {y} is not the end {prev} of the piece before")
            dom = Domain(y, y, point=True)
        try:
            got = replay(ch, slope, heading, dom,
                         steps_of(entry["steps"], compressed=compressed)) if jumps is None \
                else jumps.replay(Walk(ch, slope, heading, dom), entry["steps"])
        except Reject as exc:
            raise Reject(f"cover[{j}]: {exc}") from None
        if got != (entry["outcome"], entry["bounces"]):
            raise Reject(f"cover[{j}]: replay gives {got}, claimed "
                         f"{(entry['outcome'], entry['bounces'])}")
        outcomes.append(entry["outcome"])
    if prev != 1:
        raise Reject("the last piece does not end at 1")
    if "intervals" in answer:
        _summary(answer, cover, field, reader)
    if "claim" in cert:
        _claim(cert["claim"], outcomes)
        if answer.get("verdict", cert["claim"]["verdict"]) != cert["claim"]["verdict"]:
            raise Reject("the answer's verdict is not the certificate's claim")
    elif "verdict" in answer:
        raise Reject("a verdict without a claim in the certificate")
    return f"{len(cover) // 2 + 1} pieces and {len(cover) // 2} points checked"


def _summary(answer: dict[str, Any], cover: list[dict[str, Any]], field: Field,
             reader: Reader) -> None:
    """The answer's maximal intervals and points are the cover, merged."""
    merged: list[list[Any]] = []   # [from, to, outcome]
    points: list[list[Any]] = []   # [y0, outcome]
    for j in range(0, len(cover), 2):
        piece = cover[j]
        if j and merged[-1][2] == piece["outcome"] == cover[j - 1]["outcome"]:
            merged[-1][1] = piece["to"]
            continue
        if j:
            points.append([cover[j - 1]["y0"], cover[j - 1]["outcome"]])
        merged.append([piece["from"], piece["to"], piece["outcome"]])
    claimed = [(iv["from"], iv["to"], iv["outcome"]) for iv in answer["intervals"]]
    if len(claimed) != len(merged) or len(answer.get("points", [])) != len(points):
        raise Reject("the summary's intervals or points differ from the cover")
    for (a, b, out), (ca, cb, cout) in zip(merged, claimed):
        if out != cout or not reader.same(ca, field.num(a)) or \
                not reader.same(cb, field.num(b)):
            raise Reject(f"summary interval ({ca}, {cb}) {cout} differs from the cover")
    for (y, out), pt in zip(points, answer.get("points", [])):
        if pt["outcome"] != out or not reader.same(pt["y0"], field.num(y)):
            raise Reject(f"summary point {pt['y0']} differs from the cover")


def _claim(claim: dict[str, Any], outcomes: list[str]) -> None:
    wanted = set(claim["outcomes"])
    if not wanted <= set(OUTCOMES) or not wanted:
        raise Reject("claim outcomes must be among exit, returned, corner")
    inside = [o in wanted for o in outcomes]
    check_verdict(claim, inside)



