"""Mask, width, arity, order and entries of the local matrices (Huang, Sections 1 and 2.2)."""
from __future__ import annotations

import sympy

from .. import exact
from ..algebra import symbol
from ..local import build, huang_orders, window
from ..outcome import Outcome, decide, published_rational, require
from ..transcription import Claim, SchemeEntry, TranscriptionError, expression
from . import kind


def verify_mask(certificate: dict, scheme: SchemeEntry) -> None:
    """The certificate starts from the mask that the printed rules define."""
    if getattr(scheme, "family", None) or "terms" in (certificate.get("mask") or {}):
        from .symbol import verify_symbol_mask  # Sun and Qi: symbols given directly, families in j

        return verify_symbol_mask(certificate, scheme)
    require(certificate.get("arity") == scheme.arity, "arity differs from the transcription")
    require(certificate.get("parameter") == scheme.parameter, "parameter differs from the transcription")
    require(sympy.expand(exact.laurent_expr(certificate["mask"]) - symbol(scheme)) == 0,
            "the certificate's mask is not the mask of the printed rules")


def index0(scheme: SchemeEntry) -> list[sympy.Expr]:
    low, high = min(scheme.mask), max(scheme.mask)
    return [scheme.mask[n].as_expr() if n in scheme.mask else sympy.Integer(0) for n in range(low, high + 1)]


def width(scheme: SchemeEntry) -> int:
    return max(scheme.mask) - min(scheme.mask) + 1


def verify_width(certificate: dict, scheme: SchemeEntry) -> None:
    """The certificate's ``width`` (and ``support``, the first and last index of the mask, where
    given) are those of the mask."""
    require(certificate.get("width") == width(scheme), "width differs from the mask")
    require("support" not in certificate or certificate["support"] == [min(scheme.mask), max(scheme.mask)],
            "support differs from the mask")


@kind("mask")
def mask(claim: Claim, scheme: SchemeEntry, certificate: dict) -> Outcome:
    verify_width(certificate, scheme)
    derived = index0(scheme)
    at = ""
    if "at" in claim.published:  # a member of the family (e.g. the Dubuc-Deslauriers schemes)
        value = published_rational(claim, "at")
        derived = [sympy.expand(c.subs(sympy.Symbol(scheme.parameter), value)) for c in derived]
        at = f" at {scheme.parameter} = {value}"
    raw = claim.published["mask"]
    if not isinstance(raw, list):
        raise TranscriptionError(f"{claim.id}: published.mask must be a list")
    published = [expression(v, {scheme.parameter}, f"{claim.id}: published.mask[{i}]") for i, v in enumerate(raw)]
    equal = len(published) == len(derived) and all(sympy.expand(p - d) == 0 for p, d in zip(published, derived))
    return decide(claim, equal, published, derived, f"Mask of the printed rules{at}, written from index 0.",
                  f"The printed mask differs from the mask of the printed rules{at}.")


@kind("width")
def width_claim(claim: Claim, scheme: SchemeEntry, certificate: dict) -> Outcome:
    verify_width(certificate, scheme)
    published = [int(claim.published["width"]), int(claim.published.get("arity", scheme.arity))]
    derived = [width(scheme), scheme.arity]
    return decide(claim, published == derived, published, derived, "[width, arity].",
                  "[width, arity] differ.")


@kind("local_order")
def local_order(claim: Claim, scheme: SchemeEntry, certificate: dict) -> Outcome:
    verify_width(certificate, scheme)
    derived = huang_orders(width(scheme), scheme.arity)
    require(certificate.get("orders") == derived, "orders differ from ceil(w/(a-1))")
    published = [int(v) for v in claim.published["orders"]]
    return decide(claim, published == derived, published, derived, "N = ceil(w/(a-1)).",
                  "The printed order differs from ceil(w/(a-1)).")


def local_matrices(scheme: SchemeEntry, certificate: dict) -> list[list[list[sympy.Poly]]]:
    """Rebuild each certified local matrix from the mask and compare it entry for entry."""
    t = sympy.Symbol(scheme.parameter)
    zero = sympy.Poly(0, t, domain=sympy.QQ)
    orders = huang_orders(width(scheme), scheme.arity)
    matrices = certificate.get("matrices", [])
    require([m.get("order") for m in matrices] == orders, "the certificate's matrices are not of orders N (, N-1)")
    rebuilt = []
    for m in matrices:
        offsets2 = window(m["order"])
        require(m.get("offsets2", offsets2) == offsets2, "window is not the symmetric window")
        require(m.get("mark") == ("vertex" if m["order"] % 2 else "midpoint"), "wrong mark point")
        entries = build(scheme.mask, scheme.arity, offsets2, zero)
        if "matrix" in m:
            claimed = m["matrix"]["entries"]
            for row, claimed_row in zip(entries, claimed):
                for e, c in zip(row, claimed_row):
                    require(e == exact.poly({"vars": [scheme.parameter], "coeffs": c}),
                            "a local-matrix entry differs from m_{j - a j'}")
        rebuilt.append(entries)
    return rebuilt


@kind("local_matrix")
def local_matrix(claim: Claim, scheme: SchemeEntry, certificate: dict) -> Outcome:
    derived_matrices = local_matrices(scheme, certificate)
    where = claim.published.get("where", {})
    symbols = {scheme.parameter, *where}
    substitutions = {sympy.Symbol(k): expression(v, {scheme.parameter}, f"{claim.id}: published.where.{k}")
                     for k, v in where.items()}
    published = [[[expression(e, symbols, f"{claim.id}: published.matrices[{i}][{r}][{c}]").subs(substitutions)
                   for c, e in enumerate(row)] for r, row in enumerate(m)]
                 for i, m in enumerate(claim.published["matrices"])]
    derived = [[[e.as_expr() for e in row] for row in m] for m in derived_matrices]
    equal = len(published) == len(derived) and all(
        len(p) == len(d) and all(len(pr) == len(dr) and all(sympy.expand(a - b) == 0 for a, b in zip(pr, dr))
                                 for pr, dr in zip(p, d)) for p, d in zip(published, derived))
    mismatches = [f"({r + 1},{c + 1})" for p, d in zip(published, derived) for r, (pr, dr) in enumerate(zip(p, d))
                  for c, (a, b) in enumerate(zip(pr, dr)) if sympy.expand(a - b) != 0]
    outcome = decide(claim, equal, [sympy.Matrix(m) for m in published], [sympy.Matrix(m) for m in derived],
                     "Rebuilt as Mbar[j, j'] = m_{j - a j'} on the symmetric window of the mark point; "
                     "equal entry for entry.",
                     f"Entries differ at {', '.join(mismatches) or 'the shape'}.")
    return outcome


def rebuild(scheme: SchemeEntry) -> list[list[list[sympy.Poly]]]:
    """The local matrices of orders N (, N - 1) built from the mask alone."""
    zero = sympy.Poly(0, sympy.Symbol(scheme.parameter), domain=sympy.QQ)
    return [build(scheme.mask, scheme.arity, window(n), zero)
            for n in huang_orders(width(scheme), scheme.arity)]
