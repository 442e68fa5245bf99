"""Perturbation segments: ``C^k`` up to an exact end ``b`` from an invariant polytope AT ``b``, kept on
``[c, b]`` by ball arithmetic (docs/DESIGN.md, "Exact ends"; issue #12).

Where the symbolic polytope of ``parametric`` is too costly (transition matrices of order 7-9), the
same moving polytope is certified numerically but rigorously. ``w`` (length ``L``) is the product of
the refutation whose cell starts at ``b`` (``rho(T_w(b)) = 1``), ``x(t)`` a real eigenvalue of
``T_w(t)`` with ``s x(b) = 1`` and ``mu(t) = (s x(t))^(1/L)``. The vertices are words applied to
roots, ``v = T_path r / mu^|path|``: the eigenvector ``r_0(t)`` for ``x(t)`` (component ``column``
equal to 1), its mirror ``J r_0`` when ``J T_e J = T_(a-1-e)`` (an eigenvector of ``T_(mirror w)``
for the same ``x``), and ``UNIT`` times the unit vectors. An image ``T_e v / mu`` that is a vertex by
definition (the same root and path once the cycle ``T_w r_0 = s mu^L r_0`` is removed, a factor ``s``)
needs no check; every other image is a combination on a support ``S`` of ``n`` vertices.

On each sub-interval of a cover of ``[c, b]`` (``t`` one real ball), the eigenpair is enclosed by a
Krawczyk test (for every ``t`` exactly one eigenpair in the box, so ``x(t)`` and ``r_0(t)`` are
continuous), ``T_path(t)`` by its exact Taylor expansion about the middle (no wrapping along a
path), and ``lambda(t)`` solving ``V_S lambda = y = T_e v / mu`` has ``sum |lambda| <= 1`` to first order:
``|lambda_j(t)| <= |lambda_j(m)| + r |lambda_j'|`` about the middle ``m`` (half-width ``r``), ``lambda(m)``
a ball solve at the point, ``lambda' = V_S^-1 (y' - V_S' lambda)`` a ball solve on the cell (enclosures
of the solution for every point matrix in the balls, so for the true ``t``). Then
``T_e P(t) subset mu(t) P(t)`` with ``P(t) = absconv(v_i(t))`` (full-dimensional: the support
matrices are invertible), so ``JSR(t) <= mu(t)``. ``mu < 1`` on ``[c, b)``: ``x(t) = s`` only where
``chi(s; t) = det(s I - T_w(t)) = 0``, not on ``[c, b)`` (the refutation's cell next to ``b``), and
``s x < 1`` at the start of each sub-interval (Krawczyk at that point). Floats build the polytope
at ``b`` and the cover; python-flint's ``arb`` decides.
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import flint
import numpy as np
from sage.all__sagemath_modules import QQ, PolynomialRing

from . import encode, jsr
from .transition import DifferenceScheme

THRESHOLD = 1e-2  # an image whose polytope norm at b exceeds 1 - THRESHOLD becomes a vertex
MAX_VERTICES = 80
PREC = 53  # bits of the balls (the checker uses the same)
RADIUS_SCALES = (1, 2, 4)  # the Krawczyk box: the floats' variation of the eigenpair on the cell, then wider
MAX_CUTS = 16  # sub-intervals of [c, b] (a first-order cell costs the checker 10-130 ms, by the polytope's size)
UNIT = QQ(1) / 64  # the constant roots: UNIT times the unit vectors
QQx = PolynomialRing(QQ, "x")


def fq(x: Any) -> flint.fmpq:
    x = QQ(x)
    return flint.fmpq(int(x.numerator()), int(x.denominator()))


@dataclass
class Perturbation:
    c: Any
    b: Any  # RealAlgebraic
    side: str
    word: tuple[int, ...]
    sign: int
    column: int
    mirror: bool
    vertices: list[tuple[int, tuple[int, ...]]]  # (root, path); root 0: r_0, 1: J r_0, 2 + i: UNIT e_i
    edges: list[list[tuple[str, Any]]]  # [e][i]: ("vertex", (j, sign)) or ("support", [j...])
    cells: list[tuple[Any, list[Any], Any]]  # from c towards b: (end, centre z, radius), the last end at or beyond b


class Balls:
    """``T_e(t)`` as rational coefficient matrices; products ``T_path(t)`` enclosed on ``|t - m| <= r`` by
    their exact Taylor expansion ``sum_k C_k (t - m)^k`` (``C_0 +- sum_k |C_k| r^k``: no wrapping along
    a path)."""

    def __init__(self, ds: DifferenceScheme):
        n = ds.matrices[0].nrows()
        degree = max(max(entry.degree() for entry in m.list()) for m in ds.matrices)
        self.n = n
        self.powers = [[flint.fmpq_mat(n, n, [fq(entry[k]) for entry in m.list()]) for k in range(degree + 1)]
                       for m in ds.matrices]

    def centre(self, m: flint.fmpq, r: flint.fmpq) -> None:
        """Expand every ``T_e`` about ``m`` (``h = t - m``, ``|h| <= r``)."""
        self.m, self.r, self.taylor = m, r, {}
        self.shifted = [[sum((powers[k] * _binomial(k, j) * m ** (k - j)
                              for k in range(j, len(powers))), flint.fmpq_mat(self.n, self.n))
                         for j in range(len(powers))] for powers in self.powers]

    def expansion(self, path: tuple[int, ...]) -> list[flint.fmpq_mat]:
        """The Taylor coefficients of ``T_path = T_(path[-1]) ... T_(path[0])`` about ``m``."""
        if path not in self.taylor:
            if not path:
                self.taylor[path] = [flint.fmpq_mat(self.n, self.n, [int(i == j) for i in range(self.n)
                                                                     for j in range(self.n)])]
            else:
                inner, outer = self.expansion(path[:-1]), self.shifted[path[-1]]
                result = [flint.fmpq_mat(self.n, self.n) for _ in range(len(inner) + len(outer) - 1)]
                for i, a in enumerate(outer):
                    for j, c in enumerate(inner):
                        result[i + j] = result[i + j] + a * c
                self.taylor[path] = result
        return self.taylor[path]

    def ball(self, path: tuple[int, ...]) -> flint.arb_mat:
        coefficients = self.expansion(path)
        n = self.n
        entries = []
        for i in range(n):
            for j in range(n):
                radius = sum((abs(c[i, j]) * self.r ** k for k, c in enumerate(coefficients) if k), flint.fmpq(0))
                entries.append(flint.arb(coefficients[0][i, j]) + _pm(radius))
        return flint.arb_mat(n, n, entries)

    def middle(self, path: tuple[int, ...]) -> flint.arb_mat:
        """``T_path(m)`` exactly."""
        return flint.arb_mat(self.expansion(path)[0])

    def slope(self, path: tuple[int, ...]) -> flint.arb_mat:
        """``d T_path / dt`` on ``|t - m| <= r``: ``sum_k k C_k [-r^(k-1), r^(k-1)]``."""
        result = flint.arb_mat(self.n, self.n)
        for k, c in enumerate(self.expansion(path)[1:], 1):
            result = result + flint.arb_mat(c * k) * (_pm(self.r ** (k - 1)) if k > 1 else flint.arb(1))
        return result


def _binomial(k: int, j: int) -> int:
    from math import comb
    return comb(k, j)


def _pm(radius: flint.fmpq) -> flint.arb:
    """The ball ``[-radius, radius]``."""
    edge = flint.arb(radius)
    return edge.union(-edge)


def mirrored(ds: DifferenceScheme) -> bool:
    """``J T_e J = T_(a-1-e)`` for every ``e`` (``J`` the reversal), exactly."""
    n, a = ds.matrices[0].nrows(), len(ds.matrices)
    rev = list(range(n - 1, -1, -1))
    return all(ds.matrices[e].matrix_from_rows_and_columns(rev, rev) == ds.matrices[a - 1 - e] for e in range(a))


def canonical(root: int, path: tuple[int, ...], word: tuple[int, ...], sign: int,
              arity: int) -> tuple[int, tuple[int, ...], int]:
    """``(root, path, factor)`` with ``T_path r / mu^|path| = factor T_path' r / mu^|path'|``: leading copies
    of the applied cycle (``w`` reversed; mirrored for the root ``J r_0``) removed, each a factor ``s``."""
    if root > 1:
        return root, path, 1
    cycle = tuple(reversed(word)) if root == 0 else tuple(arity - 1 - e for e in reversed(word))
    factor = 1
    while path[:len(cycle)] == cycle:
        path, factor = path[len(cycle):], factor * sign
    return root, path, factor


def _float_matrices(ds: DifferenceScheme, t: float) -> list[np.ndarray]:
    return [np.array([[float(x(t)) for x in row] for row in m.rows()]) for m in ds.matrices]


def build(ds: DifferenceScheme, b_float: float, word: tuple[int, ...]) -> tuple | str:
    """The polytope at ``b`` (floats): roots, vertices, edges and the eigenvector's normalisation."""
    ms = _float_matrices(ds, b_float)
    n, arity = ms[0].shape[0], len(ms)
    values, vectors = np.linalg.eig(jsr.product(ms, word))
    k = int(np.argmax(abs(values)))
    if abs(values[k].imag) > 1e-9:
        return "the leading eigenvalue at b is not real"
    if len(values) > 1 and sorted(abs(values))[-2] > abs(values[k]) * (1 - 1e-6):
        return "the leading eigenvalue of T_w at b is not simple in modulus"
    sign = 1 if values[k].real > 0 else -1
    mu = abs(values[k].real) ** (1 / len(word))
    r0 = vectors[:, k].real
    column = int(np.argmax(abs(r0)))
    r0 = r0 / r0[column]
    mirror = bool(mirrored(ds) and min(np.abs(r0[::-1] - s * r0).max() for s in (1, -1)) > 1e-6)
    roots = [r0, r0[::-1].copy()] + [float(UNIT) * np.eye(n)[i] for i in range(n)]
    vertices = [(0, ())] + ([(1, ())] if mirror else []) + [(2 + i, ()) for i in range(n)]
    points = [roots[r] for r, _ in vertices]
    index = {v: i for i, v in enumerate(vertices)}
    edges: dict[tuple[int, int], tuple[str, Any]] = {}
    queue = list(range(len(vertices)))
    while queue:
        i = queue.pop(0)
        for e, m in enumerate(ms):
            root, path, factor = canonical(vertices[i][0], vertices[i][1] + (e,), word, sign, arity)
            if (root, path) in index:
                edges[(e, i)] = ("vertex", (index[(root, path)], factor))
                continue
            image = m @ points[i] / mu
            value, support = jsr.minimal_norm(np.array(points).T, image)
            if value > 1 - THRESHOLD or support is None:
                index[(root, path)] = len(vertices)
                vertices.append((root, path))
                points.append(factor * image)
                edges[(e, i)] = ("vertex", (len(vertices) - 1, factor))
                queue.append(len(vertices) - 1)
                if len(vertices) > MAX_VERTICES:
                    return f"more than {MAX_VERTICES} vertices at b"
            else:
                edges[(e, i)] = ("support", sorted(int(j) for j in support))
    table = [[edges[(e, i)] for i in range(len(vertices))] for e in range(arity)]
    return sign, column, mirror, vertices, table


