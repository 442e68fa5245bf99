"""Extraction of the factors ``sigma_a(z) = 1 + z + ... + z^(a-1)`` from the symbol.

Huang, Section 2.1, Step 3: ``m(z) = a^{-k} ((1 - z^a) / ((1 - z) z^{a-1}))^{k+1} d_k(z)``, i.e.
``d_k(z) = a^k (z^{a-1} (1 - z) / (1 - z^a))^{k+1} m(z) = a^k z^{(a-1)(k+1)} m(z) / sigma_a(z)^{k+1}``,
with ``k + 1`` the multiplicity of ``sigma_a`` in ``m``. For a one-parameter family the multiplicity
is generic; it rises exactly at the real roots of the gcd of the coefficients of the remainder of
``m / sigma_a^{k+1}`` modulo ``sigma_a``. The parameter is substituted *before* the extra factors are
extracted there (docs/DESIGN.md, pitfalls).
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Any

from sage.all__sagemath_modules import QQ, PolynomialRing, gcd

from .algebraic import RealAlgebraic, real_roots_of
from .scheme import Scheme


@dataclass(frozen=True)
class Factorization:
    """``m(z) = a^{-k} sigma_a^{k+1} z^{-(a-1)(k+1)} d_k(z)``, with ``d_k = z^shift * d_poly``."""

    k: int
    d_poly: Any  # polynomial in z over QQ[param], not divisible by sigma_a (generically)
    d_shift: int
    obstruction: Any  # remainder of d_poly modulo sigma_a (zero only at special values)


def sigma(arity: int, z_ring: Any) -> Any:
    z = z_ring.gen()
    return sum(z**i for i in range(arity))


def factorize(scheme: Scheme) -> Factorization:
    """Extract as many factors ``sigma_a`` as hold identically in the parameter."""
    poly, low = scheme.shifted_polynomial()
    s = sigma(scheme.arity, poly.parent())
    multiplicity = 0
    while True:
        quotient, remainder = poly.quo_rem(s)
        if remainder != 0:
            break
        poly, multiplicity = quotient, multiplicity + 1
    if multiplicity == 0:
        raise ValueError(f"scheme {scheme.key}: sigma_{scheme.arity} does not divide the symbol; "
                         "the stencils do not each sum to 1")
    k = multiplicity - 1
    a = scheme.arity
    return Factorization(k, QQ(a) ** k * poly, (a - 1) * (k + 1) + low, remainder)


def special_values(scheme: Scheme, factorization: Factorization) -> tuple[list[Any], list[RealAlgebraic]]:
    """Real parameter values where more factors than generically can be extracted.

    Returns the rational ones and the irrational ones (as real algebraic numbers)."""
    coefficients = [c for c in factorization.obstruction.list() if c != 0]
    if not coefficients:
        return [], []
    common = gcd(coefficients)
    if common.degree() <= 0:
        return [], []
    rational, irrational = [], []
    for root in real_roots_of(PolynomialRing(QQ, "x")(common.list())):
        (rational if root.is_rational() else irrational).append(root)
    return [r.rational() for r in rational], irrational
