"""Parametric invariant polytopes: ``C^k`` up to the exact end ``b`` where the JSR reaches 1
(docs/DESIGN.md, "Exact ends"; issue #12).

Near an end ``b`` no fixed polytope norm stays below 1 up to ``b``; the norm moves with ``t``. Let ``w``
(length ``L``) be a spectrum-maximizing product near ``b`` with a real leading eigenvalue ``s mu^L``
(``s = +-1``), ``mu(t)`` a branch of ``p(t, mu) = 0`` with ``p`` an irreducible factor, monic in ``mu``,
of ``det(s mu^L I - T_w(t))``, fixed on the segment ``[c, b]`` as the ``index``-th real root of ``p(t, .)``
(``disc_mu p`` has no root there, so the real roots stay distinct and continuous). The vertices are
``v_i = u_i / mu^{k_i}`` with ``u_i in QQ[t, mu]^n`` reduced mod ``p``: ``u_0`` a column of
``adj(T_w - s mu^L I)`` (an eigenvector), ``u_i = T_e u_j`` (``k_i = k_j + 1``) for the vertices grown
from it, and seeds with ``k = 0`` (eigenvectors, over ``QQ[t]``, of eigenvalues of a ``T_e`` that are
polynomials in ``t`` and reach the same modulus). For each vertex ``i`` and ``T_e`` a support ``S`` of
``n`` vertices and Cramer's cofactors: with ``W_j = u_j mu^{K - k_j}`` (``K = max k + 1``) and
``y = T_e u_i mu^{K - k_i - 1}``, ``D = det W_S`` and ``N_j = det(W_S, column j := y)`` (mod ``p``), so
``T_e v_i / mu = sum_j (N_j / D) v_j`` where ``D != 0``. If ``D`` has no root on the segment and
``sum_j |N_j| <= |D|`` there, then ``T_e P(t) subset mu(t) P(t)`` for ``P(t) = absconv(v_i(t))`` (full
dimensional as ``det W_S != 0``), so ``JSR(t) <= mu(t)``; ``0 < mu < 1`` on ``[c, b)`` gives ``C^k``.

A polynomial ``f(t, mu)`` changes sign on the branch only at real roots of ``Res_mu(f, p)`` (``p``
irreducible: ``f`` vanishes on the branch identically only if ``p | f``); between them one rational
sample decides. With the signs of ``N_j`` and ``D`` fixed on such a cell, ``h = s_D D - sum s_j N_j >= 0``
is decided the same way on the cells of ``Res_mu(h, p)``, and by continuity the inequality holds at
the cell ends too. Floats only choose ``w``, the vertex words and the supports.
"""
from __future__ import annotations

import itertools
from dataclasses import dataclass
from typing import Any

import numpy as np
from sage.all__sagemath_modules import AA, QQ, QQbar, RIF, PolynomialRing, RealIntervalField, matrix, vector

from . import contraction, encode, jsr, perturbation
from .algebraic import RealAlgebraic, real_roots_of, simplest_between
from .refutation import word_product
from .transition import DifferenceScheme

MAX_VERTICES = 32  # every end closed so far needs at most 20; the growth beyond is the costly failure
MAX_SIZE = 6  # the largest order of the transition matrices attempted
SEED_RATIO = 0.9  # seeds: eigenvalues of some T_e of modulus above this fraction of mu at b
MARGIN = 1e-7  # an image this close to the boundary becomes a vertex


@dataclass
class Segment:
    lo: Any  # a rational, or the RealAlgebraic end b
    hi: Any
    open_end: str  # "lo" or "hi": the end b where mu reaches 1
    word: tuple[int, ...]
    sign: int
    p: Any  # in QQ[t][mu], monic irreducible
    branch: int
    vertices: list[tuple[list[Any], int]]  # (u_i mod p, k_i)
    combinations: list[list[tuple[list[int], list[Any], Any]]]  # [e][i] -> (support, N, D)


