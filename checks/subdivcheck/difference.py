"""The checker's own difference schemes, transition matrices and joint-spectral-radius checks
(python-flint, exact; docs/DESIGN.md, "The exact smoothness criterion").

- ``q_k = a^k m / sigma_a^{k+1}``; ``(T_e)_{ij} = q_{a i - j + e}`` on ``I = [floor(al/(a-1)),
  max(ceil(be/(a-1)) - 1, floor(al/(a-1)))]`` for ``q`` supported on ``[al, be]``: there the largest
  max-column-sum of the products of length ``L`` is ``||S_q^L||_inf``, so ``JSR({T_e}) < 1`` is
  contractivity of ``S_q`` (Dyn 2002, Thms 2.3-2.5; for arity ``a``, Hassan et al. 2002).
- Upper bound (``polytope``): integer vertices ``V`` spanning ``R^n``; for every ``e``, every Bernstein
  coefficient ``B_k`` of ``T_e(t)`` on ``[lo, hi]`` (for ``T_e`` affine: the matrices at the two ends)
  and every vertex ``v_i``, the exact solution of ``V_S c = B_k v_i`` on the listed ``n`` vertices has
  ``sum |c| < 1``: then ``T_e(t) absconv(V) subset gamma absconv(V)`` for all ``t`` in ``[lo, hi]``
  and ``JSR <= gamma < 1``.
- Lower bound: ``rho(T_w) >= 1`` by Schur-Cohn on ``det(x I - T_w)``, and on whole cells between
  the real roots of the crossing polynomials ``f(1)``, ``f(-1)``, ``Res_x(f, x^n f(1/x))`` of its factors.
"""
from __future__ import annotations

from dataclasses import dataclass
from math import comb

import flint
import sympy

from . import exact
from .algebra import Z, require, sigma, symbol
from .exact import fq
from .polytope import verify_polytope_norm


@dataclass(frozen=True)
class Difference:
    arity: int
    q: dict[int, flint.fmpq_poly]  # n -> q_n(t), non-zero
    index: tuple[int, int]
    matrices: tuple[tuple[tuple[flint.fmpq_poly, ...], ...], ...]  # [e][i][j]

    @property
    def size(self) -> int:
        return self.index[1] - self.index[0] + 1

    @property
    def degree(self) -> int:
        return max(p.degree() for p in self.q.values())

    def at(self, e: int, value: flint.fmpq) -> flint.fmpq_mat:
        n = self.size
        return flint.fmpq_mat(n, n, [p(value) for row in self.matrices[e] for p in row])


