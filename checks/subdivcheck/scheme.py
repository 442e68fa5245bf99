"""The scheme layer below the kinds (docs/DESIGN.md, "Architecture"): a certificate's scheme
checked against the transcription (the mask of the printed rules, or Sun and Qi's symbol or family
in ``j``), the mask's width and support, and Huang's local matrices rebuilt from the mask."""
from __future__ import annotations

import sympy

from . import exact
from .algebra import Z, require, same, sparse, symbol
from .local import build, huang_orders, window
from .transcription import SchemeEntry


def base_expr(scheme: SchemeEntry) -> sympy.Expr:
    if scheme.family:
        f = scheme.family
        j = sympy.Symbol(f["index"])
        return f["factor"] * Z**(f["shift"] * j) * f["base"]**j
    return sympy.expand(sum(c.as_expr() * Z**n for n, c in scheme.mask.items()))


def verify_symbol_mask(certificate: dict, scheme: SchemeEntry) -> None:
    require(certificate.get("arity") == scheme.arity, "arity differs from the transcription")
    mask = certificate.get("mask")
    if scheme.family:
        require(isinstance(mask, dict) and mask.get("family") == scheme.family["index"],
                "the certificate's family index differs")
        j = sympy.Symbol(scheme.family["index"])
        a = base_expr(scheme)
        require(len(mask.get("samples", {})) >= 2, "too few samples of the family")
        for value, data in mask["samples"].items():
            require(same(sympy.expand(sympy.powsimp(a.subs(j, int(value)))), sparse(data)),
                    f"the family at {j} = {value} differs from the transcription")
        return
    require(same(sparse(mask), base_expr(scheme)), "the certificate's mask is not the symbol of the transcription")


def verify_mask(certificate: dict, scheme: SchemeEntry) -> None:
    """The certificate starts from the mask that the printed rules define."""
    if getattr(scheme, "family", None) or "terms" in (certificate.get("mask") or {}):
        return verify_symbol_mask(certificate, scheme)  # Sun and Qi: symbols given directly, families in j
    require(certificate.get("arity") == scheme.arity, "arity differs from the transcription")
    require(certificate.get("parameter") == scheme.parameter, "parameter differs from the transcription")
    require(sympy.expand(exact.laurent_expr(certificate["mask"]) - symbol(scheme)) == 0,
            "the certificate's mask is not the mask of the printed rules")


def index0(scheme: SchemeEntry) -> list[sympy.Expr]:
    low, high = min(scheme.mask), max(scheme.mask)
    return [scheme.mask[n].as_expr() if n in scheme.mask else sympy.Integer(0) for n in range(low, high + 1)]


def width(scheme: SchemeEntry) -> int:
    return max(scheme.mask) - min(scheme.mask) + 1


def verify_width(certificate: dict, scheme: SchemeEntry) -> None:
    """The certificate's ``width`` (and ``support``, the first and last index of the mask, where
    given) are those of the mask."""
    require(certificate.get("width") == width(scheme), "width differs from the mask")
    require("support" not in certificate or certificate["support"] == [min(scheme.mask), max(scheme.mask)],
            "support differs from the mask")


def local_matrices(scheme: SchemeEntry, certificate: dict) -> list[list[list[sympy.Poly]]]:
    """Rebuild each certified local matrix from the mask and compare it entry for entry."""
    t = sympy.Symbol(scheme.parameter)
    zero = sympy.Poly(0, t, domain=sympy.QQ)
    orders = huang_orders(width(scheme), scheme.arity)
    matrices = certificate.get("matrices", [])
    require([m.get("order") for m in matrices] == orders, "the certificate's matrices are not of orders N (, N-1)")
    rebuilt = []
    for m in matrices:
        offsets2 = window(m["order"])
        require(m.get("offsets2", offsets2) == offsets2, "window is not the symmetric window")
        require(m.get("mark") == ("vertex" if m["order"] % 2 else "midpoint"), "wrong mark point")
        entries = build(scheme.mask, scheme.arity, offsets2, zero)
        if "matrix" in m:
            claimed = m["matrix"]["entries"]
            for row, claimed_row in zip(entries, claimed):
                for e, c in zip(row, claimed_row):
                    require(e == exact.poly({"vars": [scheme.parameter], "coeffs": c}),
                            "a local-matrix entry differs from m_{j - a j'}")
        rebuilt.append(entries)
    return rebuilt


def rebuild(scheme: SchemeEntry) -> list[list[list[sympy.Poly]]]:
    """The local matrices of orders N (, N - 1) built from the mask alone."""
    zero = sympy.Poly(0, sympy.Symbol(scheme.parameter), domain=sympy.QQ)
    return [build(scheme.mask, scheme.arity, window(n), zero)
            for n in huang_orders(width(scheme), scheme.arity)]