def _dyadic(x: float, direction: int) -> Any:
    scaled = x * 2.0**60
    rounded = np.floor(scaled) if direction < 0 else np.ceil(scaled) if direction > 0 else np.round(scaled)
    return QQ(int(rounded)) / QQ(2) ** 60


def _identity(n: int) -> flint.arb_mat:
    return flint.arb_mat(n, n, [int(i == j) for i in range(n) for j in range(n)])


def _jacobian(product: flint.arb_mat, column: int, z: list[flint.arb]) -> flint.arb_mat:
    """``dF/dz`` for ``F(z) = T_w v - x v`` (``x = z_column``, ``v`` = ``z`` with that component 1)."""
    n = product.nrows()
    v = [flint.arb(1) if k == column else z[k] for k in range(n)]
    return flint.arb_mat(n, n, [(-v[r] if k == column else product[r, k] - (z[column] if r == k else 0))
                                for r in range(n) for k in range(n)])


def krawczyk(product: flint.arb_mat, column: int, centre: list[flint.fmpq],
             radius: flint.fmpq) -> list[flint.arb] | None:
    """The eigenpair of ``T_w`` (``product``, a ball over ``t``) as ``z``: ``z_k = v_k`` (``k != column``),
    ``z_column = x``, ``v_column = 1``. With ``Z = centre +- radius``, ``F(z) = T_w v - x v`` and ``R`` the
    midpoint of ``J(centre)^-1``: if ``K = centre - R F(centre) + (I - R J(Z)) (Z - centre)`` lies inside
    ``Z``, then for every ``t`` of the ball ``Z`` holds exactly one zero of ``F`` (Krawczyk), and it lies
    in ``K`` (returned; ``None``: not shown)."""
    n = product.nrows()
    mid = [flint.arb(c) for c in centre]
    v = flint.arb_mat(n, 1, [flint.arb(1) if k == column else mid[k] for k in range(n)])
    residual = product * v - v * mid[column]
    try:
        inverse = _jacobian(product, column, mid).inv().mid()
    except ZeroDivisionError:
        return None
    box = [c + _pm(radius) for c in mid]
    offset = flint.arb_mat(n, 1, [_pm(radius) for _ in range(n)])
    k = flint.arb_mat(n, 1, mid) - inverse * residual + (_identity(n) - inverse * _jacobian(product, column, box)) * offset
    inside = all(abs(k[r, 0] - mid[r]) < flint.arb(radius) for r in range(n))
    return [k[r, 0] for r in range(n)] if inside else None


