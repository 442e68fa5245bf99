"""Huang's method itself (Section 2.1, Theorem 4, Section 4): the bound printed in Step 4, the
quartics that define theta_0 and theta_1, and the highest level the criterion reaches.

Each re-verifies criterion certificates with :mod:`.criterion` (candidates, cells, Schur-Cohn at the
samples) and decides single parameter values exactly from the local matrices rebuilt from the mask.
"""
from __future__ import annotations

import flint
import sympy

from .. import exact
from ..algebra import analyse
from ..local import at
from ..outcome import Note, Outcome, decide, prose, require, show
from ..scheme import rebuild
from ..transcription import Claim, SchemeEntry, TranscriptionError, expression, formula
from . import criterion, kind

X = sympy.Symbol("x")


# ------------------------------------------------------------------- Step 4 as printed (Section 2.1)

@kind("step4")
def compare_step4(claim: Claim, scheme: SchemeEntry, certificate: dict) -> Outcome:
    a, level = scheme.arity, int(claim.options["level"])
    generic, _ = analyse(scheme)
    require(certificate["level"] == level and certificate["k"] == generic.k, "level or k differs")
    for name in ("printed", "corrected"):
        require(certificate[name]["level"] == level, f"the {name} set is not at level {level}")
    bound_k, bound_j = sympy.Rational(1, a**generic.k), sympy.Rational(1, a**level)
    with_k = criterion.verify(scheme, certificate["printed"], bound_k)
    with_j = criterion.verify(scheme, certificate["corrected"], bound_j)
    form = formula(claim.published["radius"], {"a", "j", "k"}, f"{claim.id}: published.radius")
    printed_radius = form.subs({sympy.Symbol("a"): a, sympy.Symbol("j"): level, sympy.Symbol("k"): generic.k})
    applied = criterion.parse_set(str(claim.published["set"]), f"{claim.id}: published.set")
    by_radius = {bound_k: with_k, bound_j: with_j}
    if printed_radius not in by_radius:
        raise TranscriptionError(f"{claim.id}: the printed bound is {printed_radius}, neither 1/a^k nor 1/a^j")
    printed_set = criterion.describe(by_radius[printed_radius])
    consistent = criterion.same_set(applied, by_radius[printed_radius])
    reproduces_j = criterion.same_set(applied, with_j)
    note = Note("step4", {"level": level, "k": generic.k, "arity": a, "bound_k": bound_k, "bound_j": bound_j,
                          "with_k": criterion.describe(with_k), "with_j": criterion.describe(with_j),
                          "printed": claim.published["set"], "equal": consistent or bound_k == bound_j,
                          "reproduces_j": reproduces_j})
    if consistent or bound_k == bound_j:
        return decide(claim, True, [form, claim.published["set"]], [form, printed_set], note, "")
    derived_form = sympy.Integer(1) / sympy.Symbol("a") ** sympy.Symbol("j")
    outcome = decide(claim, False, [form, claim.published["set"]], [derived_form, printed_set], "", note)
    return Outcome(outcome.verdict, f"|lambda_i| < {show(form)} (set at j = {level}: {claim.published['set']})",
                   f"|lambda_i| < 1/a^j (with 1/a^k the set would be {prose(printed_set)})",
                   r"|\lambda_i| < " + sympy.latex(form), r"|\lambda_i| < 1/a^j", outcome.note)


# ------------------------------------------------------------ theta_0, theta_1 (after Theorem 4)

def positive_root_count(p: flint.fmpq_poly) -> int:
    """Distinct real roots in ``(0, oo)`` (Sturm, with Cauchy's bound)."""
    return exact.sturm_count(p, flint.fmpq(0), exact.cauchy_bound(p) + 1)


