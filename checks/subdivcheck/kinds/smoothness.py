"""Continuity statements decided by the exact smoothness criterion (docs/DESIGN.md, "The exact smoothness
criterion"; issue #5), re-verified from the mask.

``S`` is ``C^k`` at ``t`` when the JSR of the transition matrices of ``q_k = a^k m / sigma_a^{k+1}`` is
``< 1``; it is not when ``q_k`` is no Laurent polynomial or the JSR is ``>= 1``, provided the basic
limit function has stable shifts (for ``k = 0`` always; for ``k >= 1`` certified here for interpolatory
masks, where ``phi(n) = delta_n`` makes the shifts independent, and for B-spline symbols). Certified:
- *pieces*: closed rational intervals with a polytope norm in which every ``T_e(t)`` contracts;
- *refuted cells*: open cells between the real roots of the crossing polynomials of a product
  ``T_w`` where ``rho(T_w) >= 1`` (the cell ends are where ``rho(T_w)`` reaches 1: sharp boundaries);
- Hoelder exponents ``-log_a JSR(m / sigma^n)`` at the special values, as intervals.
- *parametric segments* (``parametric``): ``C^k`` on ``[c, b)`` up to an end ``b`` where the JSR reaches 1.
The exact sets (``truth``, issue #12): ``holds``, the union of the pieces (closed), extended by the
segments to their ends (open); ``fails``, the
union of the refuted cells, closed at finite ends (``rho(T_w)`` is continuous, so it is ``>= 1`` at an
end too; only where the criterion is necessary, i.e. with stable shifts); ``undecided``, the rest.
Verdict on a published set: ``refuted`` where it meets a refuted cell (with a rational witness),
``confirmed`` where it lies in ``holds``, else ``open``.
"""
from __future__ import annotations

import json
from fractions import Fraction

import flint
import sympy

from .. import exact, parametric, perturbation
from ..parametric import simplest_between
from ..difference import (Difference, bernstein, difference, divide, mask_polys, not_stable, outside_count, require,
                          scaled, verify_piece, word_product)
from ..exact import Algebraic, CertificateError, fq
from ..expr import Node, ParseError, rational, to_sympy
from ..local import at_parameter, identical_charpoly
from ..outcome import Outcome, equals_algebraic, show
from ..polytope import verify_polytope_norm
from ..transcription import Claim, SchemeEntry
from ..values import end, integer_text
from . import kind, verified_once
from .criterion import parse_set, set_tex

Bivariate = tuple[flint.fmpq_poly, ...]  # chi(x, t) as its coefficients of x^0, x^1, ... in QQ[t]


def _fmpq(value: object) -> flint.fmpq:
    try:
        r = rational(value) if isinstance(value, str) else Fraction(value)
    except (TypeError, ValueError, ParseError) as error:
        raise CertificateError(f"malformed rational {value!r}: {error}") from None
    return flint.fmpq(r.numerator, r.denominator)


def _univariate(coeffs: object, where: str) -> flint.fmpq_poly:
    require(isinstance(coeffs, list), f"malformed polynomial {where}")
    return flint.fmpq_poly([_fmpq(c) for c in coeffs])


def bivariate(data: dict, t: sympy.Symbol) -> Bivariate:
    """Decode ``{"vars": ["x", t], "coeffs": [[c_ij]]}`` (``c_ij`` the coefficient of ``x^i t^j``)."""
    require(isinstance(data, dict) and data.get("vars") == ["x", t.name] and isinstance(data.get("coeffs"), list),
            f"malformed polynomial in x, {t}: {data!r}")
    result = [_univariate(row, f"in x, {t}") for row in data["coeffs"]]
    while result and result[-1] == 0:
        result.pop()
    return tuple(result)


def univariate(data: dict, t: sympy.Symbol) -> flint.fmpq_poly:
    """Decode ``{"vars": [t], "coeffs": [...]}``."""
    require(isinstance(data, dict) and data.get("vars") == [t.name], f"malformed polynomial in {t}: {data!r}")
    return _univariate(data.get("coeffs"), f"in {t}")


