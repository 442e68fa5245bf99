"""Analyze any uniform stationary scheme (issue #7): the certificate of ``subdivcheck analyze``.

For a mask ``m`` of arity ``a`` (its centre at index 0; coefficients in QQ or QQ[t]) it derives
- ``sum_rules``: the multiplicity ``n`` of ``sigma_a(z) = 1 + z + ... + z^(a-1)`` in ``m(z)``
  (generically in ``t``); the generation degree is ``n - 1``;
- the reproduction degree for the parametrization shift ``tau = m'(1)/a`` (Conti and Hormann 2011:
  ``m^(k)(1) = a tau (tau - 1) ... (tau - k + 1)`` for ``k <= d``, capped by the generation degree);
- Huang's local-matrix criterion (Step 4) at every level ``0..n-1`` (``derive.criterion_body``);
- the exact criterion (``smoothness``): for a constant mask the continuity class (``point_class``:
  a polytope norm at each level ``k`` with ``C^k``, a refutation at the first level without) and the
  Hoelder exponent ``-log_a JSR(m / sigma^n)`` as an interval (``holder``); for a parametric mask,
  for each level the certified parts of the parameter line where ``C^k`` holds and fails.
Everything is exact and re-verified by the checker (``checks/subdivcheck/analysis.py``); floats
only choose products, vertices and pieces. Work limits are counts, so the result is deterministic.
"""
from __future__ import annotations

import sys
from pathlib import Path
from typing import Any

import tomllib
from sage.all__sagemath_modules import QQ, PolynomialRing

from . import encode, perturbation, region, smoothness
from .definitions import DefinitionError, scheme_definition
from .derive import Analysis, criterion_body, criterion_cells
from .expression import parse_expression
from .factorization import sigma
from .reproduction_symbol import Symbol, multiplicity, refinement, reproduction_order, ring_of
from .scheme import Scheme
from .transition import difference_scheme

FORMAT = "subdivcheck-analysis/1"
REGION_FORMAT = "subdivcheck-region/1"


def scheme_from_mask(arity: int, coefficients: list[str], center: int | None, parameter: str | None) -> Scheme:
    """The scheme ``m_{i - center} = c_i`` (``center`` defaults to the middle index)."""
    if arity < 2:
        raise DefinitionError(f"--arity: the arity must be at least 2, not {arity}")
    if not coefficients or all(not c.strip() for c in coefficients):
        raise DefinitionError("--mask: the mask is empty")
    names = [n.strip() for n in (parameter or "t").split(",")]
    if len(names) > 2:
        raise DefinitionError(f"--param: at most two parameters, not {len(names)} ({parameter})")
    if "z" in names or not all(n.isidentifier() for n in names) or len(set(names)) < len(names):
        raise DefinitionError(f"--param: {parameter!r} is not one or two distinct names other than z")
    ring = PolynomialRing(QQ, names[0]) if len(names) == 1 else PolynomialRing(QQ, names)
    values = []
    for index, text in enumerate(coefficients):
        where = f"--mask: entry {index}"
        if parameter is not None:
            values.append(parse_expression(text.strip(), ring, where))
            continue
        try:
            values.append(ring(parse_expression(text.strip(), QQ, where)))
        except DefinitionError:
            hint = " (name a parameter with --param)" if any(ch.isalpha() for ch in text) else ""
            raise DefinitionError(f"{where}: {text.strip()!r} is not a rational number{hint}") from None
    if center is None:
        center = (len(values) - 1) // 2
    if not 0 <= center < len(values):
        raise DefinitionError(f"--center: {center} is not an index of the mask (0..{len(values) - 1})")
    mask = {i - center: c for i, c in enumerate(values) if c != 0}
    if not mask:
        raise DefinitionError("--mask: every coefficient is zero")
    return _checked(Scheme("mask", "the given mask", arity, ring, mask), parameter)


def scheme_from_rules(path: Path) -> Scheme:
    """A scheme given by refinement rules in the transcription format (a TOML file with ``arity``,
    optional ``parameter`` and ``rules``)."""
    try:
        data = tomllib.loads(path.read_text(encoding="utf-8"))
    except (OSError, UnicodeDecodeError, tomllib.TOMLDecodeError) as error:
        raise DefinitionError(f"{path}: {error}") from None
    definition = scheme_definition(path, "rules", data)
    scheme = Scheme.from_definition(definition)
    if not scheme.mask:
        raise DefinitionError(f"{path}: the rules give an empty mask")
    return _checked(scheme, data.get("parameter"))


