"""Exact objects of the checker: decoding of the certificate format (checks/FORMAT.md) and the
few exact algorithms it re-runs (Sturm root counting, Schur-Cohn, real algebraic numbers).

Polynomials are sympy ``Poly`` objects over QQ in the certificate's variables; univariate work over
QQ is done with python-flint (``fmpq_poly``, ``fmpq_mat``, ``arb``).
"""
from __future__ import annotations

from dataclasses import dataclass
from decimal import Decimal, InvalidOperation
from fractions import Fraction
from functools import lru_cache
from math import gcd
from typing import Any

import flint
import sympy

from .expr import ParseError, rational


class CertificateError(ValueError):
    """A certificate that does not verify; the message says which step failed."""


def q(value: Fraction | int | str | Any) -> sympy.Rational:
    if isinstance(value, str):
        value = rational(value)
    if isinstance(value, Fraction):
        return sympy.Rational(value.numerator, value.denominator)
    return sympy.Rational(value)


def fq(value: Any) -> flint.fmpq:
    """Any exact rational (sympy, Fraction, int, canonical string) as an ``fmpq``."""
    if isinstance(value, (int, flint.fmpz, flint.fmpq)) and not isinstance(value, bool):
        return flint.fmpq(value)
    if isinstance(value, sympy.Rational):
        return flint.fmpq(int(value.p), int(value.q))
    f = value if isinstance(value, Fraction) else Fraction(str(value))
    return flint.fmpq(f.numerator, f.denominator)


def _walk(coeffs: Any, depth: int, prefix: tuple[int, ...], out: dict) -> None:
    if depth == 1:
        for i, c in enumerate(coeffs):
            value = q(c)
            if value != 0:
                out[prefix + (i,)] = value
        return
    for i, inner in enumerate(coeffs):
        _walk(inner, depth - 1, prefix + (i,), out)


def poly(data: dict) -> sympy.Poly:
    """Decode ``{"vars": [...], "coeffs": nested[, "low": n]}`` (without the Laurent shift)."""
    try:
        names = data["vars"]
        terms: dict = {}
        _walk(data["coeffs"], len(names), (), terms)
    except (KeyError, TypeError, ParseError) as error:
        raise CertificateError(f"malformed polynomial {data!r}: {error}") from None
    gens = [sympy.Symbol(n) for n in names]
    return sympy.Poly.from_dict(terms, *gens, domain=sympy.QQ) if terms else sympy.Poly(0, *gens, domain=sympy.QQ)


def laurent(data: dict) -> tuple[sympy.Poly, int]:
    """``(p, low)`` meaning ``v^low * p`` in the first variable ``v``."""
    if not isinstance(data.get("low"), int):
        raise CertificateError(f"Laurent polynomial without an integer 'low': {data!r}")
    return poly(data), data["low"]


def laurent_expr(data: dict) -> sympy.Expr:
    p, low = laurent(data)
    return sympy.expand(p.as_expr() * p.gens[0] ** low)


def flint_poly(p: sympy.Poly) -> flint.fmpq_poly:
    """A univariate sympy polynomial over QQ as an ``fmpq_poly``."""
    coefficients = [sympy.Rational(c) for c in reversed(p.all_coeffs())]
    return flint.fmpq_poly([flint.fmpq(int(c.p), int(c.q)) for c in coefficients])


def sympy_poly_expr(p: flint.fmpq_poly, t: sympy.Symbol) -> sympy.Expr:
    """The polynomial ``p(t)`` as a SymPy expression (the inverse of ``flint_poly``)."""
    return sum((sympy.Rational(int(c.p), int(c.q)) * t**i for i, c in enumerate(p.coeffs())), sympy.Integer(0))


def _primitive(p: flint.fmpq_poly) -> flint.fmpq_poly:
    """``p`` times a positive rational: coprime integer coefficients (signs kept)."""
    numerator = p.numer()
    content = numerator.content()
    return flint.fmpq_poly(numerator) / content if content != 0 else p


@lru_cache(maxsize=8192)
def _sturm_sequence(coefficients: tuple[int, ...]) -> tuple[flint.fmpq_poly, ...]:
    """The Sturm sequence of the integer polynomial with these coefficients (one per polynomial and
    process: the root isolation of parametric ends counts on many intervals of the same polynomials)."""
    p = flint.fmpq_poly(list(coefficients))
    sequence = [_primitive(p), _primitive(p.derivative())]
    while sequence[-1].degree() > 0:
        remainder = -(sequence[-2] % sequence[-1])
        if remainder == 0:
            break
        sequence.append(_primitive(remainder))
    return tuple(sequence)


