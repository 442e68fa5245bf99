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

import json
from dataclasses import dataclass, field
from functools import lru_cache
from math import comb

import flint
import sympy

from . import exact
from .algebra import require
from .exact import fq
from .polytope import verify_polytope_norm


@dataclass(frozen=True)
class Difference:
    arity: int
    q: dict[int, flint.fmpq_poly]  # n -> q_n(t), non-zero
    index: tuple[int, int]
    matrices: tuple[tuple[tuple[flint.fmpq_poly, ...], ...], ...]  # [e][i][j]
    #: ``T_e(t) = sum_k t^k powers[e][k]``: the matrices of the coefficients (``A_e + t B_e`` when affine)
    powers: tuple[tuple[flint.fmpq_mat, ...], ...] = field(init=False, repr=False, compare=False)
    #: ``T_e(value)`` by ``(e, value)``, each evaluated once
    _values: dict = field(init=False, repr=False, compare=False, default_factory=dict)

    def __post_init__(self) -> None:
        n, top = self.size, max(self.degree, 0)
        powers = tuple(tuple(flint.fmpq_mat(n, n, [_coefficient(p, k) for row in m for p in row])
                             for k in range(top + 1)) for m in self.matrices)
        object.__setattr__(self, "powers", powers)

    @property
    def size(self) -> int:
        return self.index[1] - self.index[0] + 1

    @property
    def degree(self) -> int:
        return max(p.degree() for p in self.q.values())

    @property
    def key(self) -> tuple:
        """The content (arity and ``q``) as a hashable value: equal keys, equal transition matrices."""
        return self.arity, tuple((n, str(c)) for n, c in sorted(self.q.items()))

    def at(self, e: int, value: flint.fmpq) -> flint.fmpq_mat:
        """``T_e(value)`` (Horner on the coefficient matrices; cached)."""
        key = (e, value)
        if key not in self._values:
            result = self.powers[e][-1]
            for matrix in reversed(self.powers[e][:-1]):
                result = result * value + matrix
            self._values[key] = result
        return self._values[key]


def _coefficient(p: flint.fmpq_poly, k: int) -> flint.fmpq:
    c = p.coeffs()
    return c[k] if k < len(c) else flint.fmpq(0)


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


def mask_polys(scheme, value: sympy.Rational | None = None) -> dict[int, flint.fmpq_poly]:
    """The mask ``{n: m_n(t)}`` of a one-parameter scheme, coefficients in python-flint (the non-zero
    constants ``m_n(value)`` if ``value`` is given)."""
    t = sympy.Symbol(scheme.parameter)
    mask = {n: t_poly(c if c.gens == (t,) else sympy.Poly(c.as_expr(), t, domain=sympy.QQ))
            for n, c in scheme.mask.items()}
    if value is None:
        return mask
    at = fq(value)
    return {n: flint.fmpq_poly([c(at)]) for n, c in mask.items() if c(at) != 0}


def divide(coefficients: dict[int, flint.fmpq_poly], arity: int,
           times: int) -> tuple[dict[int, flint.fmpq_poly], bool]:
    """``m(z) / sigma_a(z)^times`` for ``m = sum_n coefficients[n] z^n`` (coefficients in QQ[t]) as
    ``{n: coefficient}`` (the non-zero ones), and whether the division is exact (long division by the
    monic ``sigma_a = 1 + z + ... + z^(a-1)``, from the top)."""
    zero = flint.fmpq_poly([])
    low = min(coefficients)
    dense = [coefficients.get(n, zero) for n in range(low, max(coefficients) + 1)]
    exact_division = True
    for _ in range(times):
        top = len(dense) - arity  # the degree of the quotient
        if top < 0:
            exact_division, dense = all(c == 0 for c in dense), []
            break
        rest, quotient = list(dense), [zero] * (top + 1)
        for i in range(top, -1, -1):
            quotient[i] = c = rest[i + arity - 1]
            if c != 0:
                for j in range(i, i + arity):
                    rest[j] = rest[j] - c
        dense = quotient
        if any(c != 0 for c in rest[:arity - 1]):
            exact_division = False
            break
    return {low + i: c for i, c in enumerate(dense) if c != 0}, exact_division


