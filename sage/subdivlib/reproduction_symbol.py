"""Polynomial generation and reproduction read off the symbol (Sun and Qi 2023; Dyn, Hormann, Sabin
and Shen 2008; Conti and Hormann 2011), for symbols given directly, for perturbed symbols
``S = a(z) b(z)`` with ``b(z) = 1 + sum_{k=1}^i alpha_k (z^-k + z^k - 2)``, and for the family
``a_j(z) = factor z^(shift j) base(z)^j`` in a symbolic integer ``j``.

All work is in a multivariate polynomial ring over QQ (the index ``j``, the ``alpha_k``, the
scheme's parameters) and in power series in ``h = z - 1`` over it: ``S^(n)(1) = n! [h^n] S(1+h)``.
For the family, ``z^(c j) = exp(c j log(1+h))`` and ``base(1+h)^j = exp(j log base(1+h))`` (with
``base(1) = 1``) have coefficients polynomial in ``j``, so every derivative is exact in ``j``.

- generation degree: the multiplicity of ``sigma_a(z) = 1 + ... + z^(a-1)`` in the symbol, minus one;
- reproduction degree w.r.t. the parametrization with shift ``tau = S'(1)/a`` (primal: ``tau = 0``):
  the largest ``d`` with ``S^(k)(1) = a prod_{l<k} (tau - l)`` for ``k <= d`` (Conti-Hormann; for
  ``a = 2``, ``tau = 0`` this is ``(1 - z)^(d+1) | S(z) - 2``, Lemma 1), capped by the generation degree;
- direct refinement: ``sum_i S_{r - a i} p(i) = p((r - tau)/a)`` for ``r = 0..a-1`` and ``p = x^e``.
"""
from __future__ import annotations

from typing import Any

from sage.all__sagemath_modules import QQ, PolynomialRing, PowerSeriesRing, factorial, gcd

from .algebraic import real_roots_of
from .reproduction import refinement_defects


def ring_of(names: list[str]) -> Any:
    return PolynomialRing(QQ, len(names), names)


class Symbol:
    """A symbol over a multivariate ring ``R``: either a finite mask ``{n: c}`` or a family."""

    def __init__(self, ring: Any, arity: int, mask: dict[int, Any] | None = None,
                 family: dict[str, Any] | None = None):
        self.ring, self.arity, self.family = ring, arity, family
        self.mask = {n: ring(c) for n, c in (mask or {}).items() if ring(c) != 0}

    @property
    def index(self) -> Any:
        return self.ring(self.family["index"]) if self.family else None

    def times(self, cofactor: dict[int, Any]) -> "Symbol":
        """The product with a Laurent polynomial (the perturbation); a family keeps its cofactor."""
        cofactor = {n: self.ring(c) for n, c in cofactor.items()}
        if self.family:
            merged = {}
            for n, c in self.family.get("cofactor", {0: 1}).items():
                for m, d in cofactor.items():
                    merged[n + m] = merged.get(n + m, 0) + self.ring(c) * d
            return Symbol(self.ring, self.arity, None,
                          {**self.family, "cofactor": {n: c for n, c in merged.items() if c != 0}})
        product: dict[int, Any] = {}
        for n, c in self.mask.items():
            for m, d in cofactor.items():
                product[n + m] = product.get(n + m, 0) + c * d
        return Symbol(self.ring, self.arity, {n: c for n, c in product.items() if c != 0})

    def substitute(self, values: dict[Any, Any]) -> "Symbol":
        sub = lambda c: self.ring(c.subs(values))  # noqa: E731
        if self.family:
            return Symbol(self.ring, self.arity, None,
                          {**self.family, "cofactor": {n: sub(c) for n, c in self.family.get("cofactor", {0: 1}).items()
                                                       if sub(c) != 0}})
        return Symbol(self.ring, self.arity, {n: sub(c) for n, c in self.mask.items()})

    def series(self, prec: int) -> Any:
        """``S(1 + h) + O(h^prec)`` over ``R``."""
        P = PowerSeriesRing(self.ring, "h", default_prec=prec + 2)
        h = P.gen()
        one_plus = lambda n: (1 + h) ** n if n >= 0 else ((1 + h) ** (-n)).inverse()  # noqa: E731
        if not self.family:
            return sum((c * one_plus(n) for n, c in self.mask.items()), P(0)).add_bigoh(prec)
        f = self.family
        base = sum((QQ(c) * one_plus(n) for n, c in f["base"].items()), P(0))
        if base(0) != 1:
            raise ValueError("family: base(1) must be 1")
        exponent = self.index * (QQ(f["shift"]) * (1 + h).log() + base.log())
        core = QQ(f["factor"]) * exponent.add_bigoh(prec).exp(prec)
        cofactor = sum((self.ring(c) * one_plus(n) for n, c in f.get("cofactor", {0: 1}).items()), P(0))
        return (core * cofactor).add_bigoh(prec)

    def derivatives(self, count: int) -> list[Any]:
        """``[S(1), S'(1), ..., S^(count-1)(1)]``."""
        s = self.series(count)
        return [self.ring(s[n]) * factorial(n) for n in range(count)]

    def polynomial(self) -> tuple[Any, int]:
        """``(p, low)`` with ``S = z^low p(z)`` (finite masks only; for a family, its cofactor)."""
        mask = self.family.get("cofactor", {0: 1}) if self.family else self.mask
        low = min(mask)
        zr = PolynomialRing(self.ring, "z")
        return zr({n - low: c for n, c in mask.items()}), low


