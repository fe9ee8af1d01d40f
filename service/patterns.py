"""The number texts' regular expressions: a small exact part of the whitelist parser's grammar.

A pattern here never takes a text that the parser's syntax stage refuses: every text it
matches lexes, parses, passes the whitelist of nodes, names and calls, and keeps within the
caps on literal digits, on exponents and root degrees, on the parts (``MAX_NODES``) and the
depth (``MAX_DEPTH``) of the syntax tree (a property test checks it).  The server checks the
pattern itself, so a number text over HTTP is one that the pattern matches: the schema says
what the server reads.  The language, the *documented subset* of the parser's
(a property test checks that the pattern takes every text built from it):

    expression(d) = operand(d) (op operand(d))*       op = + | - | * | /
    operand(d)    = [+ | -] atom(d) [** exponent]
    atom(d)       = literal | ( expression(d+1) )                 while d < DEPTH
                  | pi | f( expression(d+1) ) | root( expression(d+1) , n )  (algebraic)
    exponent      = [+ | -] k  | ( [+ | -] k / q )  (the second only algebraic)

with ``f`` one of sqrt, cbrt, tan, sin, cos, ``1 <= n, q <= MAX_ROOT``, ``0 <= k <=
MAX_POWER``, parentheses nested at most ``DEPTH`` deep, and at most ``MAX_UNITS`` operator
characters, commas and names in all.  An angle may also be ``atan( expression(0) )`` as a
whole.  Spaces and tabs may stand between tokens, and the whole text may be surrounded by
what ``str.strip()`` strips.  A literal is an integer without leading zeros (at most
``MAX_LITERAL_DIGITS`` digits) or a decimal with at most half as many on each side of the
point and an exponent of at most ``MAX_LITERAL_DIGITS``.

Why the units bound the tree: every node of the tree but the first operand is charged to an
operator character, a comma or a name before it (an operator to its own node and to the
head of its right operand, a name to its call, itself and its first argument), at most three
to one unit; and a path from the root passes one distinct unit per inner node.  So
``MAX_UNITS = MAX_DEPTH - 1`` keeps the depth within ``MAX_DEPTH`` and the parts within
``1 + 3 * MAX_UNITS <= MAX_NODES``.

Why so small a part: no regular expression holds balanced parentheses, so each level of
nesting is written out, and it holds each operand twice (an algebraic one fourfold); at
``DEPTH = 2`` the patterns stay a few kilobytes.  What the patterns do not say is about a
value, and each field's description states it: a range or a sign, a division by zero,
``pi`` only where it cancels, tan/sin/cos only at rational multiples of pi, the bits of
a rational (``MAX_BITS``) or of an algebraic value.
"""

from __future__ import annotations

from solver.numbers.parse import MAX_DEPTH, MAX_LITERAL_DIGITS, MAX_NODES, MAX_POWER, MAX_ROOT

__all__ = ["DEPTH", "END", "LITERAL", "MAX_UNITS", "expression", "pattern", "text", "units_guard"]

DEPTH = 2
MAX_UNITS = MAX_DEPTH - 1
assert 1 + 3 * MAX_UNITS <= MAX_NODES

# what str.strip() strips (the parser strips the text first)
END = r"[\t\n\v\f\r \x1c-\x1f\x85\xa0\u1680\u2000-\u200a\u2028\u2029\u202f\u205f\u3000]*"
_WS = r"[ \t]*"
_SIGN = rf"(?:[-+]{_WS})?"
_OP = r"[-+*/]"


def _up_to(cap: int) -> str:
    """A decimal integer without leading zeros from 0 to ``cap`` (10 <= cap < 100)."""
    tens, ones = divmod(cap, 10)
    return f"(?:[0-9]|[1-{tens - 1}][0-9]|{tens}[0-{ones}])"


def _one_to(cap: int) -> str:
    """A decimal integer from 1 to ``cap`` (10 <= cap < 20)."""
    return f"(?:[1-9]|1[0-{cap - 10}])"


