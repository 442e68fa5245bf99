"""Exact values as structured JSON for the verdict entries (checks/FORMAT.md, "Structured values").

The checker's exact objects (sympy numbers, expressions, sets, matrices, equations, lists) are
written so that a reader, the report among them, typesets them without parsing text:

- a list as a JSON list, a truth value as ``true``/``false``, an integer as a JSON integer, a
  plain Python string (the checker's words) as itself;
- a rational as ``{"rational": "p/q"}``;
- a set of reals as ``{"set": [{"lo": end, "hi": end}, ...]}``, ends as in the exact smoothness
  sets (``truth``): ``{"exact", "decimal", "closed"}``, ``exact`` a rational, "the root of
  <integer polynomial> in [<lo>, <hi>]" or ``-oo``/``oo``; a point is an interval with equal
  closed ends;
- a polynomial in one name with rational coefficients, written expanded, as ``{"polynomial":
  {"var": name, "coeffs": ["c0", "c1", ...]}}`` (ascending);
- a matrix as ``{"matrix": [[value, ...], ...]}``, an equation as ``{"equation": [lhs, rhs]}``;
- any other expression as ``{"expr": text, "tex": LaTeX}`` (sympy's text and its LaTeX).
"""
from __future__ import annotations

from fractions import Fraction
from typing import Any

import flint
import sympy

from .exact import Algebraic, fq


def structured(value: Any, name: str = "x") -> Any:
    """The structured JSON form of an exact value (see the module's docstring); ``name`` is the
    variable of the minimal polynomials of the ends of a set (the scheme's parameter)."""
    if isinstance(value, (list, tuple)):
        return [structured(v, name) for v in value]
    if isinstance(value, str):
        return value
    if isinstance(value, bool) or value in (sympy.true, sympy.false):
        return bool(value)
    if isinstance(value, int):
        return value
    v = value if isinstance(value, sympy.Basic) else sympy.sympify(value)
    if isinstance(v, sympy.MatrixBase):
        return {"matrix": [[structured(v[i, j], name) for j in range(v.cols)] for i in range(v.rows)]}
    if isinstance(v, sympy.Set):
        return {"set": _intervals(v, name)}
    if isinstance(v, sympy.Eq):
        return {"equation": [structured(v.lhs, name), structured(v.rhs, name)]}
    if v.is_Integer:
        return int(v)
    if v.is_Rational:
        return {"rational": str(v)}
    names = sorted(v.free_symbols, key=str)
    if len(names) == 1 and v.is_polynomial(names[0]) and v == sympy.expand(v):
        poly = sympy.Poly(v, names[0])
        if all(c.is_Rational for c in poly.all_coeffs()):
            return {"polynomial": {"var": str(names[0]),
                                   "coeffs": [str(c) for c in reversed(poly.all_coeffs())]}}
    return {"expr": sympy.sstr(v, order="lex"), "tex": sympy.latex(v, order="lex")}


def _intervals(s: sympy.Set, name: str) -> list[dict[str, Any]]:
    """The disjoint intervals and points of a sympy set, in increasing order."""
    if s is sympy.S.EmptySet:
        return []
    if isinstance(s, sympy.Union):
        return [i for part in s.args for i in _intervals(part, name)]
    if isinstance(s, sympy.Interval):
        return [{"lo": end(s.start, not s.left_open, name), "hi": end(s.end, not s.right_open, name)}]
    if isinstance(s, sympy.FiniteSet):
        return [{"lo": end(p, True, name), "hi": end(p, True, name)} for p in sorted(s.args, key=sympy.N)]
    raise TypeError(f"no structured form for the set {s}")


def end(value: Any, closed: bool, name: str = "x", sign: int = 0) -> dict[str, Any]:
    """An interval end ``{"exact", "decimal", "closed"}`` as in the ``truth`` field: infinite (``None``,
    then ``sign`` says which, or ``-oo``/``oo``), a rational, or a real algebraic number (an
    ``exact.Algebraic``, or a sympy number: its integer minimal polynomial and the isolating interval
    sympy gives) as the root of its integer minimal polynomial in an isolating rational interval."""
    if value is None or value in (sympy.oo, -sympy.oo):
        up = sign > 0 if value is None else bool(value > 0)
        return {"exact": "oo" if up else "-oo", "decimal": "inf" if up else "-inf", "closed": False}
    if isinstance(value, Algebraic) and value.rational is not None:
        value = value.rational
    if not isinstance(value, Algebraic):
        value = sympy.Rational(str(value)) if isinstance(value, (Fraction, flint.fmpq)) else sympy.sympify(value)
        if value.is_Rational:
            return {"exact": str(value), "decimal": f"{float(value):.10g}", "closed": closed,
                    "poly": [-int(value.p), int(value.q)], "interval": [str(value), str(value)]}
        x = sympy.Symbol(name)
        minimal = sympy.Poly(sympy.minimal_polynomial(value, x), x)
        lo, hi = next((a, b) for (a, b), _ in minimal.intervals() if a <= value <= b)
        value = Algebraic(flint.fmpq_poly([fq(c) for c in reversed(minimal.monic().all_coeffs())]), fq(lo), fq(hi))
    lo, hi = value.enclosure(16)
    return {"exact": f"the root of {integer_text(value.poly, name, '^')} in [{value.lo}, {value.hi}]",
            "decimal": f"{float((lo + hi) / 2):.10g}", "closed": closed,
            "poly": [int(c) for c in value.poly.numer().coeffs()], "interval": [str(value.lo), str(value.hi)]}


def integer_text(poly: flint.fmpq_poly, name: str, power: str) -> str:
    """The primitive integer multiple of ``poly`` as text, highest power first (``32*t^3 + 4*t - 1``
    with ``power`` ``"^"``)."""
    terms = [(k, int(c)) for k, c in enumerate(poly.numer().coeffs()) if c != 0][::-1]
    text = ""
    for k, c in terms:
        monomial = "" if k == 0 else name if k == 1 else f"{name}{power}{k}"
        body = str(abs(c)) if not monomial else monomial if abs(c) == 1 else f"{abs(c)}*{monomial}"
        text += ("-" if c < 0 else "") + body if not text else (" - " if c < 0 else " + ") + body
    return text
