"""Exact numbers: the whitelist parser and arithmetic in Q or Q(s), with certified signs.

The names are loaded on first use (PEP 562), so ``import solver.numbers.ranges`` loads
neither the parser of algebraic numbers nor sympy.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from solver.lazy import lazy_exports

if TYPE_CHECKING:
    from solver.numbers.exact import (
        Algebraic,
        Number,
        NumberField,
        as_number,
        as_rational,
        from_sympy,
        is_positive,
        is_rational,
        to_text,
    )
    from solver.numbers.parse import parse_algebraic, parse_angle, parse_rational
    from solver.numbers.simplest import simplest_between

__all__ = [
    "Algebraic",
    "Number",
    "NumberField",
    "as_number",
    "as_rational",
    "from_sympy",
    "is_positive",
    "is_rational",
    "parse_algebraic",
    "parse_angle",
    "parse_rational",
    "simplest_between",
    "to_text",
]

_HOME = {
    **dict.fromkeys(["Algebraic", "Number", "NumberField", "as_number", "as_rational",
                     "from_sympy", "is_positive", "is_rational", "to_text"],
                    "solver.numbers.exact"),
    **dict.fromkeys(["parse_algebraic", "parse_angle", "parse_rational"],
                    "solver.numbers.parse"),
    "simplest_between": "solver.numbers.simplest",
}


__getattr__, __dir__ = lazy_exports(__name__, _HOME, __all__)
