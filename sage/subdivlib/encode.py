"""Canonical JSON encoding of exact objects (the certificate format, checks/FORMAT.md).

- a rational is the string ``"p/q"`` (or ``"p"``);
- a polynomial is ``{"vars": [v1, v2, ...], "coeffs": nested}``: ``coeffs[i][j]...`` is the
  coefficient of ``v1^i v2^j ...``, lists ascending with trailing zeros stripped (zero is ``[]``);
  a Laurent polynomial adds ``"low"``, the exponent of ``v1`` of ``coeffs[0]``;
- a real algebraic number is ``{"poly": [...], "interval": [lo, hi], "approx": "..."}`` with the
  monic minimal polynomial over QQ (ascending) and an isolating interval (``lo == hi`` if rational).
Files are written with sorted keys and a final newline, so equal contents give equal bytes.
"""
from __future__ import annotations

import json
import shutil
import sys
import tempfile
import time
from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path
from typing import Any

from sage.all__sagemath_modules import QQ

from .algebraic import RealAlgebraic


def rational(q: Any) -> str:
    return str(QQ(q))


def _strip(values: list) -> list:
    while values and values[-1] in ("0", []):
        values.pop()
    return values


def _coefficients(p: Any) -> list[str]:
    return _strip([rational(c) for c in p.list()])


def poly(p: Any) -> dict:
    """A polynomial over QQ (or over QQ[t], nested: ``vars`` lists the outer variable first)."""
    names, nested = [], p
    while True:
        names.append(str(nested.parent().gen()))
        base = nested.parent().base_ring()
        if base is QQ or base == QQ:
            break
        nested = base.gen()
    return {"vars": names, "coeffs": _nested(p, len(names))}


def _nested(p: Any, depth: int) -> list:
    if depth == 1:
        return _coefficients(p)
    return _strip([_nested(c, depth - 1) for c in p.list()])


def laurent(p: Any, low: int) -> dict:
    """``z^low * p(z)``, normalised so that ``coeffs[0]`` is non-zero."""
    encoded = poly(p)
    leading_zeros = 0
    while encoded["coeffs"] and encoded["coeffs"][0] in ("0", []):
        encoded["coeffs"].pop(0)
        leading_zeros += 1
    return {**encoded, "low": low + leading_zeros}


def matrix(m: Any) -> dict:
    """A matrix over QQ[t]: entries as coefficient lists in ``t``."""
    return {"vars": [str(m.base_ring().gen())],
            "entries": [[_coefficients(m.base_ring()(e)) for e in row] for row in m.rows()]}


def algebraic(r: RealAlgebraic) -> dict:
    return {"poly": [rational(c) for c in r.poly.list()], "interval": [rational(r.lo), rational(r.hi)],
            "approx": r.numerical()}


def write(path: Path, data: dict) -> None:
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(json.dumps(data, sort_keys=True, indent=1, ensure_ascii=False) + "\n",
                    encoding="utf-8")


@contextmanager
def staged(out_dir: Path, paper: str) -> Iterator[Path]:
    """A temporary folder to write certificates into; ``out_dir/<paper>`` is replaced by what was
    written there only when the block completes, so a failed derivation leaves it untouched."""
    staging = Path(tempfile.mkdtemp(prefix="subdivcheck-derive-"))
    try:
        yield staging
        target = out_dir / paper
        out_dir.mkdir(parents=True, exist_ok=True)
        if target.exists():
            shutil.rmtree(target)
        produced = staging / paper
        if produced.exists():
            shutil.move(str(produced), str(target))
    finally:
        shutil.rmtree(staging, ignore_errors=True)


def progress(label: str, total: int, interval: float = 5.0) -> Iterator[int]:
    """Count ``label`` items done (``next`` after each) with a plain line on stderr at most every
    ``interval`` seconds: ``derive <label> <done>/<total>``. The papers are derived in parallel
    processes sharing one terminal, so there is no redrawn bar; the certificates are unaffected."""
    last = time.monotonic()
    for done in range(1, total + 1):
        if time.monotonic() - last >= interval and done < total:
            print(f"derive {label} {done}/{total}", file=sys.stderr, flush=True)
            last = time.monotonic()
        yield done
