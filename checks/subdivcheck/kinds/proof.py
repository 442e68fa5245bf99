"""Sun and Qi 2023, Section 3: the derivative systems of Theorems 1 and 2, re-derived by the Leibniz
rule and compared with the printed lines as polynomial ideals (reduced lex Groebner bases; membership
by division). The bases of the exact systems are the certificate's, checked by witnesses: cofactors
both ways (the basis and the system generate one ideal), leading monomials pairwise coprime
(Buchberger's product criterion: a Groebner basis), monic and reduced (so the unique reduced one).
The printed systems (published values, which the prover never reads) are inter-reduced here and
checked by Buchberger's criterion, never completed.

``S = a b``, ``b = 1 + sum_k alpha_k (z^-k + z^k - 2)``: ``b^(n)(1) = sum_k alpha_k c_n(k)`` with
``c_n(x) = (-x)_n + (x)_n`` (falling factorials), which for ``n <= 5`` is a combination of the moments
``M2 = sum k^2 alpha_k`` and ``M4 = sum k^4 alpha_k``; ``S^(n)(1) = sum_m binom(n, m) a^(n-m)(1) b^(m)(1)``.
Modes: ``identity`` (a printed ``S^(n)(1)``, equal to the exact one identically or modulo the lines
before it), ``lines`` (each printed line equivalent to the exact line given the lines before),
``line`` (one printed line replacing exact line ``n``), ``consequence`` (in the ideal of the system),
``implies`` (a printed inference), ``equivalent`` (the printed conditions generate the same ideal,
or the same radical, as the system: the "iff" of the theorems).
"""
from __future__ import annotations

from functools import lru_cache
from itertools import combinations

import sympy

from ..algebra import sparse
from ..outcome import Note, Outcome, decide_text, require, show
from ..transcription import Claim, SchemeEntry, TranscriptionError, expression
from . import kind, verified_once

VARIABLES = ["alpha1", "alpha2", "alpha3", "M2", "M4", "T2", "T4", "A5", "A4", "A3", "A2", "A1", "A0"]
G = {n: sympy.Symbol(n) for n in VARIABLES}
SYMBOLS = set(VARIABLES) | {"R2", "R4", "alphai"}

def case_map(case: str) -> dict[sympy.Symbol, sympy.Expr]:
    a1, a2, a3 = G["alpha1"], G["alpha2"], G["alpha3"]
    t2, t4 = G["T2"], G["T4"]
    zero = sympy.Integer(0)
    if case == "moments":
        return {}
    if case == "1":
        tails = {"M2": a1, "M4": a1, "R2": zero, "R4": zero, "T2": zero, "T4": zero, "alphai": a1,
                 "alpha2": zero, "alpha3": zero}
    elif case == "2":
        tails = {"M2": a1 + 4 * a2, "M4": a1 + 16 * a2, "R2": 4 * a2, "R4": 16 * a2, "T2": zero, "T4": zero,
                 "alphai": a2, "alpha3": zero}
    elif case == "3":
        tails = {"M2": a1 + 4 * a2 + 9 * a3, "M4": a1 + 16 * a2 + 81 * a3, "R2": 4 * a2 + 9 * a3,
                 "R4": 16 * a2 + 81 * a3, "T2": 9 * a3, "T4": 81 * a3, "alphai": a3}
    elif case == "ge3":
        tails = {"M2": a1 + 4 * a2 + t2, "M4": a1 + 16 * a2 + t4, "R2": 4 * a2 + t2, "R4": 16 * a2 + t4}
    else:
        raise TranscriptionError(f"unknown case {case!r}")
    return {sympy.Symbol(k): v for k, v in tails.items()}


