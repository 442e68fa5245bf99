"""Reading and validating a transcription (checks/papers/*.toml): schemes and claims.

Every malformed entry raises :class:`TranscriptionError` naming the file and the entry; every
published expression is parsed here, with the checker's grammar, so that a syntax error surfaces
before any verdict is written.
"""
from __future__ import annotations

import re
import tomllib
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import sympy

from .expr import ParseError, parse, to_sympy


class TranscriptionError(ValueError):
    pass


#: For each kind of claim, the keys its ``published`` table must have.
KINDS: dict[str, set[str]] = {
    "mask": {"mask"},
    "width": {"width"},
    "local_order": {"orders"},
    "local_matrix": {"matrices"},
    "eigenvalues": {"eigenvalues"},
    "factorization": {"k"},
    "special_eigenvalues": {"at", "eigenvalues"},
    "criterion": {"set"},
    "special_criterion": {"at", "level"},
    "precision": {"degree"},
    "continuity": {"set"},
    "special_continuity": {"at", "level"},
    # Sun and Qi 2023 (kinds/symbol.py, kinds/proof.py, kinds/pseudo_spline.py); the keys each
    # variant needs are checked by the kind itself
    "table_row": set(),
    "base_symbol": {"generation", "conditions"},
    "proof": set(),
    "pseudo_spline": set(),
    "lemma": {"holds"},
    "row_continuity": {"set"},
    # Huang 2006 (kinds/difference.py, kinds/method.py, kinds/construction.py); a construction
    # claim's keys depend on its item and are checked by the kind
    "difference_spectrum": {"orders", "equivalent"},
    "romani": {"missing", "in_error"},
    "windows": {"orders", "invariant"},
    "rules": {"residues"},
    "step4": {"radius", "set"},
    "criterion_endpoint": {"poly", "positive_roots"},
    "max_level": {"level"},
    "max_continuity": {"level"},
    "construction": set(),
    # Huang 2006, the central claims read as printed (kinds/iff.py): "criterion => C^k" and "C^k =>
    # criterion" on the listed instances
    "sufficiency": {"holds"},
    "necessity": {"holds"},
    # a statement that cannot be decided from what is available (a text we do not have); `reason`
    # says why, the verdict is `open`, and there is no certificate
    "unavailable": {"reason"},
    # background statements (kinds/background.py): B-spline limits, stencil sums, Huang's Remark 6
    "bspline": {"factor", "base"},
    "stencil_sums": {"holds"},
    "tradeoff": {"at", "precision", "continuity"},
    "column_indexing": {"row"},
}
#: kinds whose claims need no scheme (statements about formulas)
SCHEMELESS = {"proof", "pseudo_spline", "unavailable", "bspline"}
#: kinds checked without a certificate
NO_CERTIFICATE = {"unavailable"}
#: kinds whose claim names several schemes (option ``schemes``, a list of scheme keys) instead of one
MULTI_SCHEME = {"romani", "sufficiency", "necessity", "stencil_sums", "tradeoff"}
CLAIM_FIELDS = ("id", "kind", "origin", "location", "printed", "statement", "published")
#: Where a claim comes from (checks/FORMAT.md, "Origins and verdicts"): ``printed`` (the paper states
#: it; ``printed`` quotes it), ``implied`` (the paper relies on it without stating it), ``cited`` (quoted
#: from the literature), ``reconstructed`` (a fact the transcription needs that the paper leaves
#: implicit), ``example`` (a scheme outside the paper, exercising a kind).
ORIGINS = ("printed", "implied", "cited", "reconstructed", "example")
#: An erratum's ``source`` (``author``: mathematics or misprint by the authors; ``text``: very likely
#: an artefact of the source text) and ``severity`` (``result``, ``misprint``, ``artefact``).
SOURCES = ("author", "text")
SEVERITIES = ("result", "misprint", "artefact")
#: the transcriber's fields that are not kind options
JUDGEMENT_FIELDS = ("scheme", "note", "source", "severity")
ID = re.compile(r"[a-z0-9_]+:[a-z0-9_.]+")


