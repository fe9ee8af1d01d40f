"""The spec's optional ``chain.joints``: one entry per turn, ``"square"`` or
``{"inner_radius": "r"}`` with ``r`` an exact rational ``>= 0``."""

from __future__ import annotations

from collections.abc import Mapping

from gmpy2 import mpq

from solver.errors import InvalidChain
from solver.numbers.parse import parse_rational

__all__ = ["parse_joints"]


def parse_joints(value: object) -> tuple[mpq | None, ...]:
    """``None`` for a square joint, the inner radius for a circular one (field named)."""
    if not isinstance(value, list):
        raise InvalidChain("must be a list of 'square' / {\"inner_radius\": r}",
                           field="chain.joints")
    out: list[mpq | None] = []
    for i, entry in enumerate(value):
        where = f"chain.joints[{i}]"
        if entry == "square":
            out.append(None)
            continue
        if not isinstance(entry, Mapping) or set(entry) != {"inner_radius"}:
            raise InvalidChain("must be 'square' or {\"inner_radius\": r}", field=where)
        r = mpq(parse_rational(entry["inner_radius"], field=f"{where}.inner_radius"))
        if r < 0:
            raise InvalidChain(f"must be >= 0 (got {entry['inner_radius']})",
                               field=f"{where}.inner_radius")
        out.append(r)
    return tuple(out)