def b_derivative(case: str, n: int) -> sympy.Expr:
    if n == 0:
        return sympy.Integer(1)
    x = sympy.Symbol("x")
    c = sympy.Poly(sympy.expand(sympy.ff(-x, n) + sympy.ff(x, n)), x)
    moments = {2: G["M2"], 4: G["M4"]}
    total = sympy.Integer(0)
    for (e,), coefficient in c.terms():
        if coefficient == 0:
            continue
        if e not in moments:
            raise TranscriptionError(f"b^({n})(1) needs the moment of order {e}")
        total += coefficient * moments[e]
    return sympy.expand(total.subs(case_map(case)))


def s_derivative(case: str, n: int) -> sympy.Expr:
    return sympy.expand(sum(sympy.binomial(n, m) * G[f"A{n - m}"] * b_derivative(case, m) for m in range(n + 1)))


def system(case: str, degree: int) -> list[sympy.Expr]:
    return [s_derivative(case, 0) - 2] + [s_derivative(case, n) for n in range(1, degree + 1)]


_BASES: dict = {}
GENS = [G[v] for v in VARIABLES]


def _remainder(f: sympy.Expr, divisors: list[sympy.Expr]) -> sympy.Expr:
    """The remainder of multivariate division of ``f`` by ``divisors`` (lex order of ``VARIABLES``)."""
    return _divided(sympy.expand(f), tuple(divisors))


@lru_cache(maxsize=None)
def _divided(f: sympy.Expr, divisors: tuple[sympy.Expr, ...]) -> sympy.Expr:
    """``_remainder``, once per dividend and divisors in a process (the bases of the growing systems
    ``equations[:n + 1]`` divide the same polynomials again)."""
    return sympy.reduced(f, list(divisors), *GENS, order="lex")[1] if divisors else f


def _monic(f: sympy.Expr) -> sympy.Expr:
    return sympy.expand(f / sympy.Poly(f, *GENS).LC(order="lex"))


def _lead(f: sympy.Expr) -> tuple[int, ...]:
    """The exponents of the lex leading monomial of ``f`` (in ``VARIABLES``)."""
    return sympy.Poly(f, *GENS).LM(order="lex").exponents


def _coprime(f: sympy.Expr, g: sympy.Expr) -> bool:
    """Leading monomials without a common variable: then the S-polynomial of ``f`` and ``g`` reduces
    to zero modulo ``{f, g}`` (Buchberger's product criterion), so it need not be divided."""
    return not any(a and b for a, b in zip(_lead(f), _lead(g)))


def _s_polynomial(f: sympy.Expr, g: sympy.Expr) -> sympy.Expr:
    """``lcm/LT(f) f - lcm/LT(g) g`` for monic ``f``, ``g`` (lcm of the leading monomials)."""
    mf, mg = _lead(f), _lead(g)
    lcm = [max(a, b) for a, b in zip(mf, mg)]
    return sympy.expand(sympy.prod([x**(c - a) for x, c, a in zip(GENS, lcm, mf)]) * f
                        - sympy.prod([x**(c - b) for x, c, b in zip(GENS, lcm, mg)]) * g)


def basis(polys: list[sympy.Expr]) -> list[sympy.Expr]:
    """The reduced lex Groebner basis of the ideal of ``polys``, checked rather than computed: the
    polynomials are inter-reduced by division (each replaced by its remainder modulo the others,
    which keeps the ideal) and made monic, and Buchberger's criterion (every S-polynomial divides to
    zero; those of coprime leading monomials do by the product criterion) shows the result a Groebner
    basis; reduced and monic, it is the unique reduced one. Where the criterion fails the lines are
    not decided here (a Groebner completion would be needed)."""
    polys = [e for e in (sympy.expand(p) for p in polys) if e != 0]
    key = frozenset(polys)  # the ideal's generators (the reduced basis does not depend on their order)
    if key not in _BASES:
        reduced = [_monic(p) for p in polys]
        i = 0
        while i < len(reduced):
            rest = reduced[:i] + reduced[i + 1:]
            r = _remainder(reduced[i], rest)
            if r == reduced[i]:
                i += 1
            else:
                reduced, i = rest[:i] + ([_monic(r)] if r != 0 else []) + rest[i:], 0
        require(all(_coprime(f, g) or _remainder(_s_polynomial(f, g), reduced) == 0
                    for f, g in combinations(reduced, 2)),
                "Buchberger's criterion fails for the inter-reduced equations: their ideal is not decided "
                "without a Groebner completion")
        _BASES[key] = sorted(reduced, key=str)
    return _BASES[key]