def _times(a: Bivariate, b: Bivariate) -> Bivariate:
    """The product of two polynomials in ``x`` over QQ[t]."""
    if not a or not b:
        return ()
    result = [flint.fmpq_poly([])] * (len(a) + len(b) - 1)
    for i, f in enumerate(a):
        for j, g in enumerate(b):
            result[i + j] = result[i + j] + f * g
    return tuple(result)


def verify_charpoly(d: Difference, word: list[int], chi: Bivariate, t: sympy.Symbol) -> None:
    """``chi(x, t) = det(x I - T_w(t))`` (``local.identical_charpoly``; ``t``-degree at most
    ``n |w| deg``)."""
    identical_charpoly(chi, d.size, d.size * len(word) * max(d.degree, 0), lambda v: word_product(d, word, v),
                       f"characteristic polynomial of T_{word} differs", t)


def _resultant_check(f: Bivariate, circle: flint.fmpq_poly, t: sympy.Symbol) -> None:
    """``circle(t) = Res_x(f, x^n f(1/x))``, checked at ``2 n D + 1`` points where ``f(0; t) != 0``."""
    n = (len(f) - 1)
    degree = max((c.degree() for c in f), default=0)
    needed, k = 2 * n * max(degree, 0) + 1, 0
    while needed:
        specialised = at_parameter(f, flint.fmpq(k))
        constant = specialised.coeffs()[0] if specialised.coeffs() else flint.fmpq(0)
        if constant != 0:
            reverse = flint.fmpq_poly(list(reversed(specialised.coeffs())))
            value = specialised.resultant(reverse)
            require(value == circle(flint.fmpq(k)), f"circle resultant differs at {t} = {k}")
            needed -= 1
        k += 1


_REFUTATIONS: dict[tuple, tuple[Bivariate, list[tuple]]] = {}


def verify_refutation(d: Difference, entry: dict, t: sympy.Symbol) -> tuple[Bivariate, list[tuple]]:
    """``det(x I - T_w)`` and the refuted open cells ``(lower, upper)`` (``Algebraic``, ``None`` for
    infinite) of one product. A refutation met again with the same transition matrices (a certificate
    that embeds another's) is not redone."""
    key = (d.key, t.name, json.dumps(entry, sort_keys=True))
    if key not in _REFUTATIONS:
        _REFUTATIONS[key] = _verify_refutation(d, entry, t)
    return _REFUTATIONS[key]


def _verify_refutation(d: Difference, entry: dict, t: sympy.Symbol) -> tuple[Bivariate, list[tuple]]:
    word = entry["word"]
    require(isinstance(word, list) and word, "a refutation needs a non-empty word")
    chi = bivariate(entry["charpoly"], t)
    verify_charpoly(d, word, chi, t)
    factors = [(bivariate(f["factor"], t), int(f["multiplicity"])) for f in entry["factors"]]
    product: Bivariate = (flint.fmpq_poly([1]),)
    for f, e in factors:
        require((len(f) - 1) >= 1 and f[-1] == 1 and e >= 1, "factors must be monic in x")
        for _ in range(e):
            product = _times(product, f)
    require(product == chi, f"the factors of det(xI - T_{word}) do not multiply back")
    crossing_polys, everywhere = [], False
    require(len(entry["crossings"]) == len(factors), "one set of crossing polynomials per factor")
    for (f, _), c in zip(factors, entry["crossings"]):
        plus, minus, circle = (univariate(c[k], t) for k in ("plus", "minus", "circle"))
        require(plus == sum(f, flint.fmpq_poly([])), "f(1) differs")
        require(minus == sum((g if i % 2 == 0 else -g for i, g in enumerate(f)), flint.fmpq_poly([])),
                "f(-1) differs")
        if f[0] == 0 and (len(f) - 1) == 1:
            require(circle == 1, "Res(x, 1) is 1")
        else:
            _resultant_check(f, circle, t)
        for p in (plus, minus, circle):
            everywhere = everywhere or p == 0
            if p.degree() > 0:
                crossing_polys.append(p)
    require(entry["everywhere"] == everywhere, "the flag 'everywhere' is wrong")
    candidates = exact.crossing_candidates(entry["candidates"], crossing_polys)
    cells = entry["cells"]
    require(len(cells) == len(candidates) + 1, "one cell between each two candidates")
    refuted = []
    for index, cell in enumerate(cells):
        lower = candidates[index - 1] if index > 0 else None
        upper = candidates[index] if index < len(candidates) else None
        sample = _fmpq(cell["sample"])
        require((lower is None or lower.hi < sample) and (upper is None or sample < upper.lo),
                f"sample {sample} is not inside its cell")
        at_sample = at_parameter(chi, sample)
        holds = everywhere or not_stable(at_sample)
        require(holds == cell["refuted"], f"decision at sample {sample} differs")
        if holds and not everywhere:
            require(cell["outside"] == outside_count(at_sample),
                    f"count of roots outside the unit circle at {sample} differs")
        if holds:
            refuted.append((lower, upper))
    return chi, refuted


