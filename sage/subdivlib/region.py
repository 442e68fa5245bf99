"""Two-parameter regions (issue 13): where in the plane of two free parameters ``(x, y)`` the
level-``k`` difference scheme ``q_k = a^k m / sigma^{k+1}`` is contractive (``C^k``) and where it is not.

The mask is affine in ``(x, y)``, hence so are ``q_k`` and its transition matrices:
``T_e(x, y) = C_e + x X_e + y Y_e`` (``transition``). Certificates (all exact, floats only search):

- **box**: ``|tr T_e| > n`` forces ``rho(T_e) > 1`` (``n`` the size), so at level 0 (C^0, no stable
  shifts needed) a trace affine in ``y`` alone bounds ``y``; a word ``w`` whose trace is quadratic in
  ``x`` with constant leading coefficient ``L`` then bounds ``x``: for ``|x| >= X >= 1`` and ``y`` in
  the strip, ``|tr T_w| >= L x^2 - U_1 |x| - U_0 > n`` once ``L X > U_1 + U_0 + n``.
- **holds** (a polytope ``P = absconv(V)``, integer vertices): at each corner of a cell and for all
  ``e, i``, ``T_e v_i = V_S c`` on ``n`` listed vertices with ``|c|_1 < 1`` (exact), so
  ``||T_e||_P < 1`` at the corners; ``T_e(x, y)`` is affine and the cell the convex hull of its
  corners, so ``||T_e||_P < 1`` on the whole cell and the JSR is ``< 1`` there (``C^k``). A polytope
  serves many cells: the parent's and the nearest ones are tried before a new one is built; its
  LP duals reject most corners where it does not contract, and a basis that served a vertex at one
  corner is tried first at the next (shared bases: one solve each in the checker).
- **fails** (a word ``w`` and a sign ``s = +-1``): ``g(x, y) = s^n det(s I - T_w(x, y))``; the curve
  ``g = 0`` is where ``s`` is an eigenvalue of ``T_w`` (algebraic). Where every Bernstein coefficient
  of ``g`` on a cell is negative, the curve misses the cell and ``g < 0`` on it: ``s T_w`` has a real
  eigenvalue ``> 1``, ``rho(T_w) > 1`` on the whole cell. At level 0, C^0 fails there; at ``k >= 1``
  the level-``k`` difference scheme does not contract (``n`` cells: a C^k failure only with stable
  shifts); C^k fails wherever C^0 does, and ``q_k`` does not contract wherever ``q_{k-1}`` does not
  (Dyn 1992: the difference scheme of a convergent scheme contracts; ``q_k`` contracting makes
  ``sigma q_k`` convergent, ``sigma q_{k-1}`` then C^1).
- cells neither certified are split (balanced quadtree of dyadic cells, breadth first, sorted) down
  to ``Limits.depth`` along the boundary of the level below and ``Limits.inner`` levels deeper inside
  the cells certified there (where the level's own boundary runs), and at level 0 ``Limits.edge``
  levels deeper on the failing side of the boundary (failing words only); level ``k`` starts from
  the cells of level ``k - 1`` that are certified or undecided (neither failing nor noncontractive),
  so its work stays inside the region of the level below and the undecided band along the boundaries.
- the smoothest member: a float search for the smallest ``JSR(m / sigma^{k+1})`` over the cells
  certified at the highest level ``k``, then the Hoelder certificate of ``smoothness.holder`` on the
  line through that point (exact bounds).
All limits are counts, so the certificate is deterministic.
"""
from __future__ import annotations

from dataclasses import dataclass, field
from functools import lru_cache
from math import comb
from typing import Any

import flint
import numpy as np
from sage.all__sagemath_modules import QQ, PolynomialRing, identity_matrix, matrix

from . import contraction, encode, jsr, smoothness
from .scheme import Scheme
from .transition import DifferenceScheme, difference_scheme


@dataclass(frozen=True)
class Limits:
    depth: int = 6  # quadtree levels below the box, along the boundary of the level below
    inner: int = 2  # further levels inside the cells certified at the level below (levels k >= 1)
    edge: int = 2  # further levels on the failing side of the boundary (level 0, failing words only)
    scan_length: int = 4  # words of the float JSR estimates at the corners
    fail_length: int = 4  # words tried for a failing cell
    max_vertices: int = 60
    max_builds: int = 60  # polytope constructions per level
    neighbours: int = 6  # known polytopes tried on a cell, the nearest built first
    build_below: float = 0.95  # a polytope is built only where the estimates (corners, and all together) are below
    try_below: float = 0.995  # known polytopes are tried only where the corner estimates are below
    levels: int = 4  # C^0 .. C^3

    @property
    def deepest(self) -> int:
        return self.depth + max(self.inner, self.edge)


@dataclass
class Plane:
    """The level-``k`` transition matrices ``T_e = C_e + x X_e + y Y_e`` (exact and float)."""
    level: int
    ds: DifferenceScheme
    parts: list[tuple[Any, Any, Any]]  # per e: (C, X, Y) over QQ

    floats: list[tuple[np.ndarray, np.ndarray, np.ndarray]] = field(init=False)

    def __post_init__(self) -> None:
        self.floats = [tuple(np.array(m, dtype=float) for m in p) for p in self.parts]

    @property
    def size(self) -> int:
        return self.parts[0][0].nrows()

    def at(self, x: Any, y: Any) -> list[Any]:
        return [c + x * a + y * b for c, a, b in self.parts]