@kind("criterion_endpoint")
def compare_endpoint(claim: Claim, scheme: SchemeEntry, certificate: dict) -> Outcome:
    level = int(claim.options["level"])
    require(certificate["level"] == level, "level differs")
    components = [c for c in criterion.verify(scheme, certificate) if c[0] == "open"]
    index, side = int(claim.options.get("component", 0)), str(claim.options.get("side", "upper"))
    if side not in ("lower", "upper"):
        raise TranscriptionError(f"{claim.id}: side must be 'lower' or 'upper'")
    require(index < len(components), f"the level-{level} set has no component {index}")
    endpoint = components[index][1 if side == "lower" else 2]
    require(endpoint is not None, f"the {side} end of component {index} is infinite")
    value = expression(claim.published["poly"], {"x"}, f"{claim.id}: published.poly")
    try:
        printed = sympy.Poly(value, X, domain=sympy.QQ)
    except sympy.PolynomialError:
        raise TranscriptionError(f"{claim.id}: published.poly is not a polynomial in x") from None
    p = exact.flint_poly(printed)
    count = positive_root_count(p)
    is_root = p % endpoint.poly == 0
    positive = endpoint.lo > 0
    published = [printed.as_expr(), sympy.Integer(int(claim.published["positive_roots"]))]
    minimal = sympy.Poly([exact.q(str(c)) for c in reversed(endpoint.poly.coeffs())], X).as_expr()
    equal = count == int(claim.published["positive_roots"]) and is_root and positive
    return decide(claim, equal, published, [printed.as_expr(), sympy.Integer(count)],
                  f"Sturm: the quartic has exactly {count} positive real root; the {side} end of the "
                  f"level-{level} set (minimal polynomial {minimal}, in [{endpoint.lo}, {endpoint.hi}]) is a "
                  f"root of it.",
                  f"The printed polynomial has {count} positive real roots; the {side} end of the level-{level} "
                  f"set has minimal polynomial {minimal} (in [{endpoint.lo}, {endpoint.hi}]), "
                  f"{'a' if is_root else 'not a'} root of the printed one.")


# ------------------------------------------------------------------ Section 4: highest level reached

def verify_max_level(scheme: SchemeEntry, certificate: dict) -> dict:
    """Re-verify a ``max_level`` certificate; its facts: ``top`` (the highest level at which Step 4
    holds somewhere), ``where`` it holds, Huang's generic ``k`` and the ``special`` values."""
    a = scheme.arity
    generic, special = analyse(scheme)
    require(certificate["k_generic"] == generic.k, "k_generic differs")
    top = int(certificate["level"])
    higher = certificate["higher"]
    require([b["level"] for b in higher] == list(range(max(top + 1, 0), generic.k + 1)),
            "the certificate must give the sets of every level above the claimed one, up to k")
    for body in higher:
        require(criterion.verify(scheme, body) == [], f"Step 4 holds somewhere at level {body['level']}")
    listed = {exact.q(e["value"]): e for e in certificate["special"]}
    require(set(listed) == set(special), "special values differ")
    matrices = rebuild(scheme)
    above = []
    for value, entry in sorted(listed.items()):
        require(entry["k"] == special[value].k, f"k at {value} differs")
        levels = [e["level"] for e in entry["levels"]]
        require(levels == list(range(generic.k + 1, entry["k"] + 1)), f"levels decided at {value}")
        charpolys = [at(rows, value).charpoly() for rows in matrices]
        for e in entry["levels"]:
            holds = criterion.decide_flint(charpolys, a, e["level"])
            require(holds == e["holds"], f"decision at {value}, level {e['level']} differs")
            if holds:
                above.append(e["level"])
    require(all(level <= top for level in above), "Step 4 holds at a special value above the claimed level")
    if top >= 0:
        witness = exact.q(certificate["witness"])
        charpolys = [at(rows, witness).charpoly() for rows in matrices]
        require(top <= generic.k or (witness in special and special[witness].k >= top),
                "a level above k can only hold at a special value")
        require(criterion.decide_flint(charpolys, a, top), f"Step 4 does not hold at the witness {witness}")
    where = f"{scheme.parameter} = {certificate['witness']}" if top >= 0 else "nowhere"
    return {"top": top, "where": where, "k": generic.k, "special": sorted(special)}


def max_level_note(facts: dict, equal: bool) -> str:
    """What a verified ``max_level`` certificate shows, for a published level equal to its top or not."""
    top, where, k = facts["top"], facts["where"], facts["k"]
    if not equal:
        return f"The highest level at which Step 4 holds for some parameter is {top} ({where})."
    return (f"Step 4 holds at level {top} at {where} (decided exactly), and at no parameter value at a higher "
            f"level: " + (f"the sets of levels {top + 1}..{k} are empty, and " if top < k else "") +
            f"above k = {k} only the special values {facts['special']} could qualify; they are decided level by level.")


@kind("max_level")
def compare_max_level(claim: Claim, scheme: SchemeEntry, certificate: dict) -> Outcome:
    facts = verify_max_level(scheme, certificate)
    published, top = sympy.Integer(int(claim.published["level"])), facts["top"]
    return decide(claim, published == top, published, sympy.Integer(top), max_level_note(facts, True),
                  max_level_note(facts, False))
