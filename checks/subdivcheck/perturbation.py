"""Perturbation segments, re-verified by ball arithmetic (python-flint ``arb``): ``C^k`` on ``[c, b)`` from
an invariant polytope that moves with ``t`` (docs/DESIGN.md, "Exact ends"; checks/FORMAT.md,
"Perturbation segments").

``w`` (length ``L``) is the word of a verified refutation whose refuted cell starts at ``b``. The
vertices are ``v = T_path r / mu^|path|`` (``path`` the letters applied first to last) over the roots
``r_0`` (an eigenvector of ``T_w(t)`` for a real eigenvalue ``x(t)``, component ``column`` equal to 1),
``J r_0`` (``mirror``: only if ``J T_e J = T_(a-1-e)``, checked exactly; then ``T_(mirror w) J r_0 = x J r_0``)
and ``unit`` times each unit vector (all listed: ``P`` is full-dimensional); ``mu = (s x)^(1/L)``. An
image ``T_e v / mu`` is either a vertex by definition (``vertex``, ``factor``: the same root and path
after removing leading copies of the applied cycle, each a factor ``s``, since ``T_w r_0 = s mu^L r_0``)
or has a ``support``. On each cell (sub-interval from the previous end to ``end``, ``t`` one ball):

- Krawczyk: with ``z`` the eigenpair (``z_column = x``), ``F(z) = T_w v - x v``, ``Z = centre +- radius``
  and ``R`` the midpoint of ``J_F(centre)^-1``, ``K = centre - R F(centre) + (I - R J_F(Z)) (Z - centre)``
  inside ``Z`` proves exactly one eigenpair in ``Z`` for every ``t`` of the ball (so ``x(t)`` is
  continuous on the cell), enclosed by ``K``; at the cell's start (a point) ``s x < 1``, on the cell
  ``s x > 0``;
- ``T_path(t)`` is enclosed by its exact Taylor expansion about the cell's middle (``C_0 +- sum_k
  |C_k| r^k``), so the vertex balls do not wrap along a path;
- for every support image, ``lambda(t)`` solving ``V_S(t) lambda = y(t) = T_e v_i / mu`` has ``sum |lambda|
  <= 1``, by the mean value theorem about the cell's middle ``m`` (half-width ``r``): ``|lambda_j(t)| <=
  |lambda_j(m)| + r |lambda_j'|``, with ``lambda(m)`` the ball solve at the point ``m`` (eigenpair
  tightened by Krawczyk steps) and ``lambda' = V_S^-1 (y' - V_S' lambda)`` the ball solve on the cell
  (``V_S``, ``y`` and ``lambda`` themselves enclosed on it: the solve encloses the solution for every
  point matrix in the balls, so for each true ``t``, and shows ``V_S`` invertible there). The vertex
  derivatives are ``v' = (T_path' r + T_path r') / mu^|path| - |path| (x' / (L x)) v`` with the
  eigenpair's derivative ``z' = -J_F^-1 T_w' v``. The first order keeps the correlation between the
  vertices that independent balls lose: cells are orders of magnitude wider than with the ball
  solution on the whole cell.

Then ``T_e P(t) subset mu(t) P(t)`` and ``JSR(t) <= mu(t)`` on the cover of ``[c, b]``. ``mu < 1`` on
``[c, b)``: ``x(t) = s`` only at roots of ``chi(s; t) = det(s I - T_w(t))`` (the refutation's verified
characteristic polynomial), and it has none on ``[c, b)``. Nothing is searched: the certificate gives
the cells, the centres and radii, the supports.
"""
from __future__ import annotations

import json
from math import comb

import flint

from .exact import CertificateError, algebraic, equal, fq, sturm_count
from .parametric import Closed, Segment

PREC = 53  # bits of the balls (arb's preconditioned solve; the prover's precision)


def _require(condition: bool, message: str) -> None:
    if not condition:
        raise CertificateError(message)


def _pm(radius: flint.fmpq) -> flint.arb:
    edge = flint.arb(radius)
    return edge.union(-edge)


def _identity(n: int) -> flint.fmpq_mat:
    return flint.fmpq_mat(n, n, [int(i == j) for i in range(n) for j in range(n)])


