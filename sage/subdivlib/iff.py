"""Huang's central claims read as printed (Theorems 1 and 2, Step 4, Section 1.2): the scheme is
``C^k`` *if and only if* ``d_k`` is a Laurent polynomial and ``rho(D_k) < 1`` (the criterion of Step 4
at level ``k``). Each direction is tested on instances ``(scheme, k)``.

- *If* (sufficiency): a counterexample is a rational parameter value where the criterion holds at level
  ``k`` while a product ``T_w`` of the level-``k`` difference scheme ``q_k = a^k m / sigma_a^(k+1)`` has
  ``rho(T_w) >= 1``, so that the JSR is ``>= 1`` and the scheme is not ``C^k`` (for ``k >= 1`` given stable
  shifts, which the checker certifies for interpolatory masks). Searched, in every holding cell of the
  criterion: its sample, ``GRID`` evenly spaced rationals and ``ENDS`` towards each end; at each
  value where the criterion holds exactly, the word of largest spectral radius up to the search length
  (floats choose the word, Schur-Cohn decides). The counts are recorded: they say what was tried.
- *Only if* (necessity): the certificate names, per instance, the criterion and continuity claims whose
  certificates the checker reads; it checks that every certified ``C^k`` piece lies inside the
  criterion set.
"""
from __future__ import annotations

from typing import Any

from sage.all__sagemath_modules import QQ

from . import encode, jsr
from .contraction import FloatFamily
from .criterion import criterion_set, decide_at, leading_divisor, roots_inside
from .refutation import charpoly
from .smoothness import Limits, word_length
from .transition import difference_scheme

GRID = 128  # evenly spaced rationals per holding cell of the criterion
ENDS = 24  # rationals at distances 2^-i (i = 2..ENDS+1) of the cell's length from each end
SEARCH = Limits(word_length=10)  # words up to length 10 (binary), 6 (ternary)


def _candidates(cell: Any) -> list[Any]:
    """The cell's sample, ``GRID`` evenly spaced rationals inside its rational enclosure, and ``ENDS``
    rationals towards each end (where the JSR reaches 1 first); values outside the cell itself are
    discarded by the exact criterion."""
    lo = cell.lower.lo if cell.lower is not None else cell.sample - 1
    hi = cell.upper.hi if cell.upper is not None else cell.sample + 1
    towards = [QQ(2) ** (-i) for i in range(2, ENDS + 2)]
    return ([QQ(cell.sample)] + [lo + (hi - lo) * QQ(i) / (GRID + 1) for i in range(1, GRID + 1)]
            + [lo + (hi - lo) * x for x in towards] + [hi - (hi - lo) * x for x in towards])


def sufficiency_instance(analysis: Any, level: int, limits: Limits = SEARCH) -> dict:
    """One instance of the search for a counterexample to "criterion at level ``k`` implies ``C^k``"."""
    scheme = analysis.scheme
    a = scheme.arity
    found = criterion_set(a, level, analysis.charpolys(), [f for _, f in analysis.eigen()],
                          analysis.factorization().k, analysis.special())
    cells = [c for c in found.cells if c.holds]
    ds = difference_scheme(scheme, level)
    length = word_length(a, limits)
    radius, divisor = QQ(a) ** (-level), leading_divisor(a, level, analysis.charpolys()[0].parent())
    tried = holding = 0
    witness = None
    family = FloatFamily(ds) if ds is not None else None
    for cell in cells:
        for value in _candidates(cell):
            tried += 1
            if not decide_at(value, level, radius, divisor, analysis.charpolys())[0]:
                continue
            holding += 1
            rho, word = jsr.best_product(family.at(float(value)), length)
            if rho > 1 - 1e-9:
                at = tuple(m.apply_map(lambda c: c(value), QQ) for m in ds.matrices)
                if not roots_inside(charpoly(at, word), QQ(1)):
                    witness = {"value": encode.rational(value), "word": list(word)}
                    break
        if witness is not None:
            break
    return {"level": level, "witness": witness,
            "search": {"cells": len(cells), "values": tried, "criterion_holds": holding, "word_length": length}}


def sufficiency_certificate(analyses: dict[str, Any], question: Any) -> dict:
    """Per listed instance: the scheme (its mask, for the checker to rebuild) and the search."""
    entries = []
    for instance in question.options["instances"]:
        analysis = analyses[str(instance["scheme"])]
        entries.append({"scheme": str(instance["scheme"]), "arity": analysis.scheme.arity,
                        "parameter": str(analysis.scheme.parameter), "mask": analysis.mask,
                        **sufficiency_instance(analysis, int(instance["level"]))})
    return {"instances": entries}


def necessity_certificate(analyses: dict[str, Any], question: Any) -> dict:
    """Per listed instance: the claims whose criterion and continuity certificates the checker reads."""
    return {"instances": [{"scheme": str(i["scheme"]), "level": int(i["level"]),
                           "criterion": str(i["criterion"]), "continuity": str(i["continuity"])}
                          for i in question.options["instances"]]}
