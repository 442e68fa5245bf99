"""The highest continuity class a family reaches (Huang's conclusions: "the six-point scheme is C^3
in a certain range"), by the exact criterion, re-verified from the mask.

Two certified facts bound it: Huang's criterion is necessary (docs/DESIGN.md), so where it fails at level
``L + 1`` for every parameter value (``method.verify_max_level``: the sets of the levels above ``L``
are empty and the special values are decided) no value gives ``C^{L+1}``; and a polytope piece of the
level-``L`` continuity certificate (``smoothness.verify``) shows ``C^L`` attained. The published level
is ``confirmed`` when it is that ``L``, ``refuted`` when it is certified to differ.
"""
from __future__ import annotations

from ..outcome import Outcome, require
from ..transcription import Claim, SchemeEntry
from . import kind, method, smoothness


@kind("max_continuity")
def compare(claim: Claim, scheme: SchemeEntry, certificate: dict) -> Outcome:
    reached = method.verify_max_level(scheme, certificate["criterion"])
    top = reached["top"]
    published = int(claim.published["level"])
    parts = []
    if top >= 0:
        require(certificate["continuity"] is not None, "the continuity certificate at the top level is missing")
        facts = smoothness.verify(scheme, certificate["continuity"])
        require(facts["level"] == top, "the continuity certificate is not at the criterion's top level")
        parts = smoothness.merged(facts["pieces"])
    attained = bool(parts)
    where = " U ".join(f"[{a}, {b}]" for a, b in parts)
    bound = (f"No {scheme.parameter} gives C^{top + 1}: Huang's criterion is necessary and fails at level {top + 1} "
             f"everywhere ({method.max_level_note(reached, published == top).rstrip('.')})")
    if attained:
        derived = f"C^{top} for some {scheme.parameter}, C^{top + 1} for none"
        reach = f"C^{top} is certified (JSR < 1) on {where}."
    else:
        derived = f"C^{top + 1} for no {scheme.parameter}; C^{top} not certified"
        reach = f"C^{top} is not certified for any {scheme.parameter}."
    counterexample = ""
    if published > top:
        verdict, counterexample = "refuted", bound  # C^published for no parameter value
    elif published == top:
        verdict = "confirmed" if attained else "open"
    else:
        verdict = "refuted" if attained else "open"
        counterexample = f"C^{top} (so C^{published + 1}) certified on {where}" if attained else ""
    note = f"{bound}. {reach}"
    return Outcome(verdict, f"C^{published} for some {scheme.parameter}", derived, None, None, note,
                   {"counterexample": counterexample} if counterexample else {})
