"""Reading certificates for display: exact values decoded (rationals, algebraic numbers, masks,
polynomials in (x, t)) and typeset, the exact sets of criterion and continuity certificates, and
the published sets as floats for drawing. Shared by the tables and the figures; nothing here
decides a verdict (the checker did).
"""
from __future__ import annotations

import math
import re
from dataclasses import dataclass
from fractions import Fraction
from typing import Any, Callable

import flint

from . import report_tex as T


def fraction(s: Any) -> Fraction:
    return Fraction(str(s))


def laurent(mask: dict[str, Any]) -> tuple[int, list[list[Fraction]]]:
    """A certificate's mask in z and at most one parameter: (low, coefficients[i] = ascending
    parameter coefficients of z^(low + i)); dense or sparse (``terms``) form."""
    if "family" in mask:
        raise ValueError("a symbolic family of masks")
    if "terms" in mask:
        if len(mask["vars"]) > 2:
            raise ValueError("a mask in several parameters")
        terms = [([int(e) for e in exps], Fraction(str(c))) for exps, c in mask["terms"]]
        low = min(e[0] for e, _ in terms)
        rows: list[list[Fraction]] = [[] for _ in range(max(e[0] for e, _ in terms) - low + 1)]
        for e, c in terms:
            row, j = rows[e[0] - low], e[1] if len(e) > 1 else 0
            row.extend([Fraction(0)] * (j + 1 - len(row)))
            row[j] += c
        return low, [r or [Fraction(0)] for r in rows]
    coeffs = mask["coeffs"]
    if len(mask["vars"]) == 1:
        coeffs = [[c] for c in coeffs]
    return int(mask["low"]), [[fraction(c) for c in row] for row in coeffs]


def evaluate(row: list[Fraction], t: Fraction) -> Fraction:
    out = Fraction(0)
    for c in reversed(row):
        out = out * t + c
    return out


class Bivariate:
    """A polynomial in (x, t) from a certificate, factored once over QQ; the moduli of its roots
    at a parameter value come from the factors (a linear factor exactly, others by python-flint's
    numerical root finder, with its exact root isolation as the fallback)."""

    CTX = flint.fmpq_mpoly_ctx.get(("x", "t"), "lex")

    def __init__(self, poly: dict[str, Any]):
        rows = poly["coeffs"]
        if len(poly["vars"]) == 1:
            rows = [[c] for c in rows]
        terms = {(i, j): flint.fmpq(Fraction(str(c)).numerator, Fraction(str(c)).denominator)
                 for i, row in enumerate(rows) for j, c in enumerate(row) if Fraction(str(c))}
        self.factors: list[tuple[list[flint.fmpq_poly], int]] = []
        for f, mult in self.CTX.from_dict(terms).factor()[1]:
            dx, dt = f.degrees()
            if dx == 0:
                continue
            coeffs = [[flint.fmpq(0)] * (dt + 1) for _ in range(dx + 1)]
            for (i, j), c in f.to_dict().items():
                coeffs[i][j] = c
            self.factors.append(([flint.fmpq_poly(r) for r in coeffs], int(mult)))

    def moduli(self, t: Fraction) -> list[float]:
        """Moduli of the roots in x at ``t`` with multiplicity, largest first."""
        tt = flint.fmpq(t.numerator, t.denominator)
        out: list[float] = []
        for rows, mult in self.factors:
            c = [row(tt) for row in rows]
            if len(c) == 2:
                out += [abs(float(-c[0] / c[1]))] * mult
                continue
            try:
                roots = [abs(r) for r in flint.acb_poly([flint.acb(x) for x in c]).roots()]
            except (ValueError, ArithmeticError):
                roots = [abs(r) for r, m in flint.fmpq_poly(c).complex_roots() for _ in range(m)]
            out += [float(r.mid()) for r in roots] * mult
        return sorted(out, reverse=True)


def bivariate(poly: dict[str, Any]) -> Bivariate:
    return Bivariate(poly)


def moduli(charpoly: Bivariate, t: Fraction) -> list[float]:
    return charpoly.moduli(t)


@dataclass
class Level:
    """One criterion certificate: the level and the exact set where Step 4 holds."""
    claim: str
    certificate: str
    level: int
    pieces: list[tuple[Any, Any]]  # (lower, upper) candidate dicts or None; (x, x) for a point
    published: str | None


def criterion_set(cert: dict[str, Any]) -> list[tuple[Any, Any]]:
    cands = cert.get("candidates") or []
    pieces: list[tuple[Any, Any]] = []
    for cell in cert.get("cells") or []:
        if cell.get("holds"):
            lo, hi = cell.get("lower"), cell.get("upper")
            pieces.append((None if lo is None else cands[lo], None if hi is None else cands[hi]))
    for point in cert.get("points") or []:
        if point.get("holds"):
            v = str(point["value"])
            pieces.append(({"poly": [str(-fraction(v)), "1"], "interval": [v, v]},) * 2)
    return sorted(pieces, key=lambda p: -math.inf if p[0] is None else value(p[0]))