def plane(scheme: Scheme, level: int) -> Plane | None:
    """``None`` where ``sigma^{k+1}`` does not divide the symbol; the scheme's ring is ``QQ[x, y]``."""
    ds = difference_scheme(scheme, level)
    if ds is None:
        return None
    x, y = scheme.ring.gens()
    parts = []
    for t in ds.matrices:
        if any(scheme.ring(e).total_degree() > 1 for e in t.list()):
            raise ValueError("the transition matrices are not affine in the two parameters")
        parts.append(tuple(t.apply_map(f, QQ) for f in (
            lambda e: QQ(scheme.ring(e).constant_coefficient()),
            lambda e: QQ(scheme.ring(e).monomial_coefficient(x)),
            lambda e: QQ(scheme.ring(e).monomial_coefficient(y)))))
    return Plane(level, ds, parts)


# ------------------------------------------------------------------------------------ the box

def _abs_bound(p: Any, lo: Any, hi: Any) -> Any:
    """``sum |c_i| M^i >= |p(y)|`` on ``[lo, hi]`` (``M = max(|lo|, |hi|)``)."""
    m = max(abs(lo), abs(hi))
    return sum(abs(c) * m**i for i, c in enumerate(p.list()))


def _dyadic_out(v: Any, up: bool) -> Any:
    """A dyadic with denominator 8 beyond ``v`` (``up``: ``>= v``)."""
    s = v * 8
    return QQ(s.ceil() if up else s.floor()) / 8


def bounding_box(p0: Plane) -> dict:
    """The level-0 box outside of which ``C^0`` fails, with its two trace certificates."""
    n = p0.size
    ylo, yhi, which = None, None, None
    for e, (c, a, b) in enumerate(p0.parts):
        if a.trace() == 0 and b.trace() != 0:
            ends = sorted([(-n - c.trace()) / b.trace(), (n - c.trace()) / b.trace()])
            if ylo is None or ends[1] - ends[0] < yhi - ylo:
                ylo, yhi, which = ends[0], ends[1], e
    if which is None:
        raise ValueError("no trace bounds the second parameter alone")
    ylo, yhi = _dyadic_out(ylo, False), _dyadic_out(yhi, True)
    S = PolynomialRing(QQ, ["x", "y"])
    X, Y = S.gens()
    T = PolynomialRing(QQ, "y")
    best = None
    for word in ((0, 0), (0, 1), (1, 1)):
        m = identity_matrix(S, n)
        for e in word:
            c, a, b = p0.parts[e]
            m = m * (c.change_ring(S) + X * a.change_ring(S) + Y * b.change_ring(S))
        tr = m.trace()
        coeffs = [T(tr.coefficient({X: k}).subs({X: 0})) if k else T(tr.subs({X: 0})) for k in range(3)]
        if tr.degree(X) != 2 or coeffs[2].degree() > 0 or coeffs[2] == 0:
            continue
        lead = abs(QQ(coeffs[2]))
        u1, u0 = _abs_bound(coeffs[1], ylo, yhi), _abs_bound(coeffs[0], ylo, yhi)
        bound = _dyadic_out(max(QQ(1), (u1 + u0 + n) / lead + QQ(1) / 8), True)
        if best is None or bound < best[0]:
            best = (bound, word)
    if best is None:
        raise ValueError("no word of length 2 bounds the first parameter")
    bound, word = best
    return {"box": [[-bound, bound], [ylo, yhi]], "strip_matrix": which, "word": list(word), "bound": bound}


def window(p0: Plane, box: list[list[Any]], points: int = 32, length: int = 5) -> list[list[Any]]:
    """The studied rectangle (floats search, not a certificate): the grid points of ``[-R, R]^2``
    (within the certified box) with ``rho < 1`` numerically, ``R = 4, 8, .., 64`` until none is on the
    border; then twice the hull of such grid points widened by two grid steps."""
    floats = p0.floats
    (bx0, bx1), (by0, by1) = [[float(v) for v in side] for side in box]

    def below(mats: list[np.ndarray]) -> bool:  # a letter with rho >= 1 already decides it
        return all(jsr.spectral_radius(m) < 1 for m in mats) and jsr.best_product(mats, length)[0] < 1

    def good(x0: float, x1: float, y0: float, y1: float) -> list[tuple[float, float]]:
        return [(x, y) for x in np.linspace(x0, x1, points) for y in np.linspace(y0, y1, points)
                if below([c + x * a + y * b for c, a, b in floats])]

    found: list[tuple[float, float]] = []
    for radius in (4.0, 8.0, 16.0, 32.0, 64.0):  # until the points found stay off the border
        x0, x1, y0, y1 = max(bx0, -radius), min(bx1, radius), max(by0, -radius), min(by1, radius)
        found = good(x0, x1, y0, y1)
        if found and all(max(abs(x), abs(y)) < radius for x, y in found):
            break
    if not found:
        raise ValueError("no convergent member found in the box")
    for _ in range(2):
        sx, sy = 2 * (x1 - x0) / (points - 1), 2 * (y1 - y0) / (points - 1)
        x0, x1 = min(g[0] for g in found) - sx, max(g[0] for g in found) + sx
        y0, y1 = min(g[1] for g in found) - sy, max(g[1] for g in found) + sy
        found = good(x0, x1, y0, y1) or found
    return [[_dyadic_out(QQ(x0), False), _dyadic_out(QQ(x1), True)],
            [_dyadic_out(QQ(y0), False), _dyadic_out(QQ(y1), True)]]


