"""Characteristic polynomials of the local matrices, their factorization and the eigenvalues
(Huang, Step 2). A published list is right iff ``prod (x - lambda_i)`` is the characteristic
polynomial, an exact identity in ``QQ[param][x]`` once the radicals are multiplied out."""
from __future__ import annotations

from collections import Counter

import sympy

from .. import exact
from ..local import at, verify_charpoly
from ..outcome import Outcome, decide, published_rational, require
from ..transcription import Claim, SchemeEntry, TranscriptionError, expression
from . import kind
from .factorization import analyse, extract
from .structure import local_matrices, symbol

X = sympy.Symbol("x")


def roots_of(factor: sympy.Poly, multiplicity: int) -> list[sympy.Expr]:
    """Closed forms of the roots of a factor of degree <= 2 (in ``x``), repeated; else a label. The
    factors are irreducible (``verify_factors``), so a quadratic ``c2 x^2 + c1 x + c0`` has the two roots
    ``(-c1 +- sqrt(c1^2 - 4 c2 c0)) / (2 c2)``, substituted back below (nothing is solved)."""
    f = sympy.Poly(factor.as_expr(), X)
    if f.degree() <= 2:
        c = f.all_coeffs()
        if len(c) == 3:
            root = sympy.sqrt(c[1]**2 - 4 * c[0] * c[2])
            roots = [(-c[1] - root) / (2 * c[0]), (-c[1] + root) / (2 * c[0])]
        else:
            roots = [-c[1] / c[0]] if len(c) == 2 else []
        require(all(sympy.expand(f.as_expr().subs(X, r)) == 0 for r in roots), "a closed-form root is no root")
        return sorted((sympy.simplify(r) for r in roots), key=sympy.default_sort_key) * multiplicity
    return [sympy.Function("RootOf")(factor.as_expr())] * (multiplicity * f.degree())


def verify_factors(charpoly: sympy.Poly, entry: dict) -> list[sympy.Expr]:
    """``charpoly = unit * prod f^e`` with irreducible monic factors; returns the eigenvalues."""
    product = sympy.Poly(exact.q(entry["unit"]), *charpoly.gens, domain=sympy.QQ)
    eigenvalues: list[sympy.Expr] = []
    for item in entry["factors"]:
        f = exact.poly(item["factor"])
        require(len(sympy.factor_list(f.as_expr())[1]) == 1 and sympy.factor_list(f.as_expr())[1][0][1] == 1,
                f"factor {f.as_expr()} is not irreducible")
        product *= sympy.Poly(f.as_expr(), *charpoly.gens, domain=sympy.QQ) ** item["multiplicity"]
        eigenvalues += roots_of(f, item["multiplicity"])
    require(product == charpoly, "the factors do not multiply back to the characteristic polynomial")
    return eigenvalues


def verify(scheme: SchemeEntry, certificate: dict) -> list[tuple[sympy.Poly, list[sympy.Expr]]]:
    """Each matrix rebuilt from the mask; its charpoly and factorization re-verified."""
    results = []
    for entries, entry in zip(local_matrices(scheme, certificate), certificate["matrices"]):
        charpoly = exact.poly(entry["charpoly"])
        require([str(g) for g in charpoly.gens] == ["x", scheme.parameter], "charpoly variables")
        verify_charpoly(entries, charpoly)
        results.append((charpoly, verify_factors(charpoly, entry)))
    return results


def published_lists(claim: Claim, scheme: SchemeEntry) -> list[list[sympy.Expr]]:
    raw = claim.published["eigenvalues"]
    if not isinstance(raw, list) or not all(isinstance(v, list) for v in raw):
        raise TranscriptionError(f"{claim.id}: published.eigenvalues must be a list of lists (one per matrix)")
    return [[expression(v, {scheme.parameter}, f"{claim.id}: published.eigenvalues[{i}][{j}]")
             for j, v in enumerate(values)] for i, values in enumerate(raw)]


def same_spectrum(published: list[sympy.Expr], charpoly_expr: sympy.Expr) -> bool:
    product = sympy.expand(sympy.prod([X - v for v in published]))
    return sympy.expand(product - charpoly_expr) == 0


def difference(published: list[sympy.Expr], derived: list[sympy.Expr]) -> str:
    p, d = Counter(sympy.simplify(v) for v in published), Counter(sympy.simplify(v) for v in derived)
    extra, missing = p - d, d - p
    parts = [f"the printed list has {len(published)} values for {len(derived)} eigenvalues"] \
        if len(published) != len(derived) else []
    if extra:
        parts.append("printed but not eigenvalues (with multiplicity): " + ", ".join(map(str, extra.elements())))
    if missing:
        parts.append("eigenvalues missing from print: " + ", ".join(map(str, missing.elements())))
    return "; ".join(parts) + "."


def _compare_lists(claim: Claim, scheme: SchemeEntry, spectra: list, where: str) -> Outcome:
    """The printed lists against the verified spectra (one list per local matrix)."""
    published = published_lists(claim, scheme)
    equal = len(published) == len(spectra) and all(
        same_spectrum(p, chi.as_expr()) for p, (chi, _) in zip(published, spectra))
    derived = [eig for _, eig in spectra]
    notes = "; ".join(difference(p, d) for p, d in zip(published, derived))
    return decide(claim, equal, published, derived,
                  f"{where}the product of (x - lambda) over the printed list equals the characteristic polynomial of Mbar exactly.",
                  f"{where}the printed eigenvalues are not the spectrum: {notes}")


@kind("eigenvalues")
def compare(claim: Claim, scheme: SchemeEntry, certificate: dict) -> Outcome:
    spectra = verify(scheme, certificate)
    return _compare_lists(claim, scheme, spectra, "")


@kind("special_eigenvalues")
def compare_special(claim: Claim, scheme: SchemeEntry, certificate: dict) -> Outcome:
    """Eigenvalues at a special parameter value: rebuilt over QQ at that value."""
    generic, special = analyse(scheme)
    _, remainder = extract(symbol(scheme), scheme.arity, scheme.parameter)
    require(sympy.expand(exact.poly(certificate["obstruction"]).as_expr() - remainder.as_expr()) == 0,
            "the obstruction is not the remainder of m(z) / sigma_a^(k+1) modulo sigma_a")
    value = published_rational(claim, "at")
    listed = {exact.q(e["value"]): e for e in certificate["special"]}
    require(set(listed) == set(special), "the certificate's special values are not the special values")
    if value not in listed:
        return decide(claim, False, [value], [sorted(special)], "",
                      f"{scheme.parameter} = {value} is not a special value; they are {sorted(special)}.")
    t = sympy.Symbol(scheme.parameter)
    fixed = SchemeEntry(scheme.key, scheme.name, scheme.arity, scheme.parameter,
                        {n: sympy.Poly(c.as_expr().subs(t, value), t, domain=sympy.QQ)
                         for n, c in scheme.mask.items() if c.as_expr().subs(t, value) != 0},
                        scheme.location, scheme.printed, scheme.convention)
    spectra = []
    for entries, entry in zip(local_matrices(fixed, listed[value]), listed[value]["matrices"]):
        charpoly = exact.poly(entry["charpoly"])
        exact_charpoly = at(entries, sympy.Integer(0)).charpoly()
        require(exact.flint_poly(sympy.Poly(charpoly.as_expr(), X, domain=sympy.QQ)) == exact_charpoly,
                f"characteristic polynomial at {value} differs from det(xI - M)")
        spectra.append((charpoly, verify_factors(charpoly, entry)))
    return _compare_lists(claim, scheme, spectra, f"At {scheme.parameter} = {value}: ")
