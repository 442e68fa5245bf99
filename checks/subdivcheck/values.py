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

from typing import Any

import sympy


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


def end(value: sympy.Expr, closed: bool, name: str = "x") -> dict[str, Any]:
    """An interval end ``{"exact", "decimal", "closed"}`` as in the ``truth`` field: a rational,
    the root of its integer minimal polynomial in an isolating rational interval, or infinite."""
    if value in (sympy.oo, -sympy.oo):
        return {"exact": "oo" if value > 0 else "-oo", "decimal": "inf" if value > 0 else "-inf",
                "closed": False}
    decimal = f"{float(sympy.N(value, 30)):.10g}"
    if value.is_Rational:
        return {"exact": str(value), "decimal": decimal, "closed": closed,
                "poly": [-int(value.p), int(value.q)], "interval": [str(value), str(value)]}
    x = sympy.Symbol(name)
    minimal = sympy.Poly(sympy.minimal_polynomial(value, x), x)
    lo, hi = next((a, b) for (a, b), _ in minimal.intervals() if a <= value <= b)
    text = sympy.sstr(minimal.as_expr(), order="lex").replace("**", "^")
    return {"exact": f"the root of {text} in [{lo}, {hi}]", "decimal": decimal, "closed": closed,
            "poly": [int(c) for c in reversed(minimal.all_coeffs())], "interval": [str(lo), str(hi)]}
