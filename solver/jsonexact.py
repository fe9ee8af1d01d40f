"""JSON numbers read exactly: ``1.0`` is the integer 1, ``0.5`` is no integer, and no
float decides which.

JSON Schema's ``integer`` is "a number with a zero fractional part", so ``1.0`` and
``3154122.0`` are integers to a schema, and every entry point accepts them where it
accepts an integer.  Which JSON numbers those are is read off their *text*: Python's
``json`` turns ``4.0000000000000001`` into the float ``4.0``, so the entry points (the CLI
and the HTTP routes) decode with :func:`loads`, which turns a number with a fraction or an
exponent into an exact :class:`~decimal.Decimal` first, and then into an ``int`` when it is
integral.  A number that is not an integer stays a ``Decimal``, which every field rejects
by name, as it rejects a float.

A Python caller (a test, a script) may hand :func:`solver.query.parse_query` a float; a
float is read as the JSON number it is written as (its ``repr``, which ``json.dumps``
writes), so :func:`json_integer` accepts one with a zero fractional part, and a float
reaches the same integer whether it is handed over directly or sent as JSON text (above
2**53 a float's ``repr`` and its binary value differ: ``7.205759403792133e16`` is the
integer 72057594037921330, as its text says).

>>> loads('[1.0, 2e3, 0.5, 4.0000000000000001, 7]')
[1, 2000, Decimal('0.5'), Decimal('4.0000000000000001'), 7]
>>> json_integer(3.0), json_integer(2.5), json_integer(True), shown(2.5), shown(loads('2.5'))
(3, None, None, '2.5', '2.5')
"""

from __future__ import annotations

import json
from decimal import Decimal
from typing import Any

__all__ = ["MAX_INTEGER_DIGITS", "exact_number", "json_integer", "loads", "shown"]

# digits of an integral number that is turned into an int (Python's own cap on int(str));
# past it a number stays a Decimal and is rejected as too large wherever it is given
MAX_INTEGER_DIGITS = 4300


def _integral(value: Decimal) -> int | None:
    if not value.is_finite() or value != value.to_integral_value():
        return None
    if value and value.adjusted() >= MAX_INTEGER_DIGITS:
        return None
    return int(value)


def exact_number(text: str) -> int | Decimal:
    """The number a decimal text denotes: an ``int`` when it is integral, else a ``Decimal``."""
    exact = Decimal(text)
    whole = _integral(exact)
    return exact if whole is None else whole


def loads(text: str | bytes) -> Any:
    """``json.loads`` with every number exact: an integral one an ``int``, another a
    ``Decimal``."""
    return json.loads(text, parse_float=exact_number)


def json_integer(value: object) -> int | None:
    """``value`` as an ``int`` when it is a JSON integer (an int that is not a bool, or a
    float or Decimal with a zero fractional part); otherwise None."""
    if isinstance(value, bool):
        return None
    if isinstance(value, int):
        return value
    if isinstance(value, float):
        return _integral(Decimal(repr(value))) if value.is_integer() else None
    if isinstance(value, Decimal):
        return _integral(value)
    return None


def shown(value: float | Decimal) -> str:
    """A non-integral JSON number as an error message shows it, the same whether it came
    as a float (from Python) or as the Decimal of its JSON text (from :func:`loads`)."""
    exact = Decimal(repr(value)) if isinstance(value, float) else value
    return str(exact)
