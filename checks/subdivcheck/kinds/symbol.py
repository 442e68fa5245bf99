"""Sun and Qi 2023: symbols given directly, the perturbed symbols ``S = a(z) b(z)`` of Tables 1-6,
the base symbols of Section 4 and the cited Lemmas 1-3 on examples.

Everything is recomputed with sympy from the transcription: the derivatives ``S^(n)(1)`` by
differentiating the symbol (for the family ``2 z^(-j/2) ((1+z)/2)^j`` symbolically in ``j``), the
linear solve for the perturbation parameters, the multiplicity of ``1 + z`` (generation), the order of
``S - 2`` at ``z = 1`` (reproduction, primal: ``tau = 0``) and the one-step refinement of ``x^e``.
"""
from __future__ import annotations

from dataclasses import replace
from functools import lru_cache
from math import comb, factorial, prod

import flint
import sympy

from .. import exact
from ..algebra import (check_solution, expr, polynomial, refinement_degree, ring, same, sigma_multiplicity, sparse, taylor,
                       zero_order)
from ..expr import Node, ParseError, parse, to_sympy
from ..outcome import Note, Outcome, decide_text, require, show
from ..scheme import base_expr, verify_symbol_mask  # noqa: F401  (base_expr: kinds/row_smoothness.py)
from ..values import structured
from ..transcription import Claim, SchemeEntry, TranscriptionError, expression
from . import kind, verified_once

Z = sympy.Symbol("z")


# ------------------------------------------------------------------ schemes

def perturbation(order: int) -> sympy.Expr:
    return 1 + sum(sympy.Symbol(f"alpha{k}") * (Z**-k + Z**k - 2) for k in range(1, order + 1))


@lru_cache(maxsize=None)
def _family_derivatives(factor, shift, base, index: str, count: int) -> tuple:
    """``n!`` times the Taylor coefficients at ``z = 1`` of ``factor z^(shift j) base(z)^j``: binomial
    series ``(1+h)^(shift j) = sum binom(shift j, n) h^n`` and, for a linear base with ``base(1) = 1``,
    ``(1 + b1 h)^j = sum binom(j, n) b1^n h^n``; otherwise by symbolic differentiation."""
    j, h = sympy.Symbol(index), sympy.Symbol("h")
    linear = sympy.Poly(sympy.expand(base.subs(Z, 1 + h)), h)
    if linear.degree() <= 1 and linear.coeff_monomial(1) == 1 and not (factor * shift).free_symbols:
        b1, one = exact.fq(linear.coeff_monomial(h)), flint.fmpq_poly([1])
        binom = lambda top, n: prod((top - i for i in range(n)), start=one) / factorial(n)  # noqa: E731  (in QQ[j])
        first = [binom(flint.fmpq_poly([0, exact.fq(shift)]), n) for n in range(count)]
        second = [binom(flint.fmpq_poly([0, 1]), n) * b1**n for n in range(count)]
        return tuple(exact.sympy_poly_expr(exact.fq(factor) * factorial(n) * sum(
            (first[k] * second[n - k] for k in range(n + 1)), flint.fmpq_poly()), j) for n in range(count))
    core = factor * Z**(shift * j) * base**j
    return tuple(sympy.expand(sympy.simplify(sympy.diff(core, Z, n).subs(Z, 1))) for n in range(count))


def derivatives(scheme: SchemeEntry, cofactor: sympy.Expr, count: int) -> list[sympy.Expr]:
    """``[S(1), ..., S^(count-1)(1)]`` for ``S = a(z) * cofactor(z)`` (cofactor a Laurent polynomial)."""
    if scheme.family:
        f = scheme.family
        core = _family_derivatives(f["factor"], f["shift"], f["base"], f["index"], count)
        b = taylor(cofactor, 1, count, factorial=True)
        r = ring(*core, *b)  # Leibniz: (core b)^(n) = sum binom(n, m) core^(n-m) b^(m)
        core_r, b_r = [polynomial(e, r) for e in core], [polynomial(e, r) for e in b]
        return [expr(sum((core_r[n - m] * b_r[m] * comb(n, m) for m in range(n + 1)), r.constant(0)))
                for n in range(count)]
    return taylor(base_expr(scheme) * cofactor, 1, count, factorial=True)