class Taylor:
    """``T_path(t)`` about ``m`` with ``|t - m| <= r``: exact coefficient matrices of ``(t - m)^k``."""

    def __init__(self, d, m: flint.fmpq, r: flint.fmpq):
        self.n, self.r = d.size, r
        self.factors = [[sum((powers[k] * comb(k, j) * m ** (k - j) for k in range(j, len(powers))),
                             flint.fmpq_mat(d.size, d.size)) for j in range(len(powers))] for powers in d.powers]
        self.memo: dict[tuple[int, ...], list[flint.fmpq_mat]] = {(): [_identity(d.size)]}

    def expansion(self, path: tuple[int, ...]) -> list[flint.fmpq_mat]:
        if path not in self.memo:
            inner, outer = self.expansion(path[:-1]), self.factors[path[-1]]
            result = [flint.fmpq_mat(self.n, self.n) for _ in range(len(inner) + len(outer) - 1)]
            for i, a in enumerate(outer):
                for j, c in enumerate(inner):
                    result[i + j] = result[i + j] + a * c
            self.memo[path] = result
        return self.memo[path]

    def ball(self, path: tuple[int, ...]) -> flint.arb_mat:
        """``C_0 + sum_k C_k [-r^k, r^k]``: entry ``(i, j)`` has the radius ``sum_k |C_k[i, j]| r^k``."""
        coefficients = self.expansion(path)
        result = flint.arb_mat(coefficients[0])
        for k, c in enumerate(coefficients[1:], 1):
            result = result + flint.arb_mat(c) * _pm(self.r ** k)
        return result

    def slope(self, path: tuple[int, ...]) -> flint.arb_mat:
        """``d T_path / dt`` on the cell: ``sum_k k C_k [-r^(k-1), r^(k-1)]``."""
        coefficients = self.expansion(path)
        result = flint.arb_mat(self.n, self.n)
        for k, c in enumerate(coefficients[1:], 1):
            result = result + flint.arb_mat(c * k) * (_pm(self.r ** (k - 1)) if k > 1 else flint.arb(1))
        return result


def _jacobian(product: flint.arb_mat, column: int, z: list[flint.arb]) -> flint.arb_mat:
    """``dF/dz`` for ``F(z) = T_w v - x v`` (``x = z_column``, ``v`` = ``z`` with that component 1)."""
    n = product.nrows()
    v = [flint.arb(1) if k == column else z[k] for k in range(n)]
    return flint.arb_mat(n, n, [-v[r] if k == column else product[r, k] - (z[column] if r == k else 0)
                                for r in range(n) for k in range(n)])


def krawczyk(product: flint.arb_mat, column: int, centre: list[flint.fmpq], radius: flint.fmpq) -> list | None:
    """The enclosure ``K`` of the unique eigenpair in ``Z`` (module docstring), or ``None``."""
    n = product.nrows()

    def jacobian(z: list[flint.arb]) -> flint.arb_mat:
        return _jacobian(product, column, z)

    mid = [flint.arb(c) for c in centre]
    v = flint.arb_mat(n, 1, [flint.arb(1) if k == column else mid[k] for k in range(n)])
    try:
        inverse = jacobian(mid).inv().mid()
    except ZeroDivisionError:
        return None
    offset = flint.arb_mat(n, 1, [_pm(radius) for _ in range(n)])
    box = [c + _pm(radius) for c in mid]
    k = (flint.arb_mat(n, 1, mid) - inverse * (product * v - v * mid[column])
         + (flint.arb_mat(_identity(n)) - inverse * jacobian(box)) * offset)
    return [k[r, 0] for r in range(n)] if all(abs(k[r, 0] - mid[r]) < flint.arb(radius) for r in range(n)) else None


def canonical(root: int, path: tuple[int, ...], word: tuple[int, ...], sign: int,
              arity: int) -> tuple[int, tuple[int, ...], int]:
    """``T_path r / mu^|path| = factor T_path' r / mu^|path'|``: leading copies of the applied cycle removed."""
    if root > 1:
        return root, path, 1
    cycle = tuple(reversed(word)) if root == 0 else tuple(arity - 1 - e for e in reversed(word))
    factor = 1
    while path[:len(cycle)] == cycle:
        path, factor = path[len(cycle):], factor * sign
    return root, path, factor


def _mirrored(d) -> bool:
    n, a = d.size, len(d.matrices)
    return all(d.matrices[e][n - 1 - i][n - 1 - j] == d.matrices[a - 1 - e][i][j]
               for e in range(a) for i in range(n) for j in range(n))


def _chi_at(chi: tuple, value: int) -> flint.fmpq_poly:
    """``chi(value; t)`` for ``chi`` given by its coefficients in ``x`` (polynomials in ``t``)."""
    return sum((c * value**i for i, c in enumerate(chi)), flint.fmpq_poly([]))


