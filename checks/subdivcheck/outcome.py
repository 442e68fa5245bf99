"""What one checked claim yields, and the exact comparisons and printers every kind shares."""
from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import sympy

from .algebra import require  # noqa: F401  (re-exported: the kinds' one failed-check helper)
from .exact import Algebraic, q
from .expr import Node, ParseError, parse, to_arb
from .transcription import Claim, SchemeEntry, TranscriptionError, expression
from .values import structured

VERDICTS = ("confirmed", "erratum", "refuted", "supported", "open")


@dataclass(frozen=True)
class Note:
    """A checker's note given by the facts the check established: the sentence is written above the
    core, by the writer ``writer`` of ``subdivcheck.notes`` (called by the front end), from ``facts``."""
    writer: str
    facts: dict[str, Any]


@dataclass(frozen=True)
class Outcome:
    verdict: str
    published: str
    derived: Any  # text, or an exact value in the structured form of values.py
    published_tex: str | None
    derived_tex: str | None
    note: str | Note
    extra: dict[str, Any] = field(default_factory=dict)  # further structured fields of the entry


def show(value: Any) -> str:
    """Canonical text of an exact value (sympy's printer, deterministic for equal input)."""
    if isinstance(value, (list, tuple)):
        return "[" + ", ".join(show(v) for v in value) + "]"
    return sympy.sstr(sympy.sympify(value) if not isinstance(value, sympy.Basic) else value,
                      order="lex")


def prose(value: Any) -> str:
    """Readable text of an exact value for a note: sets as unions of intervals, "the empty set",
    equations as ``lhs = rhs``, other real roots as "(root of p near d)"."""
    if isinstance(value, (list, tuple)):
        return "[" + ", ".join(prose(v) for v in value) + "]"
    v = value if isinstance(value, sympy.Basic) else sympy.sympify(value)
    if v is sympy.S.EmptySet:
        return "the empty set"
    if isinstance(v, sympy.Union):
        return " U ".join(prose(a) for a in v.args)
    if isinstance(v, sympy.Interval):
        return ("(" if v.left_open else "[") + prose(v.start) + ", " + prose(v.end) + \
            (")" if v.right_open else "]")
    if isinstance(v, sympy.FiniteSet):
        return "{" + ", ".join(prose(a) for a in v.args) + "}"
    if isinstance(v, sympy.Eq):
        return f"{prose(v.lhs)} = {prose(v.rhs)}"
    text = show(v)
    for r in sorted(v.atoms(sympy.CRootOf), key=show):
        text = text.replace(show(r), f"(root of {show(r.expr)} near {sympy.N(r, 10)})")
    return text


def tex(value: Any) -> str:
    """LaTeX (math mode) of an exact value; lists as ``[...]``, matrices as small matrices."""
    if isinstance(value, (list, tuple)):
        return "[" + r",\allowbreak ".join(tex(v) for v in value) + "]"
    if isinstance(value, sympy.MatrixBase):
        return sympy.latex(value, mat_str="smallmatrix", mat_delim="(")
    return sympy.latex(value if isinstance(value, sympy.Basic) else sympy.sympify(value), order="lex")


def decide(claim: Claim, equal: bool, published: Any, derived: Any, note_equal: str | Note,
           note_differs: str | Note) -> Outcome:
    """``confirmed`` or ``erratum`` (with the corrected value) for a comparison of values."""
    note = note_equal if equal else note_differs
    return Outcome("confirmed" if equal else "erratum", show(published), structured(derived),
                   tex(published), tex(derived), note, {"published_value": structured(published)})


def decide_text(claim: Claim, equal: bool, published: object, derived: object, note_equal: str | Note,
                note_differs: str | Note) -> Outcome:
    """Like :func:`decide` for values given as text (printed equations), never sympified."""
    text = lambda v: v if isinstance(v, str) else "[" + ", ".join(text(x) for x in v) + "]" if isinstance(v, (list, tuple)) else show(v)  # noqa: E731
    note = note_equal if equal else note_differs
    words = isinstance(published, str) or isinstance(published, (list, tuple)) and any(isinstance(v, str) for v in published)
    return Outcome("confirmed" if equal else "erratum", text(published), structured(derived), None, None, note,
                   {} if words else {"published_value": structured(published)})


def published_expr(claim: Claim, scheme: SchemeEntry, key: str, extra: set[str] = frozenset()) -> sympy.Expr:
    return expression(claim.published[key], {scheme.parameter, *extra},
                      f"{claim.id}: published.{key}")


def published_rational(claim: Claim, key: str) -> sympy.Rational:
    value = expression(claim.published[key], set(), f"{claim.id}: published.{key}")
    if not value.is_Rational:
        raise TranscriptionError(f"{claim.id}: published.{key} must be a rational")
    return value


def equals_algebraic(node: Node, number: Algebraic) -> bool:
    """Whether a published closed form is exactly the algebraic number ``number``: its minimal
    polynomial is ``number.poly`` and a rigorous ball around it lies inside the isolating interval."""
    value = sympy.nsimplify(_node_value(node))
    if number.rational is not None:
        return value.is_Rational and q(str(number.rational)) == value
    x = sympy.Symbol("x")
    minimal = sympy.Poly(sympy.minimal_polynomial(value, x), x).monic()
    if [q(str(c)) for c in reversed(number.poly.coeffs())] != [sympy.Rational(c) for c in minimal.all_coeffs()]:
        return False
    if node.op == "call" and node.value == "root":
        return q(str(number.lo)) <= value <= q(str(number.hi))
    ball = to_arb(node)
    import flint

    return bool(ball > flint.arb(number.lo)) and bool(ball < flint.arb(number.hi))


def _node_value(node: Node) -> sympy.Expr:
    from .expr import to_sympy

    value = to_sympy(node)
    if value.free_symbols:
        raise TranscriptionError(f"an endpoint must be a constant: {value}")
    return value


def parse_constant(text: str, where: str) -> Node:
    try:
        return parse(text, set())
    except ParseError as error:
        raise TranscriptionError(f"{where}: {error}") from None

