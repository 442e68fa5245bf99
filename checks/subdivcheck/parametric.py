"""Parametric invariant polytopes, re-verified exactly (python-flint): ``C^k`` on ``[c, b)`` up to an end
``b`` where the joint spectral radius reaches 1 (docs/DESIGN.md, "Exact ends"; checks/FORMAT.md,
"Parametric invariant polytopes").

A segment gives ``p(mu, t)`` (irreducible, monic in ``mu``) and a branch index: ``mu(t)`` is the
``index``-th real root (ascending) of ``p(., t)``, continuous on ``[c, b)`` where ``disc_mu p`` has no
root. Vertices ``v_i = u_i / mu^{k_i}`` (``u_i`` polynomials in ``mu, t``, reduced mod ``p``); for every
``T_e`` and vertex ``i`` a support ``S`` and polynomials ``N_j``, ``D`` with
``sum_{j in S} N_j W_j = D y (mod p)``, ``W_j = u_j mu^{K - k_j}``, ``y = T_e u_i mu^{K - k_i - 1}``
(``K = max k + 1``), i.e. ``T_e v_i / mu = sum_j (N_j / D) v_j`` on the branch where ``D != 0``. The checker
verifies the identities by multiplication mod ``p``; that ``D``, and the determinant of one support
(``spanning``, computed here), have no root on ``[c, b)`` (real roots of ``Res_mu(., p)``); and that
``sum_j |N_j| <= |D|`` on ``[c, b)``: a polynomial ``f(mu(t), t)`` changes sign only at real roots of
``Res_mu(f, p)`` (``p`` irreducible), so on the cells between the roots of the ``N_j``, ``D`` resultants
the signs ``s`` are fixed, and ``h = s_D D - sum s_j N_j`` is decided at one rational sample of each
cell of its own resultant (equality is allowed; by continuity the cell ends follow). Then
``T_e P(t) subset mu(t) P(t)`` for the full-dimensional ``P(t) = absconv(v_i(t))``, so ``JSR(t) <= mu(t)``,
and ``0 < mu < 1`` on ``[c, b)`` (``p(1, t)``, ``p(0, t)`` root-free there, ``0 < mu(c) < 1``) gives
``C^k`` on ``[c, b)``. As ``p`` divides ``det(T_w - s rho^L I)`` (checked), ``s mu^L`` is an eigenvalue of
``T_w``, so ``JSR(t) = mu(t)`` exactly there. Samples are rational; ``mu`` at a sample is isolated by Sturm bisection. Nothing
is searched or solved: the resultants, determinant and root isolation are computations.
"""
from __future__ import annotations

import json
from dataclasses import dataclass
from fractions import Fraction

import flint

from .exact import Algebraic, CertificateError, algebraic, fq, sturm_count

CTX = flint.fmpq_mpoly_ctx.get(("rho", "t"), "lex")
MU, T = CTX.gens()  # "rho" is mu(t) (a parameter may be called mu)


def _require(condition: bool, message: str) -> None:
    if not condition:
        raise CertificateError(message)


def decode(data: dict, name: str, where: str) -> flint.fmpq_mpoly:
    """``{"vars": ["rho", name], "coeffs": nested}`` (``coeffs[i][j]``: of ``mu^i t^j``) as an mpoly."""
    _require(isinstance(data, dict) and data.get("vars") == ["rho", name] and isinstance(data.get("coeffs"), list),
             f"{where}: a polynomial in [rho, {name}] expected")
    terms = {}
    try:
        for i, row in enumerate(data["coeffs"]):
            for j, c in enumerate(row):
                value = flint.fmpq(c) if isinstance(c, str) else fq(c)
                if value != 0:
                    terms[(i, j)] = value
    except (TypeError, ValueError):
        raise CertificateError(f"{where}: malformed coefficients") from None
    return CTX.from_dict(terms) if terms else CTX.from_dict({})


def mu_degree(f: flint.fmpq_mpoly) -> int:
    return max((m[0] for m in f.monoms()), default=-1)


def in_t(f: flint.fmpq_mpoly) -> flint.fmpq_poly:
    """A polynomial free of ``mu`` as an ``fmpq_poly`` in ``t``."""
    coefficients: dict[int, flint.fmpq] = {}
    for (i, j), c in f.to_dict().items():
        _require(i == 0, "internal: a polynomial in t expected")
        coefficients[j] = c
    return flint.fmpq_poly([coefficients.get(j, 0) for j in range(max(coefficients, default=-1) + 1)])