# ------------------------------------------------------------------------------------ polytopes

@dataclass
class Polytope:
    """``P = absconv(V)`` (integer vertices) with the corners where every ``T_e`` contracts in it:
    ``corners[(x, y)] = bases[e][i]`` (``n`` vertex indices whose exact solution has 1-norm ``< 1``)."""
    vertices: list[list[int]]
    v: Any  # the vertices as a QQ matrix (columns)
    centre: tuple[float, float]  # of the cell it was built for (a search order only)
    corners: dict[tuple[Any, Any], tuple[list[list[list[int]]], Any] | None] = field(default_factory=dict)
    inverses: dict = field(default_factory=dict)  # basis -> exact inverse (contraction._solve)
    float_inverses: dict[tuple[int, ...], np.ndarray] = field(default_factory=dict)
    known: dict[tuple[int, int], list[int]] = field(default_factory=dict)  # (e, i) -> the basis used last
    facets: np.ndarray | None = None  # rows h with |h . v_j| <= 1: ||u||_P >= |h . u| (LP duals)
    worst: tuple[int, int] | None = None  # the (e, i) whose float norm failed last
    vf: np.ndarray = field(init=False)  # the vertices in floats, scaled to the unit size

    def __post_init__(self) -> None:
        self.vf = np.array(self.v, dtype=float) / contraction.SCALE

    def contracts_at(self, p: Plane, x: Any, y: Any) -> bool:
        """``||T_e(x, y) v_i||_P < 1`` for all ``e, i`` (bases by LP, norms exact); cached."""
        if (x, y) not in self.corners:
            self.corners[(x, y)] = self._bases(p, x, y)
        return self.corners[(x, y)] is not None

    def _reused(self, vf: np.ndarray, e: int, i: int, image: np.ndarray) -> list[int] | None:
        """The basis last used for ``T_e v_i`` (at another corner) where it still gives a float norm
        ``< 1``: any such basis certifies the vertex, the LP optimum is not needed, and the checker
        solves one system per basis for all the corners that share it."""
        basis = self.known.get((e, i))
        if basis is None:
            return None
        key = tuple(basis)
        if key not in self.float_inverses:
            self.float_inverses[key] = np.linalg.inv(vf[:, basis])
        return basis if np.abs(self.float_inverses[key] @ image).sum() < 1 - 1e-9 else None

    def _facet(self, vf: np.ndarray, basis: list[int], image: np.ndarray) -> None:
        """Keep the dual of an optimal basis: with ``c = V_S^-1 u`` the LP's solution, ``h = sign(c)
        V_S^-1`` satisfies ``|h . v_j| <= 1`` for every vertex (LP optimality), a supporting facet."""
        inverse = np.linalg.inv(vf[:, basis])
        h = np.sign(inverse @ image) @ inverse
        if np.abs(h @ vf).max() <= 1 + 1e-9:
            rows = [h] if self.facets is None else [*self.facets[-63:], h]
            self.facets = np.array(rows)

    def _bases(self, p: Plane, x: Any, y: Any) -> tuple[list[list[list[int]]], Any] | None:
        """The bases at ``(x, y)`` and the largest exact norm ``sum |c|`` there, or ``None``. The float
        norms filter before the exact solutions: a known facet ``h`` with ``|h . T_e v_i| > 1`` already
        bounds a norm from below; else a basis used at another corner, else one LP per ``e, i`` (the
        pair that failed last first)."""
        vf = self.vf
        fx, fy = float(x), float(y)
        floats = [c + fx * a + fy * b for c, a, b in p.floats]
        if self.facets is not None and any(np.abs(self.facets @ (f @ vf)).max() > 1 - 1e-9 for f in floats):
            return None
        pairs = [(e, i) for e in range(len(floats)) for i in range(vf.shape[1])]
        if self.worst in pairs:
            pairs.remove(self.worst)
            pairs.insert(0, self.worst)
        bases = {}
        for e, i in pairs:
            image = floats[e] @ vf[:, i]
            basis = self._reused(vf, e, i, image)
            if basis is None:
                value, support = jsr.minimal_norm(vf, image)
                if support is None or value > 1 - 1e-9:
                    self.worst = (e, i)
                    return None  # the float norm already fails: no exact work
                basis = contraction._complete(self.v, support)
                if basis:
                    self._facet(vf, basis, image)
            bases[(e, i)] = basis
        result, gamma = [], QQ(0)
        for e, t in enumerate(p.at(x, y)):
            images = t * self.v
            per_e = []
            for i in range(self.v.ncols()):
                basis = bases[(e, i)]
                value = contraction._solve(self.v, self.inverses, basis, images.column(i)) if basis else None
                if value is None or value >= 1:
                    return None
                gamma = max(gamma, value)
                per_e.append(basis)
            result.append(per_e)
        self.known.update(bases)
        return result, gamma