def stable_shifts(scheme: SchemeEntry) -> str | None:
    """Why the basic limit function has stable shifts (interpolatory mask or B-spline symbol)."""
    a = scheme.arity
    mask = mask_polys(scheme)
    if 0 in mask and all(n % a != 0 or c == (1 if n == 0 else 0) for n, c in mask.items()):
        return "the mask is interpolatory, so phi(n) = delta_n and its shifts are independent"
    for power in range(1, len(scheme.mask) + 1):
        quotient, exact_division = divide(mask, a, power)
        if not exact_division:
            break
        if len(quotient) == 1 and all(c.degree() <= 0 for c in quotient.values()):
            return "the symbol is a B-spline symbol c z^s sigma_a^N (Curry-Schoenberg: stable shifts)"
    return None


class Number:
    """An exact real (a sympy number or an ``Algebraic``) with shrinking rational enclosures; the
    published node, when there is one, decides equality with an algebraic number exactly."""

    def __init__(self, value: sympy.Expr | Algebraic, node: Node | None = None):
        self.value, self.node = value, node

    def enclosure(self, digits: int) -> tuple[Fraction, Fraction]:
        if isinstance(self.value, Algebraic):
            lo, hi = self.value.enclosure(digits)
            return _frac(lo), _frac(hi)
        if self.value.is_Rational:
            r = Fraction(int(self.value.p), int(self.value.q))
            return r, r
        approx = sympy.Rational(str(sympy.N(self.value, digits + 10)))
        err = sympy.Rational(1, 10 ** (digits + 5))
        return Fraction(str(approx - err)), Fraction(str(approx + err))


def _frac(v: flint.fmpq) -> Fraction:
    return Fraction(int(v.p), int(v.q))


def less(a: Number, b: Number) -> bool:
    """``a < b``, exactly (equality of an algebraic number and a closed form by minimal polynomials,
    tried only where the rational enclosures do not already separate them)."""
    (alo, ahi), (blo, bhi) = a.enclosure(10), b.enclosure(10)
    if ahi < blo or bhi < alo:
        return ahi < blo
    for first, second in ((a, b), (b, a)):
        if isinstance(first.value, Algebraic) and second.node is not None \
                and equals_algebraic(second.node, first.value):
            return False
    if isinstance(a.value, Algebraic) and isinstance(b.value, Algebraic) and exact.equal(a.value, b.value):
        return False
    if not isinstance(a.value, Algebraic) and not isinstance(b.value, Algebraic) \
            and sympy.simplify(a.value - b.value) == 0:
        return False
    for digits in (10, 30, 80, 200):
        (alo, ahi), (blo, bhi) = a.enclosure(digits), b.enclosure(digits)
        if ahi < blo:
            return True
        if bhi < alo or alo == ahi == blo == bhi:
            return False
    raise CertificateError("cannot separate two numbers that are not provably equal")


def meets(lower: list[Number | None], upper: list[Number | None]) -> bool:
    """Whether the open intervals ``(lower_i, upper_i)`` intersect (``None``: infinite end)."""
    return all(lo is None or hi is None or less(lo, hi) for lo in lower for hi in upper)


def witness(lower: list[Number | None], upper: list[Number | None]) -> Fraction:
    """A simple rational strictly inside every ``(lower_i, upper_i)`` (they are known to meet)."""
    for digits in (10, 30, 80):
        lows = [n.enclosure(digits)[1] for n in lower if n is not None]
        highs = [n.enclosure(digits)[0] for n in upper if n is not None]
        lo = max(lows) if lows else min(highs) - 2
        hi = min(highs) if highs else lo + 2
        if lo < hi:
            return simplest_between(lo, hi)
    raise CertificateError("empty intersection")


