"""The exact smoothness criterion for a one-parameter family, with certificates (docs/DESIGN.md,
"The exact smoothness criterion"; issue #5).

``S`` is ``C^k`` where the level-``k`` difference scheme ``q_k = a^k m / sigma_a^{k+1}`` is contractive,
i.e. the joint spectral radius of its transition matrices is ``< 1`` (``transition``). The prover
never sees a published range: it scans a window around Huang's level-``k`` criterion set, then
- refutes (``refutation``): for the words of largest spectral radius found at scan points, the exact
  cells of the parameter line where ``rho(T_w) >= 1``; their ends are the sharp boundaries;
- proves (``contraction``): closed rational intervals, each with a polytope norm in which every
  ``T_e(t)`` contracts: a piece at the centre of each region where the scan found ``rho < 1``, then a
  chain of pieces towards each end, each reaching the previous one exactly (for an affine family the
  polytope norm is convex in ``t``, so a piece is as long as its norm stays below 1 at both ends);
- reports the Hoelder exponent ``-log_a JSR`` of the un-scaled difference scheme ``m / sigma^n``
  (``n`` the multiplicity of ``sigma_a`` there) at the special parameter values, as an interval.
Floats choose words, vertices and pieces; every reported fact is verified exactly. All limits are
counts (never times), so the certificates are deterministic; what is not reached is left open.
"""
from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np
from sage.all__sagemath_modules import QQ, QQbar, PolynomialRing

from . import contraction, encode, jsr, parametric, perturbation
from .criterion import roots_inside
from .refutation import WordCells, charpoly, not_stable_at, refuted_intervals, word_cells
from .scheme import Scheme
from .transition import DifferenceScheme, difference_scheme


@dataclass(frozen=True)
class Limits:
    scan_points: int = 160  # uniformly over the window
    word_length: int = 8  # exhaustive product search (binary; shorter for higher arity)
    max_words: int = 6  # refuting words
    max_vertices: int = 120
    max_polytopes: int = 260  # polytope constructions per claim
    min_width: float = 1e-5  # relative to the region: a chain stops at steps finer than this


@dataclass
class Cover:
    pieces: list[contraction.Piece] = field(default_factory=list)
    polytopes: int = 0
    exhausted: bool = False


def word_length(arity: int, limits: Limits) -> int:
    """Exhaustive search over about ``2^L`` words whatever the arity."""
    return max(2, int(limits.word_length * np.log(2) / np.log(arity)))


def scan(family: contraction.FloatFamily, window: tuple[float, float], points: int,
         length: int) -> list[tuple[float, float, tuple[int, ...]]]:
    lo, hi = window
    result = []
    for t in np.linspace(lo, hi, points):
        rho, word = jsr.best_product(family.at(float(t)), length)
        result.append((float(t), rho, word))
    return result


def _inside(t: float, intervals: list[tuple[float, float]]) -> bool:
    return any(lo < t < hi for lo, hi in intervals)


def refute(ds: DifferenceScheme, samples: list, limits: Limits) -> list[WordCells]:
    found: list[WordCells] = []
    covered: list[tuple[float, float]] = []
    for t, rho, word in samples:
        if rho > 1 - 1e-9 and not _inside(t, covered) and len(found) < limits.max_words:
            if any(c.word == word for c in found):
                continue
            cells = word_cells(ds.matrices, word)
            found.append(cells)
            covered += refuted_intervals(cells)
    return found


def true_regions(samples: list, refuted: list[tuple[float, float]]) -> list[tuple[float, float]]:
    """Maximal runs of scan points with ``rho < 1`` numerically, widened to the neighbouring scan
    points (the region ends lie between)."""
    regions, start = [], None
    good = [rho < 1 - 1e-7 and not _inside(t, refuted) for t, rho, _ in samples]
    for i, ok in enumerate(good + [False]):
        if ok and start is None:
            start = i
        if not ok and start is not None:
            lo = samples[max(start - 1, 0)][0]
            hi = samples[min(i, len(samples) - 1)][0]
            regions.append((lo, hi))
            start = None
    return regions


def _dyadic(x: float, step: float) -> Any:
    """A dyadic rational near ``x`` with denominator about ``1/step``."""
    p = max(0, int(np.ceil(-np.log2(max(step, 1e-300)))))
    return QQ(int(np.round(x * 2**p))) / 2**p


