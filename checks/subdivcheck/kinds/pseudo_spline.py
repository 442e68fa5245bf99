"""Sun and Qi 2023, Definition 2 and the pseudo-spline identifications of Section 4.

Reference (Dong and Shen, ACHA 22 (2007) 78-104): with ``C = cos^2(xi/2)``, ``S = sin^2(xi/2)``,
``0 <= l <= m - 1``, the primal pseudo-spline of type I has ``|a(xi)|^2 = P_{m,l}`` and that of type II
has ``a(xi) = P_{m,l}``, where ``P_{m,l} = C^m sum_{j=0}^{l} binom(m+l, j) S^j C^(l-j)`` (Dyn, Hormann,
Sabin and Shen 2008 use the type-II symbol ``2 P_{m,l}`` in ``z = e^{-i xi}``). Formulas are compared
as sympy trees (exact for all ``m, l``) and evaluated at the samples ``1 <= m <= 5, 0 <= l < m``.
"""
from __future__ import annotations

from dataclasses import replace
from functools import lru_cache

import sympy

from ..algebra import sparse
from ..expr import ParseError, parse, to_sympy
from ..outcome import Note, Outcome, decide_text, require, show
from ..values import structured
from ..transcription import Claim, SchemeEntry, TranscriptionError, expression
from . import kind
from .symbol import analyse_row, laurent_low

Z, XI = sympy.Symbol("z"), sympy.Symbol("xi")
C, S, M, L, J = (sympy.Symbol(n) for n in ("C", "S", "m", "l", "j"))
REFERENCE_RHS = C**M * sympy.Sum(sympy.binomial(M + L, J) * S**J * C**(L - J), (J, 0, L))
REFERENCE_LHS = {1: "abs2", 2: "plain"}
LHS_TEXT = {"abs2": "|a(xi)|^2", "square": "a(xi)^2", "plain": "a(xi)"}
LHS_TEX = {"abs2": r"|a(\xi)|^2", "square": r"a(\xi)^2", "plain": r"a(\xi)"}
SAMPLES = [(m, l) for m in range(1, 6) for l in range(m)]
COS2 = (2 + Z + 1 / Z) / 4
SIN2 = (2 - Z - 1 / Z) / 4


def _formula(text: object, symbols: set[str], where: str) -> sympy.Expr:
    if not isinstance(text, str):
        raise TranscriptionError(f"{where}: expected a formula string")
    try:
        return to_sympy(parse(text, symbols, free_exponents=True))
    except (ParseError, ZeroDivisionError) as error:
        raise TranscriptionError(f"{where}: {error}") from None


@lru_cache(maxsize=None)
def _at(expr: sympy.Expr, m: int, l: int) -> sympy.Expr:
    """The formula at ``(m, l)``, its sums evaluated (once per formula and sample in a process)."""
    return sympy.expand(expr.subs({M: m, L: l}).doit())


def _samples(certificate: dict) -> dict[tuple[int, int], sympy.Expr]:
    listed = {(e["m"], e["l"]): sparse(e["mask"]) for e in certificate["samples"]}
    require(sorted(listed) == SAMPLES, "samples (m, l) differ")
    for (m, l), mask in listed.items():
        require(sympy.expand(mask - _at(REFERENCE_RHS.subs({C: COS2, S: SIN2}), m, l)) == 0,
                f"the type-II mask at (m, l) = ({m}, {l}) differs from the reference")
    return listed


def _no_square_root() -> str:
    """The printed type II at (m, l) = (1, 0): a^2 = (2 + z + 1/z)/4 = (1+z)^2/(4z) has no Laurent
    polynomial square root (its lowest exponent -1 is odd)."""
    value = sympy.expand(_at(REFERENCE_RHS.subs({C: COS2, S: SIN2}), 1, 0))
    require(laurent_low(value) % 2 == 1, "counterexample check failed")
    return (f"at (m, l) = (1, 0) the printed definition asks a(z)^2 = {show(value)}, whose lowest power z^-1 is odd, "
            "so no Laurent polynomial (no finite mask) satisfies it")