def _checked(scheme: Scheme, parameter: str | None) -> Scheme:
    total = sum(scheme.mask.values())
    if total != scheme.arity:
        raise DefinitionError(f"the mask sums to {total}, not to the arity {scheme.arity} "
                              f"(a stationary scheme's rules must reproduce constants)")
    several = scheme.ring.ngens() > 1
    for g in scheme.ring.gens() if parameter is not None else ():
        if all((c.degree(g) if several else c.degree()) <= 0 for c in scheme.mask.values()):
            raise DefinitionError(f"--param: the parameter {g} does not occur in the mask")
    return scheme


def analyze_region(scheme: Scheme, box: list[list[Any]] | None) -> dict:
    """The certificate of a mask in two parameters: the region of ``region.region`` (checks/FORMAT.md,
    "Two-parameter regions")."""
    _progress("two parameters: certifying the C^0..C^3 regions of the plane")
    names = [str(g) for g in scheme.ring.gens()]
    terms = sorted([[int(n)] + [int(e) for e in exps], encode.rational(c)]
                   for n, p in scheme.mask.items() for exps, c in p.dict().items() if c != 0)
    return {"format": REGION_FORMAT, "arity": scheme.arity, "parameters": names,
            "mask": {"vars": ["z"] + names, "terms": terms},
            "region": region.region(scheme, box=box)}


def _progress(message: str) -> None:
    print(f"analyze: {message}", file=sys.stderr, flush=True)


def sum_rules(scheme: Scheme) -> int:
    poly, _ = scheme.shifted_polynomial()
    count, _ = multiplicity(poly, sigma(scheme.arity, poly.parent()))
    return count


def reproduction(scheme: Scheme, generation: int, parametric: bool) -> dict:
    """Reproduction degree and ``tau`` (a polynomial in the parameter for a parametric mask); for a
    constant mask also the degree found by refining ``x^e`` directly."""
    names = [str(scheme.parameter)] if parametric else []
    R = ring_of(names)
    symbol = Symbol(R, scheme.arity, {n: R(c) for n, c in scheme.mask.items()})
    derivatives = symbol.derivatives(3)
    tau = derivatives[1] / scheme.arity
    order, _ = reproduction_order(symbol, tau)
    result: dict[str, Any] = {"tau": str(tau), "order_at_1": int(order), "degree": int(min(order, generation))}
    if not names:
        result["refinement"] = int(refinement(symbol, QQ(tau))[0])
    return result


def analyze(scheme: Scheme, limits: smoothness.Limits, max_level: int) -> dict:
    """The analysis certificate (checks/FORMAT.md, "Analysis certificates")."""
    parametric = any(c.degree() > 0 for c in scheme.mask.values())
    n = sum_rules(scheme)
    _progress(f"arity {scheme.arity}, {len(scheme.mask)} non-zero coefficients, sigma_a^{n} divides the symbol")
    poly, low = scheme.shifted_polynomial()
    body: dict[str, Any] = {"format": FORMAT, "arity": scheme.arity,
                            "parameter": str(scheme.parameter) if parametric else None,
                            "mask": encode.laurent(poly, low), "sum_rules": n,
                            "reproduction": reproduction(scheme, n - 1, parametric), "max_level": max_level}
    analysis = Analysis(scheme)
    levels = range(min(max(n, 1), max_level + 1))
    try:
        body["huang"] = [criterion_body(analysis, level) for level in range(n)]
    except (ValueError, NotImplementedError) as error:
        body["huang"] = None
        body["huang_reason"] = str(error)
    if parametric:  # the exact ends (parametric segments) for a mask affine in its parameter
        affine = all(c.degree() <= 1 for c in scheme.mask.values())
        ranges = []
        for level in levels:
            _progress(f"level {level}: scanning {limits.scan_points} parameter values, then certifying")
            ranges.append(smoothness.certificate(scheme, level, criterion_cells(analysis, level), {}, limits,
                                                 ends=affine))
        body["ranges"] = ranges
        return body
    _progress("deciding the continuity class level by level")
    body["class"] = smoothness.point_class(scheme, QQ(0), limits, top=max_level + 1)
    if n >= 1:
        _progress("bounding the Hoelder exponent")
        holder = smoothness.holder(scheme, QQ(0), n, limits)
        body["holder"] = None if holder is None else smoothness.holder_entry(holder)
        if holder is not None:  # the JSR exactly, where an extremal polytope closes at rho(T_w)^(1/L)
            _progress("an extremal polytope for the exact Hoelder exponent")
            found = perturbation.extremal(difference_scheme(scheme.specialize(QQ(0)), n - 1, scale=False),
                                          tuple(holder["word"]))
            if found is not None:
                body["holder"]["extremal"] = found
    return body
