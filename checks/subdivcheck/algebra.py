"""Symbol algebra below the kinds (docs/DESIGN.md, "Architecture"): the sparse polynomial
format of the certificates, identity of expressions, and the check of a linear system's solution
given by a certificate (the checker substitutes and compares; it does not solve).
"""
from __future__ import annotations

import sympy

from .exact import CertificateError, q
from .expr import ParseError

Z = sympy.Symbol("z")


def require(condition: bool, message: str) -> None:
    """A failed check: the certificate does not verify, for the reason ``message`` names."""
    if not condition:
        raise CertificateError(message)


def sparse(data: dict) -> sympy.Expr:
    """Decode ``{"vars": [...], "terms": [[[e...], "c"], ...]}`` (negative exponents allowed)."""
    try:
        gens = [sympy.Symbol(v) for v in data["vars"]]
        total = sympy.Integer(0)
        for exponents, c in data["terms"]:
            if len(exponents) != len(gens):
                raise ValueError("exponent vector of the wrong length")
            total += q(c) * sympy.prod([g**int(e) for g, e in zip(gens, exponents)])
        return sympy.expand(total)
    except (KeyError, TypeError, ValueError, ParseError) as error:
        raise CertificateError(f"malformed sparse polynomial {data!r}: {error}") from None


def symbol(scheme: object) -> sympy.Expr:
    """``m(z) = sum_n m_n z^n`` of a scheme given by its mask (internal, centred convention)."""
    return sympy.expand(sum(c.as_expr() * Z**n for n, c in scheme.mask.items()))


def sigma(arity: int) -> sympy.Expr:
    """``sigma_a(z) = 1 + z + ... + z^(a-1)``, the factor of every convergent symbol of arity ``a``."""
    return sum(Z**i for i in range(arity))


def sigma_multiplicity(expr: sympy.Expr, arity: int, parameter: str | None = None) -> tuple[int, sympy.Poly, int]:
    """How often ``sigma_a`` divides the Laurent polynomial ``expr`` (over ``QQ[parameter]``), with the
    quotient ``q`` (``expr = z^low sigma_a^mult q``) and ``low``; the caller divides ``q`` once more
    for the remainder."""
    domain = sympy.QQ[sympy.Symbol(parameter)] if parameter else sympy.QQ
    low = min(int(term.as_coeff_exponent(Z)[1]) for term in sympy.Add.make_args(sympy.expand(expr)))
    p = sympy.Poly(sympy.expand(expr * Z**(-low)), Z, domain=domain)
    s = sympy.Poly(sigma(arity), Z, domain=domain)
    multiplicity = 0
    while True:
        quotient, remainder = p.div(s)
        if not remainder.is_zero:
            return multiplicity, p, low
        p, multiplicity = quotient, multiplicity + 1


def refinement_defects(mask: dict[int, sympy.Expr], arity: int, exponent: int,
                       tau: sympy.Expr = sympy.Integer(0)) -> list[sympy.Expr]:
    """``sum_i m_{r - a i} i^e - ((r - tau)/a)^e`` for ``r = 0..a-1``: all zero exactly when one
    refinement step maps the samples of ``x^e`` to those of ``x^e`` (shift ``tau``; primal ``tau = 0``)."""
    return [sympy.expand(sum(c * sympy.Integer((r - n) // arity) ** exponent for n, c in mask.items()
                             if (r - n) % arity == 0) - ((r - tau) / sympy.Integer(arity)) ** exponent)
            for r in range(arity)]


def refinement_degree(mask: dict[int, sympy.Expr], arity: int, tau: sympy.Expr = sympy.Integer(0),
                      limit: int = 40) -> tuple[int, list[sympy.Expr]]:
    """The degree ``d`` of polynomial reproduction by direct refinement (every ``x^e``, ``e <= d``)
    and the defects of ``x^(d+1)``."""
    for e in range(limit + 1):
        defects = refinement_defects(mask, arity, e, tau)
        if any(d != 0 for d in defects):
            return e - 1, defects
    raise CertificateError("reproduces every degree up to the limit")


def same(a: sympy.Expr, b: sympy.Expr) -> bool:
    """``a = b`` identically (as expanded Laurent polynomials or rational expressions)."""
    return sympy.expand(a - b) == 0


def check_solution(equations: list[sympy.Expr], unknowns: list[sympy.Symbol], values: dict[sympy.Symbol, sympy.Expr],
                   pivots: object) -> list[sympy.Expr]:
    """The residuals ``e(values)`` of a system linear in ``unknowns``, after checking the certificate's
    witness of uniqueness: the ``pivots`` (equation indices, one per unknown) have a coefficient
    matrix ``M`` with ``det M != 0`` (identically in the other variables) and ``values`` solve them.
    So every solution of the whole system equals ``values``: it is solvable iff all residuals vanish."""
    require(isinstance(pivots, list) and len(pivots) == len(unknowns) and len(set(pivots)) == len(pivots)
            and all(isinstance(i, int) and 0 <= i < len(equations) for i in pivots),
            "the pivots are not one equation per unknown")
    polys = [sympy.Poly(e, *unknowns) if unknowns else None for e in equations]
    require(all(p is None or p.total_degree() <= 1 for p in polys), "the equations are not linear in the unknowns")
    matrix = sympy.Matrix([[polys[i].coeff_monomial(u) for u in unknowns] for i in pivots])
    require(not unknowns or sympy.expand(matrix.det(method="berkowitz")) != 0,
            "the pivot equations do not determine the unknowns (singular coefficient matrix)")
    residuals = [sympy.expand(e.subs(values)) for e in equations]
    require(all(residuals[i] == 0 for i in pivots), "the certificate's values do not solve the pivot equations")
    return residuals
