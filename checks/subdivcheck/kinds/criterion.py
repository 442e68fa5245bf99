"""Huang's Step-4 criterion as an exact parameter set (docs/DESIGN.md, "Huang's criterion").

Re-verified from scratch: the characteristic polynomials (rebuilt from the mask), the quotient by
``(x - 1)...(x - a^-j)``, the crossing polynomials ``f(r)``, ``f(-r)``, ``Res_x(f, x^n f(r^2/x))`` of each
factor, the completeness and order of the candidate endpoints (Sturm), and the Schur-Cohn decision
at each cell's rational sample point. At a candidate the criterion fails (a root on the circle or a
pair ``x, r^2/x``), so the set is the union of the holding open cells, plus isolated points where
the criterion only holds at special parameter values.
"""
from __future__ import annotations

import flint
import sympy

from .. import exact
from ..exact import Algebraic, roots_inside
from ..local import at, at_parameter, in_parameter, verify_charpoly
from ..outcome import Note, Outcome, decide, equals_algebraic, parse_constant, published_rational, require, tex
from ..values import structured
from ..transcription import Claim, SchemeEntry, TranscriptionError
from . import kind, verified_once
from .factorization import analyse
from .structure import local_matrices, rebuild

X = sympy.Symbol("x")


def _flint_at(f: sympy.Poly, t: sympy.Symbol, value: sympy.Rational) -> flint.fmpq_poly:
    return at_parameter(in_parameter(f, t), value)


def leading(arity: int, level: int) -> sympy.Expr:
    return sympy.prod([X - sympy.Rational(1, arity**i) for i in range(level + 1)])


def decide_flint(charpolys: list[flint.fmpq_poly], arity: int, level: int) -> bool:
    """Step 4 at one parameter value, from the characteristic polynomials there (over QQ)."""
    divisor = exact.flint_poly(sympy.Poly(leading(arity, level), X, domain=sympy.QQ))
    radius = flint.fmpq(1, arity**level)
    for chi in charpolys:
        quotient, remainder = divmod(chi, divisor)
        if remainder != 0 or not roots_inside(quotient, radius):
            return False
    return True


def decide_at(charpolys: list[sympy.Poly], t: sympy.Symbol, value: sympy.Rational, arity: int, level: int) -> bool:
    return decide_flint([_flint_at(chi, t, value) for chi in charpolys], arity, level)


def crossing_polys(f: sympy.Poly, radius: sympy.Rational, t: sympy.Symbol) -> list[sympy.Poly]:
    """``f(r)``, ``f(-r)`` and ``Res_x(f, x^n f(r^2/x))`` (``n = deg_x f``) in ``QQ[t]``, in python-flint:
    ``f = sum c_ij x^i t^j`` gives ``x^n f(r^2/x) = sum c_ij r^(2i) x^(n-i) t^j``."""
    n, r = f.degree(X), exact.fq(radius)
    ring = flint.fmpq_mpoly_ctx.get(("x", "t"))
    terms = {(i, j): exact.fq(c) for (i, j), c in sympy.Poly(f, X, t).terms()}
    flint_f = ring.from_dict(terms)
    star = ring.from_dict({(n - i, j): c * r ** (2 * i) for (i, j), c in terms.items()})
    circle = flint_f.resultant(star, "x")
    at_plus, at_minus = ({j: 0 for _, j in terms} for _ in range(2))
    for (i, j), c in terms.items():
        at_plus[j] += c * r ** i
        at_minus[j] += c * (-r) ** i
    return [sympy.Poly.from_dict({(j,): sympy.Rational(int(c.p), int(c.q)) for j, c in e.items() if c != 0} or {(0,): 0},
                                 t, domain=sympy.QQ)
            for e in (at_plus, at_minus, {j: c for (_, j), c in circle.to_dict().items()})]


