"""Re-verification of a two-parameter region certificate (issue 13; checks/FORMAT.md, "Two-parameter
regions"), from the row's symbol ``S(z; x, y)``, which is affine in the two free parameters.

Per level ``k``: ``q_k = a^k S / sigma^{k+1}`` is affine in ``(x, y)``, so are its transition matrices
``T_e = C_e + x X_e + y Y_e`` (recomputed here from three specialisations of ``S``).
- outer box: ``|tr T_e| > n`` forces ``rho(T_e) > 1``; ``tr T_e`` affine in ``y`` alone bounds ``y``; a
  word ``w`` with ``tr T_w = L x^2 + c_1(y) x + c_0(y)`` (``L`` a non-zero rational) bounds ``x`` by ``X``
  with ``X >= 1`` and ``|L| X > U_1 + U_0 + n`` (``U_i = sum |c_ij| M^j``, ``M`` the largest ``|y|``):
  outside, the scheme does not converge (C^0 fails, no stable shifts needed).
- holds cell: a polytope ``P = absconv(V)`` (integer vertices) with ``||T_e||_P <= gamma < 1`` at the
  four corners of the cell (``polytope.verify_polytope_norm``); ``T_e`` is affine and the cell the
  convex hull of its corners, so ``||T_e||_P < 1`` on the whole cell: JSR ``< 1``, ``C^k`` there.
- failing cell (a word ``w``, a sign ``s``, a threshold ``r >= 1``): ``g = det(r I - s T_w)`` (degrees
  bounded by the ranks of the parameter parts ``X_e``, ``Y_e``, checked on the integer points of the
  lower set of those bounds, which determine such a polynomial: ``word_polynomial``) has only negative Bernstein coefficients on the cell, so the algebraic curve ``g = 0``
  (where ``r`` is an eigenvalue of ``s T_w``) misses the cell and ``s T_w`` has an odd number of real
  eigenvalues above ``r`` on all of it: ``rho(T_w) > 1``. At level 0 ``C^0`` fails there (no stable shifts needed, Dyn 1992); at ``k >= 1``
  the level-``k`` difference scheme does not contract (``noncontractive``: a failure of ``C^k`` only
  with stable shifts, not certified for these masks); ``C^k`` fails wherever ``C^0`` does, and ``q_k``
  does not contract wherever ``q_{k-1}`` does not (``q_k`` contracting makes ``D_k = sigma q_k``
  convergent, ``D_{k-1}`` then ``C^1``, hence convergent, so ``q_{k-1}`` contracts: Dyn 1992, the
  difference scheme of a convergent scheme contracts).
- cells are quadtree nodes ``(d, i, j)`` of the box, pairwise disjoint; areas are exact sums.
"""
from __future__ import annotations

from fractions import Fraction
from functools import lru_cache
from math import comb
from typing import Any

import flint
import sympy

from . import exact
from .difference import require
from .exact import CertificateError, fq
from .expr import rational
from .kinds import smoothness
from .polytope import verify_polytope_norm
from .transcription import SchemeEntry

Z = sympy.Symbol("z")


def _laurent(expr: sympy.Expr) -> tuple[flint.fmpq_poly, int]:
    """A Laurent polynomial in ``z`` over QQ as ``(p, low)`` with ``expr = z^low p(z)``."""
    terms = sympy.Poly(sympy.expand(expr * Z**200), Z, domain=sympy.QQ).terms()
    low = min(e for (e,), _ in terms)
    coeffs = {e - low: fq(sympy.Rational(c)) for (e,), c in terms}
    return flint.fmpq_poly([coeffs.get(i, 0) for i in range(max(coeffs) + 1)]), low - 200


