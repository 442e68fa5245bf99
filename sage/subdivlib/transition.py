"""The scaled difference scheme of level ``k`` and its transition matrices (exact, over QQ[t]).

``q_k(z) = a^k m(z) / sigma_a(z)^{k+1}`` (docs/DESIGN.md, "The exact smoothness criterion"). By Dyn 2002
("Analysis of convergence and smoothness by the formalism of Laurent polynomials", Thms 2.3-2.5;
for arity ``a``: Hassan, Ivrissimtzis, Dodgson, Sabin 2002 and Charina-Conti) the scheme is ``C^k``
when ``S_{q_k}`` is contractive, ``||S_{q_k}^L||_inf < 1`` for some ``L``; conversely ``C^k`` for every
initial polygon forces it when the basic limit function has stable shifts (always for ``k = 0``).

Transition matrices ``(T_e)_{ij} = q_{a i - j + e}`` (``e = 0..a-1``) on the index range
``I = [floor(al/(a-1)), max(ceil(be/(a-1)) - 1, floor(al/(a-1)))]`` for ``q`` supported on ``[al, be]``.
On this range products of restrictions are restrictions of products, and every column of
``T_{e_1} ... T_{e_L}`` (``(i, j) -> q^{[L]}_{a^L i + E - j}``, ``E = sum e_l a^{L-l}``) is a full residue
class of the ``L``-step mask, so ``max_{|w| = L} ||T_w||_1 = ||S_q^L||_inf`` (max column sums): the
joint spectral radius of ``{T_e}`` is the contraction rate of ``S_q``.
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Any

from sage.all__sagemath_modules import QQ, matrix

from .factorization import sigma
from .scheme import Scheme


@dataclass(frozen=True)
class DifferenceScheme:
    arity: int
    level: int
    coefficients: dict[int, Any]  # n -> q_n in QQ[t]
    index: tuple[int, int]  # the range I = [p, r]
    matrices: tuple[Any, ...]  # T_0 .. T_{a-1} over QQ[t]

    @property
    def degree(self) -> int:
        """The largest degree in the parameter of an entry of a transition matrix."""
        return max(max((c.degree() for c in self.coefficients.values()), default=0), 0)


def index_range(low: int, high: int, arity: int) -> tuple[int, int]:
    p = low // (arity - 1)
    return p, max(-(-high // (arity - 1)) - 1, p)


def difference_symbol(scheme: Scheme, level: int, scale: bool = True) -> tuple[dict[int, Any], Any]:
    """``(q, remainder)``: ``q = a^k m / sigma^{k+1}`` (``scale=False``: ``m / sigma^{k+1}``) where the
    division is exact, and the remainder of ``m / sigma^{k+1}`` (zero iff it is)."""
    poly, low = scheme.shifted_polynomial()
    divisor = sigma(scheme.arity, poly.parent()) ** (level + 1)
    quotient, remainder = poly.quo_rem(divisor)
    factor = QQ(scheme.arity) ** level if scale else QQ(1)
    q = {low + i: factor * c for i, c in enumerate(quotient.list()) if c != 0}
    return q, remainder


def transition_matrices(arity: int, level: int, q: dict[int, Any], ring: Any) -> DifferenceScheme:
    p, r = index_range(min(q), max(q), arity)
    indices = range(p, r + 1)
    mats = tuple(matrix(ring, [[q.get(arity * i - j + e, ring(0)) for j in indices] for i in indices])
                 for e in range(arity))
    return DifferenceScheme(arity, level, q, (p, r), mats)


def difference_scheme(scheme: Scheme, level: int, scale: bool = True) -> DifferenceScheme | None:
    """The level-``k`` difference scheme, or ``None`` where ``sigma^{k+1}`` does not divide ``m``."""
    q, remainder = difference_symbol(scheme, level, scale)
    if remainder != 0:
        return None
    return transition_matrices(scheme.arity, level, q, scheme.ring)