def difference(scheme, level: int, value: sympy.Rational | None = None, scale: bool = True) -> Difference | None:
    """The level-``k`` difference scheme of the scheme (at ``value`` if given), or ``None`` where
    ``sigma_a^{k+1}`` does not divide the symbol."""
    a = scheme.arity
    coefficients, exact_division = divide(mask_polys(scheme, value), a, level + 1)
    if not exact_division:
        return None
    factor = flint.fmpq(a) ** level if scale else flint.fmpq(1)
    q = {n: c * factor for n, c in coefficients.items()}
    index, matrices = transition_matrices(q, a, flint.fmpq_poly([]))
    return Difference(a, q, index, tuple(tuple(tuple(row) for row in m) for m in matrices))


def scaled(d: Difference, factor: flint.fmpq) -> Difference:
    q = {n: c / factor for n, c in d.q.items()}
    return Difference(d.arity, q, d.index, tuple(tuple(tuple(c / factor for c in row) for row in m)
                                                for m in d.matrices))


def bernstein(d: Difference, e: int, lo: flint.fmpq, hi: flint.fmpq) -> list[flint.fmpq_mat]:
    """The Bernstein coefficient matrices of ``T_e(t)`` on ``[lo, hi]`` (degree ``d.degree``): for ``T_e``
    affine, the matrices at the two ends; one matrix, ``T_e(lo)``, for a point or a constant family.
    In general ``T_e(lo + (hi - lo) s) = sum_j s^j P_j`` with ``P_j = sum_{i >= j} C(i, j) lo^(i-j)
    (hi - lo)^j C_i`` (``C_i`` the coefficient matrices), and ``B_k = sum_{j <= k} C(k, j) / C(D, j) P_j``."""
    degree = d.degree if lo != hi else 0
    if degree <= 1:
        return [d.at(e, lo)] + [d.at(e, hi)] * (degree == 1)
    c, width = d.powers[e], hi - lo
    shifted = [sum((c[i] * (flint.fmpq(comb(i, j)) * lo ** (i - j) * width ** j) for i in range(j + 1, degree + 1)),
                   c[j] * width ** j) for j in range(degree + 1)]
    return [sum((shifted[j] * flint.fmpq(comb(k, j), comb(degree, j)) for j in range(1, k + 1)), shifted[0])
            for k in range(degree + 1)]


_VERIFIED: dict[tuple, tuple[flint.fmpq, flint.fmpq, flint.fmpq]] = {}


def verify_piece(d: Difference, piece: dict) -> tuple[flint.fmpq, flint.fmpq, flint.fmpq]:
    """Re-verify one polytope piece (``polytope.verify_polytope_norm`` on the Bernstein coefficients of
    every ``T_e`` on the interval); returns ``(lo, hi, gamma)`` with ``JSR <= gamma < 1`` on it. A piece
    met again with the same transition matrices (a certificate that embeds another's) is not redone."""
    key = (d.key, json.dumps(piece, sort_keys=True))
    if key not in _VERIFIED:
        lo, hi = (fq(exact.q(x)) for x in piece["interval"])
        require(lo <= hi, f"piece [{lo}, {hi}] is empty")
        matrices = [bernstein(d, e, lo, hi) for e in range(d.arity)]
        gamma = verify_polytope_norm(matrices, piece["vertices"], piece["bases"], piece["gamma"], f"on [{lo}, {hi}]")
        _VERIFIED[key] = lo, hi, gamma
    return _VERIFIED[key]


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
    return _outside_count(tuple(int(c) for c in p.numer().coeffs()), max_prec)


@lru_cache(maxsize=4096)
def _outside_count(coefficients: tuple[int, ...], max_prec: int) -> int | None:
    """``outside_count`` of the integer polynomial with these coefficients (once per process: the
    refuting cells of a row's slices meet the same characteristic polynomials again)."""
    integer = flint.fmpz_poly(list(coefficients))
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