def published_end(node: Node | None) -> Number | None:
    return None if node is None else Number(to_sympy(node), node)


def cell_end(value: Algebraic | None) -> Number | None:
    return None if value is None else Number(value)


def _log(value: flint.fmpq, arity: int) -> flint.arb:
    return -flint.arb(value).log() / flint.arb(arity).log()


def holder_bounds(scheme: SchemeEntry, entry: dict) -> tuple[flint.arb, flint.arb, bool]:
    """``-log_a JSR(m / sigma^n)`` at ``entry["value"]`` (``n = entry["power"]``) as a certified interval
    ``(low, high)``, and whether the JSR is attained (``high == low`` then)."""
    value = exact.q(entry["value"])
    power = int(entry["power"])
    d = difference(scheme, power - 1, value=value, scale=False)
    require(d is not None, f"sigma^{power} does not divide the symbol at {value}")
    t = sympy.Symbol(scheme.parameter)
    word = entry["word"]
    chi = bivariate(entry["charpoly"], t)
    verify_charpoly(d, word, chi, t)
    radius = fq(exact.q(entry["radius"]))
    require(radius > 0 and not exact.roots_inside(at_parameter(chi, 0), radius),
            f"rho(T_w) >= {radius} does not hold")
    scale = fq(exact.q(entry["scale"]))
    require(scale > 0, "the scale must be positive")
    lo, hi, gamma = verify_piece(scaled(d, scale), entry["piece"])
    require(lo == hi == 0, "the Hoelder polytope is a single point")
    upper_jsr = gamma * scale
    flint.ctx.prec = 128
    return _log(upper_jsr, scheme.arity), _log(radius, scheme.arity) / len(word), upper_jsr ** len(word) == radius


def holder_text(low: flint.arb, high: flint.arb, attained: bool) -> str:
    if attained:
        return f"exactly {low.mid().str(6, radius=False)} (the JSR is attained)"
    return f"in [{floor4(low)}, {ceil4(high)}]"


def multiplicity(mask: dict[int, flint.fmpq_poly], arity: int) -> int:
    """The largest ``n`` with ``sigma_a^n | m(z)`` identically."""
    n = 0
    while n < len(mask) and divide(mask, arity, n + 1)[1]:
        n += 1
    return n


def verify_holder(scheme: SchemeEntry, entry: dict) -> tuple[sympy.Rational, str]:
    """The Hoelder exponent at a special value of the family, as text."""
    value = exact.q(entry["value"])
    mask = mask_polys(scheme)
    at = {n: flint.fmpq_poly([c(fq(value))]) for n, c in mask.items()}
    require(multiplicity({n: c for n, c in at.items() if c != 0}, scheme.arity) == int(entry["power"])
            > multiplicity(mask, scheme.arity), f"{value} is not a special value with n = {entry['power']}")
    return value, f"{show(value)}: {holder_text(*holder_bounds(scheme, entry))}"


def floor4(x: flint.arb) -> str:
    """A decimal with four digits below ``x`` (rigorous)."""
    return f"{int((x.lower() * 10**4).floor().unique_fmpz()) / 10**4:.4f}"


def ceil4(x: flint.arb) -> str:
    """A decimal with four digits above ``x`` (rigorous)."""
    return f"{int((x.upper() * 10**4).ceil().unique_fmpz()) / 10**4:.4f}"