def _inward(x: float, step: float, up: bool) -> Any:
    """A dyadic rational with denominator about ``1/step``, ``>= x`` (``up``) or ``<= x``."""
    p = max(0, int(np.ceil(-np.log2(max(step, 1e-300)))))
    return QQ(int(np.ceil(x * 2**p) if up else np.floor(x * 2**p))) / 2**p


#: where ``mu`` is placed between ``rho`` (best product) and 1 for the search polytope, first try first
MU_FRACTIONS = (0.5, 0.8, 0.95)


def grow(ds: DifferenceScheme, family: contraction.FloatFamily, c: float, lo: Any, hi: Any,
         length: int, limits: Limits, cover: Cover, anchor: str | None = None) -> contraction.Piece | None:
    """One certified piece around ``c`` inside ``[lo, hi]``: a polytope built at ``c``, and the segment
    on which it still contracts: for an affine family ``contraction.convex_segment`` (the exact check at
    the two ends decides the whole segment), otherwise (or where a basis at ``c`` is degenerate) a
    first-order width checked on the Bernstein coefficients. ``anchor`` (``"lo"``/``"hi"``): the piece
    must reach that end exactly."""
    mats = family.at(c)
    rho, word = jsr.best_product(mats, length)
    if rho >= 1:
        return None
    for fraction in MU_FRACTIONS:
        if cover.polytopes >= limits.max_polytopes:
            cover.exhausted = True
            return None
        cover.polytopes += 1
        polytope = jsr.invariant_polytope(mats, rho + (1 - rho) * fraction, jsr.leading_vectors(mats, word),
                                          limits.max_vertices)
        if polytope is not None:
            break
    else:
        return None
    vertices = contraction.rational_vertices(polytope.vertices)
    segment = contraction.convex_segment(family, c, vertices, float(lo), float(hi)) if ds.degree <= 1 else None
    if segment is not None:
        tries = [segment]
    else:  # non-affine, or a degenerate basis at c: the first-order width, checked exactly
        half = contraction.allowed_halfwidth(family, c, polytope)
        tries = [(c - half, c + half, None), (c - half / 4, c + half / 4, None)]
    for left, right, bases in tries:
        step = max(right - left, 1e-300) / 64
        a = lo if left <= float(lo) else _inward(left, step, True)
        b = hi if right >= float(hi) else _inward(right, step, False)
        if (anchor == "lo" and a != lo) or (anchor == "hi" and b != hi):
            continue
        piece = contraction.certify(ds, a, b, vertices, bases) if a < b else None
        if piece is not None:
            return piece
    return None


def sweep(ds: DifferenceScheme, family: contraction.FloatFamily, start: Any, end: Any, width: float,
          min_width: float, length: int, limits: Limits, cover: Cover) -> Any:
    """Chain pieces from the rational ``start`` towards ``end`` (either side), each reaching exactly the
    previous one; returns how far the chain got. The step halves where no piece reaches back (towards
    an end of the true region, where the JSR tends to 1, the pieces shrink), down to ``min_width``."""
    forward = end > start
    h, x = width * 0.45, start
    while x != end and h >= min_width and not cover.exhausted:
        c = float(x) + (h if forward else -h)
        if (c >= float(end)) == forward:
            c = (float(x) + float(end)) / 2
        lo, hi = (x, end) if forward else (end, x)
        piece = grow(ds, family, c, lo, hi, length, limits, cover, "lo" if forward else "hi")
        if piece is None:
            h /= 2
            continue
        cover.pieces.append(piece)
        reached = piece.hi if forward else piece.lo
        h, x = 0.45 * float(abs(reached - x)), reached
    return x


