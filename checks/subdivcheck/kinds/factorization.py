"""Huang, Step 3 and Section 3: the certified extraction of ``sigma_a(z) = 1 + ... + z^(a-1)``,
``a^k z^{(a-1)(k+1)} m(z) = sigma_a(z)^{k+1} d_k(z)`` (the extraction itself: ``algebra.analyse``),
multiplied back, with its obstruction and special values, compared with the paper."""
from __future__ import annotations

import sympy

from .. import exact
from ..algebra import Extraction, analyse, extract, sigma, symbol  # noqa: F401  (analyse: the kinds' entry)
from ..outcome import Outcome, decide, published_expr, published_rational, require
from ..transcription import Claim, SchemeEntry
from . import kind

Z = sympy.Symbol("z")


def verify(scheme: SchemeEntry, certificate: dict) -> tuple[Extraction, dict[sympy.Rational, Extraction]]:
    """Re-verify the certified extraction against an independent one."""
    generic, special = analyse(scheme)
    a, m = scheme.arity, symbol(scheme)
    remainder = extract(m, a, scheme.parameter)[1]
    require(sympy.expand(exact.poly(certificate["obstruction"]).as_expr() - remainder.as_expr()) == 0,
            "the obstruction (remainder of d_k modulo sigma_a) differs")
    k, d = certificate["k"], exact.laurent_expr(certificate["d"])
    require(k == generic.k, f"k = {k} is not the number of factors that can be extracted ({generic.k})")
    require(sympy.expand(a**k * Z**((a - 1) * (k + 1)) * m - sigma(a)**(k + 1) * d) == 0,
            "a^k z^((a-1)(k+1)) m(z) != sigma^(k+1) d_k(z)")
    listed = {exact.q(e["value"]): e for e in certificate.get("special", [])}
    require(set(listed) == set(special), f"special values {sorted(listed)} differ from {sorted(special)}")
    t = sympy.Symbol(scheme.parameter)
    for value, entry in listed.items():
        require(entry["k"] == special[value].k, f"k at {value} differs")
        dv = exact.laurent_expr(entry["d"])
        require(sympy.expand(a**entry["k"] * Z**((a - 1) * (entry["k"] + 1)) * m.subs(t, value)
                             - sigma(a)**(entry["k"] + 1) * dv) == 0, f"d_k at {value} does not multiply back")
    return generic, special


@kind("factorization")
def compare(claim: Claim, scheme: SchemeEntry, certificate: dict) -> Outcome:
    generic, special = verify(scheme, certificate)
    at = claim.published.get("at")
    if at is not None:
        value = published_rational(claim, "at")
        if value not in special:
            return decide(claim, False, [value, claim.published["k"]], [value, generic.k], "",
                          f"At {scheme.parameter} = {value} no more factors than generically (k = "
                          f"{generic.k}); the special values are {sorted(special)}.")
        extraction = special[value]
    else:
        extraction = generic
    published = [sympy.Integer(claim.published["k"])]
    derived = [sympy.Integer(extraction.k)]
    if "prefactor" in claim.published:
        published.append(published_rational(claim, "prefactor"))
        derived.append(sympy.Rational(1, scheme.arity**extraction.k))
    if "d" in claim.published:
        published.append(sympy.factor(published_expr(claim, scheme, "d", {"z"})))
        derived.append(sympy.factor(scheme.to_paper(extraction.d)))
    equal = all(sympy.expand(p - d) == 0 for p, d in zip(published, derived))
    where = f" at {scheme.parameter} = {at}" if at is not None else " for general " + scheme.parameter
    return decide(claim, equal, published, derived,
                  f"k, a^-k and d_k{where}: multiplied back exactly; sigma_a does not divide d_k further"
                  f"{' (masks from index 0, as in the paper)' if scheme.convention == 'index0' else ''}.",
                  f"k, a^-k and d_k{where} differ from the exact extraction.")