@verified_once
def verify(scheme: SchemeEntry, certificate: dict) -> dict:
    """Re-verify everything; returns the certified facts."""
    level = int(certificate["level"])
    t = sympy.Symbol(scheme.parameter)
    d = difference(scheme, level)
    require(certificate["divisible"] == (d is not None), "the divisibility of the symbol by sigma^(k+1) differs")
    facts: dict = {"level": level, "difference": d, "pieces": [], "refuted": [], "words": [], "ends": [],
                   "holder": [verify_holder(scheme, h) for h in certificate["holder"]]}
    if d is None:
        return facts
    q = certificate["difference"]["q"]
    require(isinstance(q, dict) and q.get("vars") == ["z", t.name] and isinstance(q.get("low"), int)
            and isinstance(q.get("coeffs"), list), f"malformed Laurent polynomial q_k: {q!r}")
    claimed = {q["low"] + i: c for i, c in enumerate(_univariate(row, "q_k") for row in q["coeffs"]) if c != 0}
    require(claimed == d.q and list(certificate["difference"]["index"]) == list(d.index),
            "the difference scheme q_k or its index range differs")
    for entry in certificate["refutations"]:
        chi, cells = verify_refutation(d, entry, t)
        facts["refuted"] += [(lo, hi, entry["word"], chi) for lo, hi in cells]
    facts["pieces"] = sorted((verify_piece(d, p) for p in certificate["pieces"]), key=lambda p: (p[0], p[1]))
    claimed_union = [tuple(Fraction(str(exact.q(x))) for x in pair)
                     for pair in certificate["certified"]]
    require(claimed_union == merged(facts["pieces"]),
            "the certified union differs from the union of the verified pieces (a piece is missing or altered)")
    facts["ends"] = [parametric.verify_segment(d, entry, scheme.parameter, f"parametric end {i}")
                     for i, entry in enumerate(certificate.get("ends", []))]
    facts["ends"] += [perturbation.verify(d, entry, facts["refuted"], f"perturbation segment {i}")
                      for i, entry in enumerate(certificate.get("perturbations", []))]
    end_pieces = [verify_end_piece(d, facts, entry, f"end piece {i}")
                  for i, entry in enumerate(certificate.get("end_pieces", []))]
    facts["ends"] += end_pieces
    facts["end_pieces"] = len(end_pieces)
    for i, entry in enumerate(certificate.get("open_ends", [])):
        verify_open_end(facts, entry, f"open end {i}")
    return facts


def _refuted_end(facts: dict, b: Algebraic, side: str, where: str) -> None:
    """``b`` is an end of a refuted cell, on its side: the lower end of a cell above the certified set
    (``hi``), the upper end of a cell below it (``lo``)."""
    ends = [cell[0 if side == "hi" else 1] for cell in facts["refuted"]]
    require(any(e is not None and exact.equal(b, e) for e in ends),
            f"{where}: b is not the {'lower' if side == 'hi' else 'upper'} end of a refuted cell")


def verify_open_end(facts: dict, entry: dict, where: str) -> None:
    """An end left open (``open_ends``: ``b``, ``side``, ``reason``, shown by the report) is an end of a
    refuted cell, on its side."""
    require(entry.get("side") in ("lo", "hi") and isinstance(entry.get("reason"), str) and entry["reason"],
            f"{where}: side must be lo or hi and the reason a non-empty text")
    _refuted_end(facts, exact.algebraic(entry["b"]), entry["side"], where)


def verify_end_piece(d: Difference, facts: dict, entry: dict, where: str) -> parametric.Closed:
    """A closed-end piece (checks/FORMAT.md, "Closed-end pieces"): a fixed polytope ``P`` with
    ``||T_e(b)||_P <= 1`` at the rational end ``b`` of a refuted cell and ``< 1`` at the other Bernstein
    coefficients of ``T_e`` on the segment between ``c`` and ``b``. ``T_e(t)`` is a convex combination of
    them whose weight on ``T_e(b)`` is below 1 for ``t != b``, so ``||T_e(t)||_P < 1`` and the JSR is
    below 1 on ``[c, b)`` (``"hi"``) or ``(b, c]`` (``"lo"``); ``b`` itself stays refuted."""
    try:
        c, side = fq(exact.q(entry["c"])), str(entry["side"])
        vertices, bases, gamma, gamma_b = entry["vertices"], entry["bases"], entry["gamma"], entry["gamma_b"]
    except (KeyError, TypeError, ValueError) as error:
        raise CertificateError(f"{where}: malformed end piece ({error})") from None
    b = exact.algebraic(entry.get("b"))
    require(b.rational is not None, f"{where}: the end b must be rational (the matrices at b are checked exactly)")
    require(side in ("lo", "hi") and (c < b.rational if side == "hi" else b.rational < c),
            f"{where}: c does not lie on the stated side of b")
    _refuted_end(facts, b, side, where)
    lo, hi = (c, b.rational) if side == "hi" else (b.rational, c)
    matrices = [bernstein(d, e, lo, hi) for e in range(d.arity)]
    at_b = len(matrices[0]) - 1 if side == "hi" else 0  # the index of T_e(b) among the coefficients
    require(isinstance(bases, list) and len(bases) == d.arity and all(
        isinstance(per_e, list) and len(per_e) == len(m) >= 2 for per_e, m in zip(bases, matrices)),
        f"{where}: one basis list per Bernstein coefficient of every T_e (b's included)")

    def without_b(items: list) -> list:
        return [x for k, x in enumerate(items) if k != at_b]

    verify_polytope_norm([[m[at_b]] for m in matrices], vertices, [[per_e[at_b]] for per_e in bases], gamma_b,
                         f"{where} at b = {b.rational}", reach_one=True)
    verify_polytope_norm([without_b(m) for m in matrices], vertices, [without_b(per_e) for per_e in bases], gamma,
                         f"{where} on [{lo}, {hi}] without b")
    return parametric.Closed(c, b, side, (), len(vertices))