def multiplicity(p: Any, divisor: Any, limit: int = 64) -> tuple[int, Any]:
    """Largest ``m`` with ``divisor^m | p`` and the remainder of the next division."""
    count = 0
    while count < limit:
        quotient, remainder = p.quo_rem(divisor)
        if remainder != 0:
            return count, remainder
        p, count = quotient, count + 1
    raise ValueError("multiplicity limit reached")


def generation(symbol: Symbol) -> dict:
    """Generation degree: multiplicity of ``sigma_a`` minus one (for a family: ``j * per_index +
    offset``) and the remainder whose vanishing would raise it."""
    p, _ = symbol.polynomial()
    s = sum(p.parent().gen() ** e for e in range(symbol.arity))
    count, remainder = multiplicity(p, s)
    per_index = 0
    if symbol.family:
        zr = PolynomialRing(QQ, "z")
        base = symbol.family["base"]
        low = min(base)
        per_index, _ = multiplicity(zr({n - low: QQ(c) for n, c in base.items()}), sum(zr.gen() ** e for e in range(symbol.arity)))
    return {"per_index": per_index, "offset": count - 1, "next": [c for c in remainder.list() if c != 0]}


def shift_tau(symbol: Symbol, derivatives: list[Any]) -> Any:
    return derivatives[1] / symbol.arity


def reproduction_order(symbol: Symbol, tau: Any, prec: int = 14) -> tuple[int, list[Any]]:
    """Largest ``d`` with the Conti-Hormann conditions at 1 for ``k <= d`` (not capped by generation),
    and the defect of order ``d + 1``."""
    derivatives = symbol.derivatives(prec)
    a = symbol.arity
    for k, value in enumerate(derivatives):
        target = a * _falling(tau, k)
        if value != target:
            return k - 1, [value - target]
    raise ValueError("reproduction beyond the series precision")


def _falling(tau: Any, k: int) -> Any:
    result = 1
    for l in range(k):
        result *= (tau - l)
    return result


def refinement(symbol: Symbol, tau: Any, limit: int = 16) -> tuple[int, list[Any]]:
    """Direct one-step refinement of ``x^e``: ``sum_i S_{r - a i} i^e = ((r - tau)/a)^e``; the largest
    ``d`` with all residues exact for ``e <= d`` and the defects at ``e = d + 1`` (finite masks)."""
    for e in range(limit):
        defects = refinement_defects(symbol.mask, symbol.arity, symbol.ring, e, QQ(tau))
        if any(d != 0 for d in defects):
            return e - 1, defects
    raise ValueError("refinement limit reached")