@dataclass
class Attempt:
    segment: Segment | None = None
    perturbed: Any = None  # a perturbation.Perturbation
    fixed: contraction.EndPiece | None = None  # a fixed polytope norm <= 1 at b
    reason: str = ""  # why no segment was found

    @property
    def closed(self) -> bool:
        return self.segment is not None or self.perturbed is not None or self.fixed is not None


def _aa(x: Any) -> Any:
    if isinstance(x, RealAlgebraic):
        return AA(x.rational()) if x.is_rational() else AA.polynomial_root(x.poly, RIF(x.lo, x.hi))
    return AA(x)


def _float(x: Any) -> float:
    return float(_aa(x))


class Branch:
    """``mu(t)`` as the ``index``-th real root of ``p(t, .)``; signs of ``f(t, mu(t))`` at rational ``t``."""

    def __init__(self, p: Any, index: int):
        self.p, self.index = p, index
        self.cache: dict[Any, Any] = {}

    def at(self, t: Any) -> Any:
        if t not in self.cache:
            specialised = PolynomialRing(QQ, "m")([c(t) for c in self.p.list()])
            self.cache[t] = sorted(specialised.roots(AA, multiplicities=False))[self.index]
        return self.cache[t]

    def sign(self, f: Any, t: Any) -> int:
        m = self.at(t)
        return int(sum((AA(c(t)) * m**i for i, c in enumerate(f.list())), AA(0)).sign())


def resultant(f: Any, p: Any) -> Any:
    """``Res_mu(f, p)`` in ``QQ[t]`` (``f`` reduced mod ``p``)."""
    if f.degree() <= 0:
        return p.base_ring()(f.constant_coefficient() ** p.degree())
    return p.resultant(f)


def roots_in(poly: Any, lo: Any, hi: Any, closed: tuple[bool, bool] = (False, False)) -> list[Any]:
    """The distinct real roots (AA) of a non-zero ``poly`` in the interval from ``lo`` to ``hi`` (AA),
    each end included where ``closed`` says."""
    if poly.degree() <= 0:
        return []
    roots = [_aa(x) for x in real_roots_of(poly)]
    return [x for x in roots if (lo < x or (closed[0] and x == lo)) and (x < hi or (closed[1] and x == hi))]


def rational_between(a: Any, b: Any) -> Any:
    """A simple rational strictly between the AA numbers ``a < b``."""
    prec = 64
    while True:
        ia, ib = a.interval(RealIntervalField(prec)), b.interval(RealIntervalField(prec))
        if ia.upper() < ib.lower():
            return simplest_between(QQ(ia.upper()), QQ(ib.lower()))
        prec *= 2


def cells(polys: list[Any], lo: Any, hi: Any) -> list[tuple[Any, Any, Any]]:
    """The open cells ``(a, b, sample)`` of ``(lo, hi)`` (AA ends) cut by the real roots of ``polys``."""
    cuts = sorted({x for r in polys for x in roots_in(r, lo, hi)})
    ends = [lo] + cuts + [hi]
    return [(a, b, rational_between(a, b)) for a, b in zip(ends, ends[1:])]


def _complete(points: np.ndarray, preferred: list[int]) -> list[int] | None:
    """``n`` independent columns, taken from ``preferred`` first, then in index order (sorted)."""
    chosen: list[int] = []
    for j in list(dict.fromkeys(preferred)) + list(range(points.shape[1])):
        if j not in chosen and np.linalg.matrix_rank(points[:, chosen + [j]], tol=1e-12) == len(chosen) + 1:
            chosen.append(j)
        if len(chosen) == points.shape[0]:
            return sorted(chosen)
    return None


