"""One certificate per claim: the derived facts a claim's kind asks for, exactly, from definitions.

A certificate is self-contained: it carries the mask it starts from, so that the checker can
re-verify it against the refinement rules and recompute each step independently.
"""
from __future__ import annotations

from functools import lru_cache
from pathlib import Path
from typing import Any, Callable

from sage.all__sagemath_modules import QQ

from . import background, construction, difference, encode, iff, smoothness
from .criterion import criterion_set, decide_at, leading_divisor
from .definitions import DefinitionError, Definitions, Question, load_definitions
from .factorization import factorize, special_values
from .local_matrix import characteristic_polynomial, eigen_factors, huang_orders, local_matrix
from .reproduction import degree as reproduction_degree
from .reproduction import special_values as reproduction_special_values
from .scheme import Scheme

FORMAT = "subdivcheck-certificate/1"


class Analysis:
    """Everything derived about one scheme, computed once and shared by its claims."""

    def __init__(self, scheme: Scheme):
        self.scheme = scheme

    @property
    def mask(self) -> dict:
        poly, low = self.scheme.shifted_polynomial()
        return encode.laurent(poly, low)

    @lru_cache(maxsize=None)
    def factorization(self):
        return factorize(self.scheme)

    @lru_cache(maxsize=None)
    def special(self) -> dict[Any, int]:
        rational, irrational = special_values(self.scheme, self.factorization())
        if irrational:
            raise NotImplementedError(f"scheme {self.scheme.key}: irrational special values")
        return {v: factorize(self.scheme.specialize(v)).k for v in rational}

    @lru_cache(maxsize=None)
    def locals(self) -> list:
        return [local_matrix(self.scheme, n) for n in huang_orders(self.scheme)]

    @lru_cache(maxsize=None)
    def charpolys(self) -> list:
        return [characteristic_polynomial(m) for m in self.locals()]

    @lru_cache(maxsize=None)
    def eigen(self) -> list:
        return [eigen_factors(chi) for chi in self.charpolys()]

    @lru_cache(maxsize=None)
    def continuity(self, level: int) -> dict:
        """The continuity certificate body at ``level`` (shared by the claims that need it)."""
        return smoothness.certificate(self.scheme, level, criterion_cells(self, level), self.special(), ends=True)


def _factorization_data(f) -> dict:
    return {"k": f.k, "d": encode.laurent(f.d_poly, f.d_shift)}


def _spectrum(local, charpoly, unit_factors) -> dict:
    unit, factors = unit_factors
    return {"mark": local.mark, "order": local.order, "charpoly": encode.poly(charpoly),
            "unit": encode.rational(QQ(unit)),
            "factors": [{"factor": encode.poly(f), "multiplicity": int(e)} for f, e in factors]}


def mask_certificate(analysis: Analysis, question: Question) -> dict:
    s = analysis.scheme
    return {"width": s.width, "support": list(s.support)}


def local_order_certificate(analysis: Analysis, question: Question) -> dict:
    return {"width": analysis.scheme.width, "orders": huang_orders(analysis.scheme)}


def local_matrix_certificate(analysis: Analysis, question: Question) -> dict:
    return {"matrices": [{"mark": m.mark, "order": m.order, "offsets2": list(m.offsets2),
                          "matrix": encode.matrix(m.matrix)} for m in analysis.locals()]}


def eigenvalues_certificate(analysis: Analysis, question: Question) -> dict:
    return {"matrices": [_spectrum(m, chi, ef) for m, chi, ef in
                         zip(analysis.locals(), analysis.charpolys(), analysis.eigen())]}


def factorization_certificate(analysis: Analysis, question: Question) -> dict:
    f = analysis.factorization()
    return {**_factorization_data(f), "obstruction": encode.poly(f.obstruction),
            "special": [{"value": encode.rational(v), **_factorization_data(
                factorize(analysis.scheme.specialize(v)))} for v in sorted(analysis.special())]}


