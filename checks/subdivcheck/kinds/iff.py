"""Huang's central claims read as printed (Theorems 1 and 2, Step 4, Section 1.2): the scheme is ``C^k``
*if and only if* ``d_k`` is a Laurent polynomial and ``rho(D_k) < 1``, i.e. Step 4's eigenvalue
structure at level ``k`` (equivalent by Theorems 1-2's spectral relation, kinds/difference.py). One
direction per claim, on the instances ``(scheme, k)`` the claim lists.

- ``sufficiency`` ("criterion => C^k"): a witness (a rational parameter value and a word ``w``) is
  re-verified from the mask: ``sigma_a^(k+1)`` divides ``m``; Step 4 holds at the value (local matrices
  rebuilt, Schur-Cohn); ``rho(T_w) >= 1`` for the transition matrices of ``q_k = a^k m / sigma_a^(k+1)``
  at the value (Schur-Cohn), so the JSR is ``>= 1`` and the scheme is not ``C^k`` (for ``k >= 1`` with
  stable shifts, certified for interpolatory masks). ``refuted`` with a witness, else ``open`` with
  what was searched (counts only: the search is not a proof of absence).
- ``necessity`` ("C^k => criterion"): per instance the criterion and continuity certificates of the
  named claims are re-verified, and every certified ``C^k`` piece must lie inside the criterion set;
  ``supported`` when every instance agrees (a general statement checked on instances), ``refuted``
  with the piece otherwise.
"""
from __future__ import annotations

from fractions import Fraction

import flint

from ..difference import difference, not_stable, word_product
from ..exact import Algebraic, fq, q, sign
from ..outcome import Outcome, require
from ..scheme import rebuild, verify_mask
from ..transcription import Claim, SchemeEntry
from . import criterion, kind, smoothness


def _instances(claim: Claim, entries: list[dict], keys: tuple[str, ...]) -> None:
    listed = [tuple(str(i[k]) for k in keys) for i in claim.options["instances"]]
    require([tuple(str(e[k]) for k in keys) for e in entries] == listed,
            "the certificate's instances are not the claim's")


def criterion_at(scheme: SchemeEntry, value: Fraction, level: int) -> bool:
    """Step 4 at level ``level`` at one rational parameter value (local matrices from the mask)."""
    charpolys = []
    for m in rebuild(scheme):
        n = len(m)
        charpolys.append(flint.fmpq_mat(n, n, [fq(q(e.eval(q(str(value)))) if not e.is_zero else 0)
                                               for row in m for e in row]).charpoly())
    return criterion.decide_flint(charpolys, scheme.arity, level)


def verify_witness(scheme: SchemeEntry, level: int, witness: dict) -> str:
    """Re-verify one counterexample to "criterion => C^k"; returns its description."""
    value = Fraction(str(q(witness["value"])))
    word = [int(e) for e in witness["word"]]
    require(bool(word) and all(0 <= e < scheme.arity for e in word), "a witness needs a word in 0..a-1")
    d = difference(scheme, level)
    require(d is not None, f"sigma^{level + 1} does not divide m: no level-{level} difference scheme")
    require(criterion_at(scheme, value, level), f"Step 4 does not hold at the witness {value}")
    require(not_stable(word_product(d, word, fq(q(str(value)))).charpoly()),
            f"rho(T_{''.join(map(str, word))}) < 1 at the witness {value}")
    return (f"{scheme.key} at {scheme.parameter} = {value}: Step 4 holds at level {level}, but the product "
            f"T_{''.join(map(str, word))} of the level-{level} difference scheme has spectral radius >= 1, "
            f"so the JSR is >= 1 and the scheme is not C^{level}")