def _exact(x: flint.arb) -> flint.fmpq:
    """The exact value of a ball of radius 0 (a dyadic rational)."""
    m, e = x.mid().man_exp()
    return flint.fmpq(int(m) * 2 ** int(e)) if int(e) >= 0 else flint.fmpq(int(m), 2 ** -int(e))


def _refined(product: flint.arb_mat, column: int, enclosure: list[flint.arb]) -> list[flint.arb]:
    """A verified enclosure of the unique eigenpair tightened by Krawczyk steps: the box ``mid +- 2 rad``
    contains the enclosure, hence the eigenpair, so an inclusion there encloses the same one."""
    for _ in range(2):
        centre = [_exact(x.mid()) for x in enclosure]
        radius = 2 * max(_exact(x.rad()) for x in enclosure) + flint.fmpq(1, 2**200)
        tighter = krawczyk(product, column, centre, radius)
        if tighter is None:
            break
        enclosure = tighter
    return enclosure


class Vertices:
    """The vertices ``v = T_path r / mu^|path|`` and their derivatives ``v' = (T_path' r + T_path r') /
    mu^|path| - |path| (x' / (L x)) v`` from an enclosure ``z`` of the eigenpair (and ``z'``)."""

    def __init__(self, ball: Any, slope: Any, z: list[flint.arb], segment: Perturbation,
                 z_slope: list[flint.arb] | None):
        n, column, length = len(z), segment.column, len(segment.word)
        self.ball, self.matrix_slope, self.n = ball, slope, n
        self.mu = (segment.sign * z[column]) ** (flint.arb(1) / length)
        r0 = [flint.arb(1) if k == column else z[k] for k in range(n)]
        self.roots = [r0, r0[::-1]] + [[flint.arb(fq(UNIT)) if j == i else flint.arb(0) for j in range(n)]
                                       for i in range(n)]
        if z_slope is not None:
            d0 = [flint.arb(0) if k == column else z_slope[k] for k in range(n)]
            self.slopes = [d0, d0[::-1]] + [[flint.arb(0)] * n for _ in range(n)]
            self.growth = z_slope[column] / (z[column] * length)  # mu' / mu
        self.memo: dict[tuple, flint.arb_mat] = {}

    def value(self, root: int, path: tuple[int, ...]) -> flint.arb_mat:
        if (root, path) not in self.memo:
            self.memo[root, path] = self.ball(path) * flint.arb_mat(self.n, 1, self.roots[root]) / self.mu ** len(path)
        return self.memo[root, path]

    def slope(self, root: int, path: tuple[int, ...]) -> flint.arb_mat:
        if (root, path, "slope") not in self.memo:
            n = self.n
            moved = (self.matrix_slope(path) * flint.arb_mat(n, 1, self.roots[root])
                     + self.ball(path) * flint.arb_mat(n, 1, self.slopes[root])) / self.mu ** len(path)
            self.memo[root, path, "slope"] = moved - self.value(root, path) * (self.growth * len(path))
        return self.memo[root, path, "slope"]

    def matrix(self, vertices: list, support: list[int], slope: bool = False) -> flint.arb_mat:
        columns = [(self.slope if slope else self.value)(*vertices[j]) for j in support]
        return flint.arb_mat(self.n, self.n, [columns[j][r, 0] for r in range(self.n) for j in range(self.n)])


