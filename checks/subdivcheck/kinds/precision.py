"""Polynomial reproduction ("order of precision") by refining polynomial samples directly:
``sum_i m_{r - a i} i^e = (r/a)^e`` for ``r = 0..a-1`` and ``e <= d`` (primal parametrization)."""
from __future__ import annotations

from dataclasses import replace

import sympy

from .. import exact
from ..algebra import refinement_degree
from ..outcome import Outcome, decide, published_rational, require
from ..transcription import Claim, SchemeEntry
from . import kind


def degree(mask: dict[int, sympy.Expr], arity: int) -> int:
    """The degree of polynomial reproduction (primal) of a mask."""
    return refinement_degree(mask, arity)[0]


def verify(scheme: SchemeEntry, certificate: dict) -> tuple[int, dict[sympy.Rational, int]]:
    t = sympy.Symbol(scheme.parameter)
    mask = {n: c.as_expr() for n, c in scheme.mask.items()}
    generic, defects = refinement_degree(mask, scheme.arity)
    require(certificate["generic_degree"] == generic, "generic degree of reproduction differs")
    common = sympy.Integer(0)
    for d in defects:
        common = sympy.gcd(common, d)
    listed = {exact.q(e["value"]): e["degree"] for e in certificate["special"]}
    values = [exact.fq(v) for v in listed]
    require(exact.are_real_roots(exact.flint_poly(sympy.Poly(common, t)), values) if common.free_symbols
            else not listed, "special values of reproduction differ")
    special = {v: degree({n: c.subs(t, v) for n, c in mask.items()}, scheme.arity) for v in sorted(listed)}
    require(listed == special, "special values of reproduction differ")
    return generic, special


@kind("precision")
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