def at_t(f: flint.fmpq_mpoly, value: flint.fmpq) -> flint.fmpq_poly:
    """``f(mu, value)`` as an ``fmpq_poly`` in ``mu``."""
    coefficients: dict[int, flint.fmpq] = {}
    for (i, j), c in f.to_dict().items():
        coefficients[i] = coefficients.get(i, flint.fmpq(0)) + c * value**j
    return flint.fmpq_poly([coefficients.get(i, 0) for i in range(max(coefficients, default=-1) + 1)])


def resultant(f: flint.fmpq_mpoly, p: flint.fmpq_mpoly) -> flint.fmpq_poly:
    """``Res_mu(f, p)`` in ``t`` (``f`` reduced mod ``p``; a constant ``f`` gives ``f^deg p``)."""
    if mu_degree(f) <= 0:
        return in_t(f) ** mu_degree(p)
    return in_t(p.resultant(f, "rho"))


def simplest_between(lo: Fraction, hi: Fraction) -> Fraction:
    """A simple rational strictly inside ``(lo, hi)`` (continued fractions)."""
    integer = lo.__floor__() + 1
    if integer < hi:
        return Fraction(integer)
    whole = lo.__floor__()
    low, high = lo - whole, hi - whole
    y = (1 / high).__floor__() + 1 if low == 0 else simplest_between(1 / high, 1 / low)
    return whole + 1 / Fraction(y)


def between(lo: flint.fmpq, hi: flint.fmpq) -> flint.fmpq:
    value = simplest_between(Fraction(int(lo.p), int(lo.q)), Fraction(int(hi.p), int(hi.q)))
    return flint.fmpq(value.numerator, value.denominator)


_FACTORS: dict[str, list[flint.fmpq_poly]] = {}  # the monic irreducible factors, per polynomial


def _irreducible_factors(polys: list[flint.fmpq_poly]) -> list[flint.fmpq_poly]:
    found: list[flint.fmpq_poly] = []
    for r in polys:
        if r.degree() > 0:
            key = str(r)
            if key not in _FACTORS:
                _FACTORS[key] = [f / f.coeffs()[-1] for f, _ in r.factor()[1]]
            found += [f for f in _FACTORS[key] if f not in found]
    return found


@dataclass(frozen=True)
class Root:
    lo: flint.fmpq  # the root lies in (lo, hi], or equals lo == hi (rational)
    hi: flint.fmpq
    factor: flint.fmpq_poly


def isolate(polys: list[flint.fmpq_poly], lo: flint.fmpq, hi: flint.fmpq) -> list[Root]:
    """The real roots of the ``polys`` in the open ``(lo, hi)``, sorted, with disjoint intervals (Sturm
    bisection on each irreducible factor; an irrational root is never a midpoint). ``lo`` and ``hi`` must
    not be roots."""
    roots: list[Root] = []
    for f in _irreducible_factors(polys):
        if f.degree() == 1:
            r = -f.coeffs()[0]
            if lo < r < hi:
                roots.append(Root(r, r, f))
            continue
        stack = [(lo, hi)]
        while stack:
            a, b = stack.pop()
            count = sturm_count(f, a, b)
            if count == 1:
                roots.append(Root(a, b, f))
            elif count > 1:
                mid = (a + b) / 2
                stack += [(a, mid), (mid, b)]
    roots.sort(key=lambda r: r.lo)
    while True:  # refine until disjoint: (a, b] and (c, d] or points
        clash = next((i for i in range(len(roots) - 1) if roots[i].hi >= roots[i + 1].lo
                      and not (roots[i].hi == roots[i + 1].lo and roots[i + 1].lo != roots[i + 1].hi
                               and roots[i].lo != roots[i].hi)), None)
        if clash is None:
            return roots
        roots[clash:clash + 2] = [_halve(roots[clash]), _halve(roots[clash + 1])]
        roots.sort(key=lambda r: r.lo)


def _inside(r: Root, lo: flint.fmpq, hi: flint.fmpq) -> Root:
    """``r`` with its interval strictly inside ``(lo, hi)``."""
    while r.lo != r.hi and (r.lo == lo or r.hi == hi):
        r = _halve(r)
    return r


def _halve(r: Root) -> Root:
    if r.lo == r.hi:
        return r
    mid = (r.lo + r.hi) / 2
    return Root(r.lo, mid, r.factor) if sturm_count(r.factor, r.lo, mid) == 1 else Root(mid, r.hi, r.factor)


