"""Typesetting of exact values for every table of the report, from structured data only.

A real algebraic number is given by its minimal polynomial and an isolating interval (a
certificate's candidate ``{"poly", "interval", "approx"}``, or an end of an exact smoothness set
``{"exact", "decimal", "closed", "poly", "interval"}`` of the verdicts' ``truth`` field, read from
``poly`` and ``interval``); it is typeset as a
fraction, a closed form with one square root, or in words, "the real root ≈ 0.1927292 of
32θ³ + 4θ − 1". An exact smoothness set (issue 12: ``holds`` / ``fails`` / ``undecided``, each a
list of intervals) is read from the claim's ``truth`` in the verdicts, never re-derived from a
certificate: :func:`exact_sets`.
"""
from __future__ import annotations

import math
import re
from dataclasses import dataclass, field
from fractions import Fraction
from typing import Any

from . import report_certs as C
from . import report_tex as T



BRIEF_DEGREE = 6  # above this degree a compact line names the degree instead of the polynomial


def root_words(poly: list[Fraction], lo: Fraction, hi: Fraction, var: str) -> str:
    """A real algebraic number as math (no $): rational, one square root, or in words (of a
    high degree only the degree, for a line of text)."""
    if len(poly) - 1 > BRIEF_DEGREE:
        approx = T.sig(T.algebraic_value(poly, lo, hi))
        return rf"{approx}\ldots\text{{ (a root of degree {len(poly) - 1})}}"
    return T.algebraic(poly, lo, hi, var=C.param_tex(var))


@dataclass(frozen=True)
class End:
    """An interval end: its typeset value, a float for ordering and drawing, and closedness."""
    tex: str
    value: float
    closed: bool


@dataclass(frozen=True)
class Span:
    lo: End | None  # None: unbounded
    hi: End | None

    def tex(self) -> str:
        if self.lo is not None and self.hi is not None and self.lo.value == self.hi.value:
            return r"\{%s\}" % self.lo.tex
        return ("[" if self.lo and self.lo.closed else "(") \
            + (r"-\infty" if self.lo is None else self.lo.tex) + ", " \
            + (r"\infty" if self.hi is None else self.hi.tex) \
            + ("]" if self.hi and self.hi.closed else ")")


@dataclass
class ExactSets:
    """Where ``S`` is ``C^level`` (holds), where not (fails), and what is undecided."""
    level: int
    parameter: str
    holds: list[Span] = field(default_factory=list)
    fails: list[Span] = field(default_factory=list)
    undecided: list[Span] = field(default_factory=list)


def union_tex(spans: list[Span]) -> str:
    return r" \cup ".join(s.tex() for s in spans) if spans else r"\emptyset"


# ------------------------------------------------------------------ from the verdicts' truth

def truth_end(end: dict[str, Any], var: str) -> End | None:
    """An end of the ``truth`` field, read from its structured fields ``poly`` (the integer
    minimal polynomial, ascending) and ``interval`` (an isolating ``[lo, hi]``, rationals;
    checks/FORMAT.md, "Exact smoothness sets"); None when unbounded."""
    if str(end.get("decimal", "")) in ("-inf", "inf"):
        return None
    try:
        poly = [Fraction(int(c)) for c in end["poly"]]
        lo, hi = (Fraction(str(v)) for v in end["interval"])
    except (KeyError, TypeError, ValueError, ZeroDivisionError):
        raise ValueError(f"truth end {end.get('exact')!r} has no integer 'poly' and rational "
                         "'interval'") from None
    if len(poly) < 2 or poly[-1] == 0 or lo > hi:
        raise ValueError(f"truth end {end.get('exact')!r}: 'poly' {end['poly']} and 'interval' "
                         f"{end['interval']} do not define a number")
    closed = bool(end.get("closed"))
    if len(poly) == 2:
        v = -poly[0] / poly[1]
        return End(T.frac(v), float(v), closed)
    return End(root_words(poly, lo, hi, var), T.algebraic_value(poly, lo, hi), closed)


def from_truth(truth: dict[str, Any]) -> ExactSets:
    var = str(truth["parameter"])
    sets = ExactSets(int(truth["level"]), var)
    for key in ("holds", "fails", "undecided"):
        getattr(sets, key).extend(Span(truth_end(i["lo"], var), truth_end(i["hi"], var))
                                  for i in truth.get(key) or [])
    return sets


# ------------------------------------------------------------------ from a continuity certificate

def candidate_end(cand: dict[str, Any], var: str, closed: bool) -> End:
    poly, lo, hi, _ = T.decode_algebraic(cand)
    return End(root_words(poly, lo, hi, var), C.value(cand), closed)


def brief_end(cand: dict[str, Any], closed: bool) -> End:
    """A candidate for a narrow column: exact when rational or quadratic, else its decimal
    (seven digits) followed by dots; the exact form is in the certificate."""
    poly, lo, hi, _ = T.decode_algebraic(cand)
    tex = T.algebraic(poly, lo, hi) if len(poly) <= 3 else \
        T.sig(T.algebraic_value(poly, lo, hi)) + r"\ldots"
    return End(tex, C.value(cand), closed)


def exact_sets(claim: dict[str, Any]) -> ExactSets | None:
    """The claim's exact smoothness sets, the verdicts' ``truth``; None for a claim without one."""
    truth = claim.get("truth")
    if truth is not None:
        try:
            return from_truth(truth)
        except (KeyError, TypeError, ValueError, AttributeError) as e:
            raise ValueError(f"claim {claim['id']}: field 'truth': {e}") from None
    return None


