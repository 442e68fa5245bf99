"""Sun and Qi 2023: convergence of the table rows whose free parameters are called arbitrary
(issue #5 applied to Section 4), re-verified from the transcription.

The checker rebuilds the row (``symbol.row_solution``: ``S = a(z) b(z)`` with the certificate's
values of ``alpha_1..alpha_(target-1)/2``, checked to be the unique solution of the reproduction
conditions of the row's degree, by substitution), cuts it into the axis
slices the certificate decides (one free parameter, the others ``0``; the family in ``j`` at each
member the certificate lists, at least ``j = 4``) and re-verifies each slice's continuity certificate
as a one-parameter family (``smoothness.verify``); for a row with one free parameter also the
certificates of the higher classes ``C^1, C^2, ...`` it lists (derived information). Published: "``C^k`` for every real value of the free
parameters". Verdict: ``refuted`` when a slice has a certified refuted cell (with a rational witness;
for ``k = 0`` no stability of shifts is needed); otherwise ``open``, since no finite cover proves an
unbounded set.
"""
from __future__ import annotations

import sympy

from .. import region
from ..exact import CertificateError
from ..outcome import Outcome, require
from ..transcription import Claim, SchemeEntry
from . import kind, smoothness, structure
from .criterion import parse_set, set_tex
from .symbol import Z, base_expr, row_solution


def row_symbol(scheme: SchemeEntry, order: int, target: int, certificate: dict) -> tuple[sympy.Expr, list[sympy.Symbol]]:
    """``S`` of the row with the solved parameters, and its free parameters (sorted by name)."""
    b, _, solution, residuals = row_solution(scheme, order, target, certificate)
    require(not any(residuals), "the row's reproduction conditions have no unique solution")
    s = sympy.expand(base_expr(scheme) * b.subs(solution))
    index = {sympy.Symbol(scheme.family["index"])} if scheme.family else set()
    free = sorted(s.free_symbols - {Z} - index, key=lambda x: x.name)
    return s, free


def slice_scheme(scheme: SchemeEntry, s: sympy.Expr, parameter: sympy.Symbol, others: list[sympy.Symbol],
                 j: int | None, where: str) -> SchemeEntry:
    """One axis slice of the row as a one-parameter scheme (mask centred as the symbol is)."""
    fixed = {o: 0 for o in others}
    if j is not None:
        fixed[sympy.Symbol(scheme.family["index"])] = j
    coefficients: dict[int, sympy.Expr] = {}
    for term in sympy.Add.make_args(sympy.expand(s.subs(fixed))):
        c, n = term.as_coeff_exponent(Z)
        if not (n.is_Integer and Z not in c.free_symbols and c.free_symbols <= {parameter}):  # (no message formatted per term)
            raise CertificateError(f"{where}: not a Laurent polynomial in z over QQ[{parameter}]: {term}")
        coefficients[int(n)] = coefficients.get(int(n), 0) + c
    mask = {n: sympy.Poly(c, parameter, domain=sympy.QQ) for n, c in sorted(coefficients.items())
            if sympy.expand(c) != 0}
    return SchemeEntry(f"{scheme.key}[{where}]", where, scheme.arity, parameter.name, mask, scheme.location,
                       scheme.printed, scheme.convention, (parameter.name,))


def _members(scheme: SchemeEntry, certificate: dict, target: int) -> list[int | None]:
    """The family members decided: even ``j`` from the smallest whose generation degree ``j - 1``
    reaches ``target`` (the paper's range: ``j >= 4`` for degree 3, ``j >= 6`` for degree 5)."""
    if not scheme.family:
        return [None]
    members = sorted({int(s["j"]) for s in certificate["slices"]})
    first = target + 1 + (target + 1) % 2
    require(bool(members) and members[0] == first and all(j % 2 == 0 for j in members),
            f"the family slices must start at j = {first} and be even")
    return members