def mixed_rho(p: Plane, corners: list[tuple[Any, Any]]) -> tuple[float, tuple[int, ...], list[np.ndarray]]:
    """The float estimate of the JSR of all ``T_e`` at the corners together (a common polytope norm
    bounds it, so a cell is certified only where it is ``< 1``), its word and the matrices."""
    floats = [c + float(x) * a + float(y) * b for c, a, b in p.floats for x, y in corners]
    rho, word = jsr.best_product(floats, 3)
    return rho, word, floats


def build(corners: list[tuple[Any, Any]], mixed: tuple[float, tuple[int, ...], list[np.ndarray]],
          limits: Limits) -> Polytope | None:
    """A polytope invariant (floats, with a margin) for the transition matrices at the corners of a
    cell together (``mixed``: their ``mixed_rho``, below ``Limits.build_below``)."""
    rho, word, floats = mixed
    poly = jsr.invariant_polytope(floats, rho + (1 - rho) * 0.8, jsr.leading_vectors(floats, word), limits.max_vertices)
    if poly is None:
        return None
    vertices = contraction.rational_vertices(poly.vertices)
    v = matrix(QQ, vertices).transpose()
    centre = (sum(float(x) for x, _ in corners) / 4, sum(float(y) for _, y in corners) / 4)
    return Polytope(vertices, v, centre) if v.rank() == v.nrows() else None


# ------------------------------------------------------------------------------------ failing words

@dataclass
class Word:
    """A product ``T_w``, a sign ``s`` and a rational threshold ``r >= 1``: ``g = det(r I - s T_w(x, y))``
    (monic in ``r``; the curve ``g = 0`` is where ``r`` is an eigenvalue of ``s T_w``). ``g < 0`` on a
    cell puts an odd number of real eigenvalues of ``s T_w`` above ``r`` (complex pairs and smaller
    real ones contribute positive factors), so ``rho(T_w) > 1`` on all of it. A threshold above the
    other real eigenvalues keeps ``g < 0`` where a smaller eigenvalue crosses 1."""
    word: tuple[int, ...]
    sign: int
    threshold: Any
    coefficients: flint.fmpq_mat  # the coefficient matrix of g, rows the powers of x

    def value(self, x: float, y: float) -> float:
        """``g(x, y)`` in floating point (a filter only)."""
        a = self.floats
        return float(np.polynomial.polynomial.polyval2d(x, y, a))

    @property
    def floats(self) -> np.ndarray:
        if not hasattr(self, "_floats"):
            a = self.coefficients
            self._floats = np.array([[float(a[i, j]) for j in range(a.ncols())] for i in range(a.nrows())])
        return self._floats


def _fq(v: Any) -> flint.fmpq:
    v = QQ(v)
    return flint.fmpq(int(v.numerator()), int(v.denominator()))


@lru_cache(maxsize=64)
def _vandermonde_inverse(n: int) -> flint.fmpq_mat:
    """The inverse of ``V[a, i] = a^i`` (``a, i = 0..n``): power coefficients from values at ``0..n``."""
    return flint.fmpq_mat(n + 1, n + 1, [a**i for a in range(n + 1) for i in range(n + 1)]).inv()


def word_poly(p: Plane, word: tuple[int, ...], sign: int, threshold: Any) -> flint.fmpq_mat:
    """The coefficient matrix ``A[i, j]`` (of ``x^i y^j``) of ``g = det(r I - s T_w(x, y))``: ``g`` has
    degree ``<= N = n |w|`` in each variable, so its values ``G`` at the integer points ``0..N`` squared
    (exact determinants) give ``A = V^-1 G V^-T``; trailing zero rows and columns dropped."""
    n = p.size
    bound = n * len(word)
    parts = [tuple(flint.fmpq_mat(n, n, [_fq(v) for v in m.list()]) for m in part) for part in p.parts]
    r = flint.fmpq_mat(n, n, [_fq(threshold) if i == j else 0 for i in range(n) for j in range(n)])
    values = flint.fmpq_mat(bound + 1, bound + 1)
    for xv in range(bound + 1):
        for yv in range(bound + 1):
            m = None
            for e in word:
                c, a, b = parts[e]
                step = c + a * xv + b * yv
                m = step if m is None else m * step
            values[xv, yv] = (r - m * sign).det()
    inverse = _vandermonde_inverse(bound)
    full = inverse * values * inverse.transpose()
    rows = max(i for i in range(bound + 1) if any(full[i, j] != 0 for j in range(bound + 1)))
    cols = max(j for j in range(bound + 1) if any(full[i, j] != 0 for i in range(bound + 1)))
    return flint.fmpq_mat(rows + 1, cols + 1, [full[i, j] for i in range(rows + 1) for j in range(cols + 1)])