def cover_region(ds: DifferenceScheme, family: contraction.FloatFamily, lo: Any, hi: Any,
                 min_width: float, spacing: float, length: int, limits: Limits, cover: Cover) -> None:
    """Certify ``[lo, hi]`` up to its ends: a piece at the centre, then a chain of pieces to each side
    (``sweep``); where a chain stalls more than two scan spacings before the end, the same on the rest
    (a centre piece there, chains back to the stall and on to the end)."""
    if hi - lo < 2 * min_width or cover.exhausted:
        return
    centre = (lo + hi) / 2
    piece = grow(ds, family, float(centre), lo, hi, length, limits, cover)
    if piece is None:
        if hi - lo >= 4 * spacing:
            cover_region(ds, family, lo, centre, min_width, spacing, length, limits, cover)
            cover_region(ds, family, centre, hi, min_width, spacing, length, limits, cover)
        return
    cover.pieces.append(piece)
    width = float(piece.hi - piece.lo)
    reached = sweep(ds, family, piece.lo, lo, width, min_width, length, limits, cover)
    if float(reached - lo) > 2 * spacing:  # the rest, at most half of [lo, hi]: the recursion ends
        cover_region(ds, family, lo, reached, min_width, spacing, length, limits, cover)
    reached = sweep(ds, family, piece.hi, hi, width, min_width, length, limits, cover)
    if float(hi - reached) > 2 * spacing:
        cover_region(ds, family, reached, hi, min_width, spacing, length, limits, cover)


def prove(ds: DifferenceScheme, family: contraction.FloatFamily, regions: list[tuple[float, float]],
          limits: Limits, length: int, spacing: float) -> Cover:
    cover = Cover()
    for lo, hi in regions:
        width = hi - lo
        step = width / 4096
        cover_region(ds, family, _dyadic(lo, step), _dyadic(hi, step), limits.min_width * width, spacing,
                     length, limits, cover)
    cover.pieces.sort(key=lambda p: (p.lo, p.hi))
    return cover


def outside_count(chi: Any, value: Any) -> int:
    """The number of roots (with multiplicity) of ``chi(x; value)`` of modulus ``> 1`` (exact)."""
    specialised = chi.parent().change_ring(QQ)([c(value) for c in chi.list()])
    return sum(m for r, m in specialised.roots(QQbar) if abs(r) > 1)


def window_of(criterion_cells: list[tuple[Any, Any]], fallback: tuple[float, float]) -> tuple[float, float]:
    """The scan window: the hull of the finite ends of Huang's criterion cells, widened by a quarter
    of its width on each side."""
    ends = [float(x) for cell in criterion_cells for x in cell if x is not None]
    if len(ends) < 2 or max(ends) == min(ends):
        return fallback
    lo, hi = min(ends), max(ends)
    return lo - (hi - lo) / 4, hi + (hi - lo) / 4


#: scales ``mu / rho`` tried for the Hoelder polytope, tightest first
HOLDER_MARGINS = (1.0002, 1.001, 1.006)


def holder(scheme: Scheme, value: Any, power: int, limits: Limits) -> dict | None:
    """``-log_a JSR(m / sigma^n)`` at ``value``: a product for the lower bound of the JSR and a
    polytope for ``T_e / mu`` (``mu`` just above ``rho``, ``HOLDER_MARGINS``) for the upper bound."""
    ds = difference_scheme(scheme.specialize(value), power - 1, scale=False)
    if ds is None:
        return None
    family = contraction.FloatFamily(ds)
    mats = family.at(0.0)
    length = word_length(scheme.arity, limits)
    rho, word = jsr.best_product(mats, length)
    if rho <= 0:
        return None
    chi = charpoly(ds.matrices, word)
    radius = _lower_radius(chi, rho ** len(word))
    for margin in HOLDER_MARGINS:  # the tightest scale whose polytope certifies
        scale = _dyadic(rho * margin, rho / 65536)
        scaled = DifferenceScheme(ds.arity, ds.level, {n: c / scale for n, c in ds.coefficients.items()},
                                  ds.index, tuple(t / scale for t in ds.matrices))
        scaled_family = contraction.FloatFamily(scaled)
        polytope = contraction.build_polytope(scaled_family, 0.0, length, limits.max_vertices)
        piece = None if polytope is None else contraction.certify(scaled, QQ(0), QQ(0), contraction.rational_vertices(polytope.vertices))
        if piece is not None:
            return {"value": value, "power": power, "word": word, "charpoly": chi, "radius": radius,
                    "scale": scale, "piece": piece}
    return None