class Segment:
    """The oriented segment ``[c, b)`` (``side`` ``"hi"``: ``c < b``; ``"lo"``: ``b < c``)."""

    def __init__(self, c: flint.fmpq, b: Algebraic, side: str):
        self.c, self.b, self.side = c, b, side
        _require(side in ("hi", "lo"), f"side {side!r} is neither 'hi' nor 'lo'")
        _require(c < b.lo if side == "hi" else b.hi < c, "c does not lie on the stated side of b")

    def near(self, polys: list[flint.fmpq_poly]) -> flint.fmpq:
        """A rational ``r`` strictly between ``c`` and ``b`` with no root of the ``polys`` between ``r`` and
        ``b`` (``b`` itself excluded) and none at ``r``."""
        b = self.b
        if b.rational is not None:
            lo = hi = b.rational
            width = abs(self.c - lo) / 2
        else:
            lo, hi, width = b.lo, b.hi, None
        factors = _irreducible_factors(polys)
        while True:
            if width is not None:  # b rational: (r, b] for side "hi" holds b itself, (b, r] for "lo" does not
                r = lo - width if self.side == "hi" else hi + width
                window = (r, lo) if self.side == "hi" else (hi, r)
                own = 1 if self.side == "hi" else 0
                if all(f(r) != 0 and sturm_count(f, *window) == (own if f(lo) == 0 else 0) for f in factors):
                    return r
                width /= 2
                continue
            r = lo if self.side == "hi" else hi
            beyond = (self.side == "hi" and self.c < lo) or (self.side == "lo" and hi < self.c)
            if beyond and all(f(r) != 0 and sturm_count(f, lo, hi) == (1 if f == b.poly else 0) for f in factors):
                return r
            mid = (lo + hi) / 2
            lo, hi = (lo, mid) if sturm_count(b.poly, lo, mid) == 1 else (mid, hi)

    def samples(self, polys: list[flint.fmpq_poly]) -> list[flint.fmpq]:
        """One rational in each open cell of ``(c, b)`` cut by the real roots of the ``polys``."""
        r = self.near(polys)
        lo, hi = (self.c, r) if self.side == "hi" else (r, self.c)
        roots = [_inside(x, lo, hi) for x in isolate(polys, lo, hi)]
        bounds = [(lo, lo)] + [(x.lo, x.hi) for x in roots] + [(hi, hi)]
        result = []
        for k, ((_, left), (right, _)) in enumerate(zip(bounds, bounds[1:])):
            if (self.side == "hi" and k == len(bounds) - 2) or (self.side == "lo" and k == 0):
                result.append(r)  # the cell next to b contains r
            else:
                result.append(between(left, right) if left < right else left)
        return result

    def root_free(self, poly: flint.fmpq_poly) -> bool:
        """``poly`` (non-zero) has no root on ``[c, b)``."""
        if poly == 0:
            return False
        if poly.degree() <= 0:
            return True
        r = self.near([poly])
        lo, hi = (self.c, r) if self.side == "hi" else (r, self.c)
        return poly(self.c) != 0 and sturm_count(poly, lo, hi) == 0


class Branch:
    """``mu(t)``: the ``index``-th real root of ``p(., t)``; exact signs of ``f(mu(t), t)`` at rational ``t``."""

    def __init__(self, p: flint.fmpq_mpoly, index: int):
        self.p, self.index = p, index
        self.roots: dict[flint.fmpq, tuple[flint.fmpq_poly, Root]] = {}

    def root(self, value: flint.fmpq) -> tuple[flint.fmpq_poly, Root]:
        if value not in self.roots:
            self.roots[value] = self._root(value)
        return self.roots[value]

    def _root(self, value: flint.fmpq) -> tuple[flint.fmpq_poly, Root]:
        q = at_t(self.p, value)
        coeffs = q.coeffs()
        bound = 1 + max(abs(c) for c in coeffs[:-1]) / abs(coeffs[-1]) if q.degree() > 0 else flint.fmpq(1)
        roots = isolate([q], -bound - 1, bound + 1)
        _require(0 <= self.index < len(roots), f"the branch index {self.index} exceeds the real roots of p at t = {value}")
        return q, roots[self.index]

    def sign(self, f: flint.fmpq_mpoly, value: flint.fmpq) -> int:
        q, root = self.root(value)
        g = at_t(f, value) % q
        if g.degree() <= 0:
            x = g(0)
            return (x > 0) - (x < 0)
        if root.lo == root.hi:
            x = g(root.lo)
            return (x > 0) - (x < 0)
        common = g.gcd(q)
        if common.degree() > 0 and sturm_count(common, root.lo, root.hi) > 0:
            return 0
        lo, hi = root.lo, root.hi
        while g(lo) == 0 or sturm_count(g, lo, hi) > 0:
            mid = (lo + hi) / 2
            lo, hi = (lo, mid) if sturm_count(q, lo, mid) == 1 else (mid, hi)
        x = g(hi)
        return (x > 0) - (x < 0)