@lru_cache(maxsize=4096)
def _bernstein_map(degree: int, lo: Any, hi: Any) -> flint.fmpq_mat:
    """The matrix taking power coefficients in ``x`` to the Bernstein coefficients of degree ``d`` on
    ``[lo, hi]``: ``x = lo + (hi - lo) u``, then ``b_k = sum_{r <= k} C(k, r) / C(d, r) a_r(u)``."""
    l, w = flint.fmpq(int(lo.numerator()), int(lo.denominator())), flint.fmpq(int((hi - lo).numerator()), int((hi - lo).denominator()))
    n = degree + 1
    shift = flint.fmpq_mat(n, n, [comb(i, r) * l ** (i - r) * w ** r if r <= i else 0 for r in range(n) for i in range(n)])
    to_b = flint.fmpq_mat(n, n, [flint.fmpq(comb(k, r), comb(degree, r)) if r <= k else 0 for k in range(n) for r in range(n)])
    return to_b * shift


def negative_on(w: Word, x0: Any, x1: Any, y0: Any, y1: Any) -> bool:
    """``g < 0`` on ``[x0, x1] x [y0, y1]``: every Bernstein coefficient of ``g`` there is negative
    (``g`` is their convex combination), so the curve ``g = 0`` does not meet the cell. A float
    evaluation at the corners and the centre is tried first."""
    a = w.coefficients
    fx = [float(x0), float(x1), float(x0 + x1) / 2]
    fy = [float(y0), float(y1), float(y0 + y1) / 2]
    if any(w.value(x, y) >= 0 for x, y in zip(fx, fy)) or w.value(fx[0], fy[1]) >= 0 or w.value(fx[1], fy[0]) >= 0:
        return False
    b = _bernstein_map(a.nrows() - 1, x0, x1) * a * _bernstein_map(a.ncols() - 1, y0, y1).transpose()
    return all(b[i, j] < 0 for i in range(b.nrows()) for j in range(b.ncols()))


def _candidate_word(mats: list[np.ndarray], length: int) -> tuple[tuple[int, ...], int, Any] | None:
    """The word of length ``<= length`` (shortest first) with a real leading eigenvalue ``lambda`` of
    modulus ``> 1`` and the largest ``rho^{1/|w|}``, the sign ``s`` of ``lambda`` and a dyadic threshold
    between ``max(1, the other real eigenvalues of s T_w)`` and ``|lambda|`` (the spectra of one
    length in one call)."""
    best = None
    frontier = [((), np.eye(mats[0].shape[0]))]
    for n in range(1, length + 1):
        frontier = [(word + (e,), m @ t) for word, m in frontier for e, t in enumerate(mats)]
        for (w, _), values in zip(frontier, np.linalg.eigvals(np.array([p for _, p in frontier]))):
            k = int(np.argmax(abs(values)))
            lead = values[k]
            if abs(lead) > 1 + 1e-9 and abs(lead.imag) < 1e-9:
                score = abs(lead) ** (1 / n)
                if best is None or score > best[0] + 1e-12:
                    sign = 1 if lead.real > 0 else -1
                    others = [sign * v.real for i, v in enumerate(values) if i != k and abs(v.imag) < 1e-9]
                    below = max([1.0] + others)
                    if below < abs(lead) - 1e-9:
                        best = (score, w, sign, _between(below, abs(lead)))
        if best is not None:
            return best[1], best[2], best[3]
    return None


def _between(lo: float, hi: float) -> Any:
    """The dyadic rational of least denominator near the midpoint of ``(lo, hi)`` (``lo >= 1``) that
    lies in ``(lo, hi)``, or is 1 where ``lo`` is 1: always ``>= 1``."""
    bits = 0
    while True:
        candidate = QQ(int(np.floor((lo + hi) / 2 * 2**bits))) / 2**bits
        if (lo < float(candidate) < hi) or (candidate == 1 and lo == 1.0):
            return candidate
        bits += 1


# ------------------------------------------------------------------------------------ quadtree

Cell = tuple[int, int, int]  # (depth, i, j): the dyadic cell i, j of the box at that depth


@dataclass
class Level:
    level: int
    divisible: bool
    polytopes: list[Polytope] = field(default_factory=list)
    words: list[Word] = field(default_factory=list)
    cells: dict[Cell, tuple[str, int]] = field(default_factory=dict)  # h (polytope) | f, n (word)
    undecided: list[tuple[Cell, int]] = field(default_factory=list)  # with their depth limits
    builds: int = 0
    exhausted: bool = False


def bounds(box: list[list[Any]], cell: Cell) -> tuple[Any, Any, Any, Any]:
    """``x0, x1, y0, y1`` of a cell (exact)."""
    d, i, j = cell
    (a0, a1), (b0, b1) = box
    wx, wy = (a1 - a0) / 2**d, (b1 - b0) / 2**d
    return a0 + i * wx, a0 + (i + 1) * wx, b0 + j * wy, b0 + (j + 1) * wy


