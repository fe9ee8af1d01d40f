"""Counterexamples are replayed by the engine before they are reported."""

from __future__ import annotations

from typing import Any

from gmpy2 import mpq

from solver.answer import decision_json
from solver.decide import decide
from solver.errors import ReplayMismatch
from solver.numbers.exact import to_text

__all__ = ["pipe_spec", "replay"]


def pipe_spec(
    lengths: list[Any], turns: list[str], exit_: str, y0: Any, slope: Any, heading: str = "up"
) -> dict[str, Any]:
    """A canonical spec with exact number strings."""
    return {
        "chain": {
            "lengths": [to_text(mpq(x)) for x in lengths],
            "turns": list(turns),
            "exit": exit_,
        },
        "start": {
            "y0": to_text(mpq(y0)),
            "slope": slope if isinstance(slope, str) else to_text(slope),
            "heading": heading,
        },
    }


def replay(
    spec: dict[str, Any], *, expect: set[str] | None = None, trace: int | None = None
) -> dict[str, Any]:
    """Decide ``spec`` with the engine; ``{"spec", "outcome", "bounces", "at", ...}``.

    With ``expect``, an outcome outside it raises :class:`ReplayMismatch`.
    """
    d = decide(spec, trace=trace)
    out = {"spec": spec, **decision_json(d)}
    if expect is not None and d.outcome.value not in expect:
        raise ReplayMismatch(f"replay gave {d.outcome.value}, expected one of {sorted(expect)}")
    return out
