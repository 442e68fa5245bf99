"""Exact lower bounds: where a product ``T_w`` of transition matrices has spectral radius >= 1.

``JSR >= rho(T_w)^{1/|w|}``, so ``rho(T_w(t)) >= 1`` refutes contractivity of the difference scheme
at ``t``. Let ``chi(x; t) = det(x I - T_w(t))`` and ``f`` run over its irreducible factors in
``QQ[t][x]``. A root of ``f`` meets the unit circle only where ``f(1; t) f(-1; t) Res_x(f, x^n f(1/x))``
vanishes (the resultant also catches pairs ``x, 1/x``, which include conjugate pairs on the circle).
Between consecutive real roots of these *crossing polynomials* the number of roots in the open unit
disk is constant, so Schur-Cohn at one rational sample decides a whole cell, and inside a cell a root
outside the disk is strictly outside. A factor whose crossing polynomial vanishes identically has,
for every ``t``, a root on the circle or a pair ``x, 1/x``: then ``rho >= 1`` everywhere.
This is the method of ``criterion`` with radius 1 applied to ``chi``; the cell ends are the sharp
boundary where ``rho(T_w)`` reaches 1 (docs/DESIGN.md, "The exact smoothness criterion").
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Any

from sage.all__sagemath_modules import QQ, PolynomialRing

from .algebraic import RealAlgebraic, real_roots_of, sample_between
from .criterion import crossing, roots_inside

QQx = PolynomialRing(QQ, "x")


@dataclass
class WordCells:
    word: tuple[int, ...]
    charpoly: Any  # in QQ[t][x]
    factors: list[tuple[Any, int]]  # monic factors of chi and their multiplicities
    crossings: list[Any]  # criterion.Crossing per factor (radius 1)
    everywhere: bool  # some crossing polynomial vanishes identically
    candidates: list[RealAlgebraic]
    samples: list[Any]  # one rational per cell (len(candidates) + 1)
    refuted: list[bool]  # rho(T_w) >= 1 in the cell


def word_product(matrices: tuple[Any, ...], word: tuple[int, ...]) -> Any:
    result = matrices[0].parent().identity_matrix()
    for e in word:
        result = result * matrices[e]
    return result


def charpoly(matrices: tuple[Any, ...], word: tuple[int, ...]) -> Any:
    m = word_product(matrices, word)
    return PolynomialRing(m.base_ring(), "x")(m.charpoly("x").list())


def not_stable_at(chi: Any, value: Any) -> bool:
    """``rho >= 1`` for ``chi(x; value)``: Schur-Cohn (exact)."""
    return not roots_inside(QQx([c(value) for c in chi.list()]), QQ(1))


def word_cells(matrices: tuple[Any, ...], word: tuple[int, ...]) -> WordCells:
    chi = charpoly(matrices, word)
    # chi is monic in x, so each factor's leading coefficient is a non-zero rational
    factors = sorted(((f * ~QQ(f.leading_coefficient()), int(e)) for f, e in chi.factor()),
                     key=lambda fe: (fe[0].degree(), str(fe[0]), fe[1]))
    crossings = [crossing(f, QQ(1)) for f, _ in factors]
    polys = [p for c in crossings for p in (c.plus, c.minus, c.circle)]
    everywhere = any(p == 0 for p in polys)
    radical = QQx(1)
    for p in polys:
        if p != 0 and p.degree() > 0:
            for f, _ in QQx(p.list()).factor():
                if radical % f.monic() != 0:
                    radical *= f.monic()
    candidates = [_refine(r) for r in real_roots_of(radical)] if radical.degree() > 0 else []
    bounds = [None] + candidates + [None]
    samples = [sample_between(lo, hi) for lo, hi in zip(bounds, bounds[1:])]
    refuted = [everywhere or not_stable_at(chi, s) for s in samples]
    return WordCells(word, chi, factors, crossings, everywhere, candidates, samples, refuted)


def _refine(root: RealAlgebraic, width: Any = QQ(2) ** -40) -> RealAlgebraic:
    """Bisect an isolating interval to ``width`` (deterministic), for precise float ends."""
    while root.hi - root.lo > width and not root.is_rational():
        root = root.bisect()
    return root



def refuted_intervals(cells: WordCells) -> list[tuple[float, float]]:
    """The refuted open cells as float intervals (for steering the search only)."""
    ends = [-float("inf")] + [float(c.lo) for c in cells.candidates] + [float("inf")]
    return [(lo, hi) for lo, hi, r in zip(ends, ends[1:], cells.refuted) if r]