def cell_holds(balls: Balls, segment: Perturbation, start: Any, end: Any, centre: list[Any], radius: Any,
               point: bool = False) -> bool:
    """The checks of the module docstring on the sub-interval from ``start`` (towards ``c``) to ``end``
    (towards ``b``) (the prover's copy; the checker has its own). First order: ``lambda(t) = lambda(m) +
    (t - m) lambda'(xi)``, ``lambda(m)`` solved at the middle ``m``, ``lambda' = V_S^-1 (y' - V_S' lambda)``
    (from ``V_S lambda = y``) enclosed on the cell: ``sum_j |lambda_j(m)| + r |lambda_j'| <= 1``."""
    n, cycle, column = balls.n, tuple(reversed(segment.word)), segment.column
    centre, radius = [fq(c) for c in centre], fq(radius)
    balls.centre(fq(start), flint.fmpq(0))  # at the start: s x(start) < 1
    first = krawczyk(balls.ball(cycle), column, centre, radius)
    if first is None or not (point or segment.sign * first[column] < 1):
        return False
    half = abs(fq(end) - fq(start)) / 2
    balls.centre((fq(start) + fq(end)) / 2, half)
    product = balls.ball(cycle)
    z = krawczyk(product, column, centre, radius)
    if z is None or not segment.sign * z[column] > 0:
        return False
    middle = balls.middle(cycle)
    enclosure = krawczyk(middle, column, centre, radius)  # inside Z, as z is
    if enclosure is None:
        return False
    at_middle = Vertices(balls.middle, None, _refined(middle, column, enclosure), segment, None)
    if not point:
        v = flint.arb_mat(n, 1, [flint.arb(1) if k == column else z[k] for k in range(n)])
        try:  # the eigenpair's derivative: J_F z' = -T_w' v
            z_slope = _jacobian(product, column, z).solve(-(balls.slope(cycle) * v), algorithm="precond")
        except ZeroDivisionError:
            return False
        on_cell = Vertices(balls.ball, balls.slope, z, segment, [z_slope[k, 0] for k in range(n)])
    for e, per_e in enumerate(segment.edges):
        for i, (kind, support) in enumerate(per_e):
            if kind != "support":
                continue
            image = segment.vertices[i][0], segment.vertices[i][1] + (e,)
            try:
                at = at_middle.matrix(segment.vertices, support).solve(at_middle.value(*image), algorithm="precond")
                total = sum((abs(at[r, 0]) for r in range(n)), flint.arb(0))
                if not point:
                    basis = on_cell.matrix(segment.vertices, support)
                    lam = basis.solve(on_cell.value(*image), algorithm="precond")
                    slope = basis.solve(on_cell.slope(*image) - on_cell.matrix(segment.vertices, support, True) * lam,
                                        algorithm="precond")
                    total = total + sum((abs(slope[r, 0]) for r in range(n)), flint.arb(0)) * half
            except ZeroDivisionError:
                return False
            if not total <= 1:
                return False
    return True


