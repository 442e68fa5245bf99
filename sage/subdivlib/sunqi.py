"""Derivations for Sun and Qi 2023 (checks/papers/sun_qi2023.toml): one certificate per claim, from
the definitions only (symbols as printed, the perturbation, the degree asked for, the cases of the
theorems). Registered from the driver ``sage/sun_qi2023.sage`` through :func:`derive`.

Certificates use, besides the formats of checks/FORMAT.md, the *sparse* polynomial
``{"vars": [...], "terms": [[[e1, e2, ...], "c"], ...]}`` (terms sorted by exponents; a Laurent
polynomial in ``z`` simply has ``z`` among the variables with possibly negative exponents).
"""
from __future__ import annotations

import multiprocessing
import os
from pathlib import Path
from typing import Any, Callable

from sage.all__sagemath_modules import QQ, PolynomialRing

from . import background, encode, leibniz, pseudo_spline, region, smoothness
from .definitions import Definitions, DefinitionError, Question, load_definitions
from .derive import Analysis, Derived, criterion_cells, derive_claims, precision_certificate
from .scheme import Scheme
from .reproduction_symbol import (Symbol, generation, multiplicity, perturbation, refinement,
                                  reproduction_order, rise, ring_of, solve_primal)

# ------------------------------------------------------------------------------------ encoding

def sparse(p: Any, names: list[str]) -> dict:
    """A polynomial of a multivariate ring whose generators are ``names`` (constants allowed)."""
    R = ring_of(names)
    p = R(p)
    terms = sorted(([list(int(e) for e in exps), encode.rational(c)] for exps, c in p.dict().items() if c != 0),
                   key=lambda t: t[0])
    return {"vars": list(names), "terms": terms}


def sparse_laurent(mask: dict[int, Any], names: list[str]) -> dict:
    """``sum_n mask[n] z^n`` with coefficients in ``QQ[names]``: variables ``["z"] + names``."""
    R = ring_of(names)
    terms = []
    for n, c in mask.items():
        for exps, v in R(c).dict().items():
            if v != 0:
                terms.append([[int(n)] + [int(e) for e in exps], encode.rational(v)])
    return {"vars": ["z"] + list(names), "terms": sorted(terms, key=lambda t: t[0])}


# ------------------------------------------------------------------------------------ schemes

class Base:
    """A base symbol ``a(z)`` of the transcription (finite mask or the family in ``j``)."""

    def __init__(self, definition):
        self.definition = definition
        self.family = definition.family
        self.parameters = [p for p in definition.parameters if not self.family or p != self.family["index"]]
        self.index = [self.family["index"]] if self.family else []

    def symbol(self, extra: list[str]) -> tuple[Symbol, list[str]]:
        names = self.index + self.parameters + [e for e in extra if e not in self.parameters]
        R = ring_of(names)
        if self.family:
            f = self.family
            family = {"index": f["index"], "shift": f["shift"], "factor": f["factor"], "base": f["base"],
                      "cofactor": {0: R(1)}}
            return Symbol(R, self.definition.arity, None, family), names
        mask = self.definition.symbol_mask
        if mask is None:  # given by refinement rules: m_{r - a l} = c_{r, l}
            mask = {rule.residue - self.definition.arity * l: c
                    for rule in self.definition.rules for l, c in rule.coefficients.items() if c != 0}
            mask = {n: QQ(c) for n, c in mask.items()}
        return Symbol(R, self.definition.arity, {n: R(c) for n, c in mask.items()}), names

    def mask_field(self) -> dict:
        """The certificate's ``mask``: the symbol itself, or for the family samples at j = 4, 6, 8."""
        if self.family:
            samples = {}
            for j in (4, 6, 8):
                s, names = self.symbol([])
                mask = _family_at(s, j)
                samples[str(j)] = sparse_laurent(mask, [])
            return {"family": self.family["index"], "samples": samples}
        if self.definition.symbol_mask is None:
            s, _ = self.symbol([])
            return sparse_laurent(s.mask, [])
        return sparse_laurent(self.definition.symbol_mask, list(self.definition.parameters))