@kind("sufficiency")
def compare_sufficiency(claim: Claim, schemes: dict[str, SchemeEntry], certificate: dict) -> Outcome:
    entries = certificate["instances"]
    _instances(claim, entries, ("scheme", "level"))
    found, searched, unstable = [], [], []
    for entry in entries:
        scheme, level = schemes[entry["scheme"]], int(entry["level"])
        verify_mask(entry, scheme)
        s = entry["search"]
        searched.append(f"{scheme.key} C^{level}: {s['values']} value(s) in {s['cells']} cell(s) of the criterion, "
                        f"the criterion holding at {s['criterion_holds']}, words up to length {s['word_length']}")
        if entry["witness"] is None:
            continue
        stability = smoothness.stable_shifts(scheme) if level >= 1 else "C^0"
        text = verify_witness(scheme, level, entry["witness"])
        (found if stability is not None else unstable).append(text)
    published = bool(claim.published["holds"])
    where = "Searched: " + "; ".join(searched) + "."
    if found:
        verdict = "refuted" if published else "confirmed"
        note = f"Counterexample: {found[0]} ({len(found)} instance(s) with a witness). {where}"
        return Outcome(verdict, "holds" if published else "fails", "fails", None, None, note,
                       {"counterexample": found[0]} if published else {})
    note = ("No counterexample found (a finite search, not a proof). " + where
            + (f" Witnesses without certified stable shifts: {'; '.join(unstable)}." if unstable else ""))
    return Outcome("open", "holds" if published else "fails", "undecided", None, None, note)


def difference_sign(number: Algebraic, r: Fraction) -> int:
    """The sign of ``number - r``, exactly (an irreducible polynomial of degree >= 2 has no rational
    root, and ``number`` is the only root in its isolating interval)."""
    rf = fq(q(str(r)))
    if number.rational is not None:
        return sign(number.rational - rf)
    if rf <= number.lo or rf >= number.hi:
        return 1 if rf <= number.lo else -1
    return 1 if sign(number.poly(rf)) == sign(number.poly(number.lo)) else -1


def inside(components: list, lo: Fraction, hi: Fraction) -> bool:
    """``[lo, hi]`` inside the criterion set (open cells ``("open", lower, upper)`` and points)."""
    for c in components:
        if c[0] == "open":
            if (c[1] is None or difference_sign(c[1], lo) < 0) and (c[2] is None or difference_sign(c[2], hi) > 0):
                return True
        elif lo == hi == Fraction(str(q(str(c[1])))):
            return True
    return False


@kind("necessity", references=("criterion", "continuity"))
def compare_necessity(claim: Claim, schemes: dict[str, SchemeEntry], certificate: dict) -> Outcome:
    entries = certificate["instances"]
    _instances(claim, entries, ("scheme", "level", "criterion", "continuity"))
    referenced = certificate["referenced"]
    outside, checked = [], []
    for entry in entries:
        scheme, level = schemes[entry["scheme"]], int(entry["level"])
        crit, cont = referenced[entry["criterion"]], referenced[entry["continuity"]]
        require(int(crit["level"]) == level and int(cont["level"]) == level, "a referenced certificate is of another level")
        components = criterion.verify(scheme, crit)
        parts = smoothness.merged(smoothness.verify(scheme, cont)["pieces"])
        checked.append(f"{scheme.key} C^{level}: {len(parts)} certified interval{'' if len(parts) == 1 else 's'}")
        outside += [f"{scheme.key} is C^{level} on [{a}, {b}] (certificate of {entry['continuity']}), where Step 4 "
                    f"fails somewhere" for a, b in parts if not inside(components, a, b)]
    published = bool(claim.published["holds"])
    facts = "Checked: " + "; ".join(checked) + "."
    if outside:
        return Outcome("refuted" if published else "confirmed", "holds" if published else "fails", "fails",
                       None, None, f"Counterexample: {outside[0]}. {facts}",
                       {"counterexample": outside[0]} if published else {})
    return Outcome("supported" if published else "open", "holds" if published else "fails", "holds on every instance",
                   None, None, f"Every certified C^k interval lies inside the set where Step 4 holds. {facts} "
                   "A general statement (every mask), checked on these instances.")