def _lower_radius(chi: Any, rho_word: float) -> Any:
    """``R <= rho(T_w)`` certified by Schur-Cohn at radius ``R``: ``rho(T_w)`` itself when it is the modulus
    of a rational eigenvalue, else the simplest dyadic within ``1e-9`` below it."""
    specialised = chi.parent().change_ring(QQ)([c(0) for c in chi.list()])
    for root, _ in sorted(specialised.roots(QQ), key=lambda rm: -abs(rm[0])):  # an exact rational radius
        if abs(float(abs(root)) - rho_word) <= 1e-12 * rho_word and not roots_inside(specialised, abs(root)):
            return abs(root)
    for digits in range(1, 48):
        step = QQ(1) / 2**digits
        candidate = QQ(int(np.floor(rho_word * (1 + 1e-12) / float(step)))) * step
        if candidate >= rho_word * (1 - 1e-9) and candidate > 0 and not roots_inside(specialised, candidate):
            return candidate
    return QQ(0)


def holder_entry(h: dict) -> dict:
    """The JSON form of a ``holder`` result."""
    return {"value": encode.rational(h["value"]), "power": h["power"], "word": list(h["word"]),
            "charpoly": encode.poly(h["charpoly"]), "radius": encode.rational(h["radius"]),
            "scale": encode.rational(h["scale"]), "piece": _piece(h["piece"])}


def continuity(scheme: Scheme, level: int, criterion_cells: list[tuple[Any, Any]],
               special: dict[Any, int], limits: Limits = Limits(), ends: bool = False) -> dict[str, Any]:
    """Everything the certificate of a continuity claim holds, as Sage objects (``derive`` encodes);
    ``ends``: also the parametric segments up to the exact ends (``parametric``)."""
    ds = difference_scheme(scheme, level)
    result: dict[str, Any] = {"ds": ds, "refutations": [], "cover": Cover(), "window": None,
                              "holder": [h for v, k in sorted(special.items())
                                         if (h := holder(scheme, v, k + 1, limits)) is not None]}
    if ds is None:
        return result
    family = contraction.FloatFamily(ds)
    window = window_of(criterion_cells, (-1.0, 1.0))
    length = word_length(scheme.arity, limits)
    samples = scan(family, window, limits.scan_points, length)
    refutations = refute(ds, samples, limits)
    refuted = [i for cells in refutations for i in refuted_intervals(cells)]
    result.update(window=window, refutations=refutations,
                  cover=prove(ds, family, true_regions(samples, refuted), limits, length,
                              (window[1] - window[0]) / limits.scan_points))
    result["outside"] = [[outside_count(cells.charpoly, s) if r else None
                          for s, r in zip(cells.samples, cells.refuted)] for cells in refutations]
    result["ends"] = parametric.close_ends(ds, merged(result["cover"].pieces), refutations, length) if ends else []
    return result


def merged(pieces: list[contraction.Piece]) -> list[tuple[Any, Any]]:
    """The union of the (sorted) closed pieces as disjoint closed intervals."""
    union: list[list[Any]] = []
    for p in pieces:
        if union and p.lo <= union[-1][1]:
            union[-1][1] = max(union[-1][1], p.hi)
        else:
            union.append([p.lo, p.hi])
    return [(lo, hi) for lo, hi in union]


def _piece(piece: contraction.Piece) -> dict:
    """Compact integer lists (checks/FORMAT.md): a vertex is ``"x1 x2 ... xn"``; ``bases[e][k]`` is one
    string of ``m`` comma-separated groups of ``n`` vertex indices (one group per vertex)."""
    return {"interval": [encode.rational(piece.lo), encode.rational(piece.hi)],
            "vertices": [" ".join(str(x) for x in v) for v in piece.vertices],
            "bases": [[",".join(" ".join(str(j) for j in group) for group in per_k) for per_k in per_e]
                      for per_e in piece.bases],
            "gamma": encode.rational(piece.gamma)}


def _end_piece(end: parametric.End) -> dict:
    """A closed-end piece (checks/FORMAT.md, "Closed-end pieces"): ``c``, ``b``, ``side``, then the piece's
    ``vertices``, ``bases`` (``b``'s coefficient included) and ``gamma`` (over the others), and ``gamma_b``."""
    fixed = end.attempt.fixed
    piece = _piece(fixed.piece)
    del piece["interval"]
    return {"c": encode.rational(fixed.c), "b": encode.algebraic(end.b), "side": end.side, **piece,
            "gamma_b": encode.rational(fixed.gamma_b)}


