"""A rational spec is read without sympy, with the same values as the full parser."""

from __future__ import annotations

import json
import subprocess
import sys

import pytest
from hypothesis import given
from hypothesis import strategies as st

from solver.errors import InvalidStart
from solver.numbers.exact import from_sympy, is_positive, to_text
from solver.numbers.parse import parse_algebraic, plain_rational
from solver.spec import parse_slope, parse_spec

plain_texts = st.builds(
    lambda sign, whole, tail, pad: f"{pad}{sign}{whole}{tail}{pad}",
    st.sampled_from(["", "-"]),
    st.integers(0, 10**70).map(str),
    st.one_of(st.just(""), st.integers(0, 10**70).map(lambda q: f"/{q}"),
              st.integers(0, 10**70).map(lambda d: f".{d}")),
    st.sampled_from(["", " ", "\t"]),
)


@given(plain_texts)
def test_plain_rational_is_the_full_parser(text):
    q = plain_rational(text)
    try:
        expr = parse_algebraic(text, field="start.slope")
    except Exception:
        assert q is None  # whatever the full parser rejects, the fast path leaves to it
        return
    if q is not None:
        assert from_sympy(expr) == from_sympy(q)
        assert to_text(q) == to_text(expr)
        assert is_positive(q) == is_positive(expr)


@pytest.mark.parametrize("text", ["3/2", "6/4", "0.25", "7", " 2/3 "])
def test_a_plain_slope_gives_the_same_spec(text):
    spec = {"chain": {"lengths": ["5", "3"], "turns": ["right"]},
            "start": {"y0": "1/3", "slope": text}}
    expr, _where = parse_slope(spec["start"])
    assert not hasattr(expr, "free_symbols")  # an mpq, not a sympy expression
    full = from_sympy(parse_algebraic(text, field="start.slope"))
    parsed = parse_spec(spec)
    assert (parsed.slope, parsed.field) == full
    assert parsed.canonical()["start"]["slope"] == to_text(full[0])


@pytest.mark.parametrize("text", ["0", "-0", "-3/2"])
def test_a_plain_slope_that_is_not_positive_is_named(text):
    with pytest.raises(InvalidStart, match=r"start\.slope: must be > 0"):
        parse_slope({"slope": text})


@pytest.mark.processes
def test_a_rational_decide_loads_no_sympy(tmp_path):
    path = tmp_path / "spec.json"
    path.write_text(json.dumps({"chain": {"lengths": ["5", "3"], "turns": ["right"]},
                                "start": {"y0": "1/3", "slope": "3/2"}}))
    probe = ("import sys; from cli.main import main; status = main(['decide', sys.argv[1]]);"
             " assert 'sympy' not in sys.modules and 'flint' not in sys.modules, 'loaded';"
             " sys.exit(status)")
    out = subprocess.run([sys.executable, "-c", probe, str(path)], capture_output=True,
                         text=True, check=False)
    assert out.returncode == 0, out.stderr
    assert json.loads(out.stdout)["outcome"] == "corner"


@pytest.mark.processes
@pytest.mark.parametrize("slope", ["sqrt(2)", "1+sqrt(2)", "sqrt(2)/10**30"])
def test_a_surd_decide_loads_no_flint(tmp_path, slope):
    """A surd slope is read, walked (pairs of integers) and printed, ``at_float``
    included (Quadratic.__float__ from integer square roots), without sympy or FLINT."""
    path = tmp_path / "spec.json"
    path.write_text(json.dumps({"chain": {"lengths": ["5", "3"], "turns": ["right"]},
                                "start": {"y0": "1/3", "slope": slope}}))
    probe = ("import sys; from cli.main import main; status = main(['decide', sys.argv[1]]);"
             " assert 'sympy' not in sys.modules and 'flint' not in sys.modules, 'loaded';"
             " sys.exit(status)")
    out = subprocess.run([sys.executable, "-c", probe, str(path)], capture_output=True,
                         text=True, check=False)
    assert out.returncode == 0, out.stderr
    answer = json.loads(out.stdout)
    assert answer["outcome"] == "exit"
    assert answer["at_float"][1] == -3.0


@given(st.integers(-(10**40), 10**40), st.integers(-(10**40), 10**40).filter(bool),
       st.integers(1, 10**30), st.sampled_from([2, 3, 5, 7, 1234567]))
def test_a_surd_float_is_the_nearest_float(a, b, c, d):
    """``float((a + b*sqrt(d))/c)`` is the float of a 300-bit rational approximation (by
    the exact floor), and so is that of its fractional part (a near cancellation)."""
    import math

    from gmpy2 import mpq

    from solver.numbers.exact import quadratic_number

    theta, _field = quadratic_number(mpq(0), mpq(1), d)
    x = (theta * b + a) / c
    near = x - mpq(math.floor(x * c), c)   # in (0, 1/c): the integer part cancelled
    for y in (x, near):
        scale = 1 << (300 + abs(math.floor(y * 2**64)).bit_length())
        assert float(y) == float(mpq(math.floor(y * scale), scale))
