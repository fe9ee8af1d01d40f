"""Exact numbers: the whitelist parser and arithmetic in Q or Q(s)."""

from solver.numbers.exact import Algebraic, Number, NumberField, as_number, from_sympy, to_text
from solver.numbers.parse import parse_algebraic, parse_angle, parse_rational

__all__ = [
    "Algebraic",
    "Number",
    "NumberField",
    "as_number",
    "from_sympy",
    "parse_algebraic",
    "parse_angle",
    "parse_rational",
    "to_text",
]
