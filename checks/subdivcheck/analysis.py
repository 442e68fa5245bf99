"""Re-verification of an analysis certificate (``subdivcheck analyze``; issue #7) by the checker alone.

The certificate carries its input (arity, the mask centred at index 0, the parameter). From the mask
every answer is recomputed or re-verified, never read:
- ``sum_rules``: ``sigma_a^n`` divides ``m(z)`` and ``sigma_a^(n+1)`` does not (``difference.divide``);
  the generation degree is ``n - 1``;
- reproduction: ``tau = m'(1)/a`` and the largest ``d`` with ``m^(k)(1) = a tau (tau-1)...(tau-k+1)``
  for ``k <= d`` (Conti and Hormann 2011), capped by ``n - 1``; for a constant mask also by refining
  ``x^e`` directly;
- Huang's criterion: each level's set (``criterion.verify``); ``huang_criterion_k`` is the highest
  level that holds somewhere;
- constant mask: the continuity class (``point_smoothness.verify_class``) and the Hoelder exponent
  (``smoothness.holder_bounds``); parametric mask: each level's continuity certificate
  (``smoothness.verify``) gives the certified parts where ``C^k`` holds and fails.
"""
from __future__ import annotations

from fractions import Fraction
from typing import Any

import sympy

import flint

from . import exact, perturbation, values
from .difference import difference, divide, mask_polys, require
from .exact import Algebraic, CertificateError
from .kinds import criterion, point_smoothness, smoothness
from .kinds.smoothness import Number, stable_shifts
from .kinds.symbol import refinement
from .kinds.structure import symbol
from .transcription import SchemeEntry, TranscriptionError, expression, laurent_terms

FORMAT = "subdivcheck-analysis/1"
Z = sympy.Symbol("z")


def scheme_of(certificate: dict) -> SchemeEntry:
    """The certificate's input as a scheme (the mask is the definition here)."""
    arity = certificate["arity"]
    require(isinstance(arity, int) and arity >= 2, "the arity must be an integer >= 2")
    parameter = certificate["parameter"]
    require(parameter is None or (isinstance(parameter, str) and parameter.isidentifier() and parameter != "z"),
            "malformed parameter name")
    name = parameter or "t"
    expr = exact.laurent_expr(certificate["mask"])
    extra = {s.name for s in expr.free_symbols} - {"z", name}
    require(not extra, f"the mask has unknown symbols {sorted(extra)}")
    try:
        terms = laurent_terms(expr, (name,), "mask")
    except TranscriptionError as error:
        raise CertificateError(str(error)) from None
    t = sympy.Symbol(name)
    mask = {n: sympy.Poly(c, t, domain=sympy.QQ) for n, c in terms.items() if c != 0}
    require(bool(mask), "the mask is zero")
    require(parameter is not None or all(p.degree() <= 0 for p in mask.values()),
            "a mask without parameter depends on t")
    return SchemeEntry("analysis", "the analysed scheme", arity, name, mask, "input", "", "centred", (name,))


def _derivatives(m: sympy.Expr, count: int) -> list[sympy.Expr]:
    return [sympy.expand(sympy.diff(m, Z, k).subs(Z, 1)) for k in range(count)]