def sturm_count(p: flint.fmpq_poly, lo: flint.fmpq, hi: flint.fmpq) -> int:
    """Number of distinct real roots of ``p`` in the half-open interval ``(lo, hi]``. The sequence is
    that of ``p``'s integer numerator (``p`` times a positive integer: same roots), each term scaled
    by a positive rational to primitive integer coefficients (the signs, hence the counts, are
    unchanged; the coefficients stay small)."""
    sequence = _sturm_sequence(tuple(int(c) for c in p.numer().coeffs()))

    def changes(x: flint.fmpq) -> int:
        positive = [value > 0 for value in (f(x) for f in sequence) if value]
        return sum(a != b for a, b in zip(positive, positive[1:]))

    return changes(lo) - changes(hi)


def sign(value: flint.fmpq) -> int:
    """The sign ``-1, 0, 1`` of an exact number."""
    return (value > 0) - (value < 0)


def cauchy_bound(p: flint.fmpq_poly) -> flint.fmpq:
    """Cauchy's bound ``1 + max |c_i / c_n|``: every root has a smaller modulus (degree >= 1)."""
    coeffs = p.coeffs()
    return 1 + max(abs(c) for c in coeffs[:-1]) / abs(coeffs[-1])


def real_root_count(p: flint.fmpq_poly) -> int:
    """Number of distinct real roots, with Cauchy's bound."""
    if p.degree() <= 0:
        return 0
    bound = cauchy_bound(p)
    return sturm_count(p, -bound - 1, bound + 1)


def are_real_roots(p: flint.fmpq_poly, values: list[flint.fmpq]) -> bool:
    """``values`` are all the distinct real roots of ``p != 0``: each is a root, they are distinct,
    and Sturm counts no other (the certificate lists them; the checker substitutes and counts)."""
    return (p != 0 and len(set(values)) == len(values) and all(p(v) == 0 for v in values)
            and real_root_count(p) == len(values))


def rational_roots(p: flint.fmpq_poly) -> list[flint.fmpq]:
    """The distinct rational roots of ``p != 0``: the roots of its linear factors over QQ, sorted."""
    return sorted(-f.coeffs()[0] / f.coeffs()[1] for f, _ in p.factor()[1] if f.degree() == 1)


