"""Polynomial reproduction ("order of precision") by refining polynomial samples directly:
``sum_i m_{r - a i} i^e = (r/a)^e`` for ``r = 0..a-1`` and ``e <= d`` (primal parametrization)."""
from __future__ import annotations

from dataclasses import replace

import sympy

from .. import exact
from ..outcome import Outcome, decide, published_rational, require
from ..transcription import Claim, SchemeEntry

LIMIT = 40


def defects(mask: dict[int, sympy.Expr], arity: int, exponent: int) -> list[sympy.Expr]:
    return [sympy.expand(sum(c * sympy.Integer((r - n) // arity) ** exponent
                             for n, c in mask.items() if (r - n) % arity == 0)
                         - sympy.Rational(r, arity) ** exponent) for r in range(arity)]


def degree(mask: dict[int, sympy.Expr], arity: int) -> int:
    for e in range(LIMIT + 1):
        if any(d != 0 for d in defects(mask, arity, e)):
            return e - 1
    raise exact.CertificateError("reproduces every degree up to the limit")


def verify(scheme: SchemeEntry, certificate: dict) -> tuple[int, dict[sympy.Rational, int]]:
    t = sympy.Symbol(scheme.parameter)
    mask = {n: c.as_expr() for n, c in scheme.mask.items()}
    generic = degree(mask, scheme.arity)
    require(certificate["generic_degree"] == generic, "generic degree of reproduction differs")
    common = sympy.Integer(0)
    for d in defects(mask, scheme.arity, generic + 1):
        common = sympy.gcd(common, d)
    values = sorted(set(sympy.Poly(common, t).real_roots())) if common.free_symbols else []
    special = {v: degree({n: c.subs(t, v) for n, c in mask.items()}, scheme.arity) for v in values}
    require({exact.q(e["value"]): e["degree"] for e in certificate["special"]} == special,
            "special values of reproduction differ")
    return generic, special


def compare(claim: Claim, scheme: SchemeEntry, certificate: dict) -> Outcome:
    generic, special = verify(scheme, certificate)
    at = claim.published.get("at")
    value = published_rational(claim, "at") if at is not None else None
    derived_degree = special.get(value, generic) if value is not None else generic
    published = sympy.Integer(claim.published["degree"])
    where = f"at {scheme.parameter} = {value}" if value is not None else f"for general {scheme.parameter}"
    outcome = decide(claim, published == derived_degree, published, sympy.Integer(derived_degree),
                     f"Degree of polynomial reproduction {where}, by refining samples of 1, x, ..., x^d.",
                     f"The scheme reproduces polynomials of degree {derived_degree} {where}.")
    if claim.options.get("general") and outcome.verdict == "confirmed":  # one instance of a general statement
        return replace(outcome, verdict="supported",
                       note=f"{outcome.note} One instance of a general statement, which it supports.")
    return outcome