def verify(certificate: dict) -> dict[str, Any]:
    """All answers of the certificate, each re-verified; raises ``CertificateError`` otherwise."""
    require(isinstance(certificate, dict) and certificate.get("format") == FORMAT,
            f"not an analysis certificate (format {FORMAT!r} expected)")
    scheme = scheme_of(certificate)
    a, m = scheme.arity, symbol(scheme)
    parametric = certificate["parameter"] is not None
    require(sympy.expand(m.subs(Z, 1) - a) == 0, f"the mask does not sum to the arity {a}")
    n = int(certificate["sum_rules"])
    mask = mask_polys(scheme)
    require(n >= 0 and divide(mask, a, n)[1] and not divide(mask, a, n + 1)[1],
            f"sigma_{a}^{n} is not the exact power of sigma_a dividing the symbol")
    facts: dict[str, Any] = {"arity": a, "parameter": certificate["parameter"], "sum_rules": n,
                             "generation_degree": n - 1, "mask": {k: v.as_expr() for k, v in scheme.mask.items()}}
    # reproduction
    rep = certificate["reproduction"]
    d = _derivatives(m, n + 2)
    tau = sympy.expand(d[1] / a)
    try:
        claimed_tau = expression(rep["tau"], {scheme.parameter}, "reproduction.tau")
    except TranscriptionError as error:
        raise CertificateError(str(error)) from None
    require(sympy.expand(claimed_tau - tau) == 0, "tau differs")

    def holds(k: int) -> bool:  # Conti-Hormann condition of order k
        return sympy.expand(d[k] - a * sympy.prod([tau - j for j in range(k)])) == 0

    claimed = int(rep["order_at_1"])
    require(all(holds(k) for k in range(min(claimed, n) + 1)) and (claimed >= n or not holds(claimed + 1)),
            "the order of the reproduction conditions differs")
    degree = min(claimed, n - 1)
    require(int(rep["degree"]) == degree, "the reproduction degree differs")
    if not parametric:
        direct, _ = refinement(m, a, tau)
        require(int(rep["refinement"]) == direct and min(direct, n - 1) == degree,
                "direct refinement of x^e and the symbol disagree")
    facts.update(tau=tau, reproduction_degree=degree)
    # Huang's criterion
    huang = certificate.get("huang")
    facts.update(huang_criterion_k=None, huang_reason=certificate.get("huang_reason"), huang_sets=None)
    if huang is not None:
        require([int(b["level"]) for b in huang] == list(range(n)), "one criterion set per level 0..n-1")
        sets = {int(b["level"]): criterion.verify(scheme, b) for b in huang}
        facts["huang_criterion_k"] = max((level for level, found in sets.items() if found), default=-1)
        facts["huang_sets"] = sets
    if parametric:
        facts["ranges"] = [_range(scheme, entry) for entry in certificate["ranges"]]
        require([r["level"] for r in facts["ranges"]] == list(range(len(facts["ranges"]))),
                "the ranges must be levels 0, 1, ... in order")
        facts.update(smooth_k=None, not_smooth_k=None, holder=None)
        return facts
    facts.update(_continuity_class(scheme, certificate, n))
    return facts