def _polytope(d, entry: dict, where: str) -> tuple:
    """The polytope part of a segment or extremal entry, with its definitional edges checked:
    ``(word, sign, column, unit, vertices, supports)``."""
    try:
        word, sign, column = tuple(int(e) for e in entry["word"]), int(entry["sign"]), int(entry["column"])
        mirror, unit = bool(entry["mirror"]), fq(entry["unit"])
        vertices = [(int(root), tuple(int(e) for e in path)) for root, path in entry["vertices"]]
        edges = entry["edges"]
    except (KeyError, TypeError, ValueError) as error:
        raise CertificateError(f"{where}: malformed perturbation segment ({error})") from None
    n, arity = d.size, len(d.matrices)
    _require(sign in (1, -1) and word and all(0 <= e < arity for e in word) and 0 <= column < n,
             f"{where}: malformed word, sign or column")
    _require(not mirror or _mirrored(d), f"{where}: the mirror root needs J T_e J = T_(a-1-e), which fails")
    _require(unit > 0 and all((2 + i, ()) in vertices for i in range(n)), f"{where}: the unit vertices are missing")
    _require(all(0 <= r < 2 + n and (r != 1 or mirror) and all(0 <= e < arity for e in p) for r, p in vertices),
             f"{where}: a vertex is malformed")
    _require(len(edges) == arity and all(len(per_e) == len(vertices) for per_e in edges),
             f"{where}: one edge per vertex and T_e")
    index = {v: i for i, v in enumerate(vertices)}
    supports = []
    for e, per_e in enumerate(edges):
        for i, edge in enumerate(per_e):
            label = f"{where}: T_{e} v_{i}"
            if "support" in edge:
                support = [int(j) for j in edge["support"]]
                _require(len(support) == n and len(set(support)) == n and all(0 <= j < len(vertices) for j in support),
                         f"{label}: support {support} is malformed")
                supports.append((e, i, support))
                continue
            root, path, factor = canonical(vertices[i][0], vertices[i][1] + (e,), word, sign, arity)
            _require(index.get((root, path)) == edge.get("vertex") and factor == edge.get("factor"),
                     f"{label}: the image is not the stated vertex by definition")
    return word, sign, column, unit, vertices, supports


def verify(d, entry: dict, refuted: list[tuple], where: str) -> Closed:
    """Re-verify one perturbation segment against the difference scheme ``d`` and the verified refuted
    cells ``(lower, upper, word, chi)`` of the same certificate."""
    try:
        c, b, side, cells = fq(entry["c"]), algebraic(entry["b"]), str(entry["side"]), entry["cells"]
        word, sign = [int(e) for e in entry["word"]], int(entry["sign"])
    except (KeyError, TypeError, ValueError) as error:
        raise CertificateError(f"{where}: malformed perturbation segment ({error})") from None
    segment = Segment(c, b, side)
    chi = next((cell[3] for cell in refuted if list(cell[2]) == word
                and cell[0 if side == "hi" else 1] is not None and equal(b, cell[0 if side == "hi" else 1])), None)
    _require(chi is not None, f"{where}: no refutation of T_w has a refuted cell starting at b")
    _require(segment.root_free(_chi_at(chi, sign)), f"{where}: det(s I - T_w) has a root on [c, b): mu may reach 1")
    word, sign, column, unit, vertices, supports = _polytope(d, entry, where)
    ends = [fq(cell["end"]) for cell in cells]
    starts = [c] + ends[:-1]
    toward = 1 if side == "hi" else -1
    _require(ends and all((e - s) * toward > 0 for s, e in zip(starts, ends)),
             f"{where}: the cells do not run from c towards b")
    far = b.rational if b.rational is not None else (b.hi if side == "hi" else b.lo)
    _require((ends[-1] - far) * toward >= 0, f"{where}: the cells do not reach b")
    key = (d.key, json.dumps(entry, sort_keys=True))
    if key not in _CELLS_VERIFIED:  # certificates that embed another's share its cells
        saved, flint.ctx.prec = flint.ctx.prec, PREC
        try:
            for k, (cell, start, end) in enumerate(zip(cells, starts, ends)):
                _verify_cell(d, cell, start, end, word, sign, column, unit, vertices, supports, f"{where}: cell {k}")
        finally:
            flint.ctx.prec = saved
        _CELLS_VERIFIED.add(key)
    return Closed(c, b, side, word, len(vertices))


_CELLS_VERIFIED: set[tuple] = set()  # (transition matrices, entry) whose cells are verified