def planes(s: sympy.Expr, x: sympy.Symbol, y: sympy.Symbol, arity: int, levels: int) -> list[list | None]:
    """Per level ``[(C_e, X_e, Y_e) for e]`` as fmpq_mat, or ``None`` where ``sigma^{k+1}`` does not
    divide ``S``; ``S`` must be affine in ``(x, y)``."""
    poly = sympy.Poly(sympy.expand(s * Z**200), Z, x, y, domain=sympy.QQ)
    require(all(i + j <= 1 for (_, i, j), _ in poly.terms()), "the symbol is not affine in the two parameters")
    base = s.subs({x: 0, y: 0})
    parts = [base, sympy.expand(s.subs({x: 1, y: 0}) - base), sympy.expand(s.subs({x: 0, y: 1}) - base)]
    encoded = [_laurent(p) if p != 0 else (flint.fmpq_poly([]), 0) for p in parts]
    sig = flint.fmpq_poly([1] * arity)  # sigma_a
    result: list[list | None] = []
    for k in range(levels):
        qs = []
        for p, low in encoded:
            quotient, remainder = divmod(p, sig ** (k + 1)) if p != 0 else (p, p)
            if remainder != 0:
                break
            qs.append({low + i: c * arity**k for i, c in enumerate(quotient.coeffs()) if c != 0})
        if len(qs) < 3:
            result.append(None)
            continue
        support = [n for q in qs for n in q]
        first = min(support) // (arity - 1)
        last = max(-(-max(support) // (arity - 1)) - 1, first)
        idx = range(first, last + 1)
        n = len(idx)
        result.append([tuple(flint.fmpq_mat(n, n, [q.get(arity * i - j + e, 0) for i in idx for j in idx])
                             for q in qs) for e in range(arity)])
    return result


def _q(text: Any) -> flint.fmpq:
    """A certificate's rational (canonical ``p`` or ``p/q`` text, or an integer)."""
    return fq(rational(text) if isinstance(text, str) else text)


def polytope_corners(parts: list, entry: dict) -> set[tuple[flint.fmpq, flint.fmpq]]:
    """The corners at which every ``T_e`` is shown to contract in the polytope ``absconv(V)``
    (``polytope.verify_polytope_norm`` on the matrices ``T_e(corner)``, with the entry's ``gamma``)."""
    corners = entry["corners"]
    require(bool(corners), "a polytope without corners")
    points = [tuple(_q(c) for c in corner["point"]) for corner in corners]
    require(all(len(corner["bases"]) == len(parts) for corner in corners), "one list of bases per transition matrix")
    matrices = [[c + a * x + b * y for x, y in points] for c, a, b in parts]
    bases = [[corner["bases"][e] for corner in corners] for e in range(len(parts))]
    verify_polytope_norm(matrices, entry["vertices"], bases, entry["gamma"], "at the corners")
    return set(points)


def _context() -> flint.fmpq_mpoly_ctx:
    return flint.fmpq_mpoly_ctx.get(("x", "y"), "lex")


def degree_bounds(parts: list) -> list[tuple[int, int, int]]:
    """Per transition matrix ``T_e = C_e + x X_e + y Y_e``: ``rank X_e``, ``rank Y_e``, ``rank [X_e | Y_e]``."""
    n = parts[0][0].nrows()
    return [(a.rank(), b.rank(), flint.fmpq_mat(n, 2 * n, [v for i in range(n) for v in
                                                          [a[i, j] for j in range(n)] + [b[i, j] for j in range(n)]]).rank())
            for _, a, b in parts]


def _powers(top: int, size: int) -> flint.fmpq_mat:
    """``P[v, i] = v^i`` for ``v = 0..top``, ``i < size``: ``P_x G P_y^T`` holds the values of the polynomial
    with coefficient matrix ``G`` at the integer points."""
    return flint.fmpq_mat(top + 1, size, [v**i for v in range(top + 1) for i in range(size)])


def word_polynomial(parts: list, ranks: list[tuple[int, int, int]], entry: dict, charpolys: dict) -> flint.fmpq_mat:
    """``g`` of a failing word (its coefficient matrix ``G[i, j]``, of ``x^i y^j``), checked to be
    ``det(r I - s T_w(x, y))`` with the threshold ``r >= 1``.
    ``g < 0`` puts an odd number of real eigenvalues of ``s T_w`` above ``r``: ``rho(T_w) > 1``.

    Degrees (``ranks`` from ``degree_bounds``): on a line ``(a + t u, b + t v)`` the factors are ``A_e + t N_e``
    with ``rank N_e <= rank [X_e | Y_e]``, and ``det(r I - s F_1 .. F_k)`` is the determinant of the
    ``kn x kn`` block matrix with ``r I, I, .., I`` on the diagonal and ``-s F_1, -F_2, .., -F_k`` beside
    it (cyclically; Schur complements), affine in ``t`` with a ``t`` part of rank ``<= R = sum rank N_e``;
    ``det(K + t B)`` has degree ``<= rank B`` (its ``t^m`` coefficient is a sum of products with ``m x m``
    minors of ``B``). So ``deg_x <= D_x = sum rank X_e``, ``deg_y <= D_y = sum rank Y_e`` and the total
    degree is ``<= D = min(n |w|, sum rank [X_e | Y_e])``; both sides lie in the span of the monomials
    of the lower set ``S = {i <= D_x, j <= D_y, i + j <= D}``, and equality on the integer points ``S``
    is identity (lower sets are unisolvent on their points: ``p(0, y) = 0`` there gives ``p = x p'``,
    then induction on ``D_x`` with ``p'(x + 1, y)``). ``charpolys`` caches the characteristic
    polynomials ``chi`` of ``T_w`` at the points (words recur with the other sign and other
    thresholds): ``det(r I - s T_w) = s^n chi(s r)`` (``s^2 = 1``); ``g`` at all the points is one
    product (``_powers``)."""
    word, sign, r = [int(e) for e in entry["word"]], int(entry["sign"]), _q(entry["threshold"])
    require(sign in (1, -1) and bool(word) and all(0 <= e < len(parts) for e in word), "malformed failing word")
    require(r >= 1, f"the threshold {r} of word {word} is below 1")
    given = {(int(i), int(j)): _q(c) for (i, j), c in entry["g"]}
    terms = {e: c for e, c in given.items() if c != 0}
    require(bool(terms), f"the polynomial of word {word} is zero")
    require(all(i >= 0 and j >= 0 for i, j in terms), f"the polynomial of word {word} has a negative exponent")
    n = parts[0][0].nrows()
    total = min(n * len(word), sum(ranks[e][2] for e in word))
    dx, dy = (min(total, sum(ranks[e][k] for e in word)) for k in (0, 1))
    require(all(i <= dx and j <= dy and i + j <= total for i, j in terms),
            "the word's polynomial has too high a degree")
    g = flint.fmpq_mat(max(i for i, _ in terms) + 1, max(j for _, j in terms) + 1)
    for (i, j), c in terms.items():
        g[i, j] = c
    values = _powers(dx, g.nrows()) * g * _powers(dy, g.ncols()).transpose()
    for xv in range(dx + 1):
        for yv in range(min(dy, total - xv) + 1):
            key = (tuple(word), xv, yv)
            if key not in charpolys:
                m = None
                for e in word:
                    c, a, b = parts[e]
                    step = c + a * xv + b * yv
                    m = step if m is None else m * step
                charpolys[key] = m.charpoly()
            if values[xv, yv] != charpolys[key](sign * r) * sign**n:  # det(r I - s M)
                raise CertificateError(f"the polynomial of word {word} differs from det(r I - s T_w) at ({xv}, {yv})")
    return g


def _taylor(degree: int, lo: flint.fmpq, width: flint.fmpq) -> flint.fmpq_mat:
    """``S`` with ``S a = a'``: ``p(lo + width u) = sum_r a'_r u^r``, ``a'_r = sum_i C(i, r) lo^(i-r)
    width^r a_i``."""
    n = degree + 1
    return flint.fmpq_mat(n, n, [comb(i, r) * lo ** (i - r) * width ** r if r <= i else 0 for r in range(n) for i in range(n)])


def on_box(a: flint.fmpq_mat, box: list[list[flint.fmpq]]) -> flint.fmpz_mat:
    """The coefficient matrix ``G[i, j]`` of ``u^i v^j`` in ``c g(x_lo + W_x u, y_lo + W_y v)`` (``a``
    the coefficient matrix of ``g``), the box mapped to the unit square, with the positive ``c`` that
    makes it integral (signs are kept)."""
    (x0, x1), (y0, y1) = box
    numerators, _ = (_taylor(a.nrows() - 1, x0, x1 - x0) * a * _taylor(a.ncols() - 1, y0, y1 - y0).transpose()).numer_denom()
    return numerators


@lru_cache(maxsize=8192)
def _cell_bernstein(degree: int, depth: int, index: int) -> flint.fmpz_mat:
    """``M`` with ``(M a)_k = 2^(d n) C(n, k) b_k`` (``n`` the degree): ``b_k`` the Bernstein coefficients
    on ``[i / 2^d, (i + 1) / 2^d]`` of ``p(u) = sum_m a_m u^m``. With ``u = (i + s) / 2^d``,
    ``2^(d n) p = sum_r a'_r s^r``, ``a'_r = sum_m C(m, r) i^(m-r) 2^(d (n-m)) a_m`` (integers), and
    ``C(n, k) b_k = sum_{r <= k} C(n - r, k - r) a'_r``: integer maps, positive factors."""
    n = degree + 1
    shift = flint.fmpz_mat(n, n, [comb(m, r) * index ** (m - r) * 2 ** (depth * (degree - m)) if r <= m else 0
                                  for r in range(n) for m in range(n)])
    basis = flint.fmpz_mat(n, n, [comb(degree - r, k - r) if r <= k else 0 for k in range(n) for r in range(n)])
    return basis * shift


def negative_on(g: flint.fmpz_mat, cell: tuple[int, int, int]) -> bool:
    """``g < 0`` on the quadtree cell ``(d, i, j)`` (``g`` from ``on_box``): every tensor Bernstein
    coefficient of ``g`` there is negative (``g`` is their convex combination), so the curve ``g = 0``
    misses the cell. Exact integer arithmetic (``_cell_bernstein``)."""
    d, i, j = cell
    b = _cell_bernstein(g.nrows() - 1, d, i) * g * _cell_bernstein(g.ncols() - 1, d, j).transpose()
    return max(b.entries()) < 0


def verify_outer(level0: list, outer: dict) -> list[list[flint.fmpq]]:
    """The outer box: C^0 fails outside it."""
    (xlo, xhi), (ylo, yhi) = [[_q(v) for v in side] for side in outer["box"]]
    n = level0[0][0].nrows()
    c, a, b = level0[int(outer["matrix"])]
    tc, ta, tb = (sum((m[i, i] for i in range(n)), flint.fmpq(0)) for m in (c, a, b))
    require(ta == 0 and tb != 0, "the strip trace must depend on the second parameter alone")
    ends = sorted([(-n - tc) / tb, (n - tc) / tb])
    require(ylo <= ends[0] and ends[1] <= yhi, "the outer box does not contain the trace strip")
    require(xlo == -xhi and xhi >= 1, "the outer box must be symmetric in the first parameter, X >= 1")
    # tr T_w as a polynomial in x, y: its degree-2 part in x must be a constant L, |L| X > U1 + U0 + n
    ctx = _context()
    X, Y = ctx.gens()
    m = None
    for e in [int(e) for e in outer["word"]]:
        ce, ae, be = level0[e]
        step = [[ctx.from_dict({(0, 0): ce[i, j], (1, 0): ae[i, j], (0, 1): be[i, j]}) for j in range(n)]
                for i in range(n)]
        m = step if m is None else [[sum((m[i][k] * step[k][j] for k in range(n)), ctx.from_dict({}))
                                     for j in range(n)] for i in range(n)]
    require(m is not None and len(outer["word"]) == 2, "the outer word must have length 2")
    trace = sum((m[i][i] for i in range(n)), ctx.from_dict({}))
    by_x: dict[int, dict[int, flint.fmpq]] = {}
    for (i, j), v in trace.to_dict().items():
        by_x.setdefault(i, {})[j] = v
    require(set(by_x) <= {0, 1, 2} and set(by_x.get(2, {})) == {0}, "the outer word's trace is not L x^2 + ...")
    big = max(abs(ylo), abs(yhi))
    u = sum((abs(v) * big**j for i in (0, 1) for j, v in by_x.get(i, {}).items()), flint.fmpq(0))
    require(abs(by_x[2][0]) * xhi > u + n, "the outer box's first bound is too small")
    return [[xlo, xhi], [ylo, yhi]]


Cell = tuple[int, int, int]


def _cells(entry: dict, depth: int) -> list[tuple[Cell, str, int]]:
    """The level's cells ``"d i j t r"``, sorted, each inside the box and at most ``depth`` deep."""
    result = []
    for text in entry["cells"]:
        cell = str(text).split()
        require(len(cell) == 5 and cell[3] in ("h", "f", "n"), f"malformed cell {text!r}")
        d, i, j, ref = (int(cell[k]) for k in (0, 1, 2, 4))
        require(0 <= d <= depth and 0 <= i < 2**d and 0 <= j < 2**d, f"cell {d} {i} {j} is outside the box")
        result.append(((d, i, j), cell[3], ref))
    require([c for c, _, _ in result] == sorted(c for c, _, _ in result), "the cells are not sorted")
    return result


def _ancestors(cell: Cell) -> list[Cell]:
    d, i, j = cell
    return [(e, i >> (d - e), j >> (d - e)) for e in range(d + 1)]


def verify_level(parts: list | None, entry: dict, box: list[list[flint.fmpq]], depth: int,
                 failing: set[Cell], stalled: set[Cell]) -> dict[str, flint.fmpq]:
    """The exact areas of one level: ``holds`` (polytope cells), ``fails`` (word cells at level 0; at
    level ``k >= 1`` the level-0 failing cells ``failing``, since ``C^k`` implies ``C^0``),
    ``noncontractive`` (word cells at ``k >= 1``: the level-``k`` difference scheme does not contract,
    a failure of ``C^k`` only where the basic limit function has stable shifts; and ``stalled``, the
    word cells of the levels below: ``q_k`` contracts only where ``q_{k-1}`` does), ``undecided`` (the
    rest, which includes ``noncontractive``). The level's cells are disjoint from both sets."""
    level = int(entry["level"])
    area = (box[0][1] - box[0][0]) * (box[1][1] - box[1][0])
    require(entry["divisible"] == (parts is not None), "the divisibility of the symbol differs")
    cells = _cells(entry, depth) if parts is not None else []
    polytopes = [polytope_corners(parts, p) for p in entry["polytopes"]] if parts is not None else []
    charpolys: dict = {}
    ranks = degree_bounds(parts) if parts is not None else []
    words = [on_box(word_polynomial(parts, ranks, w, charpolys), box) for w in entry["words"]] if parts is not None else []
    seen: set[Cell] = set()
    blocked = failing | stalled
    inside_blocked = {a for c in blocked for a in _ancestors(c)}
    totals = {"h": flint.fmpq(0), "f": flint.fmpq(0), "n": flint.fmpq(0)}
    for cell, kind, ref in cells:
        d, i, j = cell
        require(not any(a in seen for a in _ancestors(cell)), f"cell {d} {i} {j} overlaps another")
        require(cell not in inside_blocked and not any(a in blocked for a in _ancestors(cell)),
                f"cell {d} {i} {j} overlaps a failing cell of level 0 or a noncontractive cell below")
        require((kind == "f") == (level == 0) or kind == "h", f"cell {d} {i} {j}: type {kind} at level {level}")
        seen.add(cell)
        wx, wy = (box[0][1] - box[0][0]) / 2**d, (box[1][1] - box[1][0]) / 2**d
        x0, y0 = box[0][0] + i * wx, box[1][0] + j * wy
        if kind == "h":
            require(0 <= ref < len(polytopes), f"cell {d} {i} {j}: no polytope {ref}")
            missing = [(x, y) for x in (x0, x0 + wx) for y in (y0, y0 + wy) if (x, y) not in polytopes[ref]]
            require(not missing, f"cell {d} {i} {j}: polytope {ref} is not shown to contract at a corner")
        else:
            require(0 <= ref < len(words), f"cell {d} {i} {j}: no word {ref}")
            require(negative_on(words[ref], cell),
                    f"cell {d} {i} {j}: the word's polynomial is not negative on it")
        totals[kind] += area / 4**d
    fails = totals["f"] + sum((area / 4**c[0] for c in failing), flint.fmpq(0))
    if parts is None:  # sigma^(k+1) does not divide the symbol: C^k fails (as for one parameter)
        fails = area
    found = {"holds": totals["h"], "fails": fails,
             "noncontractive": totals["n"] + sum((area / 4**c[0] for c in stalled if parts is not None), flint.fmpq(0)),
             "undecided": area - totals["h"] - fails}
    for name, value in found.items():
        require(_q(entry["areas"][name]) == value, f"the {name} area differs")
    return found


def _frac(v: flint.fmpq) -> Fraction:
    return Fraction(int(v.p), int(v.q))


def decimal(v: Fraction | flint.fmpq, digits: int = 6) -> str:
    f = Fraction(int(v.p), int(v.q)) if isinstance(v, flint.fmpq) else v
    return f"{float(f):.{digits}g}"


def verify(s: sympy.Expr, free: list[sympy.Symbol], arity: int, data: dict) -> dict:
    """Re-verify a row's ``region``; returns the facts (exact areas per level, the box, the holds
    cells per level for the smoothest member)."""
    require([str(f) for f in free] == list(data["parameters"]), "the region's parameters differ from the row's")
    x, y = free
    box = [[_q(v) for v in side] for side in data["box"]]
    require(box[0][0] < box[0][1] and box[1][0] < box[1][1], "the region's box has zero area")
    levels = data["levels"]
    parts = planes(s, x, y, arity, len(levels))
    require(parts[0] is not None, "the row is not divisible by sigma")
    outer = verify_outer(parts[0], data["outer"]) if data["outer"] is not None else None
    depth = int(data["depth"])
    facts: dict[int, dict] = {}
    holds: dict[int, list[Cell]] = {}
    failing: set[Cell] = set()
    stalled: set[Cell] = set()
    for k, entry in enumerate(levels):
        require(int(entry["level"]) == k, "the region's levels must be 0, 1, ... in order")
        try:
            facts[k] = verify_level(parts[k], entry, box, depth, failing, stalled)
        except CertificateError as error:
            raise CertificateError(f"region, C^{k}: {error}") from None
        cells = _cells(entry, depth) if parts[k] is not None else []
        holds[k] = [c for c, t, _ in cells if t == "h"]
        if k == 0:
            failing = {c for c, t, _ in cells if t == "f"}
        stalled |= {c for c, t, _ in cells if t == "n"}
    return {"box": box, "outer": outer, "levels": facts, "holds": holds}


def field(data: dict, facts: dict, smoothest: dict | None) -> dict:
    """The verdict entry's ``region`` (decimal strings)."""
    return {"parameters": list(data["parameters"]),
            "box": [[decimal(v) for v in side] for side in facts["box"]],
            "levels": {str(k): {f"{name}_area": decimal(f[name]) for name in ("holds", "fails", "undecided", "noncontractive")}
                       for k, f in facts["levels"].items()},
            "smoothest": smoothest}


def line(s: sympy.Expr, x: sympy.Symbol, y: sympy.Symbol, value: sympy.Rational, arity: int) -> SchemeEntry:
    """The one-parameter scheme ``x -> S(x, value)`` (mask centred as the symbol is)."""
    expr = sympy.expand(s.subs(y, value))
    poly = sympy.Poly(sympy.expand(expr * Z**200), Z, x, domain=sympy.QQ)
    mask: dict[int, sympy.Expr] = {}
    for (e, i), c in poly.terms():
        mask[e - 200] = mask.get(e - 200, 0) + sympy.Rational(c) * x**i
    where = f"{y} = {value}"
    return SchemeEntry(f"line[{where}]", where, arity, x.name,
                       {n: sympy.Poly(c, x, domain=sympy.QQ) for n, c in mask.items() if c != 0},
                       where, "", "centred", (x.name,))


def holder_class(level: int, power: int, arity: int, upper_jsr: flint.fmpq) -> int:
    """The class ``C^c`` of the smoothest member: its cell's ``level``, or ``power - 1`` where the
    Hoelder certificate's bound ``JSR(m / sigma^power) <= scale * gamma`` (verified) gives
    ``JSR(q_{power-1}) <= a^(power-1) scale gamma < 1`` (``q_k = a^k m / sigma^{k+1}``): the level-
    ``(power - 1)`` difference scheme contracts there, the criterion of the cells themselves (a Hoelder
    lower bound above ``power - 1``)."""
    return max(level, power - 1) if upper_jsr * arity ** (power - 1) < 1 else level


def checked_field(s: sympy.Expr, free: list[sympy.Symbol], arity: int, data: dict) -> dict:
    """Re-verify ``region`` and its smoothest member: the point lies in a cell certified at its
    ``level`` (so the member is ``C^level``), and its Hoelder interval is certified on the line through
    it (``smoothness.holder_bounds``); its class is ``holder_class``; the verdict entry's ``region``."""
    try:
        facts = verify(s, free, arity, data)
        best = data.get("smoothest")
        smoothest = None
        if best is not None:
            x, y = free
            px, py = (_q(v) for v in best["point"])
            level = int(best["level"])
            box = facts["box"]
            inside = False
            for d, i, j in facts["holds"].get(level, []):
                wx, wy = (box[0][1] - box[0][0]) / 2**d, (box[1][1] - box[1][0]) / 2**d
                x0, y0 = box[0][0] + i * wx, box[1][0] + j * wy
                inside = inside or (x0 <= px <= x0 + wx and y0 <= py <= y0 + wy)
            require(inside, f"the smoothest member is in no cell certified C^{level}")
            require(_q(best["holder"]["value"]) == px, "the Hoelder certificate is not at the point")
            require(int(best["holder"]["power"]) >= level + 1, "the Hoelder certificate's power is below level + 1")
            holder = best["holder"]
            low, high, _ = smoothness.holder_bounds(line(s, x, y, sympy.Rational(int(py.p), int(py.q)), arity), holder)
            smoothest = {"point": [decimal(_frac(px)), decimal(_frac(py))],
                         "class": holder_class(level, int(holder["power"]), arity,
                                               _q(holder["scale"]) * _q(holder["piece"]["gamma"])),
                         "holder_lower": smoothness.floor4(low), "holder_upper": smoothness.ceil4(high)}
    except CertificateError as error:
        raise CertificateError(f"region: {error}") from None
    return field(data, facts, smoothest)


ANALYSIS_FORMAT = "subdivcheck-region/1"


def analysis_answers(certificate: dict) -> dict:
    """``subdivcheck analyze --param a,b``: the mask (the certificate's input) and its re-verified
    ``region`` (the verdict entry's form)."""
    arity, names = certificate["arity"], certificate["parameters"]
    require(isinstance(arity, int) and arity >= 2, "the arity must be an integer >= 2")
    require(isinstance(names, list) and len(names) == 2 and all(isinstance(n, str) and n.isidentifier()
                                                                and n != "z" for n in names), "two parameter names")
    mask = certificate["mask"]
    require(mask["vars"] == ["z"] + names, "the mask's variables must be z and the parameters")
    x, y = sympy.Symbol(names[0]), sympy.Symbol(names[1])
    s = sum((exact.q(c) * Z**int(n) * x**int(i) * y**int(j) for (n, i, j), c in mask["terms"]), sympy.Integer(0))
    require(sympy.expand(s.subs(Z, 1) - arity) == 0, f"the mask does not sum to the arity {arity}")
    return {"arity": arity, "parameters": names, "region": checked_field(s, [x, y], arity, certificate["region"])}


def summary(answers: dict) -> str:
    """The readable answer of the two-parameter analyzer."""
    r = answers["region"]
    (x0, x1), (y0, y1) = r["box"]
    lines = [f"arity {answers['arity']}, parameters {', '.join(r['parameters'])}; box [{x0}, {x1}] x [{y0}, {y1}]"]
    for k, a in r["levels"].items():
        lines.append(f"C^{k}: certified on area {a['holds_area']}, certified false on {a['fails_area']}, "
                     f"undecided {a['undecided_area']}")
    best = r["smoothest"]
    lines.append("smoothest member: none certified" if best is None else
                 f"smoothest member: ({best['point'][0]}, {best['point'][1]}), Hoelder exponent in "
                 f"[{best['holder_lower']}, {best['holder_upper']}]")
    return "\n".join(lines)
