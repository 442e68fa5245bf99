"""Exact upper bounds: a polytope norm in which every transition matrix contracts, on a parameter
interval ``[lo, hi]`` (a point when ``lo == hi``).

With integer vertices ``v_1..v_m`` spanning ``R^n`` and ``P = absconv(v_i)``: if every ``T_e(t) v_i`` lies
in ``gamma P`` with ``gamma < 1``, then ``T_e(t) P subset gamma P``, the polytope norm of every product of
length ``L`` is ``<= gamma^L``, so ``JSR <= gamma < 1``. Over an interval, ``T_e(t) = sum_k B_k b_k(t)``
in the Bernstein basis of degree ``d`` on ``[lo, hi]`` (``b_k >= 0``, ``sum b_k = 1``), so
``T_e(t) v_i`` is a convex combination of the ``B_k v_i`` and it suffices that each ``B_k v_i`` is in
``gamma P``. Membership is shown by ``n`` vertex indices ``S``: the exact solution ``c`` of
``V_S c = B_k v_i`` has ``sum |c| < 1``. Floats only choose the vertices and the indices.
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np
from sage.all__sagemath_modules import QQ, PolynomialRing, binomial, matrix, vector

from . import jsr
from .transition import DifferenceScheme

SCALE = 2**24


@dataclass
class Piece:
    lo: Any
    hi: Any
    vertices: list[list[int]]  # columns
    bases: list[list[list[list[int]]]]  # [e][k][i] -> n vertex indices
    gamma: Any  # max sum |c| (exact)


class FloatFamily:
    """``T_e(t) = sum_j t^j C_{e,j}`` in floating point, for the search."""

    def __init__(self, ds: DifferenceScheme):
        self.ds = ds
        d = ds.degree
        self.coefficients = [[np.array([[float(e[j]) for e in row] for row in t.rows()], dtype=float)
                              for j in range(d + 1)] for t in ds.matrices]

    def at(self, t: float) -> list[np.ndarray]:
        return [sum((c * t**j for j, c in enumerate(cs)), np.zeros_like(cs[0])) for cs in self.coefficients]

    def derivative(self, t: float) -> list[np.ndarray]:
        return [sum((j * c * t ** (j - 1) for j, c in enumerate(cs) if j > 0), np.zeros_like(cs[0]))
                for cs in self.coefficients]


def bernstein(m: Any, lo: Any, hi: Any, degree: int) -> list[Any]:
    """Bernstein coefficient matrices of ``m(t)`` (over QQ[t]) of the given degree on ``[lo, hi]``."""
    if lo == hi or degree == 0:
        return [m.apply_map(lambda e: QQ(e(lo)))]
    s_ring = PolynomialRing(QQ, "s")
    s = s_ring.gen()
    power = [m.apply_map(lambda e, j=j: QQ(s_ring(e(lo + (hi - lo) * s))[j])) for j in range(degree + 1)]
    return [sum((binomial(k, j) / binomial(degree, j)) * power[j] for j in range(k + 1))
            for k in range(degree + 1)]


def rational_vertices(polytope: np.ndarray) -> list[list[int]]:
    """Integer vertices (columns), scaled by a common factor; zero and repeated columns dropped."""
    scaled = np.round(polytope / np.abs(polytope).max() * SCALE).astype(np.int64)
    seen, columns = set(), []
    for i in range(scaled.shape[1]):
        column = tuple(int(x) for x in scaled[:, i])
        if any(column) and column not in seen:
            seen.add(column)
            columns.append(list(column))
    return columns


def verify(ds: DifferenceScheme, lo: Any, hi: Any, vertices: list[list[int]],
           bases: list[list[list[list[int]]]] | None, reach: int | None = None) -> tuple[Any, Any, list] | None:
    """Exact check; returns ``(gamma, gamma_reach, bases)`` (``bases`` completed by LP where not given), or
    ``None``. ``reach``: the index of the Bernstein coefficient whose images may reach norm 1 (the end
    ``b`` of a closed-end piece; ``gamma_reach`` their largest norm); ``gamma < 1`` is over the others."""
    v = matrix(QQ, vertices).transpose()
    n, m = v.nrows(), v.ncols()
    if v.rank() < n:
        return None
    floats = np.array(v, dtype=float) / SCALE
    inverses: dict[tuple[int, ...], Any] = {}
    gamma, gamma_reach, chosen = QQ(0), QQ(0), []
    degree = ds.degree if lo != hi else 0
    for e, t in enumerate(ds.matrices):
        per_e = []
        for k, b in enumerate(bernstein(t, lo, hi, degree)):
            closed = k == reach  # the norm allowed: <= 1 at b, < 1 elsewhere
            per_k = []
            images = b * v
            for i in range(m):
                x = images.column(i)
                basis = bases[e][k][i] if bases and len(bases[e]) == degree + 1 else None
                value = _solve(v, inverses, basis, x) if basis else None
                if value is None or not _within(value, closed):
                    _, support = jsr.minimal_norm(floats, np.array(x, dtype=float) / SCALE)
                    basis = _complete(v, support) if support else None
                    value = _solve(v, inverses, basis, x) if basis else None
                    if value is None or not _within(value, closed):
                        return None
                if closed:
                    gamma_reach = max(gamma_reach, value)
                else:
                    gamma = max(gamma, value)
                per_k.append(list(basis))
            per_e.append(per_k)
        chosen.append(per_e)
    return gamma, gamma_reach, chosen


def _within(value: Any, closed: bool) -> bool:
    return value <= 1 if closed else value < 1


def _complete(v: Any, support: list[int]) -> list[int] | None:
    """The distinct indices of ``support``, completed (in index order) to ``n`` independent vertices."""
    chosen: list[int] = []
    for j in list(dict.fromkeys(support)) + list(range(v.ncols())):
        if j not in chosen and v.matrix_from_columns(chosen + [j]).rank() == len(chosen) + 1:
            chosen.append(j)
        if len(chosen) == v.nrows():
            return sorted(chosen)
    return None


def _solve(v: Any, inverses: dict, basis: list[int], x: Any) -> Any:
    key = tuple(basis)
    if key not in inverses:
        sub = v.matrix_from_columns(list(key))
        inverses[key] = ~sub if sub.is_invertible() else None
    inverse = inverses[key]
    if inverse is None:
        return None
    return sum(abs(c) for c in inverse * vector(QQ, x))


def build_polytope(family: FloatFamily, t: float, max_length: int, max_vertices: int,
                   mu: float | None = None) -> jsr.Polytope | None:
    mats = family.at(t)
    rho, word = jsr.best_product(mats, max_length)
    if rho >= 1:
        return None
    mu = mu if mu is not None else rho + (1 - rho) / 2
    return jsr.invariant_polytope(mats, mu, jsr.leading_vectors(mats, word), max_vertices)


def certify(ds: DifferenceScheme, lo: Any, hi: Any, vertices: list[list[int]],
            bases: list | None = None) -> Piece | None:
    """The exact check of ``verify`` as a ``Piece`` (``bases``: suggested, completed where they fail)."""
    result = verify(ds, lo, hi, vertices, bases)
    if result is None:
        return None
    gamma, _, chosen = result
    return Piece(lo, hi, vertices, chosen, gamma)


@dataclass
class EndPiece:
    """A closed-end piece: ``piece`` (on the segment between ``c`` and ``b``, its ``gamma < 1`` over the
    Bernstein coefficients other than ``T_e(b)``) and ``gamma_b = max_e ||T_e(b)||_P <= 1``."""
    c: Any
    b: Any  # the rational end, where the JSR reaches 1
    side: str  # "hi": b above c, "lo": below
    piece: Piece
    gamma_b: Any


def cross_polytope(n: int) -> list[list[int]]:
    """The vertices ``e_1 .. e_n`` of the cross-polytope: its norm is ``||x||_1``, and the polytope norm
    of a matrix its largest column sum of moduli."""
    return [[int(i == j) for i in range(n)] for j in range(n)]


def certify_end(ds: DifferenceScheme, c: Any, b: Any, side: str, vertices: list[list[int]]) -> EndPiece | None:
    """A fixed polytope norm up to the rational end ``b`` (docs/DESIGN.md, "The exact smoothness
    criterion"): ``||T_e(b)||_P <= 1`` and ``< 1`` at the other Bernstein coefficients on the segment, so
    ``||T_e(t)||_P < 1`` on ``[c, b)`` (``T_e(t)`` a convex combination with weight below 1 on ``T_e(b)``)
    and the JSR is below 1 there, the end itself excluded."""
    lo, hi = (c, b) if side == "hi" else (b, c)
    if ds.degree < 1 or not lo < hi:
        return None
    result = verify(ds, lo, hi, vertices, None, ds.degree if side == "hi" else 0)
    if result is None:
        return None
    gamma, gamma_b, chosen = result
    return EndPiece(c, b, side, Piece(lo, hi, vertices, chosen, gamma), gamma_b)


def allowed_halfwidth(family: FloatFamily, t: float, polytope: jsr.Polytope) -> float:
    """How far from ``t`` the polytope should still contract: the margin ``1 - mu`` over the
    polytope norm of ``dT_e/dt`` (a first-order estimate; the exact check decides)."""
    slope = jsr.polytope_norm_of(polytope.vertices, family.derivative(t))
    return (1 - polytope.mu) / max(slope, 1e-12) * 0.8


def _reach(c0: np.ndarray, d: np.ndarray, target: float) -> float:
    """The largest ``s >= 0`` with ``sum |c0 + s d| <= target`` (a convex piecewise-linear function
    of ``s``, ``<= target`` at ``0``); ``inf`` when it never exceeds it."""
    breaks = sorted({float(-a / b) for a, b in zip(c0, d) if b != 0 and -a / b > 0}) + [np.inf]
    s, g = 0.0, float(np.abs(c0).sum())
    for p in breaks:
        middle = s + 1.0 if p == np.inf else (s + p) / 2
        slope = float(np.sum(np.sign(c0 + middle * d) * d))
        if slope > 0 and s + (target - g) / slope <= p:
            return s + (target - g) / slope
        if p == np.inf:
            return np.inf
        s, g = p, float(np.abs(c0 + p * d).sum())
    return np.inf


def _reaches(family: FloatFamily, t: float, vertices: np.ndarray, sign: int,
             target: float) -> tuple[float, list[list[list[int]]]] | None:
    """How far from ``t`` towards ``sign`` (``+1``/``-1``) every ``T_e(s) v_i`` keeps ``sum |c| <= target``
    in the bases optimal at ``t`` (``T_e`` affine), and those bases ``[e][i]``."""
    reach, bases = np.inf, []
    for m, slope in zip(family.at(t), family.derivative(t)):
        per_e = []
        for i in range(vertices.shape[1]):
            x = m @ vertices[:, i]
            _, basis = jsr.minimal_norm(vertices, x)
            if basis is None or len(set(basis)) < len(basis):
                return None
            try:
                c0 = np.linalg.solve(vertices[:, basis], x)
                d = np.linalg.solve(vertices[:, basis], slope @ vertices[:, i])
            except np.linalg.LinAlgError:
                return None
            reach = min(reach, _reach(c0, sign * d, target))
            per_e.append(basis)
        bases.append(per_e)
    return reach, bases


def convex_segment(family: FloatFamily, t: float, vertices: list[list[int]], lo: float, hi: float,
                   steps: int = 2, target: float = 1 - 1e-6) -> tuple[float, float, list] | None:
    """For an affine family: an interval ``[l, r]`` around ``t`` inside ``[lo, hi]`` on which the polytope
    norm of every ``T_e`` stays ``<= target``, with the bases ``[e][k][i]`` (``k = 0``: at ``l``, ``1``:
    at ``r``) that show it. The polytope norm of ``T_e(s)`` is convex in ``s`` (a maximum of norms of
    affine maps), so the exact check at the two ends certifies the segment (the Bernstein coefficients
    of degree 1 are the ends). Each side is reached in ``steps`` moves, re-optimizing the bases at the
    point reached (the norm there is below the target, so the next move goes further)."""
    v = np.array(vertices, dtype=float).T / SCALE
    ends, per_end = [], []
    for sign, bound in ((-1, lo), (1, hi)):
        x, bases = t, None
        for _ in range(steps):
            found = _reaches(family, x, v, sign, target)
            if found is None:
                break
            reach, bases = found
            x = x + sign * reach
            if (x - bound) * sign >= 0:
                x = bound
                break
        if bases is None:
            return None
        ends.append(x)
        per_end.append(bases)
    return ends[0], ends[1], [[per_end[0][e], per_end[1][e]] for e in range(len(per_end[0]))]