def determinant(columns: list[list[flint.fmpq_mpoly]], p: flint.fmpq_mpoly) -> flint.fmpq_mpoly:
    """``det`` of the matrix with these columns, mod ``p`` (Laplace expansion over row subsets)."""
    n = len(columns)
    minors = {(): CTX.from_dict({(0, 0): 1})}
    for k, column in enumerate(columns):
        following = {}
        for rows, minor in minors.items():
            for r in range(n):
                if r in rows:
                    continue
                key = tuple(sorted(rows + (r,)))
                sign = -1 if sum(1 for x in rows if x > r) % 2 else 1
                term = (sign * column[r] * minor) % p
                following[key] = (following.get(key, CTX.from_dict({})) + term)
        minors = following
    return minors[tuple(range(n))] % p


def _vector(matrix: tuple[tuple[flint.fmpq_poly, ...], ...], u: list[flint.fmpq_mpoly],
            p: flint.fmpq_mpoly) -> list[flint.fmpq_mpoly]:
    """``T_e(t) u`` mod ``p``."""
    return [sum((_lift(entry) * x for entry, x in zip(row, u)), CTX.from_dict({})) % p for row in matrix]


def _lift(f: flint.fmpq_poly) -> flint.fmpq_mpoly:
    return CTX.from_dict({(0, j): c for j, c in enumerate(f.coeffs()) if c != 0})


@dataclass(frozen=True)
class Closed:
    """A verified segment: ``C^k`` holds on ``[c, b)`` (``side`` ``"hi"``) or ``(b, c]`` (``"lo"``)."""

    c: flint.fmpq
    b: Algebraic
    side: str
    word: tuple[int, ...]
    vertices: int


_VERIFIED: dict[tuple, Closed] = {}  # segments already verified, by transition matrices and entry


def verify_segment(d, entry: dict, name: str, where: str) -> Closed:
    """Re-verify one segment of a continuity certificate against the checker's difference scheme ``d``
    (a segment met again with the same transition matrices, as certificates that embed another's, is
    not verified twice)."""
    key = (d.key, name, json.dumps(entry, sort_keys=True))
    if key not in _VERIFIED:
        _VERIFIED[key] = _verify_segment(d, entry, name, where)
    return _VERIFIED[key]