def special_eigenvalues_certificate(analysis: Analysis, question: Question) -> dict:
    """The spectra at each special parameter value (the parameter substituted first)."""
    entries = []
    for value in sorted(analysis.special()):
        scheme = analysis.scheme.specialize(value)
        matrices = [local_matrix(scheme, n) for n in huang_orders(scheme)]
        spectra = []
        for m in matrices:
            chi = characteristic_polynomial(m)
            spectra.append(_spectrum(m, chi, eigen_factors(chi)))
        entries.append({"value": encode.rational(value), "matrices": spectra})
    return {"special": entries, "obstruction": encode.poly(analysis.factorization().obstruction)}


def criterion_certificate(analysis: Analysis, question: Question) -> dict:
    return criterion_body(analysis, int(question.options["level"]))


def criterion_body(analysis: Analysis, level: int, radius: Any = None) -> dict:
    """The criterion set at ``level`` (eigenvalue bound ``radius``, default ``1/a^level``)."""
    result = criterion_set(analysis.scheme.arity, level, analysis.charpolys(),
                           [factors for _, factors in analysis.eigen()],
                           analysis.factorization().k, analysis.special(), radius)
    index = {id(c): i for i, c in enumerate(result.candidates)}
    return {
        "level": level, "radius": encode.rational(result.radius), "generic": result.generic,
        "k_generic": analysis.factorization().k,
        "special": [{"value": encode.rational(v), "k": k} for v, k in sorted(analysis.special().items())],
        "matrices": [{"mark": m.mark, "order": m.order, "charpoly": encode.poly(chi)}
                     for m, chi in zip(analysis.locals(), analysis.charpolys())],
        "crossings": [[{"factor": encode.poly(c.factor), "plus": encode.poly(c.plus),
                        "minus": encode.poly(c.minus), "circle": encode.poly(c.circle)}
                       for c in per_matrix] for per_matrix in result.crossings],
        "empty_reason": result.empty_reason,
        "candidates": [encode.algebraic(c) for c in result.candidates],
        "cells": [{"lower": None if c.lower is None else index[id(c.lower)],
                   "upper": None if c.upper is None else index[id(c.upper)],
                   "sample": encode.rational(c.sample), "holds": c.holds} for c in result.cells],
        "points": [{"value": encode.rational(v), "holds": h, "reason": why}
                   for v, h, why in result.points],
    }


def special_criterion_certificate(analysis: Analysis, question: Question) -> dict:
    """Step 4 at each special parameter value, level by level up to its ``k``."""
    entries = []
    for value, k in sorted(analysis.special().items()):
        levels = []
        for level in range(k + 1):
            radius = QQ(analysis.scheme.arity) ** (-level)
            divisor = leading_divisor(analysis.scheme.arity, level, analysis.charpolys()[0].parent())
            holds, why = decide_at(value, level, radius, divisor, analysis.charpolys())
            levels.append({"level": level, "holds": holds, "reason": why})
        entries.append({"value": encode.rational(value), "k": k, "levels": levels})
    return {"special": entries}


def precision_certificate(analysis: Analysis, question: Question) -> dict:
    scheme = analysis.scheme
    return {"generic_degree": reproduction_degree(scheme),
            "special": [{"value": encode.rational(v), "degree": d}
                        for v, d in reproduction_special_values(scheme)]}


def criterion_cells(analysis: Analysis, level: int) -> list[tuple[Any, Any]]:
    """The holding cells of Huang's criterion at ``level`` (rational enclosures of their ends): the
    smoothness search window is taken around them (never around a published range)."""
    try:
        found = criterion_set(analysis.scheme.arity, level, analysis.charpolys(),
                              [factors for _, factors in analysis.eigen()],
                              analysis.factorization().k, analysis.special())
    except ValueError:  # no local matrices (e.g. a non-interpolatory even-width mask)
        return []
    return [(None if c.lower is None else c.lower.lo, None if c.upper is None else c.upper.hi)
            for c in found.cells if c.holds]


def continuity_certificate(analysis: Analysis, question: Question) -> dict:
    """The exact smoothness criterion (``smoothness``), with Hoelder exponents at the special values."""
    return analysis.continuity(int(question.options["level"]))