@dataclass(frozen=True)
class SchemeEntry:
    key: str
    name: str
    arity: int
    parameter: str
    mask: dict[int, sympy.Poly]  # m_n as polynomials in the parameter, non-zero only
    location: str
    printed: str
    convention: str  # "index0" (mask written from index 0, Huang) or "centred" (symbol centred at 0)
    #: a scheme given by its symbol: all its parameter names (``parameter`` is the first)
    parameters: tuple[str, ...] = ()
    #: the family ``factor * z^(shift*index) * base(z)^index`` (then ``mask`` is empty):
    #: ``{"index": str, "shift": Rational, "factor": Rational, "base": sympy.Expr}``
    family: dict | None = None
    #: Huang's Section 3: the template with unknown coefficients and the order of the conditions
    #: (``[schemes.<key>.construction]``: ``unknowns``, ``rules``, ``eliminate``, ``family``)
    construction: dict | None = None

    def to_paper(self, laurent: sympy.Expr) -> sympy.Expr:
        """A Laurent polynomial in ``z`` from the internal convention to the paper's:
        with masks from index 0, ``m_paper(z) = z^{-s} m(z)`` for ``s`` the first non-zero index."""
        shift = -min(self.mask) if self.convention == "index0" else 0
        return sympy.expand(laurent * sympy.Symbol("z") ** shift)


@dataclass(frozen=True)
class Claim:
    id: str
    paper: str
    kind: str
    scheme: str
    location: str
    printed: str
    statement: str
    published: dict[str, Any]
    options: dict[str, Any]
    note: str  # the transcriber's judgement (``transcriber_note`` in verdicts.json)
    origin: str = "printed"
    #: for a claim the transcriber judges an erratum: ``source`` and ``severity`` (or both empty)
    source: str = ""
    severity: str = ""


@dataclass(frozen=True)
class Transcription:
    path: Path
    paper: dict[str, str]
    schemes: dict[str, SchemeEntry]
    claims: tuple[Claim, ...]


def expression(text: Any, symbols: set[str], where: str) -> sympy.Expr:
    """Parse one published or defining expression, naming the entry on failure."""
    if isinstance(text, int):
        text = str(text)
    if not isinstance(text, str):
        raise TranscriptionError(f"{where}: expected an expression string, found {text!r}")
    try:
        return to_sympy(parse(text, symbols))
    except (ParseError, ZeroDivisionError) as error:
        raise TranscriptionError(f"{where}: {error}") from None


def formula(text: object, symbols: set[str], where: str) -> sympy.Expr:
    """A published formula whose exponents may be expressions in ``symbols`` (``z^(a-1)``, ``1/a^k``)."""
    try:
        return to_sympy(parse(str(text), symbols, free_exponents=True))
    except (ParseError, ZeroDivisionError) as error:
        raise TranscriptionError(f"{where}: {error}") from None


def laurent_terms(value: sympy.Expr, parameters: tuple[str, ...], where: str) -> dict[int, sympy.Expr]:
    """``{n: a_n}`` of a Laurent polynomial in ``z`` with coefficients polynomial in the parameters."""
    z = sympy.Symbol("z")
    numerator, denominator = sympy.fraction(sympy.together(sympy.expand(value)))
    gens = [sympy.Symbol(p) for p in parameters]
    try:
        den = sympy.Poly(denominator, z, *gens, domain=sympy.QQ)
        num = sympy.Poly(sympy.expand(numerator), z, *gens, domain=sympy.QQ)
    except sympy.PolynomialError:
        raise TranscriptionError(f"{where}: not a Laurent polynomial in z: {value}") from None
    if len(den.terms()) != 1 or any(den.terms()[0][0][1:]):
        raise TranscriptionError(f"{where}: not a Laurent polynomial in z over QQ[{', '.join(parameters)}]")
    (shift, *_), constant = den.terms()[0]
    mask: dict[int, sympy.Expr] = {}
    for (e, *rest), c in num.terms():
        term = sympy.Rational(c) / constant * sympy.prod([g**k for g, k in zip(gens, rest)])
        mask[e - shift] = mask.get(e - shift, 0) + term
    return {n: sympy.expand(c) for n, c in mask.items() if sympy.expand(c) != 0}