def _family_at(symbol: Symbol, j: int) -> dict[int, Any]:
    """The family's finite mask at an even integer ``j`` (shift * j must be an integer)."""
    f = symbol.family
    shift = QQ(f["shift"]) * j
    if shift.denominator() != 1:
        raise ValueError("shift * j is not an integer")
    zr = PolynomialRing(symbol.ring, "z")
    low = min(f["base"])
    base = zr({n - low: c for n, c in f["base"].items()})
    power = QQ(f["factor"]) * base ** j
    result: dict[int, Any] = {}
    for e, c in enumerate(power.list()):
        for n, d in f.get("cofactor", {0: 1}).items():
            key = e + low * j + int(shift) + n
            value = symbol.ring(c) * symbol.ring(d).subs({symbol.ring(f["index"]): j})
            result[key] = result.get(key, 0) + value
    return {n: c for n, c in result.items() if c != 0}


# ------------------------------------------------------------------------------------ kinds

def solved_row(base: Base, order: int, target: int) -> tuple[Symbol, list[str], list[Any], dict, list[int], list]:
    """``S = a(z) b(z)`` with ``b`` the perturbation of ``order``, and its reproduction conditions of
    degree ``target`` for ``alpha_1..alpha_(target-1)/2`` solved (``solve_primal``): ``(S, names,
    unknowns, values, pivots, obstruction)``, solvable exactly when the obstruction is empty."""
    alphas = [f"alpha{k}" for k in range(1, order + 1)]
    a, names = base.symbol(alphas)
    R = a.ring
    S = a.times(perturbation(R, order))
    count = min((target - 1) // 2, order)
    unknowns = [R(f"alpha{k}") for k in range(1, count + 1)]
    values, pivots, obstruction = solve_primal(S, unknowns, target)
    return S, names, unknowns, values, pivots, obstruction


def row_data(base: Base, order: int, target: int) -> dict:
    """Solve the reproduction conditions of degree ``target`` and analyse the resulting ``S``."""
    S, names, unknowns, solution, pivots, obstruction = solved_row(base, order, target)
    R = S.ring
    data: dict[str, Any] = {"vars": names, "perturbation": order, "target": target,
                            "unknowns": [str(u) for u in unknowns], "solvable": not obstruction,
                            "pivots": pivots, "obstruction": [sparse(p, names) for p in obstruction],
                            "alphas": {str(u): sparse(v, names)
                                       for u, v in sorted(solution.items(), key=lambda kv: str(kv[0]))}}
    if obstruction:
        return data
    T = S.substitute(solution)
    derivatives = T.derivatives(2)
    data["S1"] = sparse(derivatives[0], names)
    data["tau"] = sparse(derivatives[1] / 2, names)
    if T.family:
        data["cofactor"] = sparse_laurent(T.family["cofactor"], names)
        base_mask = T.family["base"]
        data["support"] = [[QQ(T.family["shift"]) + min(base_mask), -order],
                           [QQ(T.family["shift"]) + max(base_mask), order]]
        data["support"] = [[encode.rational(x) for x in pair] for pair in data["support"]]
    else:
        data["symbol"] = sparse_laurent(T.mask, names)
        data["support"] = [min(T.mask), max(T.mask)]
        data["symmetric"] = all(T.mask.get(-n, 0) == c for n, c in T.mask.items())
    g = generation(T)
    data["generation"] = {"per_index": g["per_index"], "offset": g["offset"],
                          "next": [sparse(c, names) for c in g["next"]]}
    r, next_r = reproduction_order(T, 0)
    data["reproduction"] = {"order": r, "next": [sparse(c, names) for c in next_r]}
    free = [R(n) for n in names if n not in data["unknowns"] and not (base.family and n == base.family["index"])]
    if not T.family:
        d, defects = refinement(T, 0)
        data["refinement"] = {"degree": d, "next": [sparse(c, names) for c in defects]}
        generic = min(g["offset"], r)
        conditions = (list(g["next"]) if g["offset"] == generic else []) + (next_r if r == generic else [])
        data["rise"] = [{"value": encode.rational(v), "degree": k} for v, k in rise(T, free, conditions)]
    data["free"] = [str(f) for f in free]
    return data


def row_solution(row: dict) -> dict:
    """The row's solution and its pivot equations (``row_data``), the witness the checker substitutes."""
    return {"alphas": row["alphas"], "pivots": row["pivots"]}


def base_data(base: Base) -> dict:
    a, names = base.symbol([])
    derivatives = a.derivatives(6)
    g = generation(a)
    r, next_r = reproduction_order(a, 0)
    data = {"vars": names, "derivatives": [sparse(d, names) for d in derivatives],
            "generation": {"per_index": g["per_index"], "offset": g["offset"],
                           "next": [sparse(c, names) for c in g["next"]]},
            "reproduction": {"order": r, "next": [sparse(c, names) for c in next_r]}}
    if not a.family:
        d, defects = refinement(a, 0)
        data["refinement"] = {"degree": d}
    return data


def proof_data(question: Question) -> dict:
    case, degree = str(question.options["case"]), int(question.options["degree"])
    if case not in leibniz.CASES:
        raise DefinitionError(f"claim {question.id}: unknown case {case!r}")
    if not 0 <= degree <= 5:
        raise DefinitionError(f"claim {question.id}: degree must be between 0 and 5 (moments up to k^4)")
    R = leibniz.ring()
    names = leibniz.VARIABLES
    equations = leibniz.system(R, case, degree)
    bases = [leibniz.groebner(equations[:n + 1]) for n in range(len(equations))]
    return {"case": case, "degree": degree, "variables": names,
            "derivatives": [sparse(leibniz.s_derivative(R, case, n), names) for n in range(degree + 1)],
            "system": [sparse(p, names) for p in equations],
            "groebner": [[sparse(p, names) for p in bases[n]] for n in range(len(equations))],
            "witnesses": [{key: [[sparse(c, names)["terms"] for c in row] for row in rows]
                           for key, rows in leibniz.witnesses(equations[:n + 1], bases[n]).items()}
                          for n in range(len(equations))],
            "conditions_on_a": [sparse(p, names) for p in leibniz.eliminate_to_a(R, equations)]}


SAMPLES = [(m, l) for m in range(1, 6) for l in range(m)]


def pseudo_data(question: Question, base: Base | None) -> dict:
    mode = str(question.options["mode"])
    L = pseudo_spline.laurent_ring([])
    if mode == "substitution":
        s = pseudo_spline.substitution(L)
        return {"mode": mode, **{k: sparse_laurent({e: c for e, c in zip(v.exponents(), v.coefficients())}, [])
                                 for k, v in s.items()}}
    if mode in ("definition", "z_form"):
        samples = []
        for m, l in SAMPLES:
            mask = pseudo_spline.type2_mask(L, m, l)
            samples.append({"m": m, "l": l, "mask": sparse_laurent(dict(zip(mask.exponents(), mask.coefficients())), [])})
        return {"mode": mode, "samples": samples}
    if mode == "identification":
        l = int(question.options["l"])
        order, target = int(question.options["perturbation"]), int(question.options["target"])
        row = row_data(base, order, target)
        Lm = pseudo_spline.laurent_ring(["m"])
        m = Lm.base_ring().gen()
        cof = pseudo_spline.cofactor(Lm, m, l)
        return {"mode": mode, "l": l, "row": row,
                "pseudo_cofactor": sparse_laurent(dict(zip(cof.exponents(), cof.coefficients())), ["m"])}
    raise DefinitionError(f"claim {question.id}: unknown pseudo_spline mode {mode!r}")


def lemma_data(question: Question, base: Base) -> dict:
    lemma = str(question.options["lemma"])
    a, names = base.symbol([])
    if names:
        raise DefinitionError(f"claim {question.id}: lemma examples must have no parameters")
    g = generation(a)
    derivatives = a.derivatives(3)
    result: dict[str, Any] = {"lemma": lemma, "generation": g["offset"], "symbol": sparse_laurent(a.mask, [])}
    if lemma == "def1":
        return result
    if lemma == "1":
        r, _ = reproduction_order(a, 0)
        d, _ = refinement(a, 0)
        result.update({"criterion": min(r, g["offset"]), "order": r, "refinement": d, "tau": "0"})
    elif lemma == "2":
        # the printed condition: (1 - z)^(d+1) | z a(z^2) - 2, i.e. order of z a(z^2) - 2 at 1
        zr = PolynomialRing(QQ, "z")
        low = min(a.mask)
        shift = 2 * low + 1
        pz = {2 * n + 1 - shift: c for n, c in a.mask.items()}
        p = zr(pz) - 2 * zr.gen() ** (-shift) if shift <= 0 else None
        if p is None:
            raise DefinitionError(f"claim {question.id}: example symbol must start at a negative index")
        order, _ = multiplicity(p, zr.gen() - 1)
        result.update({"criterion": min(order - 1, g["offset"]), "order": order - 1,
                       "refinement": refinement(a, QQ(-1) / 2)[0], "tau": "-1/2",
                       "refinement_plus": refinement(a, QQ(1) / 2)[0]})
    elif lemma == "3":
        tau = QQ(derivatives[1]) / a.arity
        r, _ = reproduction_order(a, tau)
        d, _ = refinement(a, tau)
        result.update({"criterion": min(r, g["offset"]), "order": r, "refinement": d, "tau": encode.rational(tau),
                       "refinement_primal": refinement(a, 0)[0]})
    else:
        raise DefinitionError(f"claim {question.id}: unknown lemma {lemma!r}")
    return result


def family_members(target: int) -> tuple[int, int]:
    """The members of a family in ``j`` whose continuity is decided: the two smallest even ``j`` whose
    generation degree ``j - 1`` reaches the reproduction degree ``target`` (the paper's own range:
    ``j >= 4`` in Section 4.1.1, ``j >= 6`` in Section 4.2)."""
    first = target + 1 + (target + 1) % 2
    return (first, first + 2)
#: for a row with one free parameter, the continuity classes ``C^1 .. C^CLASS_LEVELS`` are also
#: decided over the parameter (beyond the convergence the claim needs)
CLASS_LEVELS = 3


def _key(scheme: Scheme, level: int) -> tuple:
    return (scheme.arity, level, str(scheme.parameter), tuple(sorted((n, str(c)) for n, c in scheme.mask.items())))


def _slice_certificate(job: tuple[Scheme, int]) -> dict:
    scheme, level = job  # the rows' claims are on convergence: the exact ends at level 0 only
    return smoothness.certificate(scheme, level, criterion_cells(Analysis(scheme), level), {}, ends=level == 0)


def row_slices(question: Question, base: Base) -> tuple[list[str], list[tuple[int | None, str, list[str], Scheme]]]:
    """The free parameters of a row and its axis slices ``(j, parameter, fixed, scheme)``: one free
    parameter, the others 0; for the family, each of ``family_members(target)``."""
    order, target = int(question.options["perturbation"]), int(question.options["target"])
    S, names, unknowns, solution, _, obstruction = solved_row(base, order, target)
    if obstruction:
        raise DefinitionError(f"claim {question.id}: the row's reproduction conditions have no solution")
    T = S.substitute(solution)
    R = T.ring
    index = base.family["index"] if base.family else None
    free = [n for n in names if R(n) not in unknowns and n != index]
    slices = []
    for j in (family_members(target) if base.family else (None,)):
        mask = _family_at(T, j) if j is not None else T.mask
        for name in free:
            fixed = {R(other): 0 for other in free if other != name}
            ring = PolynomialRing(QQ, name)
            line = {n: ring(R(c).subs(fixed)) for n, c in mask.items()}
            scheme = Scheme(question.scheme, f"{question.id} ({name})", base.definition.arity, ring,
                            {n: c for n, c in line.items() if c != 0})
            slices.append((j, name, sorted(o for o in free if o != name), scheme))
    return free, slices


def slice_certificates(jobs: list[tuple[Scheme, int]], workers: int) -> dict[tuple, dict]:
    """The continuity certificate of every distinct slice (rows share slices: the family at j = 4 is
    Table 2, a row's slice with the higher parameter 0 is the row above), ``workers`` at a time; the
    certificates do not depend on the order or the number of workers."""
    unique = {_key(scheme, level): (scheme, level) for scheme, level in jobs}
    keys = sorted(unique)
    if workers > 1 and len(keys) > 1:
        with multiprocessing.get_context("fork").Pool(workers) as pool:
            bodies = [body for body, _ in zip(pool.imap(_slice_certificate, [unique[k] for k in keys], chunksize=1),
                                              encode.progress("sun_qi2023: row slices", len(keys)))]
    else:
        bodies = [_slice_certificate(unique[k]) for k, _ in zip(keys, encode.progress("sun_qi2023: row slices", len(keys)))]
    return dict(zip(keys, bodies))


def class_levels(level: int) -> range:
    return range(level + 1, CLASS_LEVELS + 1)


def slice_jobs(question: Question, row: tuple[list[str], list]) -> list[tuple[Scheme, int]]:
    """The (slice, level) pairs a row's certificate needs (``row`` from ``row_slices``)."""
    level = int(question.options["level"])
    free, slices = row
    levels = [level] + (list(class_levels(level)) if len(free) == 1 else [])
    return [(scheme, k) for *_, scheme in slices for k in levels]


def region_scheme(question: Question, base: Base) -> Scheme | None:
    """The row as a scheme over ``QQ[p1, p2]`` when it has exactly two free parameters and a finite
    mask (a family row in ``j`` is decided once, as the printed table it equals at the paper's ``j``)."""
    order, target = int(question.options["perturbation"]), int(question.options["target"])
    S, names, unknowns, solution, _, _ = solved_row(base, order, target)
    if solution is None or base.family:
        return None
    T = S.substitute(solution)
    free = [n for n in names if T.ring(n) not in unknowns]
    if len(free) != 2:
        return None
    ring = PolynomialRing(QQ, free)
    return Scheme(question.scheme, question.id, base.definition.arity, ring, {n: ring(c) for n, c in T.mask.items()})


def _region(scheme: Scheme) -> dict:
    return region.region(scheme)


def region_data(questions: list[Question], bases: dict[str, Base], workers: int) -> dict[str, dict]:
    """The ``region`` of every row with two free parameters (``region.region``), ``workers`` rows at a
    time (the certificates do not depend on the number of workers)."""
    schemes = {q.id: region_scheme(q, bases[q.scheme]) for q in questions if q.kind == "row_continuity"}
    ids = sorted(k for k, s in schemes.items() if s is not None)
    if workers > 1 and len(ids) > 1:
        with multiprocessing.get_context("fork").Pool(workers) as pool:
            bodies = pool.map(_region, [schemes[k] for k in ids], chunksize=1)
    else:
        bodies = [_region(schemes[k]) for k in ids]
    return dict(zip(ids, bodies))


def continuity_data(question: Question, row: tuple[list[str], list], certificates: dict[tuple, dict]) -> dict:
    """Convergence (``C^level``) of the schemes of a table row whose free parameters are called
    arbitrary. The region in several parameters is not described: the exact criterion
    (``smoothness``) decides each axis slice (``row`` from ``row_slices``); a refuted slice refutes
    the row."""
    level = int(question.options["level"])
    free, slices = row
    entries = []
    for j, name, fixed, scheme in slices:
        poly, low = scheme.shifted_polynomial()
        entry = {"j": j, "parameter": name, "fixed": fixed, "mask": encode.laurent(poly, low),
                 **certificates[_key(scheme, level)]}
        if len(free) == 1:
            entry["classes"] = [certificates[_key(scheme, k)] for k in class_levels(level)]
        entries.append(entry)
    return {"level": level, "perturbation": int(question.options["perturbation"]),
            "target": int(question.options["target"]), "free": free, "slices": entries}


# ------------------------------------------------------------------------------------ driver

class Paper:
    """What the derivations of one transcription share: the schemes, the solved rows (each once),
    the axis slices of the rows with arbitrary parameters and their continuity certificates."""

    def __init__(self, bases: dict[str, Base]):
        self.bases = bases
        self.rows: dict[str, tuple] = {}
        self.certificates: dict[tuple, dict] = {}
        self.regions: dict[str, dict] = {}  # claim id -> the region of a row with two free parameters
        self._solved: dict[tuple, dict] = {}

    def row(self, key: str, order: int, target: int) -> dict:
        if (key, order, target) not in self._solved:
            self._solved[(key, order, target)] = row_data(self.bases[key], order, target)
        return self._solved[(key, order, target)]


#: claim kind -> its derivation from the paper's shared objects, the question and its scheme (if any)
DERIVATIONS: dict[str, Callable[[Paper, Question, Base | None], dict]] = {
    "table_row": lambda paper, q, base: paper.row(q.scheme, int(q.options["perturbation"]), int(q.options["target"])),
    "base_symbol": lambda paper, q, base: base_data(base),
    "proof": lambda paper, q, base: proof_data(q),
    "pseudo_spline": lambda paper, q, base: pseudo_data(q, base),
    "lemma": lambda paper, q, base: lemma_data(q, base),
    "row_continuity": lambda paper, q, base: {**continuity_data(q, paper.rows[q.id], paper.certificates),
                                              **row_solution(paper.row(q.scheme, int(q.options["perturbation"]),
                                                                       int(q.options["target"]))),
                                              **({"region": paper.regions[q.id]} if q.id in paper.regions else {})},
    # Riesenfeld (the introduction): checks/subdivcheck/kinds/background.py
    "bspline": lambda paper, q, base: background.bspline_data(q),
    # e.g. the pseudo-splines of the introduction
    "precision": lambda paper, q, base: precision_certificate(Analysis(Scheme.from_definition(base.definition)), q),
}


def _plain(value: Any) -> Any:
    """Sage integers and booleans as plain JSON values."""
    if isinstance(value, dict):
        return {str(k): _plain(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [_plain(v) for v in value]
    if isinstance(value, (bool, str)) or value is None:
        return value
    if isinstance(value, int):
        return int(value)
    from sage.all__sagemath_modules import Integer
    if isinstance(value, Integer):
        return int(value)
    return value


def derive(transcription: Path, out_dir: Path) -> int:
    """Sun and Qi 2023: one certificate per claim (``DERIVATIONS``), through the common driver."""
    definitions: Definitions = load_definitions(transcription)
    paper = Paper({key: Base(d) for key, d in definitions.schemes.items()})
    try:
        paper.rows = {q.id: row_slices(q, paper.bases[q.scheme]) for q in definitions.questions
                      if q.kind == "row_continuity"}
        jobs = [job for q in definitions.questions if q.id in paper.rows for job in slice_jobs(q, paper.rows[q.id])]
    except (KeyError, ValueError) as error:
        if isinstance(error, DefinitionError):
            raise
        raise DefinitionError(f"{transcription}: a row_continuity claim: {error}") from None
    paper.certificates = slice_certificates(jobs, min(2, os.cpu_count() or 1))
    paper.regions = region_data(definitions.questions, paper.bases, min(2, os.cpu_count() or 1))

    def derive_one(q: Question) -> Derived:
        if q.kind == "unavailable":
            return None  # checked without a certificate
        if q.kind not in DERIVATIONS:
            raise DefinitionError(f"{transcription}: claim {q.id}: unknown kind {q.kind!r}")
        base = paper.bases.get(q.scheme)
        fields = {"arity": base.definition.arity if base else 2, "parameter": base.definition.parameter if base else "t",
                  "mask": base.mask_field() if base else None}
        return q.scheme, _plain(fields), _plain(DERIVATIONS[q.kind](paper, q, base))

    return derive_claims(transcription, definitions, out_dir, derive_one)