def cofactor_matrix(columns: list[list[Any]], p: Any) -> tuple[list[list[Any]], Any]:
    """The signed cofactors ``C[r][j]`` of the matrix with these columns and its determinant, mod ``p``
    (Laplace expansion over row subsets, reducing every product: the entries stay small). Cramer's
    numerator for column ``j`` replaced by ``y`` is ``sum_r C[r][j] y_r``."""
    n = len(columns)
    cofactors = [[None] * n for _ in range(n)]
    for j in range(n):
        minors = {(): p.parent()(1)}
        for column in columns[:j] + columns[j + 1:]:
            following: dict[tuple[int, ...], Any] = {}
            for rows, minor in minors.items():
                for r in range(n):
                    if r not in rows:
                        key = tuple(sorted(rows + (r,)))
                        sign = -1 if sum(1 for x in rows if x > r) % 2 else 1
                        following[key] = following.get(key, 0) + (sign * column[r] * minor).reduce([p])
            minors = following
        for r in range(n):
            rest = tuple(x for x in range(n) if x != r)
            cofactors[r][j] = (-1) ** (r + j) * minors[rest]
    determinant = sum((cofactors[r][0] * columns[0][r] for r in range(n)), p.parent()(0)).reduce([p])
    return cofactors, determinant


def _branch_float(p: Any, index: int, t: float) -> float | None:
    real = sorted(r.real for r in np.roots([float(c(t)) for c in reversed(p.list())]) if abs(r.imag) < 1e-9)
    return real[index] if index < len(real) else None


def _evaluate(u: list[Any], k: int, t: float, mu: float) -> np.ndarray:
    return np.array([sum(float(c(t)) * mu**i for i, c in enumerate(x.list())) for x in u]) / mu**k


def _same(u: list[Any], k: int, v: list[Any], l: int, p: Any) -> bool:
    """``u / mu^k = +-v / mu^l`` exactly (mod ``p``)."""
    mu = p.parent().gen()
    left = [(x * mu**l) % p for x in u]
    right = [(x * mu**k) % p for x in v]
    return left == right or left == [-x for x in right]