def contains(groebner: list[sympy.Expr], p: sympy.Expr) -> bool:
    """``p`` in the ideal of the checked Groebner basis ``groebner``: its remainder is zero."""
    return sympy.expand(p) == 0 or (bool(groebner) and _remainder(p, groebner) == 0)


def in_radical(groebner: list[sympy.Expr], p: sympy.Expr) -> bool:
    """``p`` vanishes on the variety of the ideal of the reduced basis ``groebner``. Decided where
    the basis has the shape ``x - f(smaller variables)`` throughout: then ``QQ[x]/I`` is a polynomial
    ring in the other variables, ``I`` is prime, and its radical is ``I`` itself."""
    if contains(groebner, p):
        return True
    require(all(sum(_lead(g)) == 1 for g in groebner), "radical membership is not decided: the ideal is not of the "
            "shape x - f(smaller variables)")
    return False


def _combination(cofactors: list[list], polys: list[sympy.Expr]) -> sympy.Expr:
    """``sum_i cofactors[i] polys[i]``, each cofactor given by its terms in ``VARIABLES``."""
    require(len(cofactors) == len(polys), "a row of cofactors has the wrong length")
    return sympy.expand(sum((sparse({"vars": VARIABLES, "terms": c}) * p for c, p in zip(cofactors, polys)),
                            sympy.Integer(0)))


def certified_basis(equations: list[sympy.Expr], listed: list[dict], witnesses: dict, n: int) -> list[sympy.Expr]:
    """The certificate's basis of ``equations`` (the first ``n + 1``), checked as their reduced lex
    Groebner basis by its witnesses: ``basis[k] = sum_i from_system[k][i] equations[i]`` and
    ``equations[i] = sum_k to_basis[i][k] basis[k]`` (one ideal); the leading monomials pairwise
    coprime (every S-polynomial reduces to zero: Buchberger's product criterion); each element monic,
    no term of one divisible by the leading monomial of another (reduced, hence unique)."""
    where = f"the Groebner basis of the first {n + 1} equations"
    given = [sparse(c) for c in listed]
    require(all(g != 0 for g in given) and (bool(given) or all(e == 0 for e in equations)), f"{where} is empty or has 0")
    require(len(witnesses["from_system"]) == len(given) and len(witnesses["to_basis"]) == len(equations),
            f"{where}: one row of cofactors per basis element and per equation is needed")
    for k, (row, g) in enumerate(zip(witnesses["from_system"], given)):
        require(_combination(row, equations) == g, f"{where}: the cofactors of element {k} do not give it")
    for i, (row, e) in enumerate(zip(witnesses["to_basis"], equations)):
        require(_combination(row, given) == sympy.expand(e), f"{where}: the cofactors of equation {i} do not give it")
    polys, leads = [sympy.Poly(g, *GENS) for g in given], [_lead(g) for g in given]
    require(all(p.LC(order="lex") == 1 for p in polys), f"{where}: an element is not monic")
    require(all(_coprime(f, g) for f, g in combinations(given, 2)),
            f"{where}: two leading monomials share a variable (the product criterion does not apply)")
    require(all(not all(x >= y for x, y in zip(m, leads[k])) for j, p in enumerate(polys) for m in p.monoms()
                for k in range(len(leads)) if k != j), f"{where}: not reduced")
    return sorted(given, key=str)