class Search:
    """One level's quadtree: float estimates (cached per point), polytopes and words (shared by all
    cells of the level), the cells decided."""

    def __init__(self, p: Plane, lv: Level, limits: Limits):
        self.p, self.lv, self.limits = p, lv, limits
        self.estimates: dict[tuple[Any, Any], float] = {}
        self.known: dict[tuple[tuple[int, ...], int], int] = {}
        self.sides = (1.0, 1.0)  # the box's, set by run

    def rho(self, x: Any, y: Any) -> float:
        """The float estimate of the JSR at a point (words up to ``Limits.scan_length``); where one
        ``T_e`` already has ``rho > 1 + 1e-6`` that lower bound, which decides every comparison the
        search makes (thresholds ``<= 1 + 1e-9``) as the estimate would."""
        if (x, y) not in self.estimates:
            mats = [c + float(x) * a + float(y) * b for c, a, b in self.p.floats]
            single = max(jsr.spectral_radius(m) for m in mats)
            self.estimates[(x, y)] = single if single > 1 + 1e-6 else jsr.best_product(mats, self.limits.scan_length)[0]
        return self.estimates[(x, y)]

    def holds(self, corners: list[tuple[Any, Any]], hint: int | None) -> int | None:
        """A known polytope (the parent's, then the ``Limits.neighbours`` built nearest, in units of the
        box's sides) contracting at the four corners (the corner of largest estimate first), else a new
        one built there: within the count, and only where
        the estimates leave a margin (``Limits.build_below``; nearer the boundary a polytope would need
        too many vertices)."""
        lv = self.lv
        cx, cy = sum(float(x) for x, _ in corners) / 4, sum(float(y) for _, y in corners) / 4
        corners = sorted(corners, key=lambda c: -self.rho(*c))
        near = sorted(range(len(lv.polytopes)), key=lambda k: (((lv.polytopes[k].centre[0] - cx) / self.sides[0]) ** 2
                                                               + ((lv.polytopes[k].centre[1] - cy) / self.sides[1]) ** 2, k))
        order = ([hint] if hint is not None else []) + near[:self.limits.neighbours]
        for k in dict.fromkeys(order):
            if all(lv.polytopes[k].contracts_at(self.p, x, y) for x, y in corners):
                return k
        if lv.exhausted:
            return None  # no build is left: the tests below could only say so again
        if self.rho(*corners[0]) > self.limits.build_below:
            return None  # no margin for a common norm: not counted
        mixed = mixed_rho(self.p, corners)
        if mixed[0] > self.limits.build_below:
            return None
        if lv.builds >= self.limits.max_builds:
            lv.exhausted = True
            return None
        lv.builds += 1
        polytope = build(corners, mixed, self.limits)
        if polytope is None or not all(polytope.contracts_at(self.p, x, y) for x, y in corners):
            return None
        lv.polytopes.append(polytope)
        return len(lv.polytopes) - 1

    def fails(self, box: tuple[Any, Any, Any, Any], hint: int | None) -> int | None:
        """A known word (the parent's, then the latest) whose ``g`` is negative on the cell, else the
        best word at the centre with a real leading eigenvalue beyond 1."""
        lv = self.lv
        x0, x1, y0, y1 = box
        order = ([hint] if hint is not None else []) + list(reversed(range(max(0, len(lv.words) - 6), len(lv.words))))
        for k in dict.fromkeys(order):
            if negative_on(lv.words[k], x0, x1, y0, y1):
                return k
        cx, cy = float(x0 + x1) / 2, float(y0 + y1) / 2
        found = _candidate_word([c + cx * a + cy * b for c, a, b in self.p.floats], self.limits.fail_length)
        if found is None:
            return None
        if found not in self.known:
            lv.words.append(Word(found[0], found[1], found[2], word_poly(self.p, *found)))
            self.known[found] = len(lv.words) - 1
        k = self.known[found]
        return k if negative_on(lv.words[k], x0, x1, y0, y1) else None

    def run(self, box: list[list[Any]], start: list[tuple[Cell, int]]) -> None:
        """Breadth first from the ``start`` cells (with their depth limits), splitting a cell neither
        certified down to its limit; at level 0 a cell at its limit where the estimates exceed 1 is
        split ``Limits.edge`` levels further trying failing words only (the failing side of the
        boundary, cheap to certify: the undecided band narrows to the holding side; such cells, not C^0
        at a point, cannot hold at a higher level, which starts without them). Deterministic: cells in
        sorted order, every limit a count."""
        lv = self.lv
        self.sides = (float(box[0][1] - box[0][0]), float(box[1][1] - box[1][0]))
        fail_type = "f" if lv.level == 0 else "n"
        deepest = self.limits.deepest
        queue: dict[int, list[tuple[Cell, int, int | None, int | None]]] = {}
        for cell, limit in start:
            queue.setdefault(cell[0], []).append((cell, limit, None, None))
        for d in range(deepest + 1):
            for cell, limit, hp, hw in sorted(queue.get(d, []), key=lambda c: c[0]):
                x0, x1, y0, y1 = bounds(box, cell)
                corners = [(x, y) for x in (x0, x1) for y in (y0, y1)]
                estimates = [self.rho(x, y) for x, y in corners]
                k = self.holds(corners, hp) if d <= limit and max(estimates) < self.limits.try_below else None
                if k is not None:
                    lv.cells[cell] = ("h", k)
                    continue
                centre = self.rho((x0 + x1) / 2, (y0 + y1) / 2)
                above = max(centre, min(estimates)) > 1 + 1e-9
                k = self.fails((x0, x1, y0, y1), hw) if above else None
                if k is not None:
                    lv.cells[cell] = (fail_type, k)
                    continue
                edge = lv.level == 0 and max(centre, *estimates) > 1 + 1e-9 and d < self.limits.depth + self.limits.edge
                if d < limit or edge:
                    _, i, j = cell
                    queue.setdefault(d + 1, []).extend(((d + 1, 2 * i + a, 2 * j + b), limit, hp, hw)
                                                       for a in (0, 1) for b in (0, 1))
                else:
                    lv.undecided.append((cell, limit))