def eigen_centre(ds: DifferenceScheme, word: tuple[int, ...], column: int, lo: Any, hi: Any) -> tuple[list, Any]:
    """``z`` (eigenvector with component ``column`` 1, that component replaced by the eigenvalue) at the
    middle of ``[lo, hi]`` as dyadic rationals, and a radius covering its variation (floats)."""
    def z_at(t: float) -> np.ndarray:
        values, vectors = np.linalg.eig(jsr.product(_float_matrices(ds, t), word))
        k = int(np.argmax(abs(values)))
        v = vectors[:, k].real / vectors[column, k].real
        v[column] = values[k].real
        return v

    middle, ends = z_at((float(lo) + float(hi)) / 2), [z_at(float(lo)), z_at(float(hi))]
    spread = max(float(np.abs(e - middle).max()) for e in ends)
    return [_dyadic(x, 0) for x in middle], _dyadic(4 * spread + 1e-12, 1)


def close(ds: DifferenceScheme, b: Any, b_float: float, c: Any, side: str, word: tuple[int, ...],
          far: Any) -> Perturbation | str:
    """A perturbation segment from ``c`` to ``b`` covered by sub-intervals up to ``far`` (the rational at or
    beyond ``b`` that ends the cover), bisected where a check fails; or the reason why none was found.
    The narrowest sub-interval allowed, next to ``b``, is tried first."""
    built = build(ds, b_float, word)
    if isinstance(built, str):
        return built
    sign, column, mirror, vertices, edges = built
    segment = Perturbation(c, b, side, word, sign, column, mirror, vertices, edges, [])
    balls = Balls(ds)
    c, far = QQ(c), QQ(far)

    def holds(start: Any, end: Any) -> tuple[list[Any], Any] | None:
        centre, radius = eigen_centre(ds, word, column, min(start, end), max(start, end))
        for scale in RADIUS_SCALES:
            if cell_holds(balls, segment, start, end, centre, radius * scale):
                return centre, radius * scale
        return None

    saved, flint.ctx.prec = flint.ctx.prec, PREC
    try:
        return _cover(segment, balls, holds, c, far)
    finally:
        flint.ctx.prec = saved


