"""Mask, width, arity, order and entries of the local matrices (Huang, Sections 1 and 2.2)."""
from __future__ import annotations

import sympy

from ..local import huang_orders
from ..outcome import Outcome, decide, published_rational, require
from ..scheme import index0, local_matrices, rebuild, symbol, verify_mask, verify_width, width  # noqa: F401
from ..transcription import Claim, SchemeEntry, TranscriptionError, expression
from . import kind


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
    return decide(claim, published == derived, published, derived, "Width and arity of the mask.",
                  "Width or arity differ.")


@kind("local_order")
def local_order(claim: Claim, scheme: SchemeEntry, certificate: dict) -> Outcome:
    verify_width(certificate, scheme)
    derived = huang_orders(width(scheme), scheme.arity)
    require(certificate.get("orders") == derived, "orders differ from ceil(w/(a-1))")
    published = [int(v) for v in claim.published["orders"]]
    return decide(claim, published == derived, published, derived, "N = ceil(w/(a-1)).",
                  "The printed order differs from ceil(w/(a-1)).")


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
