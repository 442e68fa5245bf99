"""Symbol algebra below the kinds (docs/DESIGN.md, "Architecture"): the sparse polynomial
format of the certificates, identity of expressions, the symbol of a mask, the extraction of
``sigma_a`` (Huang's Step 3), refinement of polynomial samples, and the check of a linear system's
solution given by a certificate (the checker substitutes and compares; it does not solve).
"""
from __future__ import annotations

from dataclasses import dataclass
from itertools import combinations
from math import prod

import flint
import sympy

from .exact import CertificateError, are_real_roots, flint_poly, q, rational_roots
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


Ring = flint.fmpq_mpoly_ctx


def ring(*exprs: sympy.Expr) -> Ring:
    """``QQ[x_1, ..., x_n]`` over the free symbols of ``exprs`` other than ``z``, sorted by name."""
    names = sorted({s.name for e in exprs for s in sympy.sympify(e).free_symbols} - {"z"})
    return flint.fmpq_mpoly_ctx.get(tuple(names))


def laurent(p: sympy.Expr, r: Ring) -> dict[int, flint.fmpq_mpoly]:
    """The Laurent polynomial ``p = sum_k c_k z^k`` as ``{k: c_k}`` with ``c_k`` in the ring ``r``
    (exact: the terms of the expansion, rational coefficients and integer exponents only)."""
    names, result = r.names(), {}
    for term in sympy.Add.make_args(sympy.expand(p)):
        c, rest = term.as_coeff_Mul()
        powers = rest.as_powers_dict() if rest != 1 else {}
        if not (c.is_Rational and all(b.is_Symbol and e.is_Integer for b, e in powers.items())):
            raise CertificateError(f"not a Laurent polynomial with rational coefficients: {term}")
        k = int(powers.pop(Z, 0))
        exponents = tuple(int(powers.get(sympy.Symbol(n), 0)) for n in names)
        if len(powers) != sum(e != 0 for e in exponents) or min(exponents, default=0) < 0:
            raise CertificateError(f"not a polynomial in {names}: {term}")
        coefficient = r.term(exp_vec=exponents, coeff=flint.fmpq(int(c.p), int(c.q)))
        result[k] = result[k] + coefficient if k in result else coefficient
    return {k: c for k, c in result.items() if not c.is_zero()}


def polynomial(p: sympy.Expr, r: Ring) -> flint.fmpq_mpoly:
    """A polynomial without ``z`` as an element of the ring ``r``."""
    terms = laurent(p, r)
    if not set(terms) <= {0}:
        raise CertificateError(f"not free of z: {p}")
    return terms.get(0, r.constant(0))


def expr(c: flint.fmpq_mpoly) -> sympy.Expr:
    """A ring element back as an expanded sympy expression."""
    symbols = [sympy.Symbol(n) for n in c.context().names()]
    return sympy.Add(*(sympy.Rational(int(v.p), int(v.q)) * sympy.Mul(*(g**e for g, e in zip(symbols, exps) if e))
                       for exps, v in c.to_dict().items()))