def special_continuity_certificate(analysis: Analysis, question: Question) -> dict:
    """The continuity class by the exact criterion at each special value (``smoothness.point_class``);
    the checker reads the value the claim names."""
    return {"values": [smoothness.point_class(analysis.scheme, v) for v in sorted(analysis.special())]}


def step4_certificate(analysis: Analysis, question: Question) -> dict:
    """Step 4 at level ``j`` with the bound as printed (``1/a^k``, ``k`` from Step 3) and with the
    bound ``1/a^j`` of the paper's applications."""
    level, k = int(question.options["level"]), analysis.factorization().k
    return {"level": level, "k": k,
            "printed": criterion_body(analysis, level, QQ(analysis.scheme.arity) ** (-k)),
            "corrected": criterion_body(analysis, level)}


def criterion_endpoint_certificate(analysis: Analysis, question: Question) -> dict:
    """The criterion set at the claim's level; the checker reads the asked endpoint from it."""
    return criterion_body(analysis, int(question.options["level"]))


def max_level_certificate(analysis: Analysis, question: Question) -> dict:
    """The highest level at which Step 4 holds for some parameter value: a witness there, the
    (empty) sets of every higher level up to ``k``, and the decisions at the special values above."""
    scheme, k = analysis.scheme, analysis.factorization().k
    levels = {}
    for level in range(k + 1):
        levels[level] = criterion_body(analysis, level)
    nonempty = [level for level, body in levels.items()
                if any(c["holds"] for c in body["cells"]) or any(p["holds"] for p in body["points"])]
    top = max(nonempty) if nonempty else -1
    special = []
    for value, k_value in sorted(analysis.special().items()):
        decisions = []
        for level in range(k + 1, k_value + 1):
            divisor = leading_divisor(scheme.arity, level, analysis.charpolys()[0].parent())
            holds, why = decide_at(value, level, QQ(scheme.arity) ** (-level), divisor, analysis.charpolys())
            decisions.append({"level": level, "holds": holds, "reason": why})
        special.append({"value": encode.rational(value), "k": k_value, "levels": decisions})
    above = [p for e in special for p in e["levels"] if p["holds"]]
    if above:
        top = max(top, max(p["level"] for p in above))
    witness = None
    if top in levels:
        body = levels[top]
        witness = next((c["sample"] for c in body["cells"] if c["holds"]),
                       next((p["value"] for p in body["points"] if p["holds"]), None))
    elif top > k:
        witness = next(e["value"] for e in special for p in e["levels"] if p["holds"] and p["level"] == top)
    return {"k_generic": k, "level": top, "witness": witness,
            "higher": [levels[level] for level in range(top + 1, k + 1)], "special": special}


def max_continuity_certificate(analysis: Analysis, question: Question) -> dict:
    """The highest continuity class the family reaches: Huang's criterion bounds it from above (it is
    necessary), the exact criterion shows the bound attained (a certified piece at that level)."""
    criterion = max_level_certificate(analysis, question)
    top = criterion["level"]
    return {"criterion": criterion, "continuity": analysis.continuity(top) if top >= 0 else None}


DERIVATIONS: dict[str, Callable[[Analysis, Question], dict]] = {
    "mask": mask_certificate,
    "width": mask_certificate,
    "local_order": local_order_certificate,
    "local_matrix": local_matrix_certificate,
    "eigenvalues": eigenvalues_certificate,
    "factorization": factorization_certificate,
    "special_eigenvalues": special_eigenvalues_certificate,
    "criterion": criterion_certificate,
    "special_criterion": special_criterion_certificate,
    "precision": precision_certificate,
    "continuity": continuity_certificate,
    "special_continuity": special_continuity_certificate,
    "step4": step4_certificate,
    "criterion_endpoint": criterion_endpoint_certificate,
    "max_level": max_level_certificate,
    "max_continuity": max_continuity_certificate,
    "difference_spectrum": difference.difference_spectrum_certificate,
    "windows": difference.windows_certificate,
    "rules": difference.rules_certificate,
    "construction": construction.construction_certificate,
    "bspline": lambda analysis, question: background.bspline_data(question),
    "column_indexing": mask_certificate,
}


