"""Statements of the introductions and of Huang's Section 1.1 that the papers quote or rely on:
B-splines as limits of subdivision (Chaikin, Riesenfeld), the stencil sums, and Huang's remark that
the construction raises precision but not continuity.

- ``bspline`` [``degrees``, a list; optional ``scheme``]: the cardinal B-spline ``N_n`` (support ``[0, n+1]``,
  ``N_n(x) = 1/n! sum_j (-1)^j binom(n+1, j) (x-j)_+^n``) satisfies the two-scale relation
  ``N_n(x) = sum_k c_k N_n(2x - k)``; the ``N_n(2x - k)`` are linearly independent, so ``c`` is the
  unique mask whose limit function is ``N_n``. Published: ``factor`` and ``base`` (``c(z)`` is
  ``factor * base(z)^(n+1)`` up to a power of ``z``).
- ``stencil_sums`` (Huang 1.1, option ``schemes``): ``sum_i m_{a i + l} = 1`` for ``l = 0..a-1``,
  identically in the parameter. Published: ``holds``.
- ``tradeoff`` (Huang 4 / Remark 6, option ``instances`` naming a ``precision``, a ``max_continuity``
  and a ``special_continuity`` claim): the precision and the continuity class, for general parameter
  and at ``at``. Published: ``at``, ``precision`` and ``continuity`` (pairs: general, at ``at``).
"""
from __future__ import annotations

from dataclasses import replace

import sympy

from .. import exact
from ..outcome import Note, Outcome, published_rational, require, show
from ..scheme import index0, verify_mask, verify_width
from ..transcription import Claim, SchemeEntry, TranscriptionError, expression
from . import kind, point_smoothness, precision, reach

X = sympy.Symbol("x")
Z = sympy.Symbol("z")


def bspline_pieces(n: int) -> list[sympy.Expr]:
    """The polynomial pieces of ``N_n`` on ``[i, i+1]``, ``i = 0..n`` (truncated powers)."""
    return [sympy.expand(sum((-1) ** j * sympy.binomial(n + 1, j) * (X - j) ** n for j in range(i + 1))
                         / sympy.factorial(n)) for i in range(n + 1)]


