"""A number field pickles with its minimal polynomial and interval (solver.numbers.exact).

A costly slope is parsed in a decision worker and its query pickled back to the server
(service.decisions): the server must not compute the minimal polynomial again, and the
field it gets must be that process's interned field of the generator.
"""

from __future__ import annotations

import pickle

import pytest
import sympy

from solver.numbers import exact
from solver.numbers.exact import from_sympy


@pytest.mark.parametrize("text", ["tan(pi/7)", "2**(1/3) + 1", "sqrt(2) + sqrt(3)"])
def test_a_pickled_field_is_rebuilt_without_sympy_and_interned(text, monkeypatch):
    expr = sympy.sympify(text)
    value, field = from_sympy(expr)
    data = pickle.dumps((value, field))
    exact._interned.cache_clear()  # as in a process that never saw this generator

    def refused(*args, **kwargs):
        raise AssertionError("the minimal polynomial was computed again")

    monkeypatch.setattr(sympy, "minimal_polynomial", refused)
    value2, field2 = pickle.loads(data)
    # rebuilt here, from the pickled data (a quadratic slope is parsed in the server,
    # never sent: its field may have been made without sympy, and with no interval)
    assert field2 is not field
    assert (field2.minpoly, field2.lo, field2.hi) == (field.minpoly, field.lo, field.hi)
    assert value2.field is field2
    assert from_sympy(expr)[1] is field2  # interned: the parser's later look-ups agree
    assert exact._SEEDED == {}