def holds_intervals(facts: dict, parts: list[tuple[Fraction, Fraction]]) -> list[tuple[End, End]]:
    """The certified parts, closed, each extended by the parametric segments that start inside it to
    their end ``b``, open there (``parametric``: ``C^k`` on ``[c, b)``)."""
    result = []
    used = 0
    for a, b in parts:
        lo, hi = (a, True), (b, True)
        for segment in facts.get("ends", []):
            c = _frac(segment.c)
            if a <= c <= b:
                used += 1
                if segment.side == "hi":
                    lo, hi = lo, (segment.b, False)
                else:
                    lo, hi = (segment.b, False), hi
        result.append((lo, hi))
    require(used == len(facts.get("ends", [])), "a parametric segment does not start inside a certified piece")
    return result


def merged(pieces: list[tuple]) -> list[tuple[Fraction, Fraction]]:
    result: list[list[Fraction]] = []
    for lo, hi, _ in pieces:
        lo, hi = _frac(lo), _frac(hi)
        if result and lo <= result[-1][1]:
            result[-1][1] = max(result[-1][1], hi)
        else:
            result.append([lo, hi])
    return [(a, b) for a, b in result]


def refutations_in(facts: dict, name: str, lo: Number | None, hi: Number | None) -> list[str]:
    """Certified counterexamples inside the published component ``(lo, hi)``."""
    k = facts["level"]
    if facts["difference"] is None:
        w = witness([lo], [hi])
        return [f"at {name} = {w} sigma_a^{k + 1} does not divide m(z), so q_{k} is no Laurent polynomial"]
    found = []
    for cell_lo, cell_hi, word, chi in facts["refuted"]:
        a, b = cell_end(cell_lo), cell_end(cell_hi)
        if not meets([lo, a], [hi, b]):
            continue
        w = witness([lo, a], [hi, b])
        at = at_parameter(chi, w)
        require(not_stable(at), f"rho(T_w) >= 1 fails at the witness {w}")
        outside = outside_count(at)
        count = f"{outside} eigenvalue(s)" if outside is not None else "an eigenvalue"
        found.append(f"at {name} = {w} the product T_{''.join(map(str, word))} has {count} of modulus > 1, so "
                     f"JSR > 1; rho(T_w) >= 1 on the whole cell {_cell_text(cell_lo, cell_hi, name)}, whose "
                     f"{'finite end is' if cell_lo is None or cell_hi is None else 'ends are'} where rho(T_w) reaches 1")
    return found


def inside(holds: list[tuple[End, End]], component: tuple) -> bool:
    """Whether the published component ``(closed_lo, lo, hi, closed_hi)`` lies in one interval of ``holds``."""
    closed_lo, lo_node, hi_node, closed_hi = component
    lo, hi = published_end(lo_node), published_end(hi_node)
    if lo is None or hi is None:
        return False
    for (a, a_closed), (b, b_closed) in holds:
        if a is None or b is None:
            continue
        left, right = _number(a), _number(b)
        lo_ok = less(left, lo) or (not less(lo, left) and (a_closed or not closed_lo))
        hi_ok = less(hi, right) or (not less(right, hi) and (b_closed or not closed_hi))
        if lo_ok and hi_ok:
            return True
    return False