def verify_two_scale(n: int, certificate: dict) -> list[sympy.Rational]:
    """The certificate's pieces are those of ``N_n`` and its coefficients satisfy the two-scale
    relation on every half-interval ``[h/2, (h+1)/2]`` (there ``N_n(2x-k)`` is the piece ``h - k``)."""
    pieces = bspline_pieces(n)
    given = [exact.poly(p).as_expr() for p in certificate["pieces"]]
    require(len(given) == n + 1 and all(sympy.expand(g - p) == 0 for g, p in zip(given, pieces)),
            f"the pieces are not those of the cardinal B-spline of degree {n}")
    c = [exact.q(v) for v in certificate["coefficients"]]
    require(len(c) == n + 2, f"a B-spline of degree {n} has {n + 2} two-scale coefficients")
    for h in range(2 * n + 2):
        right = sum(c[k] * pieces[h - k].subs(X, 2 * X - k) for k in range(n + 2) if 0 <= h - k <= n)
        require(sympy.expand(pieces[h // 2] - right) == 0,
                f"the two-scale relation fails on [{sympy.Rational(h, 2)}, {sympy.Rational(h + 1, 2)}]")
    return c


def published_coefficients(claim: Claim, n: int) -> list[sympy.Rational]:
    """``factor * base(z)^(n+1)`` (published ``factor`` and ``base``), from its lowest power of ``z``."""
    factor = expression(claim.published["factor"], set(), f"{claim.id}: published.factor")
    base = expression(claim.published["base"], {"z"}, f"{claim.id}: published.base")
    value = sympy.expand(factor * base ** (n + 1))
    if not value.is_polynomial(Z):
        raise TranscriptionError(f"{claim.id}: published.base must be a polynomial in z")
    coeffs = list(reversed(sympy.Poly(value, Z).all_coeffs()))
    while coeffs and coeffs[0] == 0:
        coeffs.pop(0)
    return coeffs


@kind("bspline")
def compare_bspline(claim: Claim, scheme: SchemeEntry | None, certificate: dict) -> Outcome:
    """``confirmed`` for one degree (Chaikin's scheme), ``supported`` for a statement about every
    degree checked on the listed ones; ``erratum`` when a published symbol differs."""
    degrees = [int(n) for n in claim.options["degrees"]]
    require([int(s["degree"]) for s in certificate["splines"]] == degrees, "the certificate's degrees differ")
    differ, derived = [], []  # (degree, the published coefficients) where they differ; the coefficients
    for n, spline in zip(degrees, certificate["splines"]):
        derived.append(verify_two_scale(n, spline))
        printed = published_coefficients(claim, n)
        if printed != derived[-1]:
            differ.append((n, printed))
    if scheme is not None:
        mask = index0(scheme)
        require(len(degrees) == 1, "a bspline claim on a scheme names one degree")
        require(mask == derived[0], f"the mask of {scheme.key} is {show(mask)}, not the two-scale coefficients")
    verdict = "erratum" if differ else "supported" if len(degrees) > 1 else "confirmed"
    published = f"{claim.published['factor']}*({claim.published['base']})^(n+1)"
    return Outcome(verdict, published, show(derived if len(derived) > 1 else derived[0]), None, None, Note("bspline", {
        "degrees": degrees, "coefficients": derived, "differ": differ, "scheme": scheme.key if scheme else None}))


def stencil_sums(scheme: SchemeEntry) -> list[sympy.Expr]:
    """``sum_i m_{a i + l}`` for ``l = 0..a-1``, ``l`` counted from the first mask entry (index 0)."""
    low, a = min(scheme.mask), scheme.arity
    return [sympy.expand(sum(c.as_expr() for i, c in scheme.mask.items() if (i - low) % a == l)) for l in range(a)]


@kind("stencil_sums")
def compare_stencil_sums(claim: Claim, schemes: dict[str, SchemeEntry], certificate: dict) -> Outcome:
    entries = {e["scheme"]: e for e in certificate["schemes"]}
    require(sorted(entries) == sorted(schemes), "the certificate does not cover the listed schemes")
    failing = []
    for key, scheme in schemes.items():
        verify_mask(entries[key], scheme)
        sums = stencil_sums(scheme)
        given = [exact.poly(p).as_expr() for p in entries[key]["sums"]]
        require(len(given) == len(sums) and all(sympy.expand(g - s) == 0 for g, s in zip(given, sums)),
                f"the stencil sums of {key} differ from its mask")
        failing += [f"{key}: l = {l}: {show(s)}" for l, s in enumerate(sums) if sympy.expand(s - 1) != 0]
    published = bool(claim.published["holds"])
    derived = not failing
    note = (f"sum_i m_(ai+l) = 1 for every l, identically in the parameter, for {', '.join(schemes)}."
            if derived else f"Stencil sums other than 1: {'; '.join(failing)}.")
    verdict = "confirmed" if published == derived else "refuted" if published else "erratum"
    extra = {"counterexample": failing[0]} if verdict == "refuted" else {}
    return Outcome(verdict, str(published).lower(), str(derived).lower(), None, None, note, extra)


@kind("tradeoff", references=("precision", "max_continuity", "special_continuity"))
def compare_tradeoff(claim: Claim, schemes: dict[str, SchemeEntry], certificate: dict) -> Outcome:
    keys = ("scheme", "precision", "max_continuity", "special_continuity")
    named = [{key: str(i.get(key)) for key in keys} for i in claim.options["instances"]]
    require(certificate["instances"] == named and len(named) == 1, "the certificate's instances are not the claim's")
    entry = named[0]
    scheme = schemes[entry["scheme"]]
    referenced = certificate["referenced"]
    at = published_rational(claim, "at")
    general, special = precision.verify(scheme, referenced[entry["precision"]])
    derived_precision = [general, special.get(at, general)]
    published_precision = [int(v) for v in claim.published["precision"]]
    published_continuity = [int(v) for v in claim.published["continuity"]]
    plain = replace(claim, note="", options={})
    family = reach.compare(replace(plain, published={"level": published_continuity[0]}),
                           scheme, referenced[entry["max_continuity"]])
    point = point_smoothness.compare(replace(plain, published={"at": str(at), "level": published_continuity[1]}),
                                     scheme, referenced[entry["special_continuity"]])
    continuity_ok = family.verdict == point.verdict == "confirmed"
    equal = published_precision == derived_precision and continuity_ok
    derived = (f"precision {derived_precision[0]} -> {derived_precision[1]}; "
               f"continuity {family.derived} -> {point.derived}")
    published = (f"precision {published_precision[0]} -> {published_precision[1]}; "
                 f"continuity C^{published_continuity[0]} -> C^{published_continuity[1]} at {scheme.parameter} = {show(at)}")
    note = Note("tradeoff", {**entry, "at": at, "family": family.note, "point": point.note})
    if equal:
        return Outcome("confirmed", published, derived, None, None, note)
    if not continuity_ok and "open" in (family.verdict, point.verdict):
        return Outcome("open", published, derived, None, None, note)
    return Outcome("erratum", published, derived, None, None, note)


@kind("column_indexing")
def compare_column_indexing(claim: Claim, scheme: SchemeEntry, certificate: dict) -> Outcome:
    """Huang 1.1: the columns of the subdivision matrix are the mask shifted by ``a`` rows,
    ``M_{ak+i,k} = m_i`` (``m`` from index 0; ``P^{j+1}_n = sum_k M_{n,k} P^j_k``, so ``M_{n,k} =
    m_{n-ak}`` up to the origin of the indices). A published row index ``r(a, k, i)`` is right when
    ``r - ak - i`` is a constant; otherwise two ``i`` share a row, and the formula forces their mask
    entries to be equal."""
    verify_width(certificate, scheme)
    a, k, i = sympy.symbols("a k i")
    row = expression(claim.published["row"], {"a", "k", "i"}, f"{claim.id}: published.row")
    shift = sympy.expand(row - a * k - i)
    mask = index0(scheme)
    note = Note("column_indexing", {"row": row, "shift": shift, "mask": mask, "arity": scheme.arity, "scheme": scheme.key})
    return Outcome("erratum" if shift.free_symbols else "confirmed", str(row), "a*k + i", None, None, note)