def _cover(segment: Perturbation, balls: Balls, holds: Any, c: Any, far: Any) -> Perturbation | str:
    """The cells from ``c`` to ``far``, bisected where ``holds`` fails (at most ``MAX_CUTS``)."""
    narrowest = far - (far - c) / MAX_CUTS
    if holds(narrowest, far) is None:
        return f"the ball enclosures need more than {MAX_CUTS} sub-intervals (checked next to b)"
    pending, done = [(c, far)], []
    while pending:
        start, end = pending.pop(0)
        found = holds(start, end)
        if found is not None:
            done.append((end, *found))
            continue
        if len(done) + len(pending) + 2 > MAX_CUTS:
            return f"the ball enclosures need more than {MAX_CUTS} sub-intervals"
        mid = (start + end) / 2
        pending[:0] = [(start, mid), (mid, end)]
    segment.cells = done
    return segment


def entry(segment: Perturbation) -> dict:
    """The JSON form (checks/FORMAT.md, "Perturbation segments")."""
    def edge(kind: str, data: Any) -> dict:
        return {"support": list(data)} if kind == "support" else {"vertex": int(data[0]), "factor": int(data[1])}

    return {"c": encode.rational(segment.c), "b": None if segment.b is None else encode.algebraic(segment.b), "side": segment.side,
            "word": list(segment.word), "sign": segment.sign, "column": segment.column, "mirror": segment.mirror,
            "unit": encode.rational(UNIT),
            "vertices": [[root, "".join(str(e) for e in path)] for root, path in segment.vertices],
            "edges": [[edge(*x) for x in per_e] for per_e in segment.edges],
            "cells": [{"end": encode.rational(end), "centre": [encode.rational(x) for x in centre],
                       "radius": encode.rational(radius)} for end, centre, radius in segment.cells]}


def extremal(ds: DifferenceScheme, word: tuple[int, ...]) -> dict | None:
    """At a single point (constant matrices): the invariant polytope of ``{T_e / mu}`` with
    ``mu = rho(T_w)^(1/L)`` (checks/FORMAT.md, "Extremal polytopes"), so that ``JSR = mu`` exactly;
    ``None`` where the polytope does not close or is not verified."""
    built = build(ds, 0.0, word)
    if isinstance(built, str):
        return None
    sign, column, mirror, vertices, edges = built
    segment = Perturbation(QQ(0), None, "hi", word, sign, column, mirror, vertices, edges, [])
    centre, radius = eigen_centre(ds, word, column, QQ(0), QQ(0))
    saved, flint.ctx.prec = flint.ctx.prec, PREC
    try:
        holds = cell_holds(Balls(ds), segment, QQ(0), QQ(0), centre, radius, point=True)
    finally:
        flint.ctx.prec = saved
    if not holds:
        return None
    data = entry(Perturbation(QQ(0), None, "hi", word, sign, column, mirror, vertices, edges,
                              [(QQ(0), centre, radius)]))
    return {k: v for k, v in data.items() if k not in ("c", "b", "side")}