def value(number: dict[str, Any]) -> float:
    """A float of a certificate's algebraic number, for drawing: its decimal if it has one."""
    try:
        approx = float(number["approx"])
        lo, hi = (Fraction(str(v)) for v in number["interval"])
        if lo <= Fraction(approx) <= hi or abs(approx - float(lo)) <= 1e-12 * (1 + abs(approx)):
            return approx
    except (KeyError, TypeError, ValueError):
        pass
    poly, lo, hi, _ = T.decode_algebraic(number)
    return T.algebraic_value(poly, lo, hi)


def exact_tex(number: dict[str, Any]) -> str:
    return T.algebraic(*T.decode_algebraic(number))


def set_tex(pieces: list[tuple[Any, Any]]) -> str:
    """The derived set as math (no $)."""
    parts = []
    for lo, hi in pieces:
        if lo is not None and lo is hi:
            parts.append(r"\{%s\}" % exact_tex(lo))
        else:
            parts.append(("(", None if lo is None else exact_tex(lo),
                          None if hi is None else exact_tex(hi), ")"))
    points = [p for p in parts if isinstance(p, str)]
    intervals = T.interval_set([p for p in parts if not isinstance(p, str)])
    if not points:
        return intervals
    return (intervals + r" \cup " if parts != points else "") + r" \cup ".join(points)


def published_bounds(text: str | None) -> list[tuple[float | None, float | None]] | None:
    """A published set in the transcription grammar as float intervals (for drawing), or None."""
    if not text:
        return None
    text = text.strip()
    if text == "{}":
        return []
    out = []
    for piece in text.split(" U "):
        piece = piece.strip()
        inner = T._split_top(piece[1:-1])
        if piece[:1] not in "([" or piece[-1:] not in ")]" or len(inner) != 2:
            return None
        ends: list[float | None] = []
        for end, inf in zip(inner, ("-oo", "oo")):
            end = end.strip()
            node = None if end == inf else T.parse_display(end)
            if end != inf and node is None:
                return None
            try:
                ends.append(None if node is None else node_float(node))
            except (ValueError, ZeroDivisionError, OverflowError):
                return None
        out.append((ends[0], ends[1]))
    return out


def node_float(node: T.X.Node, x: float | None = None) -> float:
    """A float value of an expression tree (``root(p, lo, hi)`` by bisection); drawing only."""
    op, args = node.op, node.args
    if op == "num":
        return float(node.value)
    if op == "sym":
        if node.value == "x" and x is not None:
            return x
        raise ValueError(f"symbol {node.value}")
    if op == "neg":
        return -node_float(args[0], x)
    if op == "call" and node.value == "sqrt" and len(args) == 1:
        return math.sqrt(node_float(args[0], x))
    if op == "call" and node.value == "root" and len(args) == 3:
        lo, hi = node_float(args[1], x), node_float(args[2], x)
        f_lo = node_float(args[0], lo)
        for _ in range(80):
            mid = (lo + hi) / 2
            if (node_float(args[0], mid) > 0) == (f_lo > 0):
                lo = mid
            else:
                hi = mid
        return (lo + hi) / 2
    if op in ("add", "sub", "mul", "div", "pow"):
        a, b = node_float(args[0], x), node_float(args[1], x)
        if op == "add":
            return a + b
        if op == "sub":
            return a - b
        if op == "mul":
            return a * b
        if op == "div":
            return a / b if b else math.nan
        return a ** b if a > 0 or float(b).is_integer() else math.nan
    raise ValueError(op)


def param_tex(name: str) -> str:
    """A parameter's name as math: ``theta`` -> ``\\theta``, ``alpha2`` -> ``\\alpha_{2}``."""
    m = re.fullmatch(r"([A-Za-z]+?)_?(\d+)", name)
    base, sub = (m.group(1), m.group(2)) if m else (name, "")
    return ("\\" + base if base in T.GREEK else base) + (f"_{{{sub}}}" if sub else "")


def decimal(v: float, up: bool, digits: int = 4) -> str:
    """``v`` to ``digits`` significant digits, rounded up or down (so an interval shown with its
    ends rounded inwards is a subset of the exact one)."""
    if v == 0:
        return "0"
    scale = 10 ** (digits - 1 - math.floor(math.log10(abs(v))))
    r = (math.ceil if up else math.floor)(v * scale - (1e-9 if up else -1e-9)) / scale
    return f"{r:.{max(0, digits - 1 - math.floor(math.log10(abs(v))))}f}".rstrip("0").rstrip(".")


def end_tex(v: Fraction | None, approx: float | None, up: bool) -> str | None:
    """An interval end: a fraction with a small denominator exactly, else a decimal rounded
    inwards; None for an infinite end."""
    if v is not None and v.denominator <= 1000:
        return T.frac(v)
    if approx is None:
        return None
    return decimal(approx, up)


def refuted_cells(refutation: dict[str, Any], convert: Callable[[Any], Any] = lambda c: c) -> list[tuple[Any, Any]]:
    """The refuted open cells ``(lower, upper)`` of one refutation entry of a continuity certificate
    (ends are its candidates, through ``convert``; ``None`` is an infinite end)."""
    cands = [convert(c) for c in refutation.get("candidates") or []]
    cells: list[tuple[Any, Any]] = [(None, None)] if refutation.get("everywhere") else []
    for i, cell in enumerate(refutation.get("cells") or []):
        if cell.get("refuted"):
            cells.append((cands[i - 1] if i > 0 else None, cands[i] if i < len(cands) else None))
    return cells