@verified_once
def verify(scheme: None, certificate: dict) -> tuple[str, int, list[sympy.Expr], list[list[sympy.Expr]]]:
    """The certificate's case, degree and Leibniz system and every listed derivative re-derived and
    compared, the Groebner bases of the first ``n + 1`` equations checked by their witnesses
    (``certified_basis``), the conditions on ``a`` read off the last (once per certificate content and
    process: the claims about one system share it; what it returns is shared, never mutated)."""
    case, degree = str(certificate["case"]), int(certificate["degree"])
    require(certificate.get("arity") == 2, "arity differs (Theorems 1 and 2: binary schemes)")
    require(certificate["variables"] == VARIABLES, "variables differ")
    equations = system(case, degree)
    require(len(certificate["system"]) == len(equations) and
            all(sympy.expand(sparse(c) - e) == 0 for c, e in zip(certificate["system"], equations)),
            "the Leibniz system differs")
    require(all(sympy.expand(sparse(c) - s_derivative(case, n)) == 0
                for n, c in enumerate(certificate["derivatives"])), "a derivative S^(n)(1) differs")
    require(len(certificate["groebner"]) == len(certificate["witnesses"]) == len(equations),
            "one Groebner basis and its witnesses per leading part of the system are needed")
    bases = [certified_basis(equations[:n + 1], listed, witnesses, n)
             for n, (listed, witnesses) in enumerate(zip(certificate["groebner"], certificate["witnesses"]))]
    on_a = {G[f"A{k}"] for k in range(6)}
    conditions = sorted((sparse(c) for c in certificate["conditions_on_a"]), key=str)
    require(conditions == sorted((g for g in bases[-1] if g.free_symbols <= on_a), key=str),
            "the conditions on a (the basis elements in A0..A5 alone) differ")
    return case, degree, equations, bases


def polynomial(text: str, case: str, where: str) -> sympy.Expr:
    """A printed equation ``lhs = rhs`` (or an expression) as a polynomial (numerator) in the case."""
    if not isinstance(text, str):
        raise TranscriptionError(f"{where}: expected an equation string, found {text!r}")
    if text.count("=") > 1:
        raise TranscriptionError(f"{where}: more than one '='")
    parts = text.split("=")
    value = expression(parts[0], SYMBOLS, where) - (expression(parts[1], SYMBOLS, where) if len(parts) == 2 else 0)
    if sympy.Symbol("alphai") in value.free_symbols and case in ("ge3", "moments"):
        raise TranscriptionError(f"{where}: alpha_i needs a concrete case")
    value = sympy.together(value.subs(case_map(case)))
    numerator, _ = sympy.fraction(value)
    return sympy.expand(numerator)