def _symbol_scheme(path: Path, key: str, entry: dict, convention: str) -> SchemeEntry:
    where = f"{path}: schemes.{key}"
    try:
        arity = int(entry.get("arity", 2))
        raw = entry.get("parameters", [entry["parameter"]] if "parameter" in entry else [])
        parameters = tuple(str(p) for p in raw)
    except (TypeError, ValueError) as error:
        raise TranscriptionError(f"{where}: malformed field ({error})") from None
    if arity < 2:
        raise TranscriptionError(f"{where}: arity must be at least 2")
    if "z" in parameters or len(set(parameters)) != len(parameters):
        raise TranscriptionError(f"{where}: parameters must be distinct and not 'z'")
    name, location, printed = str(entry.get("name", key)), str(entry.get("location", "")), str(entry.get("printed", ""))
    if "family" in entry:
        family = entry["family"]
        if not isinstance(family, dict) or not {"index", "shift", "factor", "base"} <= set(family):
            raise TranscriptionError(f"{where}.family: needs index, shift, factor, base")
        index = str(family["index"])
        data = {"index": index,
                "shift": expression(family["shift"], set(), f"{where}.family.shift"),
                "factor": expression(family["factor"], set(), f"{where}.family.factor"),
                "base": expression(family["base"], {"z"}, f"{where}.family.base")}
        if not (data["shift"].is_Rational and data["factor"].is_Rational):
            raise TranscriptionError(f"{where}.family: shift and factor must be rationals")
        return SchemeEntry(key, name, arity, index, {}, location, printed, convention, (index,) + parameters, data)
    value = expression(entry["symbol"], {*parameters, "z"}, f"{where}.symbol")
    terms = laurent_terms(value, parameters, f"{where}.symbol")
    if not terms:
        raise TranscriptionError(f"{where}.symbol: the symbol is zero")
    gens = [sympy.Symbol(p) for p in parameters] or [sympy.Symbol("t")]
    mask = {n: sympy.Poly(c, *gens, domain=sympy.QQ) for n, c in terms.items()}
    return SchemeEntry(key, name, arity, parameters[0] if parameters else "t", mask, location, printed,
                       convention, parameters)


def _mask(path: Path, key: str, entry: dict, convention: str) -> SchemeEntry:
    where = f"{path}: schemes.{key}"
    if "symbol" in entry or "family" in entry:
        return _symbol_scheme(path, key, entry, convention)
    try:
        arity, parameter, rules = int(entry["arity"]), str(entry.get("parameter", "t")), entry["rules"]
    except (KeyError, TypeError, ValueError) as error:
        raise TranscriptionError(f"{where}: missing or malformed field ({error})") from None
    if arity < 2:
        raise TranscriptionError(f"{where}: arity must be at least 2")
    t = sympy.Symbol(parameter)
    mask: dict[int, sympy.Poly] = {}
    residues = []
    for index, rule in enumerate(rules):
        rule_where = f"{where}.rules[{index}]"
        if not isinstance(rule, dict) or not isinstance(rule.get("residue"), int) \
                or not isinstance(rule.get("offsets"), dict):
            raise TranscriptionError(f"{rule_where}: a rule needs an integer 'residue' and 'offsets'")
        residues.append(rule["residue"] % arity)
        for offset, text in rule["offsets"].items():
            try:
                l = int(offset)
            except ValueError:
                raise TranscriptionError(f"{rule_where}: offset {offset!r} is not an integer") from None
            value = expression(text, {parameter}, f"{rule_where}.offsets[{offset}]")
            try:
                coefficient = sympy.Poly(value, t, domain=sympy.QQ)
            except sympy.PolynomialError:
                raise TranscriptionError(f"{rule_where}.offsets[{offset}]: not a polynomial in "
                                         f"{parameter}: {text!r}") from None
            n = rule["residue"] - arity * l
            if n in mask:
                raise TranscriptionError(f"{rule_where}: mask index {n} given twice")
            if not coefficient.is_zero:
                mask[n] = coefficient
    if sorted(residues) != list(range(arity)):
        raise TranscriptionError(f"{where}: the rules must give each residue class mod {arity} exactly "
                                 f"once; they give {sorted(residues)}")
    return SchemeEntry(key, str(entry.get("name", key)), arity, parameter, mask,
                       str(entry.get("location", "")), str(entry.get("printed", "")), convention,
                       construction=entry.get("construction"))


