"""The number texts' regular expressions, built from the whitelist parser's grammar.

The parser (:mod:`solver.numbers.parse`) reads a text with Python's own syntax over a few
tokens.  Its syntax, for parentheses nested at most ``EXACT_DEPTH`` deep, is a regular
language, and :func:`expression` writes it out level by level:

    expression(d) = operand(d) (op operand(d))*        op = ** | + | - | * | /
    operand(d)    = (+ | -)* atom(d)
    atom(d)       = literal | ( expression(d+1) )

and at ``d = EXACT_DEPTH`` a group holds a loose run of the tokens instead, so a pattern
takes every text the parser takes, nested however deep, and is exact for texts whose
parentheses nest at most ``EXACT_DEPTH`` deep (a property test checks both).

and, for an algebraic text, ``atom(d)`` also is ``pi``, ``f( expression(d+1) )`` for
``f`` in sqrt, cbrt, tan, sin, cos and ``root( expression(d+1) , expression(d+1) )``; an
angle may also be ``atan( expression(1) )`` as a whole.  Spaces and tabs may stand between tokens;
the whole text may be surrounded by what ``str.strip()`` strips.

A literal is Python's decimal literal as the lexer takes it: an integer without leading
zeros (``0``, ``00`` and ``7`` but not ``07``, as Python says), or digits with a point or
an exponent (``007.5``, ``1.``, ``.5``, ``2e-3``), with at most ``MAX_LITERAL_DIGITS``
digits before the exponent (on each side of the point: together, says the description) and
an exponent at most that in size; it never runs into a
digit, a point or a letter, since only an operator, a parenthesis, a comma or a space may
follow an operand.  A call has no trailing comma (``sqrt(2,)``: the parser refuses it).

Each level holds ``operand`` twice, so the expression doubles with each level of nesting:
that, and not the parser, is why ``EXACT_DEPTH`` is small.  What the regular language does
not hold, and each field's description states: the caps on parts and on the depth of
the syntax tree, on powers and bits, and every rule about a value
(its range or sign, a division by zero, ``pi`` only where it cancels, a transcendental
value).
"""

from __future__ import annotations

from solver.numbers.parse import MAX_LITERAL_DIGITS

__all__ = ["END", "EXACT_DEPTH", "LITERAL", "expression", "pattern"]

# parentheses nested this deep are written out exactly; a group deeper than that holds the
# loose token run below (each level doubles the pattern, an algebraic one fourfold)
EXACT_DEPTH = 3

# what str.strip() strips (the parser strips the text first)
END = r"[\t\n\v\f\r \x1c-\x1f\x85\xa0\u1680\u2000-\u200a\u2028\u2029\u202f\u205f\u3000]*"
_WS = r"[ \t]*"
_OP = r"(?:\*\*|[-+*/])"
_SIGNS = r"(?:[-+][ \t]*)*"


def _exponent_digits(cap: int) -> str:
    """A decimal exponent's digits, with leading zeros, of value at most ``cap`` (cap < 100)."""
    tens, ones = divmod(cap, 10)
    below = f"[0-{tens - 1}]?[0-9]" if tens else ""
    top = f"{tens}[0-{ones}]" if tens else f"[0-{ones}]"
    return f"0*(?:{below}|{top})" if below else f"0*{top}"


_N = MAX_LITERAL_DIGITS
_EXPONENT = rf"[eE][-+]?{_exponent_digits(_N)}"
# (with a point, at most _N digits on each side: that the two sides together hold at most
# _N is left to the description, as a look-ahead would keep the pattern from pydantic's and
# other linear-time regex engines)
LITERAL = (rf"(?:(?:[0-9]{{1,{_N}}}\.[0-9]{{0,{_N}}}|\.[0-9]{{1,{_N}}})(?:{_EXPONENT})?"
           rf"|[0-9]{{1,{_N}}}{_EXPONENT}|0{{1,{_N}}}|[1-9][0-9]{{0,{_N - 1}}})")
_ONE_ARGUMENT = ("sqrt", "cbrt", "tan", "sin", "cos")

# past EXACT_DEPTH: literals, operators, parentheses (and names, commas) in any order, a
# superset of the syntax; no look-around, so that linear-time regex engines take it
_LOOSE_NUMBER = r"(?:[0-9]+\.?[0-9]*|\.[0-9]+)(?:[eE][+-]?[0-9]+)?"
_LOOSE_RATIONAL = rf"(?:{_LOOSE_NUMBER}|\*\*|[-+*/() \t])+"
_LOOSE_ALGEBRAIC = (rf"(?:{_LOOSE_NUMBER}|\*\*|[-+*/(), \t]|pi|atan|"
                    rf"{'|'.join((*_ONE_ARGUMENT, 'root'))})+")


def expression(*, algebraic: bool, depth: int = 0) -> str:
    """The regular expression of an expression at parenthesis depth ``depth``
    (``algebraic``: with pi and the functions): exact while ``depth < EXACT_DEPTH``."""
    atoms = [LITERAL]
    if depth == EXACT_DEPTH:
        names = "|".join((*_ONE_ARGUMENT, "root"))
        opening = rf"(?:(?:{names}){_WS})?\(" if algebraic else r"\("
        atoms.append(rf"{opening}{_LOOSE_ALGEBRAIC if algebraic else _LOOSE_RATIONAL}\)")
    else:
        inner = expression(algebraic=algebraic, depth=depth + 1)
        group = rf"\({_WS}{inner}{_WS}\)"
        if algebraic:
            # f( x ) and root( x , n ) share their last argument's copy of ``inner``
            names = "|".join(_ONE_ARGUMENT)
            opening = rf"(?:(?:{names}){_WS})?\(|root{_WS}\({_WS}{inner}{_WS},"
            group = rf"(?:{opening}){_WS}{inner}{_WS}\)"
        atoms.append(group)
    if algebraic:
        atoms.append("pi")
    operand = rf"{_SIGNS}(?:{'|'.join(atoms)})"
    return rf"{operand}(?:{_WS}{_OP}{_WS}{operand})*"


def _arc_tangent() -> str:
    """``atan(x)``, the whole of an angle (the parser takes atan nowhere else), inside
    parentheses that hold nothing else."""
    forms = []
    for wrap in range(EXACT_DEPTH):
        inner = expression(algebraic=True, depth=wrap + 1)
        call = rf"atan{_WS}\({_WS}{inner}{_WS}\)"
        forms.append(rf"\({_WS}" * wrap + call + rf"{_WS}\)" * wrap)
    return "|".join(forms)


def pattern(*, algebraic: bool, angle: bool = False, guard: str = "") -> str:
    """The whole text's pattern: ``guard`` (lookaheads on the whole text) and the expression
    between the whitespace that the parser strips (``angle``: or ``atan(x)``)."""
    body = expression(algebraic=algebraic)
    if angle:
        body = f"{_arc_tangent()}|{body}"
    return rf"^{guard}{END}(?:{body}){END}$"
