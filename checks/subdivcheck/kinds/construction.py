"""Huang's Section 3: the six-point ternary scheme built by extracting factors on sequences.

The checker re-runs the construction from the template of the transcription (``[schemes.<key>.
construction]``) with sympy over ``QQ[a_0..a_5]``: condition (**) on ``m^(k)`` (every residue class of the
index-0 sequence sums to 1), its solution for the unknown the template names, the recurrence
``m^(k+1)_i = a m^(k)_i - (m^(k+1)_{i-a+1} + ... + m^(k+1)_{i-1})`` with a zero remainder, the family
after the named step, the final values, and Huang's ``d_k`` of the family; it requires the certificate
to agree at every step, then compares the claim's item with the paper.
"""
from __future__ import annotations

import sympy

from .. import exact
from ..algebra import sigma, sparse
from ..outcome import Note, Outcome, decide, require, show
from ..transcription import Claim, SchemeEntry, TranscriptionError, expression
from . import kind, verified_once

Z = sympy.Symbol("z")


def same(values: list[sympy.Expr], encoded: list[dict]) -> bool:
    return len(values) == len(encoded) and all(sympy.expand(v - sparse(e)) == 0 for v, e in zip(values, encoded))


def recurrence(sequence: list[sympy.Expr], arity: int) -> tuple[list[sympy.Expr], list[sympy.Expr]]:
    out: list[sympy.Expr] = []
    for i, value in enumerate(sequence):
        out.append(sympy.expand(arity * value - sum(out[i - l] for l in range(1, arity) if i - l >= 0)))
    cut = len(sequence) - (arity - 1)
    return out[:cut], out[cut:]


def class_sums(sequence: list[sympy.Expr], arity: int) -> list[sympy.Expr]:
    return [sympy.expand(sum(sequence[c::arity]) - 1) for c in range(arity)]


_RUNS: dict[str, dict] = {}


def rerun(scheme: SchemeEntry) -> dict:
    """The construction, from the template alone (computed once per template)."""
    key = repr((scheme.key, scheme.arity, scheme.construction))
    if key not in _RUNS:
        _RUNS[key] = _rerun(scheme)
    return _RUNS[key]


def _rerun(scheme: SchemeEntry) -> dict:
    template = scheme.construction
    where = f"schemes.{scheme.key}.construction"
    if not isinstance(template, dict):
        raise TranscriptionError(f"{where}: a construction claim needs the scheme's construction table")
    try:
        unknowns = [str(u) for u in template["unknowns"]]
        eliminate = [str(u) for u in template["eliminate"]]
        family = template["family"]
        after, family_unknown, parameter = int(family["after"]), str(family["unknown"]), str(family["parameter"])
        rules = template["rules"]
    except (KeyError, TypeError, ValueError) as error:
        raise TranscriptionError(f"{where}: missing or malformed field ({error})") from None
    a = scheme.arity
    symbols = [sympy.Symbol(u) for u in unknowns]
    mask: dict[int, sympy.Expr] = {}
    for index, rule in enumerate(rules):
        for offset, text in rule["offsets"].items():
            mask[int(rule["residue"]) - a * int(offset)] = expression(
                text, set(unknowns), f"{where}.rules[{index}].offsets[{offset}]")
    sequence = [mask.get(n, sympy.Integer(0)) for n in range(min(mask), max(mask) + 1)]
    sequences, steps, substitution, family_substitution = [sequence], [], {}, None
    for k, name in enumerate(eliminate):
        if k == after:
            family_substitution = dict(substitution)
        u = sympy.Symbol(name)
        sums = class_sums(sequence, a)
        nonzero = [s for s in sums if s != 0]
        require(bool(nonzero), f"step {k}: condition (**) holds identically")
        coefficient = sympy.Poly(nonzero[0], *symbols).coeff_monomial(u)
        require(coefficient != 0 and sympy.Poly(nonzero[0], *symbols).total_degree() == 1,
                f"step {k}: condition (**) is not linear in {name}")
        value = sympy.expand(u - nonzero[0] / coefficient)
        require(all(sympy.expand(s.subs(u, value)) == 0 for s in nonzero), f"step {k}: more than one condition")
        before = list(sequence)
        sequence = [sympy.expand(s.subs(u, value)) for s in sequence]
        substitution = {v: sympy.expand(e.subs(u, value)) for v, e in substitution.items()}
        substitution[u] = value
        following, remainder = recurrence(sequence, a)
        _, remainder_before = recurrence(before, a)
        steps.append({"sums": sums, "solve": name, "value": value, "remainder": remainder,
                      "remainder_before": remainder_before})
        sequences.append(following)
        sequence = following
    if family_substitution is None:
        family_substitution = dict(substitution)
    mu, free = sympy.Symbol(parameter), sympy.Symbol(family_unknown)
    coefficients = [sympy.expand(family_substitution.get(s, s).subs(free, mu)) for s in symbols]
    require(all(c.free_symbols <= {mu} for c in coefficients), "the family depends on more than one unknown")
    family_mask = [sympy.expand(c.subs(dict(zip(symbols, coefficients)))) for c in sequences[0]]
    final = [substitution.get(s, s) for s in symbols]
    return {"arity": a, "unknowns": unknowns, "eliminate": eliminate, "sequences": sequences, "steps": steps,
            "final_sums": class_sums(sequence, a), "coefficients": coefficients, "family_mask": family_mask,
            "final": final, "after": after, "mu": mu, "free": free, "family_substitution": family_substitution}