class Prover:
    """Builds one segment: floats choose the product, the vertices and the supports; the exact check
    (``check``) decides."""

    def __init__(self, ds: DifferenceScheme):
        self.ds = ds
        self.base = ds.matrices[0].base_ring()
        self.ring = PolynomialRing(self.base, "rho")
        self.mats = [m.change_ring(self.ring) for m in ds.matrices]
        self.flat_ring = PolynomialRing(QQ, ["rho", str(self.base.gen())], order="lex")

    def flat(self, f: Any) -> Any:
        """``f`` in ``QQ[t][mu]`` as an element of ``QQ[mu, t]`` (lex, ``mu > t``: reduction mod a monic ``p``
        is division in ``mu``), where determinants are fast."""
        return self.flat_ring({(i, j): a for i, c in enumerate(f.list()) for j, a in enumerate(c.list()) if a})

    def nested(self, f: Any) -> Any:
        """The inverse of ``flat``."""
        t = self.base.gen()
        mu = self.ring.gen()
        return sum((a * mu**i * t**j for (i, j), a in f.dict().items()), self.ring(0))

    def floats(self, t: float) -> list[np.ndarray]:
        return [np.array([[float(e(t)) for e in row] for row in m.rows()]) for m in self.ds.matrices]

    def leading(self, word: tuple[int, ...], t: float) -> tuple[Any, int, int] | None:
        """``(p, index, s)``: the factor and branch with ``s mu^L`` the leading eigenvalue of ``T_w`` at ``t``."""
        values = np.linalg.eigvals(jsr.product(self.floats(t), word))
        lead = values[int(np.argmax(abs(values)))]
        if abs(lead.imag) > 1e-9 * abs(lead):
            return None
        sign = 1 if lead.real > 0 else -1
        rho = abs(lead.real) ** (1.0 / len(word))
        chi = word_product(self.ds.matrices, word).charpoly("x")
        mu = self.ring.gen()
        target = sum((self.ring(c) * (sign * mu ** len(word)) ** i for i, c in enumerate(chi.list())), self.ring(0))
        for f, _ in sorted(target.factor(), key=lambda fe: fe[0].degree()):
            f = f * ~QQ(f.leading_coefficient())
            real = sorted(r.real for r in np.roots([float(c(t)) for c in reversed(f.list())])
                          if abs(r.imag) < 1e-9)
            for index, r in enumerate(real):
                if abs(r - rho) < 1e-8:
                    return f, index, sign
        return None

    def eigenvectors(self, word: tuple[int, ...], p: Any, sign: int, t: float, rho: float) -> list[list[Any]]:
        """For each word ``w'`` of length ``L`` with ``s mu^L`` an eigenvalue of ``T_w'`` too (``p`` divides
        its characteristic polynomial there), a column of ``adj(T_w' - s mu^L I)`` mod ``p`` (non-zero).
        Only the words whose product has the eigenvalue ``s rho^L`` at ``t`` in floats are tried exactly."""
        mu = self.ring.gen()
        identity = self.mats[0].parent().identity_matrix()
        floats, target = self.floats(t), sign * rho ** len(word)
        found = []
        for other in itertools.product(range(len(self.mats)), repeat=len(word)):
            if np.abs(np.linalg.eigvals(jsr.product(floats, other)) - target).min() > 1e-6 * max(1.0, abs(target)):
                continue
            shifted = word_product(self.mats, other) - sign * mu ** len(word) * identity
            if shifted.det() % p != 0:
                continue
            columns = [[x % p for x in column] for column in shifted.adjugate().columns()]
            found += [c for c in columns[:1] if any(c)] or [c for c in columns if any(c)][:1]
        return found

    def seeds(self, t: float, mu: float) -> list[list[Any]]:
        """Eigenvectors over ``QQ[t]`` of eigenvalues ``r(t)`` of a ``T_e`` with ``SEED_RATIO mu < |r| < mu``
        at ``t``."""
        found = []
        for m in self.ds.matrices:
            for f, _ in m.charpoly("x").factor():
                r = -f[0] / f[1] if f.degree() == 1 else None
                if r is not None and SEED_RATIO * mu < abs(float(r(t))) < mu:
                    adj = (m - r * m.parent().identity_matrix()).adjugate()
                    column = max(adj.columns(), key=lambda col: max(abs(float(x(t))) for x in col))
                    if any(column) and column not in found:
                        found.append(column)
        return [[self.ring(x) for x in col] for col in found]

    def grow(self, p: Any, index: int, t: float,
             seeds: list[list[Any]]) -> tuple[list[tuple[list[Any], int]], np.ndarray] | None:
        """The vertices: the seeds (``k = 0``, normalised to max norm 1 at ``t``) and their images
        ``T_e v / mu`` that lie outside the current polytope (floats at ``t``, exact vectors alongside)."""
        branch_mu = _branch_float(p, index, t)

        def evaluate(u: list[Any], k: int) -> np.ndarray:
            return _evaluate(u, k, t, branch_mu)

        exact, points = [], []
        self.identities: dict[tuple[int, int], int] = {}
        for u in seeds:
            scale = 1 if all(x.is_constant() for x in u) else _dyadic(1 / np.abs(evaluate(u, 0)).max())
            exact.append(([x * scale for x in u], 0))
            points.append(evaluate(exact[-1][0], 0))
        queue = list(range(len(exact)))
        floats = self.floats(t)
        while queue:
            i = queue.pop(0)
            for e, m in enumerate(floats):
                image = m @ points[i] / branch_mu
                size = np.abs(image).max()
                u, k = exact[i]
                u_image = [x % p for x in self.mats[e] * vector(self.ring, u)]
                close = [j for j, v in enumerate(points) for s in (1, -1) if np.abs(image - s * v).max() < 1e-6 * size]
                same = [j for j in close if _same(u_image, k + 1, *exact[j], p)]
                if same:
                    self.identities[(e, i)] = same[0]
                    continue
                value = jsr.minimal_norm(np.array(points).T, image)[0] if len(points) >= len(image) else np.inf
                if value > 1 - MARGIN:
                    exact.append((u_image, k + 1))
                    self.identities[(e, i)] = len(exact) - 1
                    points.append(image)
                    queue.append(len(exact) - 1)
                    if len(exact) > MAX_VERTICES:
                        return None
        return exact, np.array(points).T

    def combinations(self, p: Any, index: int, exact: list[tuple[list[Any], int]], points: np.ndarray, mu: float,
                     t: float, probes: list[float]) -> list[list[tuple[list[int], list[Any], Any]]] | None:
        """The supports (floats at ``t``, tree edges on their identity), checked in floats at the
        ``probes``, then Cramer's cofactors exactly (``None``: none found)."""
        n = points.shape[0]
        if np.linalg.matrix_rank(points) < n:
            return None
        top = max(k for _, k in exact) + 1
        mu_ring = self.ring.gen()
        columns = [[(x * mu_ring ** (top - k)) % p for x in u] for u, k in exact]
        supports = []
        for e, m in enumerate(self.floats(t)):
            per_e = []
            for i in range(len(exact)):
                _, support = jsr.minimal_norm(points, m @ points[:, i] / mu)
                if (e, i) in self.identities:
                    support = _complete(points, [self.identities[(e, i)]] + (support or []))
                if support is None or len(set(support)) < n:
                    return None
                per_e.append(support)
            supports.append(per_e)
        if not all(self.plausible(p, index, exact, supports, x) for x in probes):
            return None
        result, cache = [], {}
        flat_p = self.flat(p)
        for e, per_e in enumerate(supports):
            result.append([])
            for i, ((u, k), support) in enumerate(zip(exact, per_e)):
                y = [self.flat((x * mu_ring ** (top - k - 1)) % p) for x in self.mats[e] * vector(self.ring, u)]
                key = tuple(support)
                if key not in cache:
                    cache[key] = cofactor_matrix([[self.flat(x) for x in columns[j]] for j in support], flat_p)
                minors, d = cache[key]
                cofactors = [self.nested(sum((minors[r][j] * y[r] for r in range(n)), self.flat_ring(0)).reduce([flat_p]))
                             for j in range(n)]
                result[-1].append((list(support), cofactors, self.nested(d)))
        return result

    def plausible(self, p: Any, index: int, exact: list[tuple[list[Any], int]], supports: list[list[list[int]]],
                  t: float) -> bool:
        """In floats at ``t``: every combination on its support has ``sum |lambda| <= 1`` (up to rounding);
        a cheap test before the exact cofactors."""
        mu = _branch_float(p, index, t)
        if mu is None:
            return False
        points = np.array([_evaluate(u, k, t, mu) for u, k in exact]).T
        for m, per_e in zip(self.floats(t), supports):
            for i, support in enumerate(per_e):
                try:
                    coefficients = np.linalg.solve(points[:, support], m @ points[:, i] / mu)
                except np.linalg.LinAlgError:
                    return False
                if np.abs(coefficients).sum() > 1 + 1e-6:
                    return False
        return True