def perturbation(ring: Any, order: int) -> dict[int, Any]:
    """``b(z) = 1 + sum_{k=1}^i alpha_k (z^-k + z^k - 2)`` as a Laurent polynomial over ``ring``."""
    b = {0: ring(1)}
    for k in range(1, order + 1):
        alpha = ring(f"alpha{k}")
        b[0] -= 2 * alpha
        b[k] = b.get(k, 0) + alpha
        b[-k] = b.get(-k, 0) + alpha
    return b


def solve_primal(symbol: Symbol, unknowns: list[Any], degree: int) -> tuple[dict, list[int], list[Any]]:
    """Solve ``S(1) = 2``, ``S^(k)(1) = 0`` (``k = 1..degree``) for the ``unknowns`` (linear in them).

    Returns ``(values, pivots, obstruction)``: ``pivots`` are equations whose coefficient matrix in
    the unknowns is square and nonsingular (so they determine the unknowns uniquely), ``values``
    their solution (polynomial in the other variables) and ``obstruction`` the numerators of the
    other equations at ``values`` that do not vanish (empty exactly when the system is solvable)."""
    from sage.all__sagemath_modules import matrix, vector

    equations = symbol.derivatives(degree + 1)
    equations[0] -= symbol.arity
    field = symbol.ring.fraction_field()
    for e in equations:
        if any(e.degree(u) > 1 for u in unknowns):
            raise ValueError("equations are not linear in the unknowns")
    rows = [[field(e.coefficient({u: 1}).subs({v: 0 for v in unknowns})) if e.degree(u) == 1 else field(0)
             for u in unknowns] for e in equations]
    rhs = [-field(e.subs({u: 0 for u in unknowns})) for e in equations]
    m = matrix(field, rows)
    pivots = [int(i) for i in m.pivot_rows()]
    if len(pivots) != len(unknowns):
        raise ValueError("the reproduction conditions do not determine the unknowns")
    x = m.matrix_from_rows(pivots).solve_right(vector(field, [rhs[i] for i in pivots]))
    values = {}
    for u, value in zip(unknowns, x):
        if not value.denominator().is_constant():
            raise ValueError("a solved parameter is not polynomial in the others")
        values[u] = symbol.ring(value.numerator()) / QQ(value.denominator().constant_coefficient())
    left = [field(sum(m[i, c] * x[c] for c in range(len(unknowns))) - rhs[i]) for i in range(len(rhs))]
    return values, pivots, [symbol.ring(f.numerator()) for f in left if f != 0]


def rise(symbol: Symbol, free: list[Any], conditions: list[Any]) -> list[tuple[Any, int]]:
    """Rational values of a single free parameter where every condition vanishes, with the
    (generation-capped) reproduction degree there; empty for none or several free parameters."""
    conditions = [c for c in conditions if c != 0]
    if len(free) != 1 or not conditions:
        return []
    variable = free[0]
    if any(any(c.degree(v) for v in symbol.ring.gens() if v != variable) for c in conditions):
        return []
    uni = PolynomialRing(QQ, "x")
    common = gcd([uni(c.polynomial(variable).change_ring(QQ)) if c.degree(variable) else uni(QQ(c)) for c in conditions])
    if common.degree() <= 0:
        return []
    result = []
    for root in real_roots_of(common):
        if root.is_rational():
            value = root.rational()
            special = symbol.substitute({variable: value})
            result.append((value, capped_degree(special)))
    return result


def capped_degree(symbol: Symbol) -> int:
    derivatives = symbol.derivatives(2)
    tau = shift_tau(symbol, derivatives)
    g = generation(symbol)
    r, _ = reproduction_order(symbol, tau)
    return min(g["offset"], r) if not symbol.family else r