_HALF = MAX_LITERAL_DIGITS // 2
_EXP_DIGITS = rf"[eE][-+]?[1-{MAX_LITERAL_DIGITS // 10 - 1}]?[0-9]"
LITERAL = (rf"(?:(?:[0-9]{{1,{_HALF}}}\.[0-9]{{0,{_HALF}}}|\.[0-9]{{1,{_HALF}}})"
           rf"(?:{_EXP_DIGITS})?|[0-9]{{1,{_HALF}}}{_EXP_DIGITS}"
           rf"|0|[1-9][0-9]{{0,{MAX_LITERAL_DIGITS - 1}}})")
_POWER = _up_to(MAX_POWER)
_ROOT = _one_to(MAX_ROOT)
_FUNCTIONS = "sqrt|cbrt|tan|sin|cos"
# the operators of an expression at each depth: bounded, so that a generator's texts
# rarely break the units guard (which bounds them all together)
_REPEAT = ("{0,5}", "{0,3}", "{0,1}")


def _exponent(algebraic: bool) -> str:
    whole = rf"{_SIGN}{_POWER}"
    if not algebraic:
        return whole
    return rf"(?:{whole}|\({_WS}{_SIGN}{_POWER}{_WS}/{_WS}{_ROOT}{_WS}\))"


def expression(*, algebraic: bool, depth: int = 0) -> str:
    """The regular expression of ``expression(depth)`` (``algebraic``: with pi and the
    functions), without the units guard."""
    atoms = [LITERAL]
    if algebraic:
        atoms.append("pi")
    if depth < DEPTH:
        inner = expression(algebraic=algebraic, depth=depth + 1)
        call = rf"(?:(?:{_FUNCTIONS}){_WS})?" if algebraic else ""
        atoms.append(rf"{call}\({_WS}{inner}{_WS}\)")
        if algebraic:  # a flat radicand: a second copy of ``inner`` would double the size
            flat = expression(algebraic=True, depth=DEPTH)
            atoms.append(rf"root{_WS}\({_WS}{flat}{_WS},{_WS}{_ROOT}{_WS}\)")
    power = rf"(?:{_WS}\*\*{_WS}{_exponent(algebraic)})?"
    operand = rf"{_SIGN}(?:{'|'.join(atoms)}){power}"
    return rf"{operand}(?:{_WS}{_OP}{_WS}{operand}){_REPEAT[depth]}"


# at most MAX_UNITS operator characters, commas and names (a name is one unit: it is read
# whole, and it is not followed by a letter, so the count cannot backtrack into it) before
# ``stop``: the end of the text, or the colon of a range "A:B"
_UNIT = r"(?:[-+*/,]|[A-Za-z]+(?![A-Za-z]))"


def units_guard(stop: str = "$") -> str:
    """The look-ahead that bounds the units of the text before ``stop`` ("$" or ":").

    It is negative (there are not MAX_UNITS + 1 units): a generator such as Hypothesis's
    ``from_regex`` writes out the text of a positive look-ahead in front of the rest, but
    reads a negative one as empty, so its texts still fit the pattern."""
    other = r"[^-+*/,A-Za-z]*" if stop == "$" else rf"[^-+*/,A-Za-z{stop}]*"
    return rf"(?!(?:{other}{_UNIT}){{{MAX_UNITS + 1}}})"


def text(*, algebraic: bool, angle: bool = False, guard: str = "", stop: str = "$") -> str:
    """One number text, unanchored: ``guard`` (look-aheads on the text up to ``stop``), the
    units guard, and the expression between the whitespace that the parser strips
    (``angle``: or ``atan(x)``, the whole angle)."""
    body = expression(algebraic=algebraic)
    if angle:
        body = rf"atan{_WS}\({_WS}{body}{_WS}\)|{body}"
    return rf"{guard}{units_guard(stop)}{END}(?:{body}){END}"


def pattern(*, algebraic: bool, angle: bool = False, guard: str = "") -> str:
    """The whole text's pattern (see :func:`text`)."""
    return rf"^{text(algebraic=algebraic, angle=angle, guard=guard)}$"