def check(segment: Segment) -> str | None:
    """The exact check of a segment (``None``: it holds; otherwise the first failure)."""
    p, branch = segment.p, Branch(segment.p, segment.branch)
    lo, hi = _aa(segment.lo), _aa(segment.hi)
    towards = (True, False) if segment.open_end == "hi" else (False, True)  # [c, b)
    closed = segment.lo if segment.open_end == "hi" else segment.hi
    if p.degree() > 1 and roots_in(p.discriminant(), lo, hi, towards):
        return "disc_mu p vanishes on the segment"
    for bound, name in ((1, "mu(t) = 1"), (0, "mu(t) = 0")):
        value = sum((c * bound**i for i, c in enumerate(p.list())), p.base_ring()(0))
        if roots_in(value, lo, hi, towards):
            return f"{name} has a root on the segment"
    if not 0 < branch.at(closed) < 1:
        return "mu(c) is not in (0, 1)"
    for e, per_e in enumerate(segment.combinations):
        for i, (support, cofactors, d) in enumerate(per_e):
            r_d = resultant(d, p)
            if r_d == 0 or roots_in(r_d, lo, hi, towards):
                return f"T_{e} v_{i}: det W_S vanishes on the segment"
            polys = [resultant(n_j, p) for n_j in cofactors if n_j != 0] + [r_d]
            for a, b, sample in cells(polys, lo, hi):
                h = branch.sign(d, sample) * d - sum((branch.sign(n_j, sample) * n_j for n_j in cofactors),
                                                     p.parent()(0))
                if h == 0:
                    continue
                for _, _, inner in cells([resultant(h, p)], a, b):
                    if branch.sign(h, inner) < 0:
                        return f"T_{e} v_{i}: sum |N_j| > |D| at t = {inner}"
    return None