@kind("continuity")
def compare(claim: Claim, scheme: SchemeEntry, certificate: dict) -> Outcome:
    facts = verify(scheme, certificate)
    k, name = facts["level"], scheme.parameter
    published = parse_set(str(claim.published["set"]), f"{claim.id}: published.set")
    stability = stable_shifts(scheme) if k >= 1 else "for C^0 none is needed (Dyn 1992)"
    parts = merged(facts["pieces"])
    derived = derived_text(facts, parts, name)
    refutations, full = [], bool(published)
    holds = holds_intervals(facts, parts) if facts["difference"] is not None else []
    for component in published:
        lo, hi = published_end(component[1]), published_end(component[2])
        refutations += refutations_in(facts, name, lo, hi)
        full = full and inside(holds, component)
    certified = holds_text(facts, parts, name) or "nothing"
    if refutations and (k == 0 or stability is not None):
        verdict = "refuted"
        note = (f"C^{k} fails: " + "; ".join(refutations) + f" (necessity of the criterion: {stability}). "
                f"C^{k} is certified (JSR < 1) on {certified}. Corrected range: {derived}.")
    elif refutations:
        verdict = "open"
        note = ("The exact criterion fails inside the published set (" + "; ".join(refutations) + "), but "
                "stable shifts of the basic limit function are not certified for this mask.")
    else:
        verdict = "confirmed" if full else "open"
        fixed = facts.get("end_pieces", 0)
        segments = len(facts["ends"]) - fixed
        pieces = f", {fixed} closed-end piece{'s' if fixed != 1 else ''}" if fixed else ""
        note = (f"JSR < 1 certified on {certified} ({len(facts['pieces'])} polytope pieces, {segments} parametric "
                f"end segment{'s' if segments != 1 else ''}{pieces}); nothing in the published set is refuted. "
                f"Derived: {derived}.")
        if verdict == "open":
            note += (" The published set is not inside the certified set: the slivers between the certified "
                     "and the refuted sets are undecided (the certificate gives the reason for each undecided end).")
    holder = "; ".join(text for _, text in facts["holder"])
    if holder:
        note += f" Hoelder exponent -log_{scheme.arity} JSR(m/sigma^n) at {name} = {holder}."
    return Outcome(verdict, str(claim.published["set"]), derived, set_tex(published), None, note,
                   {"truth": truth(facts, parts, name, k == 0 or stability is not None)})


End = tuple  # (value: Fraction | Algebraic | None, closed: bool); None is -oo at a lower, oo at an upper end


def _number(value: Fraction | Algebraic) -> Number:
    return Number(sympy.Rational(value.numerator, value.denominator)) if isinstance(value, Fraction) else Number(value)


def failing_cells(facts: dict, necessary: bool) -> list[tuple[Algebraic | None, Algebraic | None]]:
    """The refuted cells of the level where its criterion is known to be necessary, else none."""
    return [(lo, hi) for lo, hi, _, _ in facts["refuted"]] if necessary and facts["difference"] is not None else []


def truth(facts: dict, parts: list[tuple[Fraction, Fraction]], name: str, necessary: bool,
          below: list[tuple[Algebraic | None, Algebraic | None]] = ()) -> dict:
    """The exact sets of the level: ``holds`` (the pieces), ``fails`` (the refuted cells, closed at finite
    ends; none where the criterion is not known to be necessary; plus the cells ``below`` that fail at a
    lower level, since C^k is contained in C^(k-1)) and ``undecided`` (the complement), each a sorted
    list of disjoint intervals."""
    k = facts["level"]
    holds = holds_intervals(facts, parts)
    if facts["difference"] is None:
        fails = [((None, False), (None, False))] if necessary else []
        holds = []
    else:
        cells = refuted_union(failing_cells(facts, necessary) + list(below))
        fails = [((lo, lo is not None), (hi, hi is not None)) for lo, hi in cells]
    known = sorted(holds + fails, key=lambda i: Fraction(-10**30) if i[0][0] is None else
                   (i[0][0] if isinstance(i[0][0], Fraction) else _frac(i[0][0].lo)))
    undecided, previous = [], (None, True)  # the upper end of the last known interval
    for lo, hi in known:
        if previous[0] is None and not previous[1]:
            raise CertificateError("a certified interval follows one that is unbounded above")
        if lo[0] is None:
            require(previous == (None, True), "two certified intervals unbounded below")
        elif previous[0] is None:
            undecided.append(((None, False), (lo[0], not lo[1])))
        else:
            a, b = _number(previous[0]), _number(lo[0])
            require(less(a, b) or (not less(b, a) and not (previous[1] and lo[1])),
                    f"C^{k} is certified to hold and to fail at the same parameter values")
            if less(a, b):
                undecided.append(((previous[0], not previous[1]), (lo[0], not lo[1])))
        previous = hi
    if previous[0] is not None or previous[1]:
        undecided.append(((previous[0], not previous[1]), (None, False)))
    return {"level": k, "parameter": name,
            **{key: [{"lo": end(*lo, name, -1), "hi": end(*hi, name, 1)} for lo, hi in intervals]
               for key, intervals in (("holds", holds), ("fails", fails), ("undecided", undecided))}}


