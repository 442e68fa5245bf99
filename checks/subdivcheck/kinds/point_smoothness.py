"""Continuity statements at one parameter value (Huang's Remarks 2-6: "at theta = 1/16 the limit
curve is only C^1"), decided by the exact criterion and re-verified from the mask.

At the value ``v`` the certificate lists a polytope norm for every level ``k < L`` (``JSR(T_e) < 1``
for ``q_k = a^k m / sigma_a^{k+1}``, so ``S`` is ``C^k``) and a refutation at ``L``: ``sigma_a^{L+1}``
does not divide ``m(z; v)``, or a product with ``rho(T_w) >= 1`` (Schur-Cohn on its exact
characteristic polynomial). The refutation implies "not ``C^L``" when the basic limit function has
stable shifts (``smoothness.stable_shifts``; for ``L = 0`` none is needed). The published level ``l``
reads "``C^l`` and not ``C^{l+1}``": ``confirmed`` when the certified class is ``l``, ``refuted`` when it
is certified to differ, ``open`` otherwise.
"""
from __future__ import annotations

import sympy

from .. import exact
from ..difference import difference, not_stable, require, verify_piece, word_product
from ..exact import fq
from ..outcome import Note, Outcome, show
from ..transcription import Claim, SchemeEntry
from . import kind
from .smoothness import bivariate, stable_shifts, verify_charpoly


def verify_class(scheme: SchemeEntry, entry: dict) -> tuple[int, int | None, str]:
    """``(proved, refuted, why)``: ``C^k`` is certified for ``k < proved``; ``refuted`` is the level
    certified false (or ``None``); ``why`` says how."""
    value = exact.q(entry["value"])
    t = sympy.Symbol(scheme.parameter)
    proved = 0
    for expected, item in enumerate(entry["proved"]):
        require(int(item["level"]) == expected, "the proved levels must be 0, 1, ... in order")
        d = difference(scheme, expected, value=value)
        require(d is not None, f"sigma^{expected + 1} does not divide m at {value}, yet C^{expected} is claimed")
        lo, hi, gamma = verify_piece(d, item["piece"])
        require(lo == hi == fq(value), f"the polytope of level {expected} is not at {value}")
        proved = expected + 1
    fails = entry["fails"]
    if fails is None:
        return proved, None, f"C^{proved} is left open by the search"
    level = int(fails["level"])
    require(level == proved, "the refuted level must follow the proved ones")
    d = difference(scheme, level, value=value)
    require(fails["divisible"] == (d is not None), f"divisibility by sigma^{level + 1} at {value} differs")
    if d is None:
        return proved, level, f"sigma_a^{level + 1} does not divide m(z) at {show(value)}"
    word = fails["word"]
    chi = bivariate(fails["charpoly"], t)
    verify_charpoly(d, word, chi, t)
    at = word_product(d, word, fq(value)).charpoly()
    require(not_stable(at), f"rho(T_w) >= 1 fails for the product {word} at {value}")
    return proved, level, f"the product T_{''.join(map(str, word))} of q_{level} has rho >= 1 (Schur-Cohn)"


@kind("special_continuity")
def compare(claim: Claim, scheme: SchemeEntry, certificate: dict) -> Outcome:
    at = exact.q(str(claim.published["at"]))
    level = int(claim.published["level"])
    entries = [e for e in certificate["values"] if exact.q(e["value"]) == at]
    published = f"C^{level}, not C^{level + 1} at {scheme.parameter} = {show(at)}"
    if not entries:
        return Outcome("refuted", published, f"{show(at)} is no special value", None, None,
                       f"{scheme.parameter} = {show(at)} is not a value where more factors sigma_a can be extracted.")
    proved, refuted, why = verify_class(scheme, entries[0])
    stability = stable_shifts(scheme) if refuted else None
    necessary = refuted is not None and (refuted == 0 or stability is not None)
    if necessary:
        derived = f"C^{proved - 1}, not C^{refuted}" if proved else f"not C^{refuted}"
        verdict = "confirmed" if refuted == level + 1 else "refuted"
    else:
        derived = f"C^{proved - 1} certified" if proved else "nothing certified"
        verdict = "refuted" if proved > level + 1 else "open"
    return Outcome(verdict, published, derived, None, None, Note("special_continuity", {
        "parameter": scheme.parameter, "at": at, "proved": proved, "why": why, "necessary": necessary,
        "stability": stability}))
