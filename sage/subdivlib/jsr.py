"""Floating-point search for joint-spectral-radius certificates (numpy). Nothing here decides:
it proposes a product (lower bound) or a polytope (upper bound), which ``smoothness`` then
verifies in exact arithmetic.

- Lower bound: ``JSR >= rho(T_w)^{1/|w|}`` for every word ``w``; the search is exhaustive over words
  up to a length, in a fixed (deterministic) order.
- Upper bound: an absolutely convex polytope ``P = absconv(V)`` with ``T_e P subset mu P`` for all ``e``
  gives ``JSR <= mu`` (the polytope norm is then an extremal-type norm; Guglielmi-Protasov 2013,
  "Exact computation of joint spectral characteristics of linear operators"). It is grown from the
  leading eigenvectors of a spectrum-maximizing candidate by adding every image ``T_e v / mu`` that
  lies outside the current polytope; membership is the linear program ``min sum |c|, V c = x``.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

TOL = 1e-10


def product(mats: list[np.ndarray], word: tuple[int, ...]) -> np.ndarray:
    result = np.eye(mats[0].shape[0])
    for e in word:
        result = result @ mats[e]
    return result


def spectral_radius(m: np.ndarray) -> float:
    return float(max(abs(np.linalg.eigvals(m)))) if m.size else 0.0


def best_product(mats: list[np.ndarray], max_length: int) -> tuple[float, tuple[int, ...]]:
    """The word of length ``<= max_length`` with the largest ``rho^{1/|w|}`` (shortest, then first in
    lexicographic order, among ties up to 1e-12); the prefix of each word is reused, and the spectra
    of one length are computed in one call."""
    best, best_word = -1.0, (0,)
    frontier = [((), np.eye(mats[0].shape[0]))]
    for length in range(1, max_length + 1):
        frontier = [(word + (e,), m @ t) for word, m in frontier for e, t in enumerate(mats)]
        canonical = [(w, p) for w, p in frontier if _is_canonical(w)]
        radii = np.abs(np.linalg.eigvals(np.array([p for _, p in canonical]))).max(axis=1)
        for (w, _), radius in zip(canonical, radii):
            value = float(radius) ** (1.0 / length)
            if value > best + 1e-12:
                best, best_word = value, w
    return best, best_word


def _is_canonical(word: tuple[int, ...]) -> bool:
    """The least rotation of a primitive word (rotations and powers have the same ``rho^{1/|w|}``)."""
    rotations = [word[d:] + word[:d] for d in range(1, len(word))]
    return all(word < r for r in rotations)


def minimal_norm(vertices: np.ndarray, x: np.ndarray) -> tuple[float, list[int] | None]:
    """``min sum |c|`` over ``vertices @ c = x`` (the polytope norm of ``x``) and an optimal basis: the
    list of ``n`` vertex indices it uses. Two-phase tableau simplex on ``[V, -V]``."""
    n, m = vertices.shape
    a = np.hstack([vertices, -vertices])
    sign = np.where(x < 0, -1.0, 1.0)
    a, b = a * sign[:, None], x * sign
    cols = 2 * m
    tab = np.zeros((n + 1, cols + n + 1))
    tab[:n, :cols], tab[:n, cols:cols + n], tab[:n, -1] = a, np.eye(n), b
    basis = list(range(cols, cols + n))
    tab[-1, :cols], tab[-1, -1] = -a.sum(axis=0), -b.sum()
    if not _simplex(tab, basis, cols + n):
        return np.inf, None
    if tab[-1, -1] < -1e-9:
        return np.inf, None
    for i in range(n):  # drive remaining artificial variables out of the basis
        if basis[i] >= cols:
            candidates = [j for j in range(cols) if abs(tab[i, j]) > 1e-9]
            if not candidates:
                return np.inf, None
            _pivot(tab, basis, i, candidates[0])
    tab[:, cols:cols + n] = 0.0
    tab[-1, :] = 0.0
    tab[-1, :cols] = 1.0
    for i in range(n):
        tab[-1] -= tab[-1, basis[i]] * tab[i]
    if not _simplex(tab, basis, cols):
        return np.inf, None
    return float(-tab[-1, -1]), sorted(j % m for j in basis)


def _pivot(tab: np.ndarray, basis: list[int], i: int, j: int) -> None:
    """Pivot on ``(i, j)``: row ``i`` scaled to ``tab[i, j] = 1``, then subtracted from every other row
    (all rows at once; the same floating-point operations row by row)."""
    tab[i] /= tab[i, j]
    factors = tab[:, j].copy()
    factors[i] = 0.0
    tab -= np.outer(factors, tab[i])
    basis[i] = j


def _simplex(tab: np.ndarray, basis: list[int], allowed: int, max_steps: int = 500) -> bool:
    n = tab.shape[0] - 1
    for _ in range(max_steps):
        reduced = tab[-1, :allowed]
        j = int(np.argmin(reduced))
        if reduced[j] >= -TOL:
            return True
        col = tab[:n, j]
        rows = [i for i in range(n) if col[i] > TOL]
        if not rows:
            return False
        i = min(rows, key=lambda i: (tab[i, -1] / col[i], basis[i]))
        _pivot(tab, basis, i, j)
    return False


@dataclass
class Polytope:
    vertices: np.ndarray  # n x m, columns
    mu: float


def leading_vectors(mats: list[np.ndarray], word: tuple[int, ...]) -> list[np.ndarray]:
    """Leading eigenvectors (real and imaginary parts) of the cyclic shifts of ``T_word``."""
    vectors = []
    for shift in range(len(word)):
        values, vecs = np.linalg.eig(product(mats, word[shift:] + word[:shift]))
        lead = vecs[:, int(np.argmax(abs(values)))]
        for part in (lead.real, lead.imag):
            if np.abs(part).max() > 1e-8:
                vectors.append(part / np.abs(part).max())
    return vectors


def invariant_polytope(mats: list[np.ndarray], mu: float, seeds: list[np.ndarray],
                       max_vertices: int, fatness: float = 1.0) -> Polytope | None:
    """Grow ``absconv(V)`` until ``T_e V / mu`` lies inside it for every ``e`` (``None``: too many).
    The seeds are completed by ``fatness`` times the unit vectors, so that ``P`` is full-dimensional."""
    n = mats[0].shape[0]
    vertices = [s for s in seeds] + [fatness * np.eye(n)[i] for i in range(n)]
    queue = list(range(len(vertices)))
    while queue:
        v = vertices[queue.pop(0)]
        for t in mats:
            image = t @ v / mu
            value, _ = minimal_norm(np.array(vertices).T, image)
            if value > 1.0 - 1e-9:
                vertices.append(image)
                queue.append(len(vertices) - 1)
                if len(vertices) > max_vertices:
                    return None
    return Polytope(np.array(vertices).T, mu)


def polytope_norm_of(polytope: np.ndarray, mats: list[np.ndarray]) -> float:
    """``max_e max_i ||T_e v_i||_P``: the induced polytope norm of the family."""
    worst = 0.0
    for t in mats:
        for i in range(polytope.shape[1]):
            worst = max(worst, minimal_norm(polytope, t @ polytope[:, i])[0])
    return worst
