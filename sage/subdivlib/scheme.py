"""A uniform stationary scheme of arity ``a``: its mask and its symbol.

Internal convention (docs/DESIGN.md): the rules ``P^{j+1}_{a i + r} = sum_l c_{r,l} P^j_{i+l}`` give the
mask ``m_{r - a l} = c_{r,l}``, so that ``P^{j+1}_n = sum_i m_{n - a i} P^j_i``; the symbol is the
Laurent polynomial ``m(z) = sum_n m_n z^n`` over ``QQ[param]``. Huang writes masks from index 0
(first non-zero entry); :meth:`Scheme.index0_mask` converts at that boundary.
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Any

from sage.all__sagemath_modules import QQ, PolynomialRing

from .definitions import SchemeDefinition


@dataclass(frozen=True)
class Scheme:
    key: str
    name: str
    arity: int
    ring: Any  # QQ[param]
    mask: dict[int, Any]  # n -> m_n, non-zero entries only

    @staticmethod
    def from_definition(definition: SchemeDefinition) -> "Scheme":
        if definition.family is not None:
            raise ValueError(f"scheme {definition.key}: a family in a symbolic index has no finite mask")
        if definition.symbol_mask is not None:  # a scheme given by its symbol (Sun and Qi)
            ring = PolynomialRing(QQ, list(definition.parameters) or ["t"])
            return Scheme(definition.key, definition.name, definition.arity, ring,
                          {n: ring(c) for n, c in definition.symbol_mask.items()})
        ring = PolynomialRing(QQ, definition.parameter)
        mask: dict[int, Any] = {}
        for rule in definition.rules:
            for offset, coefficient in rule.coefficients.items():
                n = rule.residue - definition.arity * offset
                if n in mask:
                    raise ValueError(f"scheme {definition.key}: mask index {n} given twice")
                if coefficient != 0:
                    mask[n] = ring(coefficient)
        return Scheme(definition.key, definition.name, definition.arity, ring, mask)

    @property
    def parameter(self) -> Any:
        return self.ring.gen()

    @property
    def support(self) -> tuple[int, int]:
        """Smallest and largest index of a non-zero mask entry."""
        return min(self.mask), max(self.mask)

    @property
    def width(self) -> int:
        """Huang's width ``w``: the number of entries from the first to the last non-zero one."""
        low, high = self.support
        return high - low + 1

    def index0_mask(self) -> list[Any]:
        """The mask written from index 0 (Huang's convention): ``[m_s, m_{s+1}, ..., m_e]``."""
        low, high = self.support
        return [self.mask.get(n, self.ring(0)) for n in range(low, high + 1)]

    def shifted_polynomial(self) -> tuple[Any, int]:
        """``(p, s)`` with ``m(z) = z^s p(z)``, ``p`` a polynomial in ``z`` over ``QQ[param]``."""
        low, _ = self.support
        z_ring = PolynomialRing(self.ring, "z")
        return z_ring({n - low: c for n, c in self.mask.items()}), low

    def specialize(self, value: Any) -> "Scheme":
        """The scheme at a rational parameter value (the ring keeps its name, degree 0)."""
        return Scheme(self.key, self.name, self.arity, self.ring,
                      {n: self.ring(c(value)) for n, c in self.mask.items() if c(value) != 0})