@verified_once
def verify(scheme: SchemeEntry, certificate: dict, radius: sympy.Rational | None = None) -> list:
    """Return the derived set: a list of ``("open", lower, upper)`` and ``("point", value)``.

    ``radius`` bounds the eigenvalues beyond ``1, ..., 1/a^j``: ``1/a^j`` (Step 4 as applied) unless
    given (e.g. ``1/a^k``, Step 4 as printed)."""
    a, level = scheme.arity, int(certificate["level"])
    t = sympy.Symbol(scheme.parameter)
    radius = sympy.Rational(1, a**level) if radius is None else sympy.Rational(radius)
    require(exact.q(certificate["radius"]) == radius, f"radius is not {radius}")
    generic, special = analyse(scheme)
    require(certificate["k_generic"] == generic.k, "k_generic differs")
    require({exact.q(e["value"]): e["k"] for e in certificate["special"]} == {v: e.k for v, e in special.items()},
            "special values differ")
    charpolys = []
    for entries, entry in zip(local_matrices(scheme, certificate), certificate["matrices"]):
        chi = exact.poly(entry["charpoly"])
        verify_charpoly(entries, chi)
        charpolys.append(chi)
    divisor = sympy.Poly(leading(a, level), X, t, domain=sympy.QQ)
    divisible = all(chi.rem(divisor).is_zero for chi in charpolys)
    generic_case = level <= generic.k and divisible
    require(certificate["generic"] == generic_case, "generic flag is wrong")
    if not generic_case:
        return _points(scheme, certificate, charpolys, t, special, generic.k)
    candidate_polys = []
    empty = False
    require(len(certificate["crossings"]) == len(charpolys), "one crossing list per matrix")
    for chi, listed in zip(charpolys, certificate["crossings"]):
        quotient = chi.quo(divisor)
        factors = [exact.poly(c["factor"]) for c in listed]
        product = sympy.prod([f.as_expr() for f in factors])
        require(sympy.expand(product - sympy.Poly(quotient.as_expr(), X, t).sqf_part().monic().as_expr()) == 0
                if factors else quotient.degree(X) == 0,
                "the listed factors are not the distinct factors of the quotient")
        for f, c in zip(factors, listed):
            polys = crossing_polys(sympy.Poly(f.as_expr(), X, t, domain=sympy.QQ), radius, t)
            require(polys == [exact.poly(c[k]) for k in ("plus", "minus", "circle")],
                    f"crossing polynomials of {f.as_expr()} differ")
            empty = empty or any(p.is_zero for p in polys)
            candidate_polys += [p for p in polys if not p.is_zero and p.degree() > 0]
    require(empty == (certificate["empty_reason"] is not None), "empty_reason is wrong")
    if empty:
        return []
    candidates = exact.crossing_candidates(certificate["candidates"], candidate_polys)
    cells = certificate["cells"]
    require(len(cells) == len(candidates) + 1, "one cell between each two candidates")
    quotients = [chi.quo(divisor) for chi in charpolys]
    result = []
    for index, cell in enumerate(cells):
        lower = candidates[index - 1] if index > 0 else None
        upper = candidates[index] if index < len(candidates) else None
        require(cell["lower"] == (index - 1 if index > 0 else None) and
                cell["upper"] == (index if upper is not None else None), "cells out of order")
        sample = exact.q(cell["sample"])
        sf = exact.fq(sample)
        require((lower is None or lower.hi < sf) and (upper is None or sf < upper.lo),
                f"sample {sample} is not inside its cell")
        holds = all(roots_inside(_flint_at(qt, t, sample), exact.fq(radius)) for qt in quotients)
        require(holds == cell["holds"], f"decision at sample {sample} differs")
        if holds:
            result.append(("open", lower, upper))
    return result


def _points(scheme: SchemeEntry, certificate: dict, charpolys: list[sympy.Poly], t: sympy.Symbol,
            special: dict, k_generic: int) -> list:
    a, level = scheme.arity, int(certificate["level"])
    if level > k_generic:
        values = sorted(v for v, e in special.items() if e.k >= level)
    else:
        common = sympy.Integer(0)
        for chi in charpolys:
            for i in range(level + 1):
                common = sympy.gcd(common, chi.as_expr().subs(X, sympy.Rational(1, a**i)))
        values = sorted(set(sympy.Poly(common, t).real_roots())) if common.free_symbols else []
    listed = [exact.q(p["value"]) for p in certificate["points"]]
    require(listed == values, f"isolated points {listed} differ from {values}")
    result = []
    for value, point in zip(values, certificate["points"]):
        holds = decide_at(charpolys, t, value, a, level)
        require(holds == point["holds"], f"decision at {value} differs")
        if holds:
            result.append(("point", value))
    return result


def _endpoint(value: Algebraic | None, sign: int) -> sympy.Expr:
    return sign * sympy.oo if value is None else value.sympy()


def describe(components: list) -> sympy.Expr:
    """The derived set as an exact sympy set (open intervals and points)."""
    pieces = []
    for c in components:
        if c[0] == "open":
            pieces.append(sympy.Interval.open(_endpoint(c[1], -1), _endpoint(c[2], 1)))
        else:
            pieces.append(sympy.FiniteSet(c[1]))
    return sympy.Union(*pieces) if pieces else sympy.EmptySet