def schur_stable(coefficients: list[flint.fmpq]) -> bool:
    """All roots of ``sum c_i x^i`` in the open unit disk: the Schur-Cohn recursion
    ``p -> (c_n p - c_0 x^n p(1/x)) / x``, valid while ``|c_0| < |c_n|``."""
    p = list(coefficients)
    while p and p[-1] == 0:
        p.pop()
    if not p:
        raise CertificateError("Schur-Cohn test of the zero polynomial")
    # integer coefficients, divided by their content after each step (a positive factor changes no test)
    p = [int(c) for c in flint.fmpq_poly(p).numer().coeffs()]
    while len(p) > 1:
        c0, cn = p[0], p[-1]
        if abs(c0) >= abs(cn):
            return False
        n = len(p) - 1
        p = [cn * p[i] - c0 * p[n - i] for i in range(1, n + 1)]
        content = gcd(*p)
        p = [c // content for c in p] if content > 1 else p
    return True


def roots_inside(p: flint.fmpq_poly, radius: flint.fmpq) -> bool:
    """All roots of ``p`` have modulus ``< radius``."""
    return schur_stable([c * radius**i for i, c in enumerate(p.coeffs())])


@dataclass(frozen=True)
class Algebraic:
    """A real algebraic number: monic irreducible ``poly`` over QQ and isolating ``[lo, hi]``."""

    poly: flint.fmpq_poly
    lo: flint.fmpq
    hi: flint.fmpq

    @property
    def rational(self) -> flint.fmpq | None:
        return -self.poly.coeffs()[0] if self.poly.degree() == 1 else None

    def enclosure(self, digits: int) -> tuple[flint.fmpq, flint.fmpq]:
        """A rational interval of width at most ``10^-digits`` around it: bisection of the isolating
        interval by the sign of ``poly`` (a point where it vanishes is returned twice)."""
        if self.rational is not None:
            return self.rational, self.rational
        lo, hi = self.lo, self.hi
        while hi - lo > flint.fmpq(1, 10**digits):
            mid = (lo + hi) / 2
            if self.poly(mid) == 0:
                return mid, mid
            lo, hi = (lo, mid) if sign(self.poly(lo)) != sign(self.poly(mid)) else (mid, hi)
        return lo, hi

    def sympy(self) -> sympy.Expr:
        """Its exact value: a rational; for ``x^2 + b x + c`` the root ``(-b +- sqrt(b^2 - 4c)) / 2``,
        the larger exactly when the interval starts beyond the midpoint ``-b/2`` or between both
        roots, where ``p(lo) < 0``; else ``CRootOf(poly, i)``, ``i`` the number of real roots below the
        interval (Sturm counting)."""
        if self.rational is not None:
            return q(str(self.rational))
        coefficients = [q(str(c)) for c in self.poly.coeffs()]
        if self.poly.degree() == 2:
            c, b, _ = coefficients
            larger = self.lo > -self.poly.coeffs()[1] / 2 or self.poly(self.lo) < 0
            return sympy.radsimp((-b + (1 if larger else -1) * sympy.sqrt(b**2 - 4 * c)) / 2)
        below = sturm_count(self.poly, -cauchy_bound(self.poly) - 1, self.lo)
        return sympy.CRootOf(sympy.Poly(coefficients[::-1], sympy.Symbol("x")), below)


def algebraic(data: dict) -> Algebraic:
    """Decode and verify a real algebraic number (monic, irreducible, isolating interval)."""
    try:
        p = flint.fmpq_poly([fq(rational(c)) for c in data["poly"]])
        lo, hi = (fq(rational(v)) for v in data["interval"])
    except (KeyError, TypeError, ValueError) as error:
        raise CertificateError(f"malformed algebraic number {data!r}: {error}") from None
    if p.degree() < 1 or p.coeffs()[-1] != 1:
        raise CertificateError(f"algebraic number: polynomial {p} is not monic of positive degree")
    factors = p.factor()[1]
    if len(factors) != 1 or factors[0][1] != 1:
        raise CertificateError(f"algebraic number: polynomial {p} is not irreducible over QQ")
    if lo > hi:
        raise CertificateError(f"algebraic number: empty interval [{lo}, {hi}]")
    if lo == hi:
        if p(lo) != 0:
            raise CertificateError(f"algebraic number: {lo} is not a root of {p}")
    elif p(lo) == 0 or p(hi) == 0 or sturm_count(p, lo, hi) != 1:
        raise CertificateError(f"algebraic number: [{lo}, {hi}] does not isolate one root of {p}")
    if data.get("approx") is not None:
        verify_decimal(p, lo, hi, data["approx"])
    return Algebraic(p, lo, hi)


def verify_decimal(p: flint.fmpq_poly, lo: flint.fmpq, hi: flint.fmpq, text: object) -> None:
    """The decimal ``text`` is the root of ``p`` in ``[lo, hi]`` to within one unit of its last digit:
    the root lies in ``[d - u, d + u]`` (``u`` that unit), i.e. in its meet with ``[lo, hi]``."""
    try:
        decimal = Decimal(str(text))
        value, unit = Fraction(decimal), Fraction(Decimal(1).scaleb(decimal.as_tuple().exponent))
    except (InvalidOperation, ValueError, TypeError):
        raise CertificateError(f"algebraic number: malformed decimal {text!r}") from None
    u, v = max(lo, fq(value - unit)), min(hi, fq(value + unit))
    if not (u <= v and (p(u) == 0 or (u < v and sturm_count(p, u, v) == 1))):
        raise CertificateError(f"algebraic number: the decimal {text} is not the root of {p} in [{lo}, {hi}]")


def less(a: Algebraic, b: Algebraic) -> bool:
    """``a < b`` when their intervals are disjoint and ordered (as certificates give them)."""
    return a.hi < b.lo


def equal(a: Algebraic, b: Algebraic) -> bool:
    """``a == b``: the same minimal polynomial and a root of it in the meet of the two isolating
    intervals (that root is then the one root of each)."""
    lo, hi = max(a.lo, b.lo), min(a.hi, b.hi)
    return a.poly == b.poly and lo <= hi and (a.poly(lo) == 0 or sturm_count(a.poly, lo, hi) > 0)


def crossing_candidates(entries: list[dict], crossings: list[sympy.Poly | flint.fmpq_poly]) -> list[Algebraic]:
    """The certificate's ``candidates``, verified to be all the real roots of the crossing polynomials
    (sorted, each a root of their square-free product, as many as that product has real roots)."""
    candidates = [algebraic(c) for c in entries]
    if not all(less(u, v) for u, v in zip(candidates, candidates[1:])):
        raise CertificateError("candidates are not sorted with disjoint intervals")
    product = flint.fmpq_poly([1])
    for p in crossings:
        product *= p if isinstance(p, flint.fmpq_poly) else flint_poly(p)
    radical_f = product / product.gcd(product.derivative()) if product.degree() > 0 else product
    if not all(radical_f % c.poly == 0 for c in candidates):
        raise CertificateError("a candidate is not a crossing")
    if real_root_count(radical_f) != len(candidates):
        raise CertificateError("the candidate list is incomplete")
    return candidates
