"""Polytope norms, re-verified exactly (python-flint): the upper bound of every joint-spectral-radius
certificate, for any finite set of matrices (the transition matrices at the ends of a parameter
segment, at the corners of a parameter box, at one point).

With integer vertices ``v_1..v_m`` spanning ``R^n`` and ``P = absconv(v_i)``: if every ``M v_i`` is
``V_S c`` on ``n`` listed vertices ``S`` with ``sum |c| < 1``, then ``M P subset gamma P`` with ``gamma``
the largest such sum. Where the matrices of a family ``T_e(t)`` are convex combinations of the checked
ones for every ``t`` of a set (a segment and its ends for ``T_e`` affine in ``t``, or its Bernstein
coefficients; a box and its corners for ``T_e`` affine in each parameter), ``T_e(t) P subset gamma P``
there, so the polytope norm of every product of length ``L`` is ``<= gamma^L`` and ``JSR <= gamma``.

Each basis ``V_S`` is factored once: one fraction-free reduction of ``[V_S | N v_i ...]`` to
``[s I | A]`` solves ``V_S X = [N v_i ...]`` for all the images ``M v_i = N v_i / D`` (``N`` integer,
of every matrix and vertex) that the certificate expresses on ``S``; with ``X = A / s`` (``A``
integer) the test ``sum |c| < 1`` is the integer comparison ``sum_r |A_ri| < |s| D``.
"""
from __future__ import annotations

from collections.abc import Sequence

import flint

from .exact import CertificateError, fq, q


def _ints(text: str, where: str) -> list[int]:
    try:
        return [int(x) for x in text.split()]
    except (AttributeError, ValueError):
        raise CertificateError(f"{where}: malformed integer list {text!r}") from None


def _require(condition: bool, message: str) -> None:
    if not condition:
        raise CertificateError(message)


def verify_polytope_norm(matrices: Sequence[Sequence[flint.fmpq_mat]], vertices: Sequence[str],
                         bases: Sequence[Sequence[str]], gamma: str, where: str,
                         reach_one: bool = False) -> flint.fmpq:
    """Verify a polytope-norm certificate: ``matrices[e][k]`` (for the ``e``-th matrix of the family,
    its ``k``-th checked instance: an end, a corner, a Bernstein coefficient), ``vertices`` as
    ``"x1 ... xn"``, ``bases[e][k]`` one comma-separated group of ``n`` vertex indices per vertex, and
    the claimed ``gamma``; returns ``gamma < 1`` (``<= 1`` with ``reach_one``: the matrices at the end
    of a closed-end piece), the largest ``sum |c|``. ``where`` names the set of parameters in messages
    (``"on [lo, hi]"``)."""
    n = matrices[0][0].nrows()
    points = [_ints(v, "vertex") for v in vertices]
    _require(bool(points) and all(len(v) == n for v in points), f"vertices must have {n} coordinates")
    m = len(points)
    v = flint.fmpz_mat(n, m, [points[j][i] for i in range(n) for j in range(m)])
    _require(v.rank() == n, "the vertices do not span R^n")
    _require(len(bases) == len(matrices), "one list of bases per transition matrix")
    # every image M v_i = N v_i / D (N integer), in the order of the checks, with the basis it is expressed on
    order: list[tuple[int, int, str]] = []
    images: dict[str, list[tuple[list[flint.fmpz], int]]] = {}
    for e, (instances, per_e) in enumerate(zip(matrices, bases)):
        _require(len(per_e) == len(instances), "one list of bases per Bernstein coefficient")
        for matrix, text in zip(instances, per_e):
            groups = str(text).split(",")
            _require(len(groups) == m, "one basis per vertex")
            numerator, denominator = matrix.numer_denom()
            columns, denominator = (numerator * v).transpose().tolist(), int(denominator)
            for i, group in enumerate(groups):
                order.append((e, i, group))
                images.setdefault(group, []).append((columns[i], denominator))
    norms: dict[str, list[tuple[int, int]]] = {}
    for group, columns in images.items():  # (messages formatted only on failure: these loops run per image)
        basis = _ints(group, "basis")
        if len(basis) != n or not all(0 <= j < m for j in basis):
            raise CertificateError(f"basis {tuple(basis)} is malformed")
        # fraction-free reduced row echelon form of [V_S | N v_i ...]: [s I | A] with V_S X = N v_i ... for X = A / s
        reduced, scale, _ = flint.fmpz_mat([points[j] for j in basis] + [c for c, _ in columns]).transpose().rref(True)
        if not all(reduced[i, i] for i in range(n)):  # a column of V_S without a pivot
            raise CertificateError(f"basis {tuple(basis)} is singular")
        scale = abs(int(scale))
        norms[group] = [(int(sum(abs(reduced[r, c]) for r in range(n))), scale * d)
                        for c, (_, d) in enumerate(columns, start=n)][::-1]
    best = (0, 1)  # the largest sum |c|, as numerator and denominator
    for e, i, group in order:
        total, bound = norms[group].pop()
        if total > bound or (total == bound and not reach_one):
            raise CertificateError(f"{where}: T_{e} maps vertex {i} to norm {flint.fmpq(total, bound)} "
                                   + ("> 1" if reach_one else ">= 1"))
        if total * best[1] > best[0] * bound:
            best = (total, bound)
    largest = flint.fmpq(*best)
    _require(fq(q(gamma)) == largest, f"gamma {where} is {largest}, not {gamma}")
    return largest
