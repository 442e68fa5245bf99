"""Derivations for statements the papers quote or rely on (checks/subdivcheck/kinds/background.py):
the two-scale relation of the cardinal B-splines, the stencil sums, and the claims that Huang's
Remark 6 combines (the checker reads their certificates).
"""
from __future__ import annotations

from typing import Any

from sage.all__sagemath_modules import QQ, PolynomialRing, binomial, factorial, matrix, vector

from . import encode


def bspline_pieces(n: int) -> list[Any]:
    """``N_n`` on ``[i, i+1]`` for ``i = 0..n``: ``1/n! sum_{j <= i} (-1)^j binom(n+1, j) (x - j)^n``."""
    x = PolynomialRing(QQ, "x").gen()
    return [sum((-1) ** j * binomial(n + 1, j) * (x - j) ** n for j in range(i + 1)) / factorial(n)
            for i in range(n + 1)]


def two_scale(n: int) -> list[Any]:
    """The coefficients ``c_0..c_{n+1}`` of ``N_n(x) = sum_k c_k N_n(2x - k)``, solved from the
    polynomial identity on each half-interval ``[h/2, (h+1)/2]`` (where ``N_n(2x-k)`` is piece ``h-k`` at ``2x-k``)."""
    pieces = bspline_pieces(n)
    x = pieces[0].parent().gen()
    rows, rhs = [], []
    for h in range(2 * n + 2):
        scaled = [pieces[h - k](2 * x - k) if 0 <= h - k <= n else 0 * x for k in range(n + 2)]
        for e in range(n + 1):
            rows.append([p[e] for p in scaled])
            rhs.append(pieces[h // 2][e])
    return list(matrix(QQ, rows).solve_right(vector(QQ, rhs)))


def bspline_data(question: Any) -> dict:
    return {"splines": [{"degree": int(n), "pieces": [encode.poly(p) for p in bspline_pieces(int(n))],
                         "coefficients": [encode.rational(c) for c in two_scale(int(n))]}
                        for n in question.options["degrees"]]}


def stencil_sums_certificate(analyses: dict[str, Any], question: Any) -> dict:
    """Per listed scheme: ``sum_i m_{a i + l}`` for ``l = 0..a-1`` (``l`` from the first mask entry)."""
    entries = []
    for key in question.options["schemes"]:
        scheme = analyses[key].scheme
        low = scheme.support[0]
        sums = [sum((c for i, c in scheme.mask.items() if (i - low) % scheme.arity == l), scheme.ring(0))
                for l in range(scheme.arity)]
        entries.append({"scheme": key, "arity": scheme.arity, "parameter": str(scheme.parameter),
                        "mask": analyses[key].mask, "sums": [encode.poly(s) for s in sums]})
    return {"schemes": entries}


def tradeoff_certificate(analyses: dict[str, Any], question: Any) -> dict:
    """The claims whose certificates the checker combines (precision, family class, class at a value)."""
    return {"instances": [{key: str(i[key]) for key in ("scheme", "precision", "max_continuity", "special_continuity")}
                          for i in question.options["instances"]]}