def laurent_low(p: sympy.Expr) -> int:
    return min(int(t.as_coeff_exponent(Z)[1]) for t in sympy.Add.make_args(sympy.expand(p)))


def refinement(s: sympy.Expr, arity: int, tau: sympy.Expr, limit: int = 16) -> tuple[int, list]:
    """``refinement_degree`` of the Laurent polynomial ``s`` (as a mask)."""
    coefficients = sympy.Poly(sympy.expand(s * Z**(-laurent_low(s))), Z).all_coeffs()[::-1]
    low = laurent_low(s)
    return refinement_degree({low + i: c for i, c in enumerate(coefficients) if c != 0}, arity, tau, limit - 1)


# ------------------------------------------------------------------ table rows

@verified_once
def analyse_row(scheme: SchemeEntry, certificate: dict) -> dict:
    """Re-derive the row from the transcription and compare with every certified value (once per
    scheme and certificate content: ``kinds.verified_once``)."""
    return _analyse_row(scheme, certificate)


def row_system(scheme: SchemeEntry, order: int, target: int) -> tuple[sympy.Expr, list[sympy.Symbol], list[sympy.Expr]]:
    """The perturbation ``b`` of ``order``, the unknowns ``alpha_1..alpha_(target-1)/2`` and the
    reproduction conditions ``S(1) - a``, ``S^(n)(1)`` (``n = 1..target``, primal) of ``S = a(z) b(z)``
    (Lemma 1), linear in the unknowns."""
    b = perturbation(order)
    unknowns = [sympy.Symbol(f"alpha{k}") for k in range(1, min((target - 1) // 2, order) + 1)]
    eqs = derivatives(scheme, b, target + 1)
    eqs[0] -= scheme.arity
    return b, unknowns, eqs


def row_solution(scheme: SchemeEntry, order: int, target: int,
                 certificate: dict) -> tuple[sympy.Expr, list[sympy.Symbol], dict, list[sympy.Expr]]:
    """``b``, the unknowns, the certificate's values ``alphas`` for them (unique: ``check_solution`` on
    its ``pivots``) and the residuals of every reproduction condition at them (all zero iff solvable)."""
    b, unknowns, eqs = row_system(scheme, order, target)
    require(sorted(certificate["alphas"]) == sorted(map(str, unknowns)), "the values of the unknowns differ")
    solution = {u: sparse(certificate["alphas"][str(u)]) for u in unknowns}
    return b, unknowns, solution, check_solution(eqs, unknowns, solution, certificate["pivots"])


def _analyse_row(scheme: SchemeEntry, certificate: dict) -> dict:
    order, target = int(certificate["perturbation"]), int(certificate["target"])
    b, unknowns, solution, residuals = row_solution(scheme, order, target, certificate)
    require(certificate["unknowns"] == [str(u) for u in unknowns], "unknowns differ")
    result = {"order": order, "target": target, "unknowns": unknowns, "b": b}
    left = [r for r in residuals if r != 0]
    require(certificate["solvable"] == (not left), "solvability differs")
    require(len(certificate["obstruction"]) == len(left) and
            all(same(sparse(c), r) for c, r in zip(certificate["obstruction"], left)), "the obstruction differs")
    if left:
        result.update(solvable=False, obstruction=left)
        return result
    bs = sympy.expand(b.subs(solution))
    d = derivatives(scheme, bs, 16)
    require(same(sparse(certificate["S1"]), d[0]) and same(sparse(certificate["tau"]), d[1] / scheme.arity),
            "S(1) or tau differs")
    r = next(k - 1 for k in range(1, 16) if d[k] != 0)
    require(certificate["reproduction"]["order"] == r, "order of S - 2 at 1 differs")
    require(same(sparse(certificate["reproduction"]["next"][0]), d[r + 1]), "next reproduction defect differs")
    result.update(solvable=True, alphas=solution, cofactor=bs, order_at_1=r, derivatives=d)
    if scheme.family:
        f = scheme.family
        require(same(sparse(certificate["cofactor"]), bs), "the cofactor b(z) with the solved parameters differs")
        exponents = [int(t.as_coeff_exponent(Z)[1]) for t in sympy.Add.make_args(sympy.expand(f["base"]))]
        require([[exact.q(x) for x in end] for end in certificate["support"]]
                == [[f["shift"] + min(exponents), -order], [f["shift"] + max(exponents), order]],
                "support differs (per index j and constant)")
        m, nxt = zero_order(sympy.expand(bs * Z**order), -1)
        g = certificate["generation"]
        require(g["per_index"] == 1 and g["offset"] == m - 1, "generation degree differs")
        require(same(sparse(g["next"][0]), nxt), "generation defect differs")
        result.update(generation_offset=m - 1, degree=r, free=[sympy.Symbol(v) for v in certificate["free"]])
        return result
    s = sympy.expand(base_expr(scheme) * bs)
    require(same(sparse(certificate["symbol"]), s), "the symbol S with the solved parameters differs")
    low = laurent_low(s)
    m, nxt = zero_order(sympy.expand(s * Z**(-low)), -1)
    require(certificate["generation"]["offset"] == m - 1 and certificate["generation"]["per_index"] == 0,
            "generation degree differs")
    require(same(sparse(certificate["generation"]["next"][0]), nxt), "generation defect differs")
    dr, defects = refinement(s, scheme.arity, sympy.Integer(0))
    require(certificate["refinement"]["degree"] == dr, "refinement degree differs")
    require(all(same(sparse(c), e) for c, e in zip(certificate["refinement"]["next"], defects)),
            "refinement defects differ")
    require(certificate["support"] == [low, -laurent_low(sympy.expand(s.subs(Z, 1 / Z)))], "support differs")
    symmetric = same(s, s.subs(Z, 1 / Z))
    require(certificate["symmetric"] == symmetric, "symmetry differs")
    generic = min(m - 1, r)
    require(generic == dr, "direct refinement and the symbol disagree")
    free = [sympy.Symbol(v) for v in certificate["free"]]
    rises = {}
    if len(free) == 1:
        conditions = ([nxt] if m - 1 == generic else []) + ([d[r + 1]] if r == generic else [])
        common = sympy.Integer(0)
        for c in conditions:
            common = sympy.gcd(common, c)
        if common.free_symbols:
            for value in exact.rational_roots(exact.flint_poly(sympy.Poly(common, free[0]))):
                value = exact.q(str(value))
                rises[value] = refinement(sympy.expand(s.subs(free[0], value)), scheme.arity, sympy.Integer(0))[0]
    require({exact.q(e["value"]): e["degree"] for e in certificate["rise"]} == rises, "special values differ")
    result.update(symbol=s, generation=m - 1, degree=generic, refinement=dr, symmetric=symmetric,
                  support=(low, -laurent_low(sympy.expand(s.subs(Z, 1 / Z)))), rises=rises, free=free)
    return result


def _family_text(scheme: SchemeEntry, cofactor: sympy.Expr) -> str:
    f = scheme.family
    return f"{show(f['factor'])}*z^({show(f['shift'])}*{f['index']})*({show(f['base'])})^{f['index']}*({show(cofactor)})"


def written_constant(node: Node) -> list[int]:
    """``[n, d]``: the integers a product multiplies and divides by at its top level, as written
    (not reduced): ``2*z^(-3)*(1+z)^6*(...)/128`` gives ``[2, 128]``."""
    ends = [1, 1]

    def walk(n: Node, below: bool) -> None:
        if n.op in ("mul", "div"):
            walk(n.args[0], below)
            walk(n.args[1], below != (n.op == "div"))
        elif n.op == "num" and n.value.denominator == 1:
            ends[below] *= n.value.numerator
    walk(node, False)
    return ends


def _published_symbol(claim: Claim, scheme: SchemeEntry, row: dict) -> tuple[sympy.Expr, list[int]]:
    """The printed S (solved parameters substituted) and its written constant."""
    symbols = {"z", *scheme.parameters, *(f"alpha{k}" for k in range(1, row["order"] + 1))}
    text = claim.published.get("S")
    if not isinstance(text, str):
        raise TranscriptionError(f"{claim.id}: published.S must be an expression")
    try:
        node = parse(text, symbols, free_exponents=bool(scheme.family))
        value = to_sympy(node)
    except (ParseError, ZeroDivisionError) as error:
        raise TranscriptionError(f"{claim.id}: published.S: {error}") from None
    return value.subs(row["alphas"]), written_constant(node)  # solved parameters: abbreviations in the cell


@kind("table_row")
def compare_row(claim: Claim, scheme: SchemeEntry, certificate: dict) -> Outcome:
    row = analyse_row(scheme, certificate)
    part = str(claim.options.get("part", "symbol"))
    published = claim.published
    if part == "solvable":
        derived, equal = row["solvable"], bool(published["solvable"]) == row["solvable"]
        note = Note("table_row.solvable", {"equal": equal, "solvable": derived, "target": row["target"],
                                           "obstruction": row.get("obstruction", [])})
        return decide_text(claim, equal, published["solvable"], derived, note, note)
    require(row["solvable"], "the row's system has no solution")
    if part in ("form", "alphas") and published.get("unreadable"):
        derived = row["b"] if part == "form" else [sympy.Eq(u, v) for u, v in sorted(row["alphas"].items(), key=str)]
        return Outcome("open", "unreadable in the source text", structured(derived), None, None,
                       Note("table_row.unreadable", {"target": row["target"], "derived": derived}))
    if part == "form":
        symbols = {"z", *(f"alpha{k}" for k in range(1, row["order"] + 1))}
        value = expression(published["b"], symbols, f"{claim.id}: published.b")
        return decide_text(claim, same(value, row["b"]), value, row["b"], "The perturbation b(z) of the caption.",
                      "The printed perturbation differs from 1 + sum alpha_k (z^-k + z^k - 2).")
    if part == "alphas":
        raw = published["alphas"]
        symbols = {*scheme.parameters, *(f"alpha{k}" for k in range(1, row["order"] + 1))}
        pub = {k: expression(v, symbols, f"{claim.id}: published.alphas.{k}") for k, v in raw.items()}
        der = {str(u): v for u, v in row["alphas"].items()}
        equal = set(pub) == set(der) and all(same(pub[k], der[k]) for k in pub)
        return decide_text(claim, equal, [sympy.Eq(sympy.Symbol(k), v) for k, v in sorted(pub.items())],
                      [sympy.Eq(sympy.Symbol(k), v) for k, v in sorted(der.items())],
                      f"Solved from S(1) = 2, S^(k)(1) = 0 for k = 1..{row['target']} (Lemma 1).",
                      "The printed parameter values differ from the solution.")
    if part == "interpolatory":
        require(not scheme.family and not row["free"], "interpolation is checked on a finite symbol")
        total = sympy.expand(row["symbol"] + row["symbol"].subs(Z, -Z))
        return decide_text(claim, bool(published["interpolatory"]) == (total == 2), published["interpolatory"],
                           total == 2, f"S(z) + S(-z) = {show(total)}: the even coefficients of S are those of "
                           "2 delta (binary interpolation, P^(k+1)_(2i) = P^k_i).",
                           f"S(z) + S(-z) = {show(total)}.")
    if part == "reproduction":
        derived = row["degree"]
        note = Note("table_row.reproduction", {"family": bool(scheme.family), **{k: row.get(k) for k in (
            "degree", "generation_offset", "rises", "free", "order_at_1", "generation", "refinement")}})
        return decide_text(claim, int(published["degree"]) == derived, published["degree"], derived, note, note)
    # the generating function itself
    value, constant = _published_symbol(claim, scheme, row)
    if scheme.family:
        f = scheme.family
        j = sympy.Symbol(f["index"])
        core = f["factor"] * Z**(f["shift"] * j) * sympy.expand_power_base(f["base"]**j, force=True)
        ratio = sympy.powsimp(sympy.expand_power_base(sympy.expand(value / core), force=True), force=True)
        ratio = sympy.expand(sympy.powsimp(sympy.expand(ratio), force=True))
        equal = same(ratio, row["cofactor"])
        derived_text = _family_text(scheme, row["cofactor"])
        note = Note("table_row.family_symbol", {"equal": equal, "derived": derived_text, "ratio": ratio, "index": j,
                                                **{k: row[k] for k in ("cofactor", "derivatives", "order")}})
        return Outcome("confirmed" if equal else "erratum", show(value), derived_text, sympy.latex(value),
                       None, note)
    s = row["symbol"]
    equal = same(value, s)
    note = Note("table_row.symbol", {"equal": equal, "printed": value,
                                     **{k: row[k] for k in ("derivatives", "support", "symmetric")}})
    outcome = decide_text(claim, equal, sympy.factor(value), sympy.factor(s), note, note)
    outcome = replace(outcome, extra={**outcome.extra, "published_text": claim.published["S"]})
    factor = None if equal else sympy.cancel(sympy.together(s / value))  # exact = factor * printed, if a number
    return replace(outcome, extra={**outcome.extra, "factor": structured(factor), "printed_constant": constant}) \
        if factor is not None and factor.is_Rational else outcome


# ------------------------------------------------------------------ base symbols

@kind("base_symbol")
def compare_base(claim: Claim, scheme: SchemeEntry, certificate: dict) -> Outcome:
    more = derivatives(scheme, sympy.Integer(1), 16)
    d = more[:6]
    require(all(same(sparse(c), v) for c, v in zip(certificate["derivatives"], d)), "derivatives a^(k)(1) differ")
    r = next(k - 1 for k in range(1, 16) if more[k] != 0)
    require(certificate["reproduction"]["order"] == r and len(certificate["reproduction"]["next"]) == 1
            and same(sparse(certificate["reproduction"]["next"][0]), more[r + 1]), "order of a - 2 at 1 differs")
    if scheme.family:
        m, nxt = zero_order(sympy.Integer(1), -1)
        generation = sympy.Symbol(scheme.family["index"]) * certificate["generation"]["per_index"] + m - 1
        require(certificate["generation"]["per_index"] == 1 and certificate["generation"]["offset"] == m - 1,
                "generation degree differs")
    else:
        a = base_expr(scheme)
        m, nxt = zero_order(sympy.expand(a * Z**(-laurent_low(a))), -1)
        require(certificate["generation"]["offset"] == m - 1 and certificate["generation"]["per_index"] == 0,
                "generation degree differs")
        require(certificate["refinement"]["degree"] == refinement(a, scheme.arity, sympy.Integer(0))[0],
                "refinement degree differs")
        generation = sympy.Integer(m - 1)
    require(len(certificate["generation"]["next"]) == 1 and same(sparse(certificate["generation"]["next"][0]), nxt),
            "generation defect differs")
    values = {sympy.Symbol(f"A{k}"): v for k, v in enumerate(d)}
    symbols = {f"A{k}" for k in range(6)} | set(scheme.parameters)
    failed = []  # (the printed condition, lhs - rhs at the derivatives) where it does not vanish
    for i, text in enumerate(claim.published["conditions"]):
        lhs, rhs = _equation(text, symbols, f"{claim.id}: published.conditions[{i}]")
        if not same((lhs - rhs).subs(values), 0):
            failed.append((text, sympy.expand((lhs - rhs).subs(values))))
    pub_gen = expression(claim.published["generation"], set(scheme.parameters), f"{claim.id}: published.generation")
    equal = same(pub_gen, generation) and not failed
    note = Note("base_symbol", {"equal": equal, "generation": generation, "derivatives": d, "failed": failed})
    outcome = decide_text(claim, equal, [pub_gen] + list(claim.published["conditions"]), [], note, note)
    at_one = [{"equation": [{"expr": f"a^({k})(1)", "tex": f"a^{{({k})}}(1)"}, structured(v)]} for k, v in enumerate(d)]
    return replace(outcome, derived=[structured(generation), *at_one])


def _equation(text: str, symbols: set[str], where: str) -> tuple[sympy.Expr, sympy.Expr]:
    if not isinstance(text, str) or text.count("=") != 1:
        raise TranscriptionError(f"{where}: an equation 'lhs = rhs' is expected, found {text!r}")
    left, right = text.split("=")
    return expression(left, symbols, where), expression(right, symbols, where)


# ------------------------------------------------------------------ lemmas

@kind("lemma")
def compare_lemma(claim: Claim, scheme: SchemeEntry, certificate: dict) -> Outcome:
    lemma = str(claim.options.get("lemma"))
    require(certificate.get("lemma") == lemma, "lemma differs")
    a = base_expr(scheme)
    require(same(sparse(certificate["symbol"]), a), "the example's symbol differs from the transcription")
    generation = sigma_multiplicity(a, scheme.arity)[0] - 1
    require(certificate["generation"] == generation, "generation degree differs")
    if lemma == "def1":
        one = a.subs(Z, 1)
        equal = one == scheme.arity and bool(claim.published["holds"])
        return decide_text(claim, equal, "a(z) = sum a_n z^n", a,
                      f"The rules give the mask m_(r - 2l) = c_(r,l) and the symbol {show(a)}, a(1) = {one}.",
                      f"a(1) = {one} differs from the arity.")
    d = taylor(a, 1, 16, factorial=True)  # a^(k)(1)
    if lemma == "1":
        tau, test = sympy.Integer(0), sympy.expand(a - 2)
    elif lemma == "2":
        tau, test = sympy.Rational(-1, 2), sympy.expand(Z * a.subs(Z, Z**2) - 2)
    else:
        tau = d[1] / scheme.arity
        test = None
    if test is not None:
        order, _ = zero_order(test, 1)
        order -= 1
    else:
        ff = lambda k: sympy.prod([tau - l for l in range(k)])  # noqa: E731
        order = next(k - 1 for k in range(16) if d[k] != scheme.arity * ff(k))
    criterion = min(order, generation)
    refined, _ = refinement(a, scheme.arity, tau)
    require(certificate["criterion"] == criterion and certificate["order"] == order, "criterion degree differs")
    require(certificate["refinement"] == refined and exact.q(certificate["tau"]) == tau, "refinement degree differs")
    facts = {"example": scheme.key, "arity": scheme.arity, "symbol": a, "generation": generation,
             "criterion": criterion, "order": order, "tau": tau, "refined": refined, "cited": claim.origin == "cited"}
    if lemma == "2":
        facts["plus"] = refinement(a, scheme.arity, sympy.Rational(1, 2))[0]
        require(certificate["refinement_plus"] == facts["plus"], "refinement at tau = 1/2 differs")
    if lemma == "3":
        facts["primal"] = refinement(a, scheme.arity, sympy.Integer(0))[0]
        require(certificate["refinement_primal"] == facts["primal"], "primal refinement differs")
    agree = criterion == refined
    note = Note("lemma", facts)
    # the cited lemma (a general statement) is supported by its instances; an example is one instance
    verdict = ("supported" if claim.origin == "cited" else "confirmed") if agree and claim.published["holds"] \
        else "refuted" if not agree else "open"
    return Outcome(verdict, "holds", structured([criterion, refined]), None, None, note,
                   {"counterexample": f"the example {scheme.key}"} if verdict == "refuted" else {})
