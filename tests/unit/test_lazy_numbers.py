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