@kind("pseudo_spline")
def compare(claim: Claim, scheme: SchemeEntry | None, certificate: dict) -> Outcome:
    mode = str(claim.options.get("mode"))
    require(certificate.get("mode") == mode, "mode differs")
    require(scheme is not None or certificate.get("arity") == 2, "arity differs (Definition 2: binary schemes)")
    where = f"{claim.id}: published"
    if mode == "substitution":
        checks, derived = [], {}
        truth = {"cos_xi": sympy.cos(XI), "cos2_half": sympy.cos(XI / 2)**2, "sin2_half": sympy.sin(XI / 2)**2}
        for key, target in truth.items():
            cert = sparse(certificate[key])
            identity = sympy.simplify((cert.subs(Z, sympy.exp(-sympy.I * XI)) - target).rewrite(sympy.exp)) == 0
            require(identity, f"{key}: the certified Laurent polynomial is not {target} at z = exp(-i xi)")
            published = expression(claim.published[key], {"z"}, f"{where}.{key}")
            checks.append(sympy.expand(published - cert) == 0)
            derived[key] = cert
        return decide_text(claim, all(checks), [claim.published[k] for k in truth], [derived[k] for k in truth],
                      "Each identity verified symbolically with z = exp(-i xi) (Euler's formula).",
                      "A printed substitution differs from the exact one.")
    if mode in ("definition", "z_form"):
        kind = int(claim.options["type"])
        listed = _samples(certificate)
        symbols = {"C", "S", "m", "l", "j"} if mode == "definition" else {"z", "m", "l", "j"}
        rhs = _formula(claim.published["rhs"], symbols, f"{where}.rhs")
        reference = REFERENCE_RHS if mode == "definition" else REFERENCE_RHS.subs({C: COS2, S: SIN2})
        structural = rhs == reference or sympy.simplify(rhs - reference) == 0
        at_samples = all(sympy.expand(_at(rhs.subs({C: COS2, S: SIN2}), m, l) - listed[(m, l)]) == 0
                         for m, l in SAMPLES)
        lhs = str(claim.published["lhs"])
        if lhs not in LHS_TEXT:
            raise TranscriptionError(f"{where}.lhs must be one of {sorted(LHS_TEXT)}")
        equal = structural and at_samples and lhs == REFERENCE_LHS[kind]
        reason = []
        if not (structural and at_samples):
            reason.append("the printed right-hand side differs from C^m sum_j binom(m+l, j) S^j C^(l-j)")
        if lhs != REFERENCE_LHS[kind]:
            reason.append(f"the left-hand side is {LHS_TEXT[lhs]} where Dong and Shen's type {kind} has "
                          f"{LHS_TEXT[REFERENCE_LHS[kind]]}" + ("; " + _no_square_root() if lhs == "square" else ""))
        outcome = decide_text(claim, equal, f"{LHS_TEXT[lhs]} = {show(rhs)}", "",
                              f"Equal to Dong and Shen's type-{kind} definition (as formulas; also at {len(SAMPLES)} "
                              "samples (m, l)). Masks of Dong and Shen have value 1 at z = 1; the subdivision symbol is "
                              "twice the mask.", "; ".join(reason) + ".")
        ref = REFERENCE_LHS[kind]  # the equation derived, its left-hand side given as text and LaTeX
        derived = {"equation": [{"expr": LHS_TEXT[ref], "tex": LHS_TEX[ref]}, structured(reference)]}
        return replace(outcome, derived=derived, published_tex=f"{LHS_TEX[lhs]} = {sympy.latex(rhs)}",
                       derived_tex=f"{LHS_TEX[ref]} = {sympy.latex(reference)}")
    if mode == "identification":
        require(scheme is not None and scheme.family is not None, "identification needs the family in j")
        l = int(certificate["l"])
        row = analyse_row(scheme, certificate["row"])
        require(row["solvable"], "the row has no solution")
        j = sympy.Symbol(scheme.family["index"])
        cofactor = sympy.expand(row["cofactor"].subs(j, 2 * M))
        pseudo = sympy.expand(sympy.expand_func(
            sum(sympy.binomial(M + l, k) * SIN2**k * COS2**(l - k) for k in range(l + 1))))
        require(sympy.expand(sparse(certificate["pseudo_cofactor"]) - pseudo) == 0, "the pseudo-spline cofactor differs")
        # a_(2m) = 2 C^m: (2 + z + 1/z)/4 = z^-1 ((1+z)/2)^2, checked on the base and the shift
        f = scheme.family
        base_ok = (f["factor"] == 2 and sympy.simplify(Z**(2 * f["shift"]) * f["base"]**2 - COS2) == 0)
        equal = base_ok and sympy.expand(cofactor - pseudo) == 0 and int(claim.published["l"]) == l \
            and int(claim.published.get("type", 2)) == 2
        note = Note("pseudo_spline.identification", {"equal": equal, "l": l, "cofactor": cofactor, "pseudo": pseudo})
        return decide_text(claim, equal, [claim.published["l"], claim.published.get("type", 2)], [l, 2], note, note)
    raise TranscriptionError(f"{claim.id}: unknown pseudo_spline mode {mode!r}")