def _dyadic(x: float) -> Any:
    exponent = int(np.floor(np.log2(x)))
    return QQ(int(np.round(x / 2.0**exponent * 256))) / 256 * QQ(2) ** exponent


def close_end(ds: DifferenceScheme, b: RealAlgebraic, c: Any, length: int, prover: Prover | None = None) -> Attempt:
    """A segment from the rational ``c`` (inside the certified set) to the end ``b``, or the reason why
    none was found."""
    prover = prover or Prover(ds)
    fb, fc = _float(b), float(c)
    t = fc + 0.5 * (fb - fc)
    rho, word = jsr.best_product(prover.floats(t), length)
    lead = prover.leading(word, t)
    if lead is None:
        return Attempt(reason=f"the leading eigenvalue of T_{''.join(map(str, word))} is not real")
    p, index, sign = lead
    lo, hi, open_end = (c, b, "hi") if fb > fc else (b, c, "lo")
    reason = f"more than {MAX_VERTICES} vertices"
    leading = prover.eigenvectors(word, p, sign, t, rho)
    n = ds.matrices[0].nrows()
    units = [[prover.ring(QQ(1) / 1024 if r == i else 0) for r in range(n)] for i in range(n)]
    tries = [leading[:1], leading, leading + units, leading + prover.seeds(t, rho) + units]
    for seeds in [s for i, s in enumerate(tries) if s not in tries[:i]]:
        grown = prover.grow(p, index, t, seeds)
        if grown is None:
            continue
        exact, points = grown
        probes = [fc + (fb - fc) * s for s in (0.0, 0.25, 0.75)]
        combos = prover.combinations(p, index, exact, points, rho, t, probes)
        if combos is None:
            reason = "no support holds on the whole segment (floats) or the vertices do not span R^n"
            continue
        segment = Segment(lo, hi, open_end, word, sign, p, index, exact, combos)
        failure = check(segment)
        if failure is None:
            return Attempt(segment)
        reason = failure
    return Attempt(reason=reason)


#: how far from ``b`` the segment starts, in multiples of the gap between the pieces and ``b``, first first
REACH = (1, 64, 1024)


@dataclass
class End:
    b: RealAlgebraic
    side: str  # "hi": b above the certified interval, "lo": below
    attempt: Attempt


def refuted_ends(refutations: list[Any]) -> tuple[list[RealAlgebraic], list[RealAlgebraic]]:
    """The finite lower and upper ends of every refuted cell."""
    lowers, uppers = [], []
    for cells in refutations:
        for i, refuted in enumerate(cells.refuted):
            if refuted and i > 0:
                lowers.append(cells.candidates[i - 1])
            if refuted and i < len(cells.candidates):
                uppers.append(cells.candidates[i])
    return lowers, uppers


def _refuting(refutations: list[Any], b: RealAlgebraic, side: str, c: Any) -> tuple[Any, Any] | None:
    """The refutation whose refuted cell starts at ``b`` (beyond it on ``side``) and whose cell on the
    other side of ``b`` is not refuted and contains ``c``: its cells and the rational ``far`` ending the
    cover (``b`` itself if rational, else the isolating interval's end beyond ``b``)."""
    for cells in refutations:
        for i, x in enumerate(cells.candidates):
            if x != b:
                continue
            beyond, inner = (i + 1, i) if side == "hi" else (i, i + 1)
            previous = cells.candidates[i - 1] if side == "hi" and i > 0 else (
                cells.candidates[i + 1] if side == "lo" and i + 1 < len(cells.candidates) else None)
            inside = previous is None or (_float(previous) < float(c) if side == "hi" else _float(previous) > float(c))
            if cells.refuted[beyond] and not cells.refuted[inner] and inside:
                far = b.rational() if b.is_rational() else (b.hi if side == "hi" else b.lo)
                return cells, far
    return None