def _taylor(p: sympy.Expr, point: int, factorial: bool):
    """The Taylor coefficients ``p^(n)(point) / n!`` (the derivatives ``p^(n)(point)`` if
    ``factorial``), ``n = 0, 1, ...``, of a Laurent polynomial ``p`` in ``z``, in ``QQ[others]``:
    ``(z^k)^(n)(x) = k (k-1) ... (k-n+1) x^(k-n)`` for every integer ``k``."""
    r = ring(p)
    terms = laurent(p, r)
    x, n = flint.fmpq(point), 0
    while True:
        scale = 1 if factorial else prod(range(1, n + 1))
        yield sum((c * (x ** (k - n) * (prod(k - i for i in range(n)) // scale)) for k, c in terms.items()),
                  r.constant(0))
        n += 1


def taylor(p: sympy.Expr, point: int, count: int, factorial: bool = False) -> list[sympy.Expr]:
    """The first ``count`` coefficients of ``_taylor``."""
    coefficients = _taylor(p, point, factorial)
    return [expr(next(coefficients)) for _ in range(count)]


def zero_order(p: sympy.Expr, point: int, limit: int = 64) -> tuple[int, sympy.Expr]:
    """The order ``m`` of the zero of the Laurent polynomial ``p`` at ``point`` and the Taylor
    coefficient ``p^(m)(point) / m!``."""
    for m, c in zip(range(limit), _taylor(p, point, False)):
        if not c.is_zero():
            return m, expr(c)
    raise CertificateError("multiplicity limit reached")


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


@dataclass(frozen=True)
class Extraction:
    k: int
    d: sympy.Expr  # d_k(z), a Laurent polynomial in z over QQ[param]


def extract(symbol_expr: sympy.Expr, arity: int, parameter: str) -> tuple[Extraction, sympy.Poly]:
    """Divide by ``sigma_a`` as often as it goes identically; return the remainder of the next try."""
    multiplicity, p, low = sigma_multiplicity(symbol_expr, arity, parameter)
    remainder = p.rem(sympy.Poly(sigma(arity), Z, domain=p.domain))
    require(multiplicity >= 1, "sigma_a does not divide the symbol (stencils do not sum to 1)")
    k = multiplicity - 1
    d = sympy.expand(sympy.Integer(arity)**k * p.as_expr() * Z**((arity - 1) * (k + 1) + low))
    return Extraction(k, d), remainder


def special_values(remainder: sympy.Poly, parameter: str) -> list[sympy.Rational]:
    """The real parameter values where ``sigma_a`` divides once more (all must be rational here)."""
    t = sympy.Symbol(parameter)
    common = sympy.Integer(0)
    for c in remainder.all_coeffs():
        common = sympy.gcd(common, c)
    if not common.free_symbols:
        return []
    p = flint_poly(sympy.Poly(common, t))
    roots = rational_roots(p)
    require(are_real_roots(p, roots), "irrational special values are not handled")
    return [q(str(r)) for r in roots]


_ANALYSED: dict[tuple, tuple[Extraction, dict[sympy.Rational, Extraction]]] = {}


def analyse(scheme: object) -> tuple[Extraction, dict[sympy.Rational, Extraction]]:
    """The generic extraction and the extraction at each special value (substituted first); once per
    mask, arity and parameter in a process (the result is shared: callers never mutate it)."""
    key = (scheme.arity, scheme.parameter, repr(sorted(scheme.mask.items())))
    if key not in _ANALYSED:
        _ANALYSED[key] = _analyse(scheme)
    return _ANALYSED[key]


def _analyse(scheme: object) -> tuple[Extraction, dict[sympy.Rational, Extraction]]:
    m = symbol(scheme)
    generic, remainder = extract(m, scheme.arity, scheme.parameter)
    t = sympy.Symbol(scheme.parameter)
    special = {}
    for value in special_values(remainder, scheme.parameter):
        special[value] = extract(sympy.expand(m.subs(t, value)), scheme.arity, scheme.parameter)[0]
    return generic, special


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


def _dependent(rows: list[list[sympy.Expr]]) -> bool:
    """The rows (linear forms in the unknowns, coefficients polynomial in the other variables) are
    linearly dependent: every maximal minor vanishes identically (none when there are more rows than
    unknowns)."""
    width = len(rows[0]) if rows else 0
    return len(rows) > width or all(sympy.expand(sympy.Matrix([[row[c] for c in cols] for row in rows]).det(method="berkowitz")) == 0
                                    for cols in combinations(range(width), len(rows)))


def check_solution(equations: list[sympy.Expr], unknowns: list[sympy.Symbol], values: dict[sympy.Symbol, sympy.Expr],
                   pivots: object) -> list[sympy.Expr]:
    """The residuals ``e(values)`` of a system linear in ``unknowns``, after checking the certificate's
    witness of uniqueness: the ``pivots`` (equation indices, one per unknown) have a coefficient
    matrix ``M`` with ``det M != 0`` (identically in the other variables) and ``values`` solve them.
    So every solution of the whole system equals ``values``: it is solvable iff all residuals vanish.
    The pivots are canonical (the first independent equations, in order: each equation skipped
    before the last pivot depends on the pivots before it), so the certificate has one witness."""
    require(isinstance(pivots, list) and len(pivots) == len(unknowns) and len(set(pivots)) == len(pivots)
            and all(isinstance(i, int) and 0 <= i < len(equations) for i in pivots),
            "the pivots are not one equation per unknown")
    polys = [sympy.Poly(e, *unknowns) if unknowns else None for e in equations]
    require(all(p is None or p.total_degree() <= 1 for p in polys), "the equations are not linear in the unknowns")
    rows = [[p.coeff_monomial(u) for u in unknowns] if p is not None else [] for p in polys]
    require(not unknowns or not _dependent([rows[i] for i in pivots]),
            "the pivot equations do not determine the unknowns (singular coefficient matrix)")
    chosen = sorted(pivots)
    require(pivots == chosen and all(_dependent([rows[i] for i in chosen if i < r] + [rows[r]])
                                     for r in range(max(chosen, default=-1)) if r not in chosen),
            "the pivots are not the first independent equations")
    residuals = [sympy.expand(e.subs(values)) for e in equations]
    require(all(residuals[i] == 0 for i in pivots), "the certificate's values do not solve the pivot equations")
    return residuals