def huang_d_index0(mask: list[sympy.Expr], arity: int, k: int, mu: sympy.Symbol) -> list[sympy.Expr] | None:
    p = sympy.Poly(sum(c * Z**i for i, c in enumerate(mask)), Z, domain=sympy.QQ[mu])
    quotient, remainder = p.div(sympy.Poly(sigma(arity)**(k + 1), Z, domain=sympy.QQ[mu]))
    if not remainder.is_zero:
        return None
    coeffs = sympy.Poly(quotient.as_expr(), Z).all_coeffs()[::-1]
    return [sympy.expand(arity**k * c) for c in coeffs]


@verified_once
def verify(scheme: SchemeEntry, certificate: dict) -> dict:
    r = dict(rerun(scheme))
    a = r["arity"]
    require(certificate["arity"] == a and certificate["unknowns"] == r["unknowns"]
            and certificate["eliminate"] == r["eliminate"], "template header differs")
    require(same(r["sequences"][0], certificate["template"]), "m^(0) differs from the template's mask")
    require(len(certificate["steps"]) == len(r["steps"]), "number of steps differs")
    for k, (mine, theirs) in enumerate(zip(r["steps"], certificate["steps"])):
        require(theirs["index"] == k and theirs["solve"] == mine["solve"], f"step {k}: unknown differs")
        require(same(mine["sums"], theirs["sums"]), f"step {k}: class sums of m^({k}) differ")
        require(same([mine["value"]], [theirs["value"]]), f"step {k}: the solution for {mine['solve']} differs")
        require(same(mine["remainder"], theirs["remainder"]) and all(v == 0 for v in mine["remainder"]),
                f"step {k}: the remainder of a m^({k}) / sigma is not zero")
    require(len(certificate["sequences"]) == len(r["sequences"]) and all(
        same(s, c) for s, c in zip(r["sequences"], certificate["sequences"])), "a sequence m^(k) differs")
    require(same(r["final_sums"], certificate["final_sums"]), "class sums of the last sequence differ")
    family = certificate["family"]
    require(family["after"] == r["after"] and family["parameter"] == str(r["mu"]), "family header differs")
    require(same(r["coefficients"], family["coefficients"]), "the family's coefficients differ")
    require(same(r["family_mask"], family["mask"]), "the family's mask differs")
    require([exact.q(v) for v in certificate["final"]] == r["final"], "the final coefficients differ")
    # the family is the scheme the transcription defines (Theorem 7 analyses it)
    t = sympy.Symbol(scheme.parameter)
    low = min(scheme.mask)
    printed = [scheme.mask[n].as_expr() if n in scheme.mask else sympy.Integer(0)
               for n in range(low, max(scheme.mask) + 1)]
    r["is_scheme"] = str(r["mu"]) == scheme.parameter and len(printed) == len(r["family_mask"]) and all(
        sympy.expand(p - q.subs(r["mu"], t)) == 0 for p, q in zip(printed, r["family_mask"]))
    # Huang's d_k of the family against m^(k+1)/a
    require([e["k"] for e in certificate["dk"]] == list(range(r["after"])), "d_k for k < after")
    relations = []
    for entry in certificate["dk"]:
        k = entry["k"]
        d = huang_d_index0(r["family_mask"], a, k, r["mu"])
        m_over_a = [sympy.expand(c.subs(r["family_substitution"]).subs(r["free"], r["mu"]) / a)
                    for c in r["sequences"][k + 1]]
        require((d is None) == (entry["d"] is None) and (d is None or same(d, entry["d"])), f"d_{k} differs")
        require(same(m_over_a, entry["m_over_a"]), f"m^({k + 1})/a differs")
        relations.append(d is not None and len(d) == len(m_over_a) and all(
            sympy.expand(x - y) == 0 for x, y in zip(d, m_over_a)))
    last = len(r["steps"])
    final_mask = [c.subs(r["mu"], r["final"][r["unknowns"].index(str(r["free"]))]) for c in r["family_mask"]]
    d_final = huang_d_index0(final_mask, a, last - 1, r["mu"])
    m_final = [sympy.Rational(c) / a for c in r["sequences"][last]]
    entry = certificate["dk_final"]
    require(entry["k"] == last - 1 and [exact.q(v) for v in entry["m_over_a"]] == m_final
            and (d_final is None) == (entry["d"] is None)
            and (d_final is None or [exact.q(v) for v in entry["d"]] == d_final), "d_k at the final value differs")
    relations.append(d_final == m_final)
    r["relations"] = relations
    return r