def romani_certificate(analyses: dict[str, Analysis], question: Question) -> dict:
    """Remark 1 on each listed scheme: its mask and Huang's and Romani's ``d_k`` side by side."""
    return {"schemes": [{"scheme": key, "arity": analyses[key].scheme.arity,
                         "parameter": str(analyses[key].scheme.parameter), "mask": analyses[key].mask,
                         **difference.romani_certificate(analyses[key], question)}
                        for key in question.options["schemes"]]}


#: derivations of claims that name several schemes (option ``schemes``): they get all the analyses
MULTI_SCHEME: dict[str, Callable[[dict[str, Analysis], Question], dict]] = {
    "romani": romani_certificate,
    "sufficiency": iff.sufficiency_certificate,
    "necessity": iff.necessity_certificate,
    "stencil_sums": background.stencil_sums_certificate,
    "tradeoff": background.tradeoff_certificate,
}


def certificate_path(out_dir: Path, claim_id: str) -> Path:
    paper, place = claim_id.split(":", 1)
    return out_dir / paper / f"{place}.json"


#: what a derivation gives for one claim: ``(scheme, fields, body)``, ``fields`` being the scheme's
#: definition for the checker to rebuild (``arity``, ``parameter``, ``mask``; empty for a claim on
#: several schemes or none), or ``None`` for a claim checked without a certificate
Derived = tuple[str, dict, dict] | None


def envelope(question: Question, scheme: str, fields: dict, body: dict) -> dict:
    """The one certificate envelope (checks/FORMAT.md, "Certificates"): what the checker compares
    before anything else (``format``, ``claim``, ``kind``, ``scheme``), the scheme's definition, the body."""
    return {"format": FORMAT, "claim": question.id, "kind": question.kind, "scheme": scheme, **fields, **body}


def derive_claims(transcription: Path, definitions: Definitions, out_dir: Path,
                  derive_one: Callable[[Question], Derived]) -> int:
    """The one driver of both papers: each claim's certificate in ``out_dir/<paper>/<place>.json``;
    the paper's folder is replaced only once every certificate has been derived. A definition that
    does not make sense stops the run with a message naming the transcription and the claim."""
    done = encode.progress(f"{definitions.paper}: claims", len(definitions.questions))
    with encode.staged(out_dir, definitions.paper) as staging:
        for question in definitions.questions:
            next(done)
            try:
                derived = derive_one(question)
            except (KeyError, ValueError) as error:
                if isinstance(error, DefinitionError):
                    raise
                raise DefinitionError(f"{transcription}: claim {question.id}: {error}") from None
            if derived is not None:
                encode.write(certificate_path(staging, question.id), envelope(question, *derived))
    return len(definitions.questions)


def derive_paper(transcription: Path, out_dir: Path,
                 derivations: dict[str, Callable[[Analysis, Question], dict]] = DERIVATIONS) -> int:
    """Huang 2006: one certificate per claim of the transcription (``DERIVATIONS``, ``MULTI_SCHEME``)."""
    definitions: Definitions = load_definitions(transcription)
    analyses = {key: Analysis(Scheme.from_definition(d)) for key, d in definitions.schemes.items()}
    for analysis in analyses.values():
        analysis.transcription = transcription  # read by derivations of definitions beyond the rules

    def derive_one(question: Question) -> Derived:
        if question.kind in MULTI_SCHEME:
            return "", {}, MULTI_SCHEME[question.kind](analyses, question)
        if question.kind not in derivations:
            return None  # a claim checked without a certificate (e.g. a citation)
        analysis = analyses[question.scheme]
        return question.scheme, {"arity": analysis.scheme.arity, "parameter": str(analysis.scheme.parameter),
                                 "mask": analysis.mask}, derivations[question.kind](analysis, question)

    return derive_claims(transcription, definitions, out_dir, derive_one)