def decide_level(p: Plane | None, level: int, box: list[list[Any]], start: list[tuple[Cell, int]], limits: Limits) -> Level:
    """The cells of one level, from ``start`` (the cells certified or undecided at the level below, with
    their depth limits)."""
    lv = Level(level, p is not None)
    if p is not None:
        Search(p, lv, limits).run(box, start)
    return lv


def _area(box: list[list[Any]], cells: list[Cell]) -> Any:
    return sum(((box[0][1] - box[0][0]) * (box[1][1] - box[1][0]) / 4**d for d, _, _ in cells), QQ(0))


def level_entry(lv: Level, box: list[list[Any]], inherited: Any, stalled: Any) -> dict:
    """The JSON form: only the polytopes and words some cell uses, renumbered in order; the corners
    of a polytope only where a cell uses them. ``inherited``: the area of the level-0 failing cells;
    ``stalled``: that of the noncontractive cells of the levels below."""
    used_p = sorted({r for t, r in lv.cells.values() if t == "h"})
    used_w = sorted({r for t, r in lv.cells.values() if t != "h"})
    pmap, wmap = {k: n for n, k in enumerate(used_p)}, {k: n for n, k in enumerate(used_w)}
    corners: dict[int, set] = {}
    for cell, (t, r) in lv.cells.items():
        if t == "h":
            x0, x1, y0, y1 = bounds(box, cell)
            corners.setdefault(r, set()).update((x, y) for x in (x0, x1) for y in (y0, y1))
    total = (box[0][1] - box[0][0]) * (box[1][1] - box[1][0])
    by = {t: _area(box, [c for c, (u, _) in lv.cells.items() if u == t]) for t in "hfn"}
    fails = by["f"] + inherited if lv.divisible else total  # C^k fails where sigma^{k+1} does not divide
    return {
        "level": lv.level, "divisible": lv.divisible, "exhausted": lv.exhausted,
        "polytopes": [_polytope(lv.polytopes[k], corners[k]) for k in used_p],
        "words": [{"word": list(lv.words[k].word), "sign": lv.words[k].sign,
                   "threshold": encode.rational(lv.words[k].threshold), "g": terms(lv.words[k].coefficients)}
                  for k in used_w],
        "cells": [f"{d} {i} {j} {t} {pmap[r] if t == 'h' else wmap[r]}" for (d, i, j), (t, r) in sorted(lv.cells.items())],
        "areas": {"holds": encode.rational(by["h"]), "fails": encode.rational(fails),
                  "noncontractive": encode.rational(by["n"] + stalled if lv.divisible else 0),
                  "undecided": encode.rational(total - by["h"] - fails)},
    }


def terms(a: flint.fmpq_mat) -> list[list]:
    """A polynomial of ``QQ[x, y]`` (its coefficient matrix) as sorted ``[[i, j], "c"]`` terms."""
    return [[[i, j], str(a[i, j])] for i in range(a.nrows()) for j in range(a.ncols()) if a[i, j] != 0]


def _polytope(polytope: Polytope, corners: set) -> dict:
    """Vertices, the corners (some cell uses) where every ``T_e`` contracts, sorted, and ``gamma``, the
    largest exact norm there (``polytope.verify_polytope_norm`` on the checker's side)."""
    return {"vertices": [" ".join(str(x) for x in v) for v in polytope.vertices],
            "gamma": encode.rational(max(polytope.corners[c][1] for c in corners)),
            "corners": [{"point": [encode.rational(x), encode.rational(y)],
                         "bases": [",".join(" ".join(str(j) for j in b) for b in per_e) for per_e in polytope.corners[(x, y)][0]]}
                        for x, y in sorted(corners)]}


# ------------------------------------------------------------------------------------ smoothest member

def _dyadic(v: float, bits: int = 10) -> Any:
    return QQ(int(round(v * 2**bits))) / 2**bits