def _verify_segment(d, entry: dict, name: str, where: str) -> Closed:
    try:
        c, b, side = fq(entry["c"]), algebraic(entry["b"]), str(entry["side"])
        index, raw_vertices, raw_combinations = int(entry["branch"]), entry["vertices"], entry["combinations"]
        word, sign = tuple(int(e) for e in entry["word"]), int(entry["sign"])
    except (KeyError, TypeError, ValueError) as error:
        raise CertificateError(f"{where}: malformed segment ({error})") from None
    segment = Segment(c, b, side)
    p = decode(entry["p"], name, f"{where}: p")
    degree = mu_degree(p)
    _require(degree >= 1, f"{where}: p has no mu")
    _require(in_t(_coefficient(p, degree)) == 1, f"{where}: p is not monic in mu")
    factors = p.factor()[1]
    _require(len(factors) == 1 and factors[0][1] == 1, f"{where}: p is not irreducible")
    if degree > 1:
        _require(segment.root_free(in_t(p.discriminant("rho"))),
                 f"{where}: disc_mu p has a root on [c, b): the branch is not fixed by its index")
    for bound in (1, 0):
        _require(segment.root_free(at_mu(p, bound)), f"{where}: mu(t) = {bound} has a root on [c, b)")
    _require(sign in (1, -1) and word and all(0 <= e < len(d.matrices) for e in word), f"{where}: malformed word or sign")
    product = [[_lift(x) for x in row] for row in d.matrices[word[0]]]
    for e in word[1:]:
        product = [[sum((a * _lift(d.matrices[e][r][j]) for r, a in enumerate(row)), CTX.from_dict({})) % p
                    for j in range(d.size)] for row in product]
    shifted = [[x - (sign * MU ** len(word) if r == j else 0) for j, x in enumerate(row)] for r, row in enumerate(product)]
    _require(determinant([[shifted[r][j] for r in range(d.size)] for j in range(d.size)], p) == 0,
             f"{where}: s mu^L is no eigenvalue of T_w (p does not divide det(T_w - s rho^L I))")
    branch = Branch(p, index)
    _require(branch.sign(MU - 1, c) < 0 and branch.sign(MU, c) > 0, f"{where}: mu(c) is not in (0, 1)")
    size = d.size
    vertices = []
    for i, v in enumerate(raw_vertices):
        u = [decode(x, name, f"{where}: vertex {i}") for x in v["u"]]
        _require(len(u) == size and all(mu_degree(x) < degree for x in u), f"{where}: vertex {i} is malformed")
        vertices.append((u, int(v["k"])))
    _require(len(vertices) >= size, f"{where}: fewer vertices than dimensions")
    top = max(k for _, k in vertices) + 1
    columns = [[(x * MU ** (top - k)) % p for x in u] for u, k in vertices]
    _require(len(raw_combinations) == len(d.matrices), f"{where}: one list of combinations per T_e")
    for e, (matrix, per_e) in enumerate(zip(d.matrices, raw_combinations)):
        _require(len(per_e) == len(vertices), f"{where}: one combination per vertex for T_{e}")
        for i, ((u, k), combination) in enumerate(zip(vertices, per_e)):
            label = f"{where}: T_{e} v_{i}"
            support = [int(j) for j in combination["support"]]
            _require(len(support) == size and len(set(support)) == size and all(0 <= j < len(vertices) for j in support),
                     f"{label}: support {support} is malformed")
            cofactors = [decode(x, name, f"{label}: N") for x in combination["N"]]
            denominator = decode(combination["D"], name, f"{label}: D")
            _require(len(cofactors) == size, f"{label}: one N_j per support vertex")
            y = [(x * MU ** (top - k - 1)) % p for x in _vector(matrix, u, p)]
            for r in range(size):
                lhs = sum((cofactors[s] * columns[j][r] for s, j in enumerate(support)), CTX.from_dict({}))
                _require((lhs - denominator * y[r]) % p == 0,
                         f"{label}: the identity sum N_j W_j = D T_e v_i fails (row {r})")
            _check_inequality(segment, branch, p, cofactors, denominator, label)
        if e == 0:
            spanning = determinant([columns[j] for j in [int(x) for x in per_e[0]["support"]]], p)
            _require(spanning != 0 and segment.root_free(resultant(spanning, p)),
                     f"{where}: the vertices of support {per_e[0]['support']} do not span R^n on [c, b)")
    return Closed(c, b, side, word, len(vertices))


def _coefficient(f: flint.fmpq_mpoly, power: int) -> flint.fmpq_mpoly:
    return CTX.from_dict({(0, j): c for (i, j), c in f.to_dict().items() if i == power})


def at_mu(f: flint.fmpq_mpoly, value: int) -> flint.fmpq_poly:
    """``f(value, t)`` in ``t``."""
    coefficients: dict[int, flint.fmpq] = {}
    for (i, j), c in f.to_dict().items():
        coefficients[j] = coefficients.get(j, flint.fmpq(0)) + c * value**i
    return flint.fmpq_poly([coefficients.get(j, 0) for j in range(max(coefficients, default=-1) + 1)])


def _check_inequality(segment: Segment, branch: Branch, p: flint.fmpq_mpoly, cofactors: list[flint.fmpq_mpoly],
                      denominator: flint.fmpq_mpoly, label: str) -> None:
    """``D`` root-free on ``[c, b)`` and ``sum |N_j| <= |D|`` there (two passes: the cells of the ``N_j``
    and ``D`` resultants give the sign patterns; the cells of those and of every pattern's ``h`` decide)."""
    r_d = resultant(denominator, p)
    _require(r_d != 0 and segment.root_free(r_d), f"{label}: D vanishes on [c, b)")
    polys = [resultant(x, p) for x in cofactors if x != 0] + [r_d]

    def h_at(value: flint.fmpq) -> flint.fmpq_mpoly:
        total = branch.sign(denominator, value) * denominator
        for x in cofactors:
            if x != 0:
                total -= branch.sign(x, value) * x
        return total

    patterns = {str(h): h for h in (h_at(v) for v in segment.samples(polys)) if h != 0}
    refined = polys + [resultant(h, p) for h in patterns.values()]
    for value in segment.samples(refined):
        h = h_at(value)
        _require(h == 0 or str(h) in patterns, f"{label}: internal: a sign pattern not seen in the first pass")
        _require(h == 0 or branch.sign(h, value) > 0, f"{label}: sum |N_j / D| > 1 at t = {value}")