def _claim(path: Path, index: int, entry: dict, paper: str, schemes: dict[str, SchemeEntry]) -> Claim:
    label = entry.get("id", f"claims[{index}]")
    where = f"{path}: claim {label}"
    missing = [f for f in CLAIM_FIELDS if f not in entry]
    if missing:
        raise TranscriptionError(f"{where}: missing field(s) {', '.join(missing)}")
    claim_id, kind = str(entry["id"]), str(entry["kind"])
    if not ID.fullmatch(claim_id) or claim_id.split(":")[0] != paper:
        raise TranscriptionError(f"{where}: id must be '{paper}:<place>' in lower case")
    if kind not in KINDS:
        raise TranscriptionError(f"{where}: unknown kind {kind!r} (known: {', '.join(sorted(KINDS))})")
    scheme = str(entry.get("scheme", ""))
    if kind in MULTI_SCHEME:
        listed = entry.get("schemes")
        if scheme or not isinstance(listed, list) or not listed or any(k not in schemes for k in listed):
            raise TranscriptionError(f"{where}: a {kind} claim lists known scheme keys in 'schemes' (and no 'scheme')")
    elif scheme not in schemes and not (scheme == "" and kind in SCHEMELESS):
        raise TranscriptionError(f"{where}: unknown scheme {scheme!r}")
    published = entry["published"]
    if not isinstance(published, dict) or not KINDS[kind] <= set(published):
        raise TranscriptionError(f"{where}: 'published' must have {', '.join(sorted(KINDS[kind]))}")
    origin, source, severity = (str(entry.get(k, "")) for k in ("origin", "source", "severity"))
    if origin not in ORIGINS:
        raise TranscriptionError(f"{where}: origin must be one of {', '.join(ORIGINS)}, not {origin!r}")
    if origin == "printed" and not str(entry["printed"]).strip():
        raise TranscriptionError(f"{where}: a printed claim must quote the text in 'printed'")
    if bool(source) != bool(severity):
        raise TranscriptionError(f"{where}: an erratum needs both 'source' and 'severity'")
    if source and source not in SOURCES:
        raise TranscriptionError(f"{where}: source must be one of {', '.join(SOURCES)}, not {source!r}")
    if severity and severity not in SEVERITIES:
        raise TranscriptionError(f"{where}: severity must be one of {', '.join(SEVERITIES)}, not {severity!r}")
    options = {k: v for k, v in entry.items() if k not in CLAIM_FIELDS + JUDGEMENT_FIELDS}
    return Claim(claim_id, paper, kind, scheme, str(entry["location"]), str(entry["printed"]),
                 str(entry["statement"]), published, options, str(entry.get("note", "")), origin,
                 source, severity)


def load(path: Path) -> Transcription:
    """Read and validate a transcription; published values are parsed when compared."""
    try:
        data = tomllib.loads(path.read_text(encoding="utf-8"))
    except (OSError, UnicodeDecodeError) as error:
        raise TranscriptionError(f"{path}: cannot read: {error}") from None
    except tomllib.TOMLDecodeError as error:
        raise TranscriptionError(f"{path}: TOML syntax error: {error}") from None
    paper = data.get("paper", {})
    if not isinstance(paper, dict) or "id" not in paper:
        raise TranscriptionError(f"{path}: [paper] with an 'id' is required")
    convention = str(paper.get("mask_convention", "centred"))
    if convention not in ("index0", "centred"):
        raise TranscriptionError(f"{path}: paper.mask_convention must be 'index0' or 'centred'")
    schemes = {key: _mask(path, key, {**entry, **entry.get("corrected", {})}, convention)
               for key, entry in sorted(data.get("schemes", {}).items())}
    claims = [_claim(path, i, entry, paper["id"], schemes) for i, entry in enumerate(data.get("claims", []))]
    seen: set[str] = set()
    for claim in claims:
        if claim.id in seen:
            raise TranscriptionError(f"{path}: claim {claim.id}: duplicate id")
        seen.add(claim.id)
    return Transcription(path, {k: str(v) for k, v in paper.items()}, schemes, tuple(claims))
