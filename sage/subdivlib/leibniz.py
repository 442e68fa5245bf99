"""The derivative systems of Sun and Qi's Theorems 1 and 2, re-derived by the Leibniz rule.

``S = a b`` with ``b(z) = 1 + sum_{k=1}^i alpha_k (z^-k + z^k - 2)``. Then ``b(1) = 1`` and, for
``n >= 1``, ``b^(n)(1) = sum_k alpha_k c_n(k)`` with ``c_n(x) = (-x)_n + (x)_n`` (falling
factorials), an even polynomial in ``x`` without constant term; for ``n <= 5`` it involves only
the moments ``M2 = sum k^2 alpha_k`` and ``M4 = sum k^4 alpha_k``. With ``A_m = a^(m)(1)``,
``S^(n)(1) = sum_m binom(n, m) A_{n-m} b^(m)(1)``.

Cases (how the moments are expressed): ``moments`` (``M2``, ``M4`` free), ``1`` (``M2 = M4 = alpha1``),
``2``, ``3`` (``alpha3`` explicit), ``ge3`` (``M2 = alpha1 + 4 alpha2 + T2``, ``M4 = alpha1 + 16 alpha2
+ T4`` with the tails ``T2 = sum_{k>=3} k^2 alpha_k``, ``T4 = sum_{k>=3} k^4 alpha_k`` free).
The system of Lemma 1 for degree ``d``: ``S(1) - 2 = 0`` and ``S^(n)(1) = 0`` for ``n = 1..d``.
"""
from __future__ import annotations

from typing import Any

from sage.all__sagemath_modules import QQ, PolynomialRing, binomial

#: variable order of every system (lex order for the Groebner bases, in this order)
VARIABLES = ["alpha1", "alpha2", "alpha3", "M2", "M4", "T2", "T4", "A5", "A4", "A3", "A2", "A1", "A0"]
CASES = ("moments", "1", "2", "3", "ge3")


def ring(order: str = "lex") -> Any:
    return PolynomialRing(QQ, VARIABLES, order=order)


def c_poly(n: int) -> Any:
    """``c_n(x) = (-x)(-x-1)...(-x-n+1) + x(x-1)...(x-n+1)``."""
    x = PolynomialRing(QQ, "x").gen()
    down = up = 1
    for l in range(n):
        down *= (-x - l)
        up *= (x - l)
    return down + up


def moments(R: Any, case: str) -> dict[int, Any]:
    g = {str(v): v for v in R.gens()}
    a1, a2, a3 = g["alpha1"], g["alpha2"], g["alpha3"]
    if case == "moments":
        return {2: g["M2"], 4: g["M4"]}
    if case == "1":
        return {2: a1, 4: a1}
    if case == "2":
        return {2: a1 + 4 * a2, 4: a1 + 16 * a2}
    if case == "3":
        return {2: a1 + 4 * a2 + 9 * a3, 4: a1 + 16 * a2 + 81 * a3}
    if case == "ge3":
        return {2: a1 + 4 * a2 + g["T2"], 4: a1 + 16 * a2 + g["T4"]}
    raise ValueError(f"unknown case {case!r}")


def b_derivative(R: Any, case: str, n: int) -> Any:
    if n == 0:
        return R(1)
    c = c_poly(n)
    if c[0] != 0 or any(c[e] != 0 for e in range(1, c.degree() + 1, 2)):
        raise ValueError("c_n is not even without constant term")
    m = moments(R, case)
    if c.degree() > 4:
        raise ValueError("moments beyond M4 are not needed for n <= 5")
    return sum((c[e] * m[e] for e in range(2, c.degree() + 1, 2)), R(0))


def s_derivative(R: Any, case: str, n: int) -> Any:
    g = {str(v): v for v in R.gens()}
    return sum(binomial(n, m) * g[f"A{n - m}"] * b_derivative(R, case, m) for m in range(n + 1))


def system(R: Any, case: str, degree: int) -> list[Any]:
    return [s_derivative(R, case, 0) - 2] + [s_derivative(R, case, n) for n in range(1, degree + 1)]


def groebner(polys: list[Any]) -> list[Any]:
    """Reduced Groebner basis (lex, :data:`VARIABLES` order), monic, sorted canonically."""
    polys = [p for p in polys if p != 0]
    if not polys:
        return []
    basis = polys[0].parent().ideal(polys).groebner_basis()
    return sorted((b / b.lc() for b in basis), key=lambda p: str(p))


def witnesses(polys: list[Any], basis: list[Any]) -> dict[str, list[list[Any]]]:
    """The cofactors that show ``basis`` and ``polys`` generate one ideal: ``from_system[k][i]`` with
    ``basis[k] = sum_i from_system[k][i] polys[i]`` and ``to_basis[i][k]`` with ``polys[i] = sum_k
    to_basis[i][k] basis[k]`` (Singular's ``lift``; a zero polynomial gets zero cofactors)."""
    R = polys[0].parent()
    nonzero = [i for i, p in enumerate(polys) if p != 0]
    system = R.ideal([polys[i] for i in nonzero])
    from_system = []
    for g in basis:
        lifted = dict(zip(nonzero, g.lift(system)))
        from_system.append([lifted.get(i, R(0)) for i in range(len(polys))])
    to_basis = [list(p.lift(R.ideal(basis))) if p != 0 else [R(0)] * len(basis) for p in polys]
    return {"from_system": from_system, "to_basis": to_basis}


def eliminate_to_a(R: Any, polys: list[Any]) -> list[Any]:
    """The conditions on ``a`` alone: the basis elements free of the alphas and moments."""
    a_vars = {f"A{i}" for i in range(6)}
    return [p for p in groebner(polys) if {str(v) for v in p.variables()} <= a_vars]