def _approx(value: Algebraic | None, sign: int, name: str = "t") -> str:
    """An end for readers: a rational, or a decimal with the integer polynomial it is a root of."""
    if value is None:
        return "oo" if sign > 0 else "-oo"
    if value.rational is not None:
        return str(value.rational)
    lo, hi = Number(value).enclosure(10)
    return f"{float((lo + hi) / 2):.8f} (root of {integer_text(value.poly, name, '**')})"


def _cell_text(lo: Algebraic | None, hi: Algebraic | None, name: str = "t", closed: bool = False) -> str:
    """An open cell, or ``closed`` at its finite ends (a refuted set: rho(T_w) >= 1 there too)."""
    return (f"{'[' if closed and lo is not None else '('}{_approx(lo, -1, name)}, "
            f"{_approx(hi, 1, name)}{']' if closed and hi is not None else ')'}")


def refuted_union(cells: list[tuple[Algebraic | None, Algebraic | None]]) -> list[tuple[Algebraic | None, Algebraic | None]]:
    """The union of the refuted open cells of all words, sorted; touching cells merge, since at
    their common end ``rho(T_w) >= 1`` too (``rho`` is continuous in ``t``)."""
    result: list[list] = []
    for lo, hi in sorted(cells, key=lambda c: Fraction(-10**30) if c[0] is None else _frac(c[0].lo)):
        if result and (lo is None or result[-1][1] is None or not less(Number(result[-1][1]), Number(lo))):
            last = result[-1][1]
            result[-1][1] = None if hi is None or last is None else hi if less(Number(last), Number(hi)) else last
        else:
            result.append([lo, hi])
    return [(lo, hi) for lo, hi in result]


def holds_text(facts: dict, parts: list[tuple[Fraction, Fraction]], name: str) -> str:
    """The certified set: closed pieces, extended to open algebraic ends by the parametric segments."""
    texts = []
    for (lo, lo_closed), (hi, hi_closed) in holds_intervals(facts, parts):
        ends = [str(x) if isinstance(x, Fraction) else _approx(x, 0, name) for x in (lo, hi)]
        texts.append(f"{'[' if lo_closed else '('}{ends[0]}, {ends[1]}{']' if hi_closed else ')'}")
    return " U ".join(texts)


def derived_text(facts: dict, parts: list[tuple[Fraction, Fraction]], name: str, necessary: bool = True) -> str:
    """The level's certified pieces and refuted cells in words; where the criterion is not known to be
    necessary (no stable shifts known), the cells only say that the level-k criterion fails there."""
    k = facts["level"]
    if facts["difference"] is None:
        return f"not C^{k} except at special values (sigma_a^{k + 1} does not divide m(z))"
    certified = holds_text(facts, parts, name) or "{}"
    cells = refuted_union([(lo, hi) for lo, hi, _, _ in facts["refuted"]])
    refuted = " U ".join(_cell_text(lo, hi, name, closed=necessary) for lo, hi in cells) or "{}"
    if not necessary:
        return (f"C^{k} certified on {certified}; the level-{k} criterion fails on {refuted} "
                f"(not a refutation: stable shifts are not known)")
    return f"C^{k} certified on {certified}; not C^{k} on {refuted}"