@kind("row_continuity")
def compare(claim: Claim, scheme: SchemeEntry, certificate: dict) -> Outcome:
    level = int(claim.options["level"])
    order, target = int(claim.options["perturbation"]), int(claim.options["target"])
    require((certificate["level"], certificate["perturbation"], certificate["target"]) == (level, order, target),
            "the certificate decides another row or level")
    s, free = row_symbol(scheme, order, target, certificate)
    require(certificate["free"] == [f.name for f in free], "the free parameters differ")
    expected = [(j, p) for j in _members(scheme, certificate, target) for p in free]
    slices = certificate["slices"]
    require([(s_["j"], s_["parameter"]) for s_ in slices] == [(j, p.name) for j, p in expected],
            "the slices are not one per family member and free parameter")
    published = parse_set(str(claim.published["set"]), f"{claim.id}: published.set")
    refutations, derived, truths = [], [], []
    for (j, parameter), entry in zip(expected, slices):
        others = [f for f in free if f != parameter]
        require(entry["fixed"] == [o.name for o in others], "the fixed parameters differ")
        name = ", ".join([f"j = {j}"] * (j is not None) + [f"{o} = 0" for o in others]) or "the row"
        line = slice_scheme(scheme, s, parameter, others, j, name)
        try:
            structure.verify_mask({"arity": scheme.arity, "parameter": parameter.name, "mask": entry["mask"]}, line)
            facts = smoothness.verify(line, entry)
        except CertificateError as error:
            raise CertificateError(f"slice {name}: {error}") from None
        require(facts["level"] == level, "a slice decides another level")
        parts = smoothness.merged(facts["pieces"])
        texts = [smoothness.derived_text(facts, parts, parameter.name)]
        stable = level == 0 or smoothness.stable_shifts(line) is not None
        levels = [smoothness.truth(facts, parts, parameter.name, stable)]
        below = smoothness.failing_cells(facts, stable)  # not C^0 there, so not C^k either
        classes = entry.get("classes", [])
        require(len(free) == 1 or not classes, "classes are decided for rows with one free parameter only")
        for expected_level, higher in enumerate(classes, start=level + 1):
            try:
                more = smoothness.verify(line, higher)
            except CertificateError as error:
                raise CertificateError(f"slice {name}, C^{expected_level}: {error}") from None
            require(more["level"] == expected_level, "the classes must be the levels above, in order")
            necessary = smoothness.stable_shifts(line) is not None
            texts.append(smoothness.derived_text(more, smoothness.merged(more["pieces"]), parameter.name, necessary))
            levels.append(smoothness.truth(more, smoothness.merged(more["pieces"]), parameter.name, necessary,
                                           below))
            below = below + smoothness.failing_cells(more, necessary)
        derived.append(f"{name}: {'; '.join(texts)}")
        truths.append({"slice": name, "levels": levels})
        for _, lo_node, hi_node, _ in published:
            lo, hi = smoothness.published_end(lo_node), smoothness.published_end(hi_node)
            refutations += [f"{name}: {r}" for r in smoothness.refutations_in(facts, parameter.name, lo, hi)]
    derived_text = "; ".join(derived)
    plane = verify_region(scheme, s, free, certificate["region"]) if "region" in certificate else None
    beyond = (f" {region_text(plane)}" if plane is not None
              else " The region in several parameters is not described beyond these slices." if len(free) > 1
              else "")
    if refutations:
        verdict = "refuted"
        note = (f"Lemma 3 is stated for convergent schemes, so the row's reproduction presupposes C^{level} for "
                f"the 'arbitrary' free parameters (an implied claim, not printed); it fails for some values: "
                f"{refutations[0]}. By slice: "
                f"{derived_text}.{beyond}")
    else:
        verdict = "open"
        note = (f"Nothing refuted on the slices, and an unbounded set cannot be covered by finitely many "
                f"pieces: {derived_text}." + (beyond if plane is not None else ""))
    extra = {"slice_truths": truths} | ({"truth": truths[0]["levels"][0]} if len(truths) == 1 else {})
    if plane is not None:
        extra["region"] = plane
    if refutations:
        extra["counterexample"] = refutations[0]
    return Outcome(verdict, str(claim.published["set"]), derived_text, set_tex(published), None, note, extra)


def region_text(field: dict) -> str:
    """One sentence on the certified region in the plane (the entry's ``region``)."""
    (x0, x1), (y0, y1) = field["box"]
    p, q = field["parameters"]
    parts = [f"C^{k} certified on area {a['holds_area']}, refuted on {a['fails_area']}, undecided "
             f"{a['undecided_area']} (of which {a['noncontractive_area']} not contractive)"
             for k, a in field["levels"].items()]
    best = field["smoothest"]
    tail = "" if best is None else (f"; the smoothest member found, ({best['point'][0]}, {best['point'][1]}), is C^"
                                    f"{best['class']} with Hoelder exponent in [{best['holder_lower']}, {best['holder_upper']}]")
    return (f"In the plane of ({p}, {q}), within the box [{x0}, {x1}] x [{y0}, {y1}] (field region; C^k fails "
            f"where C^0 does; where only the level-k difference scheme is shown not to contract, C^k is "
            f"undecided, stable shifts not being certified): {'; '.join(parts)}{tail}.")


def verify_region(scheme: SchemeEntry, s: sympy.Expr, free: list[sympy.Symbol], data: dict) -> dict:
    """The row's two-parameter region and its smoothest member (``region.checked_field``)."""
    require(len(free) == 2 and not scheme.family, "a region needs a row with two free parameters and a finite mask")
    return region.checked_field(s, free, scheme.arity, data)