def _continuity_class(scheme: SchemeEntry, certificate: dict, n: int) -> dict[str, Any]:
    """``smooth_k``, ``not_smooth_k``, ``convergent`` and the ``class_reason`` of a constant mask: the
    levels decided one by one (polytope norms, a refutation), then the Hoelder bounds: ``C^k`` for
    every ``k`` below the exponent and, with stable shifts, not ``C^k`` above it (Rioul 1992;
    Daubechies and Lagarias 1992)."""
    require(exact.q(certificate["class"]["value"]) == 0, "a constant mask is decided at t = 0")
    proved, refuted, why = point_smoothness.verify_class(scheme, certificate["class"])
    shifts = stable_shifts(scheme)
    smooth = proved - 1 if proved else None
    not_smooth = refuted if refuted is not None and (refuted == 0 or shifts is not None) else None
    reasons = [f"C^0..C^{proved - 1} by polytope norms of q_0..q_{proved - 1}"] if proved else []
    if refuted is not None:
        reasons.append(f"not C^{refuted}: {why}")
    result: dict[str, Any] = {"holder": None}
    if certificate.get("holder") is not None:
        entry = certificate["holder"]
        require(int(entry["power"]) == n and exact.q(entry["value"]) == 0,
                "the Hoelder bound must use m / sigma^n at t = 0")
        result["holder"] = smoothness.holder_bounds(scheme, entry)
        result["holder_radius"] = (exact.q(entry["radius"]), len(entry["word"]))
        if entry.get("extremal") is not None:  # verified whenever present; used where the bounds differ
            extremal = _extremal(scheme, entry["extremal"], n)
            if not result["holder"][2]:
                result.update(extremal)
        low = Fraction(smoothness.floor4(result["holder"][0]))
        below = -(-low.numerator // low.denominator) - 1 if low > 0 else -1  # the largest k < low
        if below > (-1 if smooth is None else smooth):
            reasons.append(f"C^{below} because the Hoelder exponent exceeds {below}")
            smooth = below
        high = Fraction(smoothness.ceil4(result["holder"][1]))
        above = max(0, high.numerator // high.denominator + 1)  # the smallest k >= 0 above high
        if shifts is not None and (not_smooth is None or above < not_smooth):
            reasons.append(f"not C^{above} because the Hoelder exponent is below {above} ({shifts})")
            not_smooth = above
    if smooth is None and not_smooth != 0:
        reasons.append(why)
    convergent = True if smooth is not None else False if not_smooth == 0 else None
    return {**result, "smooth_k": smooth, "not_smooth_k": not_smooth, "convergent": convergent,
            "class_reason": "; ".join(reasons)}


def _range(scheme: SchemeEntry, entry: dict) -> dict:
    facts = smoothness.verify(scheme, entry)
    parts = smoothness.merged(facts["pieces"])
    refuted = smoothness.refuted_union([(lo, hi) for lo, hi, _, _ in facts["refuted"]])
    if facts["difference"] is None:
        refuted = [(None, None)]
    necessary = facts["level"] == 0 or stable_shifts(scheme) is not None
    truth = smoothness.truth(facts, parts, scheme.parameter, necessary)
    return {"level": facts["level"], "holds": parts, "fails": refuted,
            "text": smoothness.derived_text(facts, parts, scheme.parameter), "truth": truth,
            "unclosed_reason": unclosed_reason(facts, entry, scheme.parameter, necessary) if truth["undecided"] else None}


def unclosed_reason(facts: dict, entry: dict, name: str, necessary: bool) -> str:
    """Why the ends of the undecided intervals of a level are not closed (issue #12): the prover's
    reasons for the ends it left open (``open_ends``), else why no end was attempted."""
    k, d = facts["level"], facts["difference"]
    if necessary and entry.get("open_ends"):
        return "; ".join(f"{name} = {e['b'].get('approx', '?')[:12]} ({'upper' if e['side'] == 'hi' else 'lower'} end): "
                         f"{e['reason']}" for e in entry["open_ends"])
    if not necessary:
        return (f"C^{k} is not certified false anywhere: the failure of the criterion implies 'not C^{k}' only "
                f"with stable shifts, which are not certified for this mask")
    if d is not None and d.degree >= 2:
        return (f"the mask is not affine in {name} (the transition matrices of q_{k} have degree {d.degree} in {name}): "
                f"the pieces are certified on closed segments by the Bernstein coefficients of T_e({name}), which "
                f"cannot reach an end where the JSR tends to 1")
    return ("no certified polytope piece reaches these ends within the search limits (--polytopes, "
            "--scan-points): a fixed polytope norm cannot reach an end where the JSR tends to 1")


def algebraic_json(value: Algebraic | None) -> Any:
    """An end as JSON: ``null`` for an infinite end, else ``{polynomial, interval, decimal}``."""
    if value is None:
        return None
    lo, hi = Number(value).enclosure(12)
    coefficients = [str(c) for c in value.poly.coeffs()]
    return {"polynomial": coefficients, "interval": [str(value.lo), str(value.hi)],
            "decimal": f"{float((lo + hi) / 2):.10g}"}


def answers(facts: dict) -> dict[str, Any]:
    """The JSON answer of ``subdivcheck analyze --json`` (README, "Analyze a scheme")."""
    low = min(facts["mask"])
    result: dict[str, Any] = {
        "arity": facts["arity"], "parameter": facts["parameter"],
        "mask": [_grammar(facts["mask"].get(i, 0)) for i in range(low, max(facts["mask"]) + 1)], "mask_low": low,
        "sum_rules": facts["sum_rules"], "generation_degree": facts["generation_degree"],
        "reproduction_degree": facts["reproduction_degree"], "tau": _grammar(facts["tau"]),
        "huang_criterion_k": facts["huang_criterion_k"],
        "smooth_k": facts["smooth_k"], "not_smooth_k": facts["not_smooth_k"],
        "holder_lower": None, "holder_upper": None,
    }
    if facts["holder"] is not None:
        lo, hi, attained = facts["holder"]
        result["holder_lower"] = smoothness.floor4(lo)
        result["holder_upper"] = smoothness.floor4(lo) if attained and smoothness.floor4(lo) == smoothness.ceil4(hi) \
            else smoothness.ceil4(hi)
        result["holder_exact"] = bool(attained)
        exact_value = None if not attained or facts.get("holder_algebraic") else _exact_exponent(
            facts["holder_radius"], facts["arity"])
        if exact_value is not None:
            result["holder_lower"] = result["holder_upper"] = exact_value
        if attained:
            r, length = facts["holder_radius"]
            result["holder_value"] = {"exact": exact_value or facts.get("holder_algebraic")
                                      or f"-log_{facts['arity']}({r})" + (f"/{length}" if length > 1 else ""),
                                      "decimal": lo.mid().str(10, radius=False)}
    if facts["parameter"] is not None:
        result["ranges"] = [{
            "k": r["level"],
            "criterion": None if facts.get("huang_sets") is None or r["level"] not in facts["huang_sets"]
            else [_criterion_part(p) for p in facts["huang_sets"][r["level"]]],
            "holds": [[str(a), str(b)] for a, b in r["holds"]],
            "fails": [[algebraic_json(lo), algebraic_json(hi)] for lo, hi in r["fails"]],
            "truth": r["truth"], "unclosed_reason": r["unclosed_reason"],
        } for r in facts["ranges"]]
    else:
        result["convergent"] = facts["convergent"]
        result["reason"] = facts["class_reason"]
    return result


def _grammar(value: Any) -> str:
    """An exact value in the input grammar (``t^2``, not Python's ``t**2``)."""
    return str(value).replace("**", "^")


def _extremal(scheme: SchemeEntry, entry: dict, n: int) -> dict[str, Any]:
    """The exact Hoelder exponent from an extremal polytope (``perturbation.verify_extremal``):
    ``JSR(m / sigma^n) = (s x)^(1/L)``, so the exponent is ``-log_a(s x) / L`` with ``x`` algebraic."""
    d = difference(scheme, n - 1, value=sympy.Integer(0), scale=False)
    f, lo, hi, length, sign = perturbation.verify_extremal(d, entry, "the extremal polytope of the Hoelder bound")
    x = flint.arb(lo).union(flint.arb(hi))
    flint.ctx.prec = 128
    value = -(sign * x).log() / (length * flint.arb(scheme.arity).log())
    per = f"/{length}" if length > 1 else ""
    if f.degree() == 1:  # a rational eigenvalue
        return {"holder": (value, value, True), "holder_algebraic": f"-log_{scheme.arity}({-sign * f.coeffs()[0]}){per}"}
    text = (f"-log_{scheme.arity}({'x' if sign > 0 else '-x'}){per}"
            + f", x the root of {values.integer_text(f, 'x', '^')} in [{lo}, {hi}]")
    return {"holder": (value, value, True), "holder_algebraic": text}


def _exact_exponent(radius: tuple[sympy.Rational, int], arity: int) -> str | None:
    """``-log_a r / L`` as an exact rational when ``r = a^(-e)`` for an integer ``e`` (else ``None``)."""
    r, length = radius
    e, value = 0, sympy.Rational(r)
    while value < 1 and value.q % arity == 0 and value.p == 1:
        value, e = value * arity, e + 1
    return str(sympy.Rational(e, length)) if value == 1 and e > 0 else None


def _criterion_part(part: tuple) -> dict:
    if part[0] == "point":
        return {"point": str(part[1])}
    return {"open": [_end(part[1]), _end(part[2])]}


def _end(value: Any) -> Any:
    if value is None:
        return None
    if isinstance(value, Algebraic):
        return algebraic_json(value)
    return {"value": str(value)}