def smoothest(scheme: Scheme, box: list[list[Any]], levels: list[Level],
              limits: smoothness.Limits = smoothness.Limits()) -> dict | None:
    """The member with the smallest float estimate of ``JSR(m / sigma^{top+1})`` (the largest Hoelder
    exponent ``-log_a`` of it) over the cells certified at the highest level ``top``: the cell centres,
    then a deterministic pattern search from the best; the Hoelder interval certified there
    (``smoothness.holder`` on the line ``y = y*``). Floats choose the point, the bounds are exact."""
    top = max((lv.level for lv in levels if any(t == "h" for t, _ in lv.cells.values())), default=None)
    if top is None:
        return None
    ds = difference_scheme(scheme, top, scale=False)
    x, y = scheme.ring.gens()
    parts = [[np.array(m.apply_map(lambda e, f=f: float(f(e))), dtype=float) for f in
              (lambda e: scheme.ring(e).constant_coefficient(), lambda e: scheme.ring(e).monomial_coefficient(x),
               lambda e: scheme.ring(e).monomial_coefficient(y))] for m in ds.matrices]
    inside = [bounds(box, c) for c, (t, _) in sorted(levels[top].cells.items()) if t == "h"]

    def value(px: float, py: float) -> float:
        if not any(float(a) <= px <= float(b) and float(c) <= py <= float(d) for a, b, c, d in inside):
            return float("inf")
        return jsr.best_product([c + px * a + py * b for c, a, b in parts], 6)[0]

    centres = sorted((value(float(a + b) / 2, float(c + d) / 2), float(a + b) / 2, float(c + d) / 2) for a, b, c, d in inside)
    best = centres[0]
    _, px, py = best
    step = max(float(box[0][1] - box[0][0]), float(box[1][1] - box[1][0])) / 2 ** 6
    for _ in range(40):  # pattern search: move while a neighbour improves, else halve the step
        moves = [(value(px + u * step, py + v * step), px + u * step, py + v * step)
                 for u, v in ((1, 0), (-1, 0), (0, 1), (0, -1))]
        candidate = min(moves)
        if candidate[0] < best[0] - 1e-12:
            best, px, py = candidate, candidate[1], candidate[2]
        else:
            step /= 2
    # the point found, then the best cell centres; per point the powers top + 1, ... (a polytope for
    # the Hoelder upper bound is not found at every one)
    for _, fx, fy in [best] + centres[:3]:
        qx, qy = _dyadic(fx), _dyadic(fy)
        if not any(a <= qx <= b and c <= qy <= d for a, b, c, d in inside):
            continue
        for power in range(top + 1, len(levels) + 1):
            h = smoothness.holder(line_scheme(scheme, qy), qx, power, limits)
            if h is not None:
                return {"point": [encode.rational(qx), encode.rational(qy)], "level": top,
                        "holder": smoothness.holder_entry(h)}
    return None


def line_scheme(scheme: Scheme, y: Any) -> Scheme:
    """The one-parameter scheme ``x -> S(x, y)`` (ring ``QQ[x]``)."""
    gx, gy = scheme.ring.gens()
    ring = PolynomialRing(QQ, str(gx))
    mask = {n: ring(c.subs({gy: y}).polynomial(gx).change_ring(QQ)) if c.degree() else ring(QQ(c))
            for n, c in scheme.mask.items()}
    return Scheme(scheme.key, scheme.name, scheme.arity, ring, {n: c for n, c in mask.items() if c != 0})


# ------------------------------------------------------------------------------------ driver

def region(scheme: Scheme, limits: Limits = Limits(), box: list[list[Any]] | None = None) -> dict:
    """The certificate's ``region``: box (given, or found by ``window``), the levels' cells (level
    ``k`` starts from the cells of level ``k - 1`` that are certified or undecided), the smoothest member."""
    planes = [plane(scheme, k) for k in range(limits.levels)]
    if planes[0] is None:
        raise ValueError("the symbol is not divisible by sigma: no convergent member")
    try:
        b = bounding_box(planes[0])
    except ValueError:  # no trace certificate of this shape: nothing is claimed outside the box
        b = None
    if box is None:
        box = window(planes[0], b["box"] if b else [[QQ(-64), QQ(64)], [QQ(-64), QQ(64)]])
    levels: list[Level] = []
    start: list[tuple[Cell, int]] = [((0, 0, 0), limits.depth)]
    for k in range(limits.levels):
        lv = decide_level(planes[k], k, box, start, limits)
        levels.append(lv)
        start = sorted([(c, limits.depth + limits.inner) for c, (t, _) in lv.cells.items() if t == "h"]
                       + [(c, limit) for c, limit in lv.undecided if c[0] <= limit])  # not the failing side's
    inherited = _area(box, [c for c, (t, _) in levels[0].cells.items() if t == "f"])
    stalled = [QQ(0)]
    for lv in levels[:-1]:
        stalled.append(stalled[-1] + (_area(box, [c for c, (t, _) in lv.cells.items() if t == "n"]) if lv.divisible else 0))
    return {"parameters": [str(g) for g in scheme.ring.gens()],
            "box": [[encode.rational(v) for v in side] for side in box],
            "outer": None if b is None else {"box": [[encode.rational(v) for v in side] for side in b["box"]],
                                             "matrix": b["strip_matrix"], "word": b["word"]},
            "depth": limits.deepest,
            "levels": [level_entry(lv, box, inherited if lv.level else QQ(0), stalled[lv.level]) for lv in levels],
            "smoothest": smoothest(scheme, box, levels)}
