"""Exact numbers: the whitelist parser and arithmetic in Q or Q(s), with certified signs."""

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