def _perturbed(ds: DifferenceScheme, b: RealAlgebraic, side: str, c: Any, refutations: list[Any]) -> Attempt:
    found = _refuting(refutations, b, side, c)
    if found is None:
        return Attempt(reason="no refutation starts at b with a stable cell reaching the certified set")
    cells, far = found
    result = perturbation.close(ds, b, _float(b), c, side, tuple(cells.word), far)
    return Attempt(reason=result) if isinstance(result, str) else Attempt(perturbed=result)


def close_ends(ds: DifferenceScheme, union: list[tuple[Any, Any]], refutations: list[Any], length: int) -> list[End]:
    """For each end of each certified interval that a refuted cell starts beyond, a segment up to it."""
    lowers, uppers = refuted_ends(refutations)
    prover = Prover(ds)
    result = []
    size = ds.matrices[0].nrows()
    for lo, hi in union:
        above = [b for b in lowers if _float(b) >= float(hi)]
        below = [b for b in uppers if _float(b) <= float(lo)]
        for side, b, inner, outer in (("hi", min(above, key=_float, default=None), hi, lo),
                                       ("lo", max(below, key=_float, default=None), lo, hi)):
            if b is None:
                continue
            fixed = _fixed_norm(ds, b, side, inner)
            if fixed is not None:
                result.append(End(b, side, Attempt(fixed=fixed)))
                continue
            attempt = Attempt(reason=f"not attempted: the transition matrices have order {size} > {MAX_SIZE} "
                                     "(symbolic determinants too large)")
            gap = abs(_float(b) - float(inner))
            for factor in REACH if size <= MAX_SIZE else ():
                c = inner if factor == 1 else _toward(_float(b), gap * factor, side, outer)
                if c is None:
                    break
                attempt = close_end(ds, b, c, length, prover)
                if attempt.segment is not None:
                    break
            if attempt.segment is None:
                perturbed = _perturbed(ds, b, side, inner, refutations)
                attempt = perturbed if perturbed.perturbed is not None else Attempt(
                    reason=f"{attempt.reason}; at b: {perturbed.reason}{_fixed_norm_reason(ds, b, inner)}")
            result.append(End(b, side, attempt))
    return result


def _fixed_norm(ds: DifferenceScheme, b: RealAlgebraic, side: str, c: Any) -> contraction.EndPiece | None:
    """A closed-end piece from the certified end ``c`` to a rational ``b`` in the l1 norm (the
    cross-polytope): it reaches ``b`` where the family is degenerate there (every ``||T_e(b)||_1 <= 1``)."""
    if not b.is_rational():
        return None
    return contraction.certify_end(ds, c, b.rational(), side, contraction.cross_polytope(ds.matrices[0].nrows()))


def _l1(ds: DifferenceScheme, t: Any) -> Any:
    """``max_e ||T_e(t)||_1``, the largest column sum of moduli (exact)."""
    return max(sum(abs(x(t)) for x in column) for m in ds.matrices for column in m.columns())