def verify_extremal(d, entry: dict, where: str) -> tuple[flint.fmpq_poly, flint.fmpq, flint.fmpq, int, int]:
    """An extremal polytope at one point (constant matrices ``d``; checks/FORMAT.md, "Extremal
    polytopes"): ``T_e P subset mu P`` with ``mu = (s x)^(1/L)``, ``x`` an eigenvalue of ``T_w``, so
    ``JSR = mu`` exactly. Returns ``x`` as ``(f, lo, hi)`` (the irreducible factor of ``det(x I - T_w)``
    with the only eigenvalue in ``(lo, hi]``), ``L`` and ``s``."""
    word, sign, column, unit, vertices, supports = _polytope(d, entry, where)
    _require(isinstance(entry.get("cells"), list) and len(entry["cells"]) == 1 and fq(entry["cells"][0]["end"]) == 0,
             f"{where}: one cell at the point expected")
    saved, flint.ctx.prec = flint.ctx.prec, PREC
    try:
        x = _verify_cell(d, entry["cells"][0], flint.fmpq(0), flint.fmpq(0), word, sign, column, unit, vertices,
                         supports, f"{where}: the point", point=True)
    finally:
        flint.ctx.prec = saved
    lo, hi = (flint.fmpq(*_exact(x.lower())), flint.fmpq(*_exact(x.upper())))
    product = _identity(d.size)
    for e in word:
        product = product * d.at(e, flint.fmpq(0))
    factors = [f / f.coeffs()[-1] for f, _ in product.charpoly().factor()[1]]
    inside = [f for f in factors if f(lo) == 0 or sturm_count(f, lo, hi) > 0]
    isolated = len(inside) == 1 and (sturm_count(inside[0], lo, hi) == 1 if inside[0](lo) != 0 else lo == hi)
    _require(isolated, f"{where}: the eigenvalue x is not isolated by its enclosure")
    return inside[0], lo, hi, len(word), sign


def _exact(x: flint.arb) -> tuple[int, int]:
    """The exact dyadic value of a ball of radius 0 as ``(numerator, denominator)``."""
    m, e = x.mid().man_exp()
    return (int(m) * 2 ** int(e), 1) if int(e) >= 0 else (int(m), 2 ** -int(e))


def _refined(product: flint.arb_mat, column: int, enclosure: list[flint.arb]) -> list[flint.arb]:
    """A verified enclosure of the unique eigenpair tightened by Krawczyk steps: the box ``mid +- 2 rad``
    contains the enclosure, hence the eigenpair, so an inclusion there encloses the same one."""
    for _ in range(2):
        centre = [flint.fmpq(*_exact(x.mid())) for x in enclosure]
        radius = 2 * max(flint.fmpq(*_exact(x.rad())) for x in enclosure) + flint.fmpq(1, 2**200)
        tighter = krawczyk(product, column, centre, radius)
        if tighter is None:
            break
        enclosure = tighter
    return enclosure