def _split_top(text: str) -> list[str]:
    """Split at the commas outside parentheses."""
    parts, depth, start = [], 0, 0
    for i, ch in enumerate(text):
        depth += (ch == "(") - (ch == ")")
        if ch == "," and depth == 0:
            parts.append(text[start:i])
            start = i + 1
    return parts + [text[start:]]


def parse_set(text: str, where: str) -> list[tuple]:
    """``{}``, or components ``(lo, hi)`` / ``[lo, hi]`` joined by `` U ``; ends may be ``-oo``, ``oo``."""
    if text.strip() == "{}":
        return []
    components = []
    for part in text.split(" U "):
        part = part.strip()
        inner = _split_top(part[1:-1]) if len(part) > 2 else []
        if part[:1] not in "([" or part[-1:] not in ")]" or len(inner) != 2:
            raise TranscriptionError(f"{where}: cannot parse set component {part!r}")
        lo, hi = (p.strip() for p in inner)
        components.append((part[0] == "[", None if lo == "-oo" else parse_constant(lo, where),
                           None if hi == "oo" else parse_constant(hi, where), part[-1] == "]"))
    return components


def same_set(published: list[tuple], derived: list) -> bool:
    if len(published) != len(derived):
        return False
    for (closed_lo, lo, hi, closed_hi), d in zip(published, derived):
        if d[0] != "open" or closed_lo or closed_hi:
            return False
        for node, number in ((lo, d[1]), (hi, d[2])):
            if (node is None) != (number is None) or (node is not None and not equals_algebraic(node, number)):
                return False
    return True


@kind("criterion")
def compare(claim: Claim, scheme: SchemeEntry, certificate: dict) -> Outcome:
    derived = verify(scheme, certificate)
    where = f"{claim.id}: published.set"
    published = parse_set(str(claim.published["set"]), where)
    equal = same_set(published, derived)
    derived_set = describe(derived)
    level = certificate["level"]
    cells = len(certificate["cells"])
    note = Note("criterion", {"equal": equal, "level": level, "cells": cells, "set": derived_set,
                              "candidates": len(certificate["candidates"]) if certificate["generic"] else None,
                              "points": len(certificate["points"]) if not certificate["generic"] else None})
    outcome = decide(claim, equal, claim.published["set"], derived_set, note, note)
    return Outcome(outcome.verdict, str(claim.published["set"]), structured(derived_set, scheme.parameter),
                   set_tex(published), tex(derived_set), outcome.note)


def set_tex(components: list[tuple]) -> str:
    from ..expr import to_sympy

    if not components:
        return r"\emptyset"
    parts = []
    for closed_lo, lo, hi, closed_hi in components:
        low = r"-\infty" if lo is None else sympy.latex(to_sympy(lo))
        high = r"\infty" if hi is None else sympy.latex(to_sympy(hi))
        parts.append(("[" if closed_lo else "(") + f"{low}, {high}" + ("]" if closed_hi else ")"))
    return r" \cup ".join(parts)


@kind("special_criterion")
def compare_special(claim: Claim, scheme: SchemeEntry, certificate: dict) -> Outcome:
    """The highest level at which Step 4 holds at a special parameter value."""
    generic, special = analyse(scheme)
    listed = {exact.q(e["value"]): e for e in certificate["special"]}
    require(set(listed) == set(special), "special values differ")
    matrices = rebuild(scheme)
    highest = {}
    for value, entry in listed.items():
        require(entry["k"] == special[value].k, f"k at {value} differs")
        charpolys = [at(entries, value).charpoly() for entries in matrices]
        levels = [decide_flint(charpolys, scheme.arity, level) for level in range(entry["k"] + 1)]
        require([e["level"] for e in entry["levels"]] == list(range(entry["k"] + 1)),
                f"the levels at {value} are not 0..{entry['k']}")
        require(levels == [e["holds"] for e in entry["levels"]], f"decisions at {value} differ")
        highest[value] = next((i - 1 for i, h in enumerate(levels) if not h), len(levels) - 1)
    value = published_rational(claim, "at")
    published = [value, sympy.Integer(claim.published["level"])]
    derived = [value, sympy.Integer(highest.get(value, -2))]
    return decide(claim, value in highest and published == derived, published, derived,
                  "Step 4 decided exactly at the special value, level by level (the value and the highest level).",
                  f"Step 4 at {scheme.parameter} = {value} holds up to level {highest.get(value)}."
                  if value in highest else f"{value} is not a special value.")