def _step_of(r: dict, unknown: str) -> int:
    if unknown not in r["eliminate"]:
        raise TranscriptionError(f"{unknown!r} is not solved for in the construction")
    return r["eliminate"].index(unknown)


@kind("construction")
def compare(claim: Claim, scheme: SchemeEntry, certificate: dict) -> Outcome:
    r = verify(scheme, certificate)
    a = r["arity"]
    item = str(claim.options.get("item", ""))
    symbols = set(r["unknowns"])
    where = f"{claim.id}: published"
    if item == "sequence":
        k = int(claim.options["index"])
        require(0 <= k < len(r["sequences"]), f"there is no m^({k})")
        derived = r["sequences"][k]
        factor = expression(claim.published.get("prefactor", "1"), set(), f"{where}.prefactor")
        raw = claim.published["sequence"]
        if not isinstance(raw, list):
            raise TranscriptionError(f"{where}.sequence must be a list")
        printed = [expression(v, symbols, f"{where}.sequence[{i}]") for i, v in enumerate(raw)]
        equal = len(printed) == len(derived) and all(sympy.expand(factor * p - d) == 0 for p, d in zip(printed, derived))
        scale = sympy.Integer(a) ** k if any(d.free_symbols for d in derived) else sympy.Integer(1)
        shown = [sympy.expand(d / scale) for d in derived]
        note = Note("construction.sequence", {"equal": equal, "index": k, "eliminated": r["eliminate"][:k],
                                              "derived": derived, "printed": printed, "factor": factor, "scale": scale})
        return decide(claim, equal, [factor, printed], [scale, shown], note, note)
    if item == "solve":
        unknown = str(claim.options["unknown"])
        k = _step_of(r, unknown)
        derived = r["steps"][k]["value"]
        printed = expression(claim.published["value"], symbols, f"{where}.value")
        return decide(claim, sympy.expand(printed - derived) == 0, printed, derived,
                      f"Condition (**) on m^({k}) is one linear equation; solved for {unknown}.",
                      f"Condition (**) on m^({k}) gives {unknown} = {show(derived)}.")
    if item == "family":
        raw = claim.published["coefficients"]
        printed = [expression(v, {str(r["mu"])}, f"{where}.coefficients[{i}]") for i, v in enumerate(raw)]
        equal = len(printed) == len(r["coefficients"]) and all(
            sympy.expand(p - d) == 0 for p, d in zip(printed, r["coefficients"]))
        scheme_note = ("; it is the scheme the transcription's rules define (Theorem 7)" if r["is_scheme"]
                       else "; it is NOT the scheme the transcription's rules define")
        return decide(claim, equal and r["is_scheme"], printed, r["coefficients"],
                      f"Back-substituting the first {r['after']} conditions, {r['free']} = {r['mu']} free" + scheme_note + ".",
                      f"The derived family differs{scheme_note}.")
    if item == "at":
        value = expression(claim.published["at"], set(), f"{where}.at")
        raw = claim.published["coefficients"]
        printed = [expression(v, set(), f"{where}.coefficients[{i}]") for i, v in enumerate(raw)]
        solved = r["final"][r["unknowns"].index(str(r["free"]))]
        at_family = [sympy.expand(c.subs(r["mu"], value)) for c in r["coefficients"]]
        consistent = at_family == r["final"]
        equal = value == solved and printed == r["final"]
        note = Note("construction.at", {"equal": equal, "free": r["free"], "solved": solved, "consistent": consistent,
                                        "unknowns": r["unknowns"], "printed": printed, "final": r["final"]})
        return decide(claim, equal, [value, printed], [solved, r["final"]], note, note)
    if item == "last":
        derived = len(r["steps"]) if any(s != 0 for s in r["final_sums"]) else len(r["steps"]) + 1
        published = int(claim.published["last"])
        return decide(claim, published == derived, sympy.Integer(published), sympy.Integer(derived),
                      Note("construction.last", {"last": derived, "sums": r["final_sums"]}),
                      f"The last sequence that can be derived is m^({derived}).")
    if item == "condition":
        sufficient = all(all(v == 0 for v in s["remainder"]) for s in r["steps"])
        necessary = all(any(v != 0 for v in s["remainder_before"]) for s in r["steps"])
        return decide(claim, bool(claim.published["sufficient"]) == sufficient, bool(claim.published["sufficient"]),
                      sufficient, Note("construction.condition", {"necessary": necessary}),
                      "Condition (**) does not make the division exact at every step.")
    if item == "recurrence":
        identities = []
        for k in range(len(r["steps"])):
            solved = sympy.Symbol(r["steps"][k]["solve"])
            before = [c.subs(solved, r["steps"][k]["value"]) for c in r["sequences"][k]]
            lhs = sympy.expand(a * sum(c * Z**i for i, c in enumerate(before)))
            rhs = sympy.expand(sigma(a) * sum(c * Z**i for i, c in enumerate(r["sequences"][k + 1])))
            identities.append(sympy.expand(lhs - rhs) == 0)
        derived = 0 if all(identities) else None
        published = int(claim.published["shift"])
        return decide(claim, derived == published, sympy.Integer(published),
                      sympy.Integer(0) if derived == 0 else sympy.nan, Note("construction.recurrence", {"arity": a}),
                      "The sequences do not satisfy the printed recurrence.")
    if item == "dk":
        divisor = expression(claim.published["divisor"], {"a"}, f"{where}.divisor").subs(sympy.Symbol("a"), a)
        holds = all(r["relations"])
        return decide(claim, holds and divisor == a, divisor, sympy.Integer(a) if holds else sympy.nan,
                      Note("construction.dk", {"after": r["after"], "last": len(r["steps"]) - 1, "arity": a}),
                      "d_k is not m^(k+1)/a.")
    raise TranscriptionError(f"{claim.id}: unknown construction item {item!r}")