def _fixed_norm_reason(ds: DifferenceScheme, b: RealAlgebraic, c: Any) -> str:
    """Why no fixed norm reaches a rational end ``b`` from the certified end ``c`` (empty for an irrational
    ``b``): the l1 norm of the ``T_e`` at ``b`` (and at ``c`` where it is at most 1 at ``b``), and where it
    applies, that no quadratic norm has every ``||T_e(b)||_Q <= 1``."""
    if not b.is_rational():
        return ""
    mats = [m.apply_map(lambda x: QQ(x(b.rational()))) for m in ds.matrices]
    l1 = _l1(ds, b.rational())
    text = f"; fixed norms: max_e ||T_e(b)||_1 = {l1}" + (f", {_l1(ds, c)} at c = {c}" if l1 <= 1 else "")
    if no_quadratic_norm(mats):
        text += (", and no quadratic norm has every ||T_e(b)||_Q <= 1 (each symmetric Q mapping the "
                 "eigenvectors of the eigenvalues +-1 of the T_e(b) to left eigenvectors is singular)")
    return text


def no_quadratic_norm(mats: list[Any]) -> bool:
    """Whether no ``Q > 0`` has ``T^T Q T <= Q`` for every ``T`` of ``mats`` (exact; ``False``: not shown).
    If ``T v = s v`` with ``s = +-1``, then ``v^T (Q - T^T Q T) v = 0``, so the positive semidefinite
    ``Q - T^T Q T`` annihilates ``v`` and ``Q v = s T^T Q v``: ``Q`` maps the right eigenspace of ``s`` into the
    left one. Shown where every eigenvalue of modulus 1 of each ``T`` is ``+-1`` and every symmetric ``Q``
    doing so for all of them is singular (their kernels share a vector)."""
    n = mats[0].nrows()
    pairs = []
    for m in mats:
        chi = m.charpoly()
        unit = [(QQ(r), k) for r, k in chi.roots(AA) if abs(r) == 1]
        if sum(k for _, k in unit) != sum(k for r, k in chi.roots(QQbar) if abs(r) == 1):
            return False  # a complex eigenvalue on the unit circle
        for s, _ in unit:
            right, left = (m - s).right_kernel().basis(), (m - s).left_kernel().basis()
            pairs += [(v, left) for v in right]
    if not pairs:
        return False
    entries = [(i, j) for i in range(n) for j in range(i, n)]
    extra = sum(len(left) for _, left in pairs)
    rows = []  # unknowns: Q_ij (i <= j), then alpha_k: Q v - sum_k alpha_k l_k = 0 for each pair
    offset = len(entries)
    for v, left in pairs:
        for r in range(n):
            row = [0] * (len(entries) + extra)
            for c in range(n):
                row[entries.index((min(r, c), max(r, c)))] += v[c]
            for k, l in enumerate(left):
                row[offset + k] = -l[r]
            rows.append(row)
        offset += len(left)
    solutions = matrix(QQ, rows).right_kernel().basis()
    stacked = [row for x in solutions
               for row in matrix(QQ, n, n, lambda i, j: x[entries.index((min(i, j), max(i, j)))]).rows()]
    return not stacked or matrix(QQ, stacked).rank() < n


def _toward(b: float, distance: float, side: str, outer: Any) -> Any:
    """A dyadic rational at about ``distance`` from ``b`` towards the certified interval (``None``: past
    its other end ``outer``)."""
    x = b - distance if side == "hi" else b + distance
    step = 2.0 ** np.floor(np.log2(distance / 8))
    c = QQ(int(np.round(x / step))) * QQ(step)
    if (side == "hi" and c <= outer) or (side == "lo" and c >= outer):
        return None
    return c


def segment_entry(segment: Segment) -> dict:
    """The JSON form of a segment (checks/FORMAT.md, "Parametric invariant polytopes")."""
    closed = segment.lo if segment.open_end == "hi" else segment.hi
    end = segment.hi if segment.open_end == "hi" else segment.lo
    return {"c": encode.rational(closed), "b": encode.algebraic(end), "side": segment.open_end,
            "word": list(segment.word), "sign": segment.sign, "p": encode.poly(segment.p),
            "branch": segment.branch,
            "vertices": [{"u": [encode.poly(x) for x in u], "k": k} for u, k in segment.vertices],
            "combinations": [[{"support": support, "N": [encode.poly(x) for x in cofactors], "D": encode.poly(d)}
                              for support, cofactors, d in per_e] for per_e in segment.combinations]}
