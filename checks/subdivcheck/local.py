"""The checker's own construction of Huang's local matrices and of their characteristic polynomials.

``Mbar[j, j'] = m_{j - a j'}`` over the symmetric window ``J`` of the mark point (integers at a
vertex, half-integers at an edge midpoint; offsets are stored doubled). A characteristic
polynomial ``chi(x; t)`` of total ``t``-degree at most ``D`` is verified by exact ``fmpq_mat``
charpolys at ``D + 1`` parameter values: a polynomial identity of degree ``D`` in ``t`` that holds
at ``D + 1`` points holds identically.
"""
from __future__ import annotations

from collections.abc import Callable, Sequence
from functools import lru_cache

import flint
import sympy

from .exact import CertificateError, flint_poly, fq

Mask = dict[int, sympy.Poly]


def window(order: int) -> list[int]:
    return list(range(-(order - 1), order, 2))


def huang_orders(width: int, arity: int) -> list[int]:
    """``N = ceil(w/(a-1))``, and ``N - 1`` as well for odd arity (Theorems 1 and 2)."""
    n = -(-width // (arity - 1))
    return [n] if arity % 2 == 0 else [n, n - 1]


def outside(mask: dict, arity: int, offsets2: list[int]) -> tuple[int, int] | None:
    """A fine offset of the window that uses a coarse offset outside it (``(j2, i2)``, doubled), or
    ``None``: the window is invariant (every fine point depends only on coarse points of the window)."""
    inside = set(offsets2)
    for j2 in offsets2:
        for n in mask:
            i2, rest = divmod(j2 - 2 * n, arity)
            if rest == 0 and (i2 - j2) % 2 == 0 and i2 not in inside:
                return j2, i2
    return None


def is_invariant(mask: dict, arity: int, offsets2: list[int]) -> bool:
    return outside(mask, arity, offsets2) is None


def entries(mask: dict, arity: int, offsets2: list[int], zero: object) -> list[list]:
    """``Mbar[j, j'] = m_{j - a j'}`` on the window (offsets doubled)."""
    return [[mask.get((j2 - arity * i2) // 2, zero) if (j2 - arity * i2) % 2 == 0 else zero
             for i2 in offsets2] for j2 in offsets2]


def build(mask: Mask, arity: int, offsets2: list[int], zero: sympy.Poly) -> list[list[sympy.Poly]]:
    """The local matrix on the window, after checking that the window is invariant."""
    if len({o % 2 for o in offsets2}) != 1 or (offsets2[0] % 2 == 1 and arity % 2 == 0):
        raise CertificateError(f"window {offsets2} is not a mark-point window for arity {arity}")
    uses = outside(mask, arity, offsets2)
    if uses is not None:
        raise CertificateError(f"window {offsets2} is not invariant: fine offset {uses[0]}/2 "
                               f"uses coarse offset {uses[1]}/2")
    return entries(mask, arity, offsets2, zero)


def polys(rows: list[list[sympy.Expr]], parameter: sympy.Symbol) -> list[list[sympy.Poly]]:
    """A matrix of expressions as polynomials in the parameter over QQ."""
    return [[_poly(e, parameter) for e in row] for row in rows]


@lru_cache(maxsize=None)
def _poly(e: sympy.Expr, parameter: sympy.Symbol) -> sympy.Poly:
    """One entry of ``polys`` (a matrix's entries are a few mask coefficients and zeros, each
    converted once per process)."""
    return sympy.Poly(e, parameter, domain=sympy.QQ)


def in_parameter(f: sympy.Poly, t: sympy.Symbol) -> list[flint.fmpq_poly]:
    """``f(x, t) = sum_i c_i(t) x^i`` (``x`` the generator other than ``t``) as ``[c_0, c_1, ...]``
    in ``QQ[t]``."""
    place = f.gens.index(t) if t in f.gens else None
    coefficients: dict[int, dict[int, flint.fmpq]] = {}
    for monomial, c in f.as_dict().items():
        i = sum(e for k, e in enumerate(monomial) if k != place)
        j = monomial[place] if place is not None else 0
        coefficients.setdefault(i, {})[j] = fq(c)
    top = max(coefficients, default=-1)
    return [flint.fmpq_poly([coefficients.get(i, {}).get(j, 0) for j in range(max(coefficients.get(i, {0: 0})) + 1)])
            for i in range(top + 1)]


def at_parameter(coefficients: Sequence[flint.fmpq_poly], value: object) -> flint.fmpq_poly:
    """``f(x, value)`` from ``in_parameter``."""
    v = fq(value)
    return flint.fmpq_poly([c(v) for c in coefficients])


def at(entries: list[list[sympy.Poly]], value: sympy.Rational) -> flint.fmpq_mat:
    n, m = len(entries), len(entries[0]) if entries else 0
    return flint.fmpq_mat(n, m, [fq(e.eval(value) if not e.is_zero else 0) for row in entries for e in row])


def identical_charpoly(chi: Sequence[flint.fmpq_poly], size: int, bound: int,
                       matrix_at: Callable[[flint.fmpq], flint.fmpq_mat], what: str, t: object) -> None:
    """``chi(x, t) = det(x I - M(t))`` identically, for ``chi`` given by ``in_parameter`` and a matrix
    ``M(t)`` of ``size`` whose characteristic polynomial has ``t``-degree at most ``bound``: both sides
    have ``t``-degree at most ``bound``, so equality at ``t = 0, ..., bound`` is an identity. The one
    characteristic-polynomial check of the checker (local matrices, products of transition matrices)."""
    if len(chi) - 1 != size:
        raise CertificateError("characteristic polynomial of the wrong degree")
    for k in range(bound + 1):
        if at_parameter(chi, k) != matrix_at(flint.fmpq(k)).charpoly():
            raise CertificateError(f"{what} at {t} = {k}")


def verify_charpoly(entries: list[list[sympy.Poly]], charpoly: sympy.Poly) -> None:
    """``charpoly(x, t) == det(x I - M(t))`` for a local matrix with entries in ``QQ[t]``."""
    x, t = charpoly.gens
    n = len(entries)
    bound = n * max((e.degree() for row in entries for e in row if not e.is_zero), default=0)
    matrix = [flint_poly(e) if not e.is_zero else flint.fmpq_poly(0) for row in entries for e in row]
    identical_charpoly(in_parameter(charpoly, t), n, bound, lambda v: flint.fmpq_mat(n, n, [e(v) for e in matrix]),
                       "characteristic polynomial differs from det(xI - M)", t)