def _refutation(cells: WordCells, outside: list[int | None]) -> dict:
    return {"word": list(cells.word), "charpoly": encode.poly(cells.charpoly),
            "factors": [{"factor": encode.poly(f), "multiplicity": int(e)} for f, e in cells.factors],
            "crossings": [{"plus": encode.poly(c.plus), "minus": encode.poly(c.minus),
                           "circle": encode.poly(c.circle)} for c in cells.crossings],
            "everywhere": cells.everywhere, "candidates": [encode.algebraic(c) for c in cells.candidates],
            "cells": [{"sample": encode.rational(s), "refuted": r, "outside": o}
                      for s, r, o in zip(cells.samples, cells.refuted, outside)]}


def certificate(scheme: Scheme, level: int, criterion_cells: list[tuple[Any, Any]],
                special: dict[Any, int], limits: Limits = Limits(), ends: bool = False) -> dict[str, Any]:
    """The JSON body of a continuity certificate (checks/FORMAT.md)."""
    data = continuity(scheme, level, criterion_cells, special, limits, ends)
    ds, cover = data["ds"], data["cover"]
    body: dict[str, Any] = {
        "level": level, "divisible": ds is not None,
        "holder": [holder_entry(h) for h in data["holder"]],
    }
    if ds is None:
        return body
    low = min(ds.coefficients)
    body.update({
        "difference": {"q": encode.laurent(PolynomialRing(scheme.ring, "z")(
            [ds.coefficients.get(n, 0) for n in range(low, max(ds.coefficients) + 1)]), low),
            "index": list(ds.index)},
        "refutations": [_refutation(c, o) for c, o in zip(data["refutations"], data["outside"])],
        "pieces": [_piece(p) for p in cover.pieces],
        "certified": [[encode.rational(lo), encode.rational(hi)] for lo, hi in merged(cover.pieces)],
        "ends": [parametric.segment_entry(e.attempt.segment) for e in data["ends"] if e.attempt.segment],
        "perturbations": [perturbation.entry(e.attempt.perturbed) for e in data["ends"] if e.attempt.perturbed],
        "end_pieces": [_end_piece(e) for e in data["ends"] if e.attempt.fixed],
        "open_ends": [{"b": encode.algebraic(e.b), "side": e.side, "reason": e.attempt.reason}
                      for e in data["ends"] if not e.attempt.closed],
    })
    return body


def decide_point(ds: DifferenceScheme, value: Any, limits: Limits = Limits()) -> tuple[str, Any]:
    """``C^k`` at one rational parameter value: ``("refuted", word)`` with ``rho(T_w) >= 1`` shown by
    Schur-Cohn, ``("proved", piece)`` with a polytope norm, or ``("open", None)``."""
    family = contraction.FloatFamily(ds)
    length = word_length(ds.arity, limits)
    rho, word = jsr.best_product(family.at(float(value)), length)
    if rho > 1 - 1e-9 and not_stable_at(charpoly(ds.matrices, word), value):
        return "refuted", word
    polytope = contraction.build_polytope(family, float(value), length, limits.max_vertices)
    piece = None if polytope is None else contraction.certify(ds, QQ(value), QQ(value), contraction.rational_vertices(polytope.vertices))
    return ("proved", piece) if piece is not None else ("open", None)


def point_class(scheme: Scheme, value: Any, limits: Limits = Limits(), top: int = 8) -> dict:
    """The continuity class at one rational parameter value: ``C^k`` proved by a polytope at every
    level ``k < L`` and refuted at ``L`` (``sigma^{L+1}`` does not divide ``m``, or a product with
    ``rho(T_w) >= 1``); ``L`` is ``None`` where level ``top`` is reached or a level is left open."""
    at = scheme.specialize(value)
    proved, fails = [], None
    for level in range(top):
        ds = difference_scheme(at, level)
        if ds is None:
            fails = {"level": level, "divisible": False}
            break
        outcome, witness = decide_point(ds, value, limits)
        if outcome == "proved":
            proved.append({"level": level, "piece": _piece(witness)})
        elif outcome == "refuted":
            fails = {"level": level, "divisible": True, "word": list(witness),
                     "charpoly": encode.poly(charpoly(ds.matrices, witness))}
            break
        else:
            break
    return {"value": encode.rational(value), "proved": proved, "fails": fails}