def index_range(low: int, high: int, arity: int) -> tuple[int, int]:
    """``I = [floor(al/(a-1)), max(ceil(be/(a-1)) - 1, floor(al/(a-1)))]`` for a mask on ``[al, be]``."""
    p = low // (arity - 1)
    return p, max(-(-high // (arity - 1)) - 1, p)


def transition_matrices(mask: dict, arity: int, zero: object) -> tuple[tuple[int, int], list[list[list]]]:
    """The index range ``I`` and ``(T_e)_{ij} = mask_{a i - j + e}`` (``i, j`` in ``I``, ``e < a``)."""
    p, r = index_range(min(mask), max(mask), arity)
    indices = range(p, r + 1)
    return (p, r), [[[mask.get(arity * i - j + e, zero) for j in indices] for i in indices] for e in range(arity)]


def t_poly(p: sympy.Poly) -> flint.fmpq_poly:
    return exact.flint_poly(p) if not p.is_zero else flint.fmpq_poly([])


def divide(expr: sympy.Expr, arity: int, parameter: str, times: int) -> tuple[dict[int, sympy.Poly], bool]:
    """``expr / sigma_a^times`` as ``{n: coefficient}``, and whether the division is exact."""
    t = sympy.Symbol(parameter)
    terms = sympy.Add.make_args(sympy.expand(expr))
    low = min(int(term.as_coeff_exponent(Z)[1]) for term in terms)
    domain = sympy.QQ[t]
    p = sympy.Poly(sympy.expand(expr * Z**(-low)), Z, domain=domain)
    quotient, remainder = p.div(sympy.Poly(sigma(arity) ** times, Z, domain=domain))
    coefficients = {}
    for (power,), c in quotient.terms():
        coefficients[low + power] = sympy.Poly(domain.to_sympy(c), t, domain=sympy.QQ)
    return coefficients, remainder.is_zero


def difference(scheme, level: int, value: sympy.Rational | None = None, scale: bool = True) -> Difference | None:
    """The level-``k`` difference scheme of the scheme (at ``value`` if given), or ``None`` where
    ``sigma_a^{k+1}`` does not divide the symbol."""
    m = symbol(scheme)
    if value is not None:
        m = sympy.expand(m.subs(sympy.Symbol(scheme.parameter), value))
    a = scheme.arity
    coefficients, exact_division = divide(m, a, scheme.parameter, level + 1)
    if not exact_division:
        return None
    factor = sympy.Integer(a) ** level if scale else sympy.Integer(1)
    q = {n: t_poly(c * factor) for n, c in coefficients.items() if not c.is_zero}
    index, matrices = transition_matrices(q, a, flint.fmpq_poly([]))
    return Difference(a, q, index, tuple(tuple(tuple(row) for row in m) for m in matrices))


def scaled(d: Difference, factor: flint.fmpq) -> Difference:
    q = {n: c / factor for n, c in d.q.items()}
    return Difference(d.arity, q, d.index, tuple(tuple(tuple(c / factor for c in row) for row in m)
                                                for m in d.matrices))


def bernstein(d: Difference, e: int, lo: flint.fmpq, hi: flint.fmpq) -> list[flint.fmpq_mat]:
    """The Bernstein coefficient matrices of ``T_e(t)`` on ``[lo, hi]`` (degree ``d.degree``; one
    matrix, ``T_e(lo)``, for a point)."""
    degree = d.degree if lo != hi else 0
    if degree == 0:
        return [d.at(e, lo)]
    n = d.size
    line = flint.fmpq_poly([lo, hi - lo])
    powers = [[p(line) for p in row] for row in d.matrices[e]]

    def coefficient(p: flint.fmpq_poly, j: int) -> flint.fmpq:
        c = p.coeffs()
        return c[j] if j < len(c) else flint.fmpq(0)

    result = []
    for k in range(degree + 1):
        entries = [sum((flint.fmpq(comb(k, j), comb(degree, j)) * coefficient(p, j) for j in range(k + 1)),
                       flint.fmpq(0)) for row in powers for p in row]
        result.append(flint.fmpq_mat(n, n, entries))
    return result


def verify_piece(d: Difference, piece: dict) -> tuple[flint.fmpq, flint.fmpq, flint.fmpq]:
    """Re-verify one polytope piece (``polytope.verify_polytope_norm`` on the Bernstein coefficients of
    every ``T_e`` on the interval); returns ``(lo, hi, gamma)`` with ``JSR <= gamma < 1`` on it."""
    lo, hi = (fq(exact.q(x)) for x in piece["interval"])
    require(lo <= hi, f"piece [{lo}, {hi}] is empty")
    matrices = [bernstein(d, e, lo, hi) for e in range(d.arity)]
    gamma = verify_polytope_norm(matrices, piece["vertices"], piece["bases"], piece["gamma"], f"on [{lo}, {hi}]")
    return lo, hi, gamma


def word_product(d: Difference, word: list[int], value: flint.fmpq) -> flint.fmpq_mat:
    result = flint.fmpq_mat(d.size, d.size, [1 if i == j else 0 for i in range(d.size) for j in range(d.size)])
    for e in word:
        require(isinstance(e, int) and 0 <= e < d.arity, f"bad letter {e!r} in a word")
        result = result * d.at(e, value)
    return result


def not_stable(p: flint.fmpq_poly) -> bool:
    """``rho >= 1`` for the roots of ``p`` (Schur-Cohn, exact)."""
    return not exact.roots_inside(p, flint.fmpq(1))


def outside_count(p: flint.fmpq_poly, max_prec: int = 4096) -> int | None:
    """Roots (with multiplicity) of modulus ``> 1``, from rigorous enclosures; ``None`` if a root
    cannot be separated from the unit circle (it may lie on it)."""
    denominator = p.denom()
    integer = flint.fmpz_poly([int(c * denominator) for c in p.coeffs()])
    saved, prec = flint.ctx.prec, 64
    try:
        while prec <= max_prec:
            flint.ctx.prec = prec
            moduli = [(abs(root), multiplicity) for root, multiplicity in integer.complex_roots()]
            if all(r > 1 or r < 1 for r, _ in moduli):
                return sum(mult for r, mult in moduli if r > 1)
            prec *= 2
        return None
    finally:
        flint.ctx.prec = saved

