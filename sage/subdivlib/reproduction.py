"""Polynomial reproduction by direct refinement of polynomial samples.

In the primal parametrization coarse point ``i`` sits at ``i`` and fine point ``n`` at ``n / a``. The
scheme reproduces ``x^e`` iff ``sum_i m_{r - a i} i^e = (r / a)^e`` for every residue ``r = 0..a-1``
(shift invariance of the polynomial space makes the residues enough). For a family each condition
is a polynomial in the parameter: the generic degree is the largest ``d`` with all conditions of
degree ``<= d`` identically zero, and it rises at the common real roots of the next conditions.
Huang calls the degree of reproduction of an interpolatory scheme its "order of precision".
"""
from __future__ import annotations

from typing import Any

from sage.all__sagemath_modules import QQ, PolynomialRing, gcd

from .algebraic import real_roots_of
from .scheme import Scheme

MAX_DEGREE = 40


def refinement_defects(mask: dict[int, Any], arity: int, ring: Any, exponent: int, tau: Any = 0) -> list[Any]:
    """The defects ``sum_i m_{r - a i} i^e - ((r - tau)/a)^e`` for ``r = 0..a-1``, in ``ring`` (one
    refinement step of the samples of ``x^e``, shift ``tau``; the primal parametrization is ``tau = 0``).
    The one copy of the refinement test: also ``reproduction_symbol.refinement``."""
    defects = []
    for r in range(arity):
        total = ring(0)
        for n, c in mask.items():
            if (r - n) % arity == 0:
                total += c * QQ((r - n) // arity) ** exponent
        defects.append(total - ((QQ(r) - tau) / arity) ** exponent)
    return defects


def conditions(scheme: Scheme, exponent: int) -> list[Any]:
    """The defects of ``x^exponent`` in ``QQ[param]`` (primal)."""
    return refinement_defects(scheme.mask, scheme.arity, scheme.ring, exponent)


def degree(scheme: Scheme) -> int:
    """The generic degree of reproduction (``-1``: not even constants)."""
    for e in range(MAX_DEGREE + 1):
        if any(c != 0 for c in conditions(scheme, e)):
            return e - 1
    raise ValueError(f"scheme {scheme.key}: reproduces degree {MAX_DEGREE}; not a finite mask?")


def special_values(scheme: Scheme) -> list[tuple[Any, int]]:
    """Rational parameter values where the degree exceeds the generic one, with that degree."""
    generic = degree(scheme)
    common = gcd([c for c in conditions(scheme, generic + 1) if c != 0])
    if common.degree() <= 0:
        return []
    roots = real_roots_of(PolynomialRing(QQ, "x")(common.list()))
    if any(not r.is_rational() for r in roots):
        raise NotImplementedError("irrational parameter values of higher reproduction")
    return [(r.rational(), degree(scheme.specialize(r.rational()))) for r in roots]