def _verify_cell(d, cell: dict, start: flint.fmpq, end: flint.fmpq, word: tuple[int, ...], sign: int, column: int,
                 unit: flint.fmpq, vertices: list, supports: list, where: str, point: bool = False) -> flint.arb:
    """The checks of one cell (module docstring; ``point``: a single parameter value, no ``s x < 1``);
    returns the ball of ``x``. First order: ``lambda(t) = lambda(m) + (t - m) lambda'(xi)`` with
    ``lambda(m)`` solved at the middle ``m`` and ``lambda' = V_S^-1 (y' - V_S' lambda)`` (from
    ``V_S lambda = y``) enclosed on the cell, so ``sum_j |lambda_j(m)| + r |lambda_j'| <= 1``."""
    n, cycle = d.size, tuple(reversed(word))
    try:
        centre, radius = [fq(x) for x in cell["centre"]], fq(cell["radius"])
    except (KeyError, TypeError, ValueError) as error:
        raise CertificateError(f"{where}: malformed cell ({error})") from None
    _require(len(centre) == n and radius > 0, f"{where}: malformed centre or radius")
    first = krawczyk(Taylor(d, start, flint.fmpq(0)).ball(cycle), column, centre, radius)
    _require(first is not None, f"{where}: the eigenpair is not enclosed at the start (Krawczyk)")
    _require(point or sign * first[column] < 1, f"{where}: s x < 1 at the start is not shown")
    half = abs(end - start) / 2
    taylor = Taylor(d, (start + end) / 2, half)
    product = taylor.ball(cycle)
    z = krawczyk(product, column, centre, radius)
    _require(z is not None and sign * z[column] > 0, f"{where}: the eigenpair is not enclosed (Krawczyk)")
    middle = flint.arb_mat(taylor.expansion(cycle)[0])
    enclosure = krawczyk(middle, column, centre, radius)  # inside Z, as z is
    _require(enclosure is not None, f"{where}: the eigenpair is not enclosed at the middle (Krawczyk)")
    at_middle = _refined(middle, column, enclosure)
    vertex_at_middle = _Vertices(taylor, lambda path: flint.arb_mat(taylor.expansion(path)[0]), at_middle,
                                 column, len(word), sign, unit, None)
    if point:
        on_cell = vertex_at_middle
    else:
        v = flint.arb_mat(n, 1, [flint.arb(1) if k == column else z[k] for k in range(n)])
        try:  # the eigenpair's derivative: J_F z' = -T_w' v
            slope = _jacobian(product, column, z).solve(-(taylor.slope(cycle) * v), algorithm="precond")
        except ZeroDivisionError:
            raise CertificateError(f"{where}: the eigenpair's derivative is not enclosed") from None
        on_cell = _Vertices(taylor, taylor.ball, z, column, len(word), sign, unit, [slope[k, 0] for k in range(n)])
    for e, i, support in supports:
        label = f"{where}: T_{e} v_{i}"
        image = vertices[i][0], vertices[i][1] + (e,)
        try:
            at = vertex_at_middle.matrix(vertices, support).solve(vertex_at_middle.value(*image), algorithm="precond")
            total = sum((abs(at[r, 0]) for r in range(n)), flint.arb(0))
            if not point:
                basis, derivative = on_cell.matrix(vertices, support), on_cell.matrix(vertices, support, True)
                lam = basis.solve(on_cell.value(*image), algorithm="precond")
                slope = basis.solve(on_cell.slope(*image) - derivative * lam, algorithm="precond")
                total = total + sum((abs(slope[r, 0]) for r in range(n)), flint.arb(0)) * half
        except ZeroDivisionError:
            raise CertificateError(f"{label}: the support matrix is not shown invertible") from None
        _require(total <= 1, f"{label}: sum |lambda| <= 1 is not shown ({total})")
    return z[column]


class _Vertices:
    """The vertices ``v = T_path r / mu^|path|`` and their derivatives ``v' = (T_path' r + T_path r') /
    mu^|path| - |path| (x' / (L x)) v`` from an enclosure ``z`` of the eigenpair (and ``z'``)."""

    def __init__(self, taylor: Taylor, ball, z: list[flint.arb], column: int, length: int, sign: int,
                 unit: flint.fmpq, slope: list[flint.arb] | None):
        n = len(z)
        self.taylor, self.ball, self.n = taylor, ball, n
        self.mu = (sign * z[column]) ** (flint.arb(1) / length)
        r0 = [flint.arb(1) if k == column else z[k] for k in range(n)]
        self.roots = [r0, r0[::-1]] + [[flint.arb(unit) if j == i else flint.arb(0) for j in range(n)]
                                       for i in range(n)]
        if slope is not None:
            d0 = [flint.arb(0) if k == column else slope[k] for k in range(n)]
            self.slopes = [d0, d0[::-1]] + [[flint.arb(0)] * n for _ in range(n)]
            self.growth = slope[column] / (z[column] * length)  # mu' / mu
        self.memo: dict[tuple, flint.arb_mat] = {}

    def value(self, root: int, path: tuple[int, ...]) -> flint.arb_mat:
        if (root, path) not in self.memo:
            self.memo[root, path] = self.ball(path) * flint.arb_mat(self.n, 1, self.roots[root]) / self.mu ** len(path)
        return self.memo[root, path]

    def slope(self, root: int, path: tuple[int, ...]) -> flint.arb_mat:
        if (root, path, "slope") not in self.memo:
            n = self.n
            moved = (self.taylor.slope(path) * flint.arb_mat(n, 1, self.roots[root])
                     + self.ball(path) * flint.arb_mat(n, 1, self.slopes[root])) / self.mu ** len(path)
            self.memo[root, path, "slope"] = moved - self.value(root, path) * (self.growth * len(path))
        return self.memo[root, path, "slope"]

    def matrix(self, vertices: list, support: list[int], slope: bool = False) -> flint.arb_mat:
        columns = [(self.slope if slope else self.value)(*vertices[j]) for j in support]
        return flint.arb_mat(self.n, self.n, [columns[j][r, 0] for r in range(self.n) for j in range(self.n)])