def ends_tex(cert: dict[str, Any] | None) -> str:
    """How the ends of the certified set were closed (issue 12), as text-mode LaTeX: each end a
    parametric invariant polytope reaches (its product and number of vertices; the refutation
    starts there) or a fixed polytope norm (a closed-end piece), and each end left undecided with the prover's reason; empty when there is none."""
    if cert and "ends" not in cert and len(cert.get("slices") or []) == 1:
        cert = cert["slices"][0]
    if not cert:
        return ""
    var = str(cert.get("parameter", "t"))
    closed = [rf"${candidate_end(e['b'], var, False).tex}$ by a parametric polytope "
              rf"($T_{{{''.join(str(x) for x in e['word'])}}}$, {count(e['vertices'], 'vertex')})"
              for e in cert.get("ends") or []]
    closed += [rf"${candidate_end(e['b'], var, False).tex}$ by a parametric polytope in ball arithmetic "
               rf"($T_{{{''.join(str(x) for x in e['word'])}}}$, {count(e['vertices'], 'vertex')}, "
               rf"{count(e['cells'], 'cell')})"
               for e in cert.get("perturbations") or []]
    closed += [rf"${candidate_end(e['b'], var, False).tex}$ by a fixed polytope norm, at most 1 there "
               rf"({count(e['vertices'], 'vertex')})" for e in cert.get("end_pieces") or []]
    left = [rf"${candidate_end(e['b'], var, False).tex}$ undecided ({T.text(str(e['reason']))})"
            for e in cert.get("open_ends") or []]
    return "; ".join(closed + left)


def count(items: list[Any], noun: str) -> str:
    """``"1 vertex"``, ``"12 vertices"``, ``"2 cells"``."""
    plural = noun[:-2] + "ices" if noun.endswith("ex") else noun + "s"
    return f"{len(items)} {noun if len(items) == 1 else plural}"


# the prover's reasons write norms and signs in ASCII: "max_e ||T_e(b)||_1 = 3/2",
# "||T_e(b)||_Q <= 1", "the eigenvalues +-1", "R^n"
def short_decimal(end: End, up: bool) -> str:
    """An end for a compact line: a small fraction or words as they are, a long fraction as a
    decimal rounded inwards (so the shown interval lies inside the exact one)."""
    m = re.fullmatch(r"(-?)\\frac\{(\d+)\}\{(\d+)\}", end.tex)
    if m and int(m.group(3)) > 1000:
        return C.decimal(end.value, up)
    return end.tex


def compact_tex(spans: list[Span], outward: bool = False) -> str:
    """A union for one line: decimals for long rational ends, rounded inwards (a certified set:
    the shown one lies inside), or ``outward`` (an undecided gap: the shown one covers it, and
    meets the inward-rounded certified piece beside it instead of crossing the gap's other end)."""
    parts = []
    for s in spans:
        lo = r"-\infty" if s.lo is None else short_decimal(s.lo, not outward)
        hi = r"\infty" if s.hi is None else short_decimal(s.hi, outward)
        parts.append(("[" if s.lo and s.lo.closed else "(") + lo + ", " + hi
                     + ("]" if s.hi and s.hi.closed else ")"))
    return r" \cup ".join(parts) if parts else r"\emptyset"


# ------------------------------------------------------------------ matrices over Q[t]

def sets_text(sets: ExactSets) -> str:
    """The exact set in words as text-mode LaTeX: "not C^k for t in ...; C^k certified on ...;
    undecided on ..." (the parts present)."""
    k, var = sets.level, C.param_tex(sets.parameter)
    out = []
    if sets.fails:
        out.append(rf"not $C^{{{k}}}$ for ${var} \in {union_tex(sets.fails)}$")
    if sets.holds:
        out.append(rf"$C^{{{k}}}$ certified on ${compact_tex(sets.holds)}$")
    if sets.undecided:
        out.append(rf"undecided on ${compact_tex(sets.undecided, outward=True)}$")
    return "; ".join(out)


def univariate_tex(coeffs: list[Any], var: str) -> str:
    """A polynomial with rational coefficients (ascending, as strings or numbers) as math,
    highest power first, fractions with a slash (for matrix entries): ``2\\theta + 9/16``."""
    terms = []
    for power in range(len(coeffs) - 1, -1, -1):
        c = Fraction(str(coeffs[power]))
        if c == 0:
            continue
        mag = abs(c)
        head = ("" if mag == 1 and power else str(mag)) + (
            "" if power == 0 else var if power == 1 else f"{var}^{{{power}}}")
        terms.append(("-" if c < 0 else "+", head))
    if not terms:
        return "0"
    first = ("-" if terms[0][0] == "-" else "") + terms[0][1]
    return first + "".join(f" {sign} {body}" for sign, body in terms[1:])


def matrix_tex(matrix: dict[str, Any], var: str) -> str:
    """A certificate's matrix ``{"entries": rows of coefficient lists, "vars"}`` as a pmatrix
    (math, no $)."""
    rows = [" & ".join(univariate_tex(e, var) for e in row) for row in matrix["entries"]]
    cols = max(len(r) for r in matrix["entries"])
    return (r"\left(\begin{array}{@{}*{%d}{c}@{}}" % cols + r" \\ ".join(rows)
            + r"\end{array}\right)")