@kind("proof")
def compare(claim: Claim, scheme: SchemeEntry | None, certificate: dict) -> Outcome:
    case, degree, equations, bases = verify(scheme, certificate)
    require(case == str(claim.options.get("case")) and degree == int(claim.options.get("degree")),
            "case or degree differs from the claim")
    mode = str(claim.options.get("mode"))
    where = f"{claim.id}: published"
    conditions = [sparse(c) for c in certificate["conditions_on_a"]]
    if mode == "identity":
        exact_value = equations[degree] + (2 if degree == 0 else 0)
        printed = polynomial(str(claim.published["value"]), case, f"{where}.value")
        difference = sympy.expand(printed - exact_value)
        if difference == 0:
            return decide_text(claim, True, printed, exact_value, f"Equal to S^({degree})(1) identically.", "")
        used = next((k for k in range(1, degree + 1) if contains(bases[k - 1], difference)), None)
        if used is None:
            return decide_text(claim, False, printed, exact_value, "", f"S^({degree})(1) = {show(exact_value)}.")
        return decide_text(claim, False, printed, exact_value, "", Note("proof.identity", {
            "degree": degree, "exact": exact_value, "difference": difference, "used": used}))
    if mode in ("lines", "equivalent"):
        printed = [polynomial(t, case, f"{where}.equations[{i}]") for i, t in enumerate(claim.published["equations"])]
        if mode == "lines":
            require(len(printed) == len(equations), "lines: one printed line per equation of the system")
            bad = next((n for n in range(len(printed)) if basis(printed[:n + 1]) != bases[n]), None)
            return decide_text(claim, bad is None, claim.published["equations"], [sympy.Eq(e, 0) for e in equations],
                          "Each printed line is equivalent to the exact line S^(n)(1) = 0 given the lines before it "
                          "(equal ideals, lex Groebner bases).",
                          f"Line {bad} is not equivalent to S^({bad})(1) = 0 given the lines before it." if bad is not None else "")
        same_ideal = basis(printed) == bases[-1]
        same_variety = same_ideal or (all(in_radical(basis(printed), e) for e in equations) and
                                      all(in_radical(bases[-1], p) for p in printed))
        solved = [g for g in bases[-1] if g not in conditions]
        derived = [sympy.Eq(g, 0) for g in conditions + solved]
        note = Note("proof.equivalent", {
            "equal": same_variety, "degree": degree, "case": case, "same_ideal": same_ideal, "conditions": conditions,
            "missing": [e for e in equations if not in_radical(basis(printed), e)],
            "extra": [p for p in printed if not in_radical(bases[-1], p)]})
        return decide_text(claim, same_variety, claim.published["equations"], derived, note, note)
    if mode == "line":
        n = int(claim.options["line"])
        printed = polynomial(str(claim.published["equation"]), case, f"{where}.equation")
        equal = basis(equations[:n] + [printed]) == bases[n]
        return decide_text(claim, equal, claim.published["equation"], sympy.Eq(equations[n], 0),
                      f"Equivalent to S^({n})(1) = 0 given the earlier lines.",
                      f"Not equivalent to S^({n})(1) = 0 = {show(equations[n])} given the earlier lines.")
    if mode == "consequence":
        printed = polynomial(str(claim.published["equation"]), case, f"{where}.equation")
        holds = contains(bases[-1], printed)
        correction = claim.options.get("correction")
        derived: object = "holds"
        note_bad = "Not a consequence of the system (not in its ideal, checked by Groebner reduction)."
        if not holds:
            if in_radical(bases[-1], printed):
                return decide_text(claim, True, claim.published["equation"], "holds on the solution set",
                              "Vanishes on the solution set of the system (radical membership).", "")
            derived = "false"
            if correction is not None:
                fixed = polynomial(str(correction), case, f"{claim.id}: correction")
                if contains(bases[-1], fixed):
                    derived = str(correction)
                    note_bad += f" The corrected equation {correction} is in the ideal (checked)."
                else:
                    note_bad += f" The transcriber's correction {correction} is not a consequence either."
        return decide_text(claim, holds, claim.published["equation"], derived,
                      "In the ideal of the system S(1) = 2, S^(n)(1) = 0 (Groebner reduction).", note_bad)
    if mode == "implies":
        premises = [polynomial(t, case, f"{where}.premises[{i}]") for i, t in enumerate(claim.published["premises"])]
        conclusion = polynomial(str(claim.published["conclusion"]), case, f"{where}.conclusion")
        valid = contains(basis(premises), conclusion)
        true = contains(bases[-1], conclusion)
        note = f"The conclusion {'is' if true else 'is not'} a consequence of the whole system."
        correction = claim.options.get("correction")
        if not valid and correction is not None:
            fixed = [polynomial(str(correction), case, f"{claim.id}: correction")] + premises[:1]
            note += (f" With the corrected premise {correction} the inference is valid." if contains(basis(fixed), conclusion)
                     else f" Even with {correction} the inference fails.")
        return decide_text(claim, valid, claim.published["conclusion"], "follows" if valid else "does not follow",
                      "The conclusion lies in the ideal of the printed premises. " + note,
                      "The conclusion does not follow from the printed premises. " + note)
    raise TranscriptionError(f"{claim.id}: unknown proof mode {mode!r}")
