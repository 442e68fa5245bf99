"""Read the definitions of a transcription: schemes (refinement rules as printed) and the questions
the claims ask. Published values (``published``, ``printed``, ``statement``, ``note``) are dropped on
reading, so that nothing the paper states can reach a derivation.

Coefficients are parsed by a small recursive-descent grammar (rationals, one parameter symbol,
``+ - * / ^`` and parentheses) straight into ``QQ[param]``; no text is ever evaluated.
"""
from __future__ import annotations

import tomllib
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from sage.all__sagemath_modules import QQ, PolynomialRing

from .expression import DefinitionError, parse_expression

#: Keys of a claim that carry what the paper states or the transcriber's judgement of it (origin,
#: erratum source and severity); the prover never sees them.
PUBLISHED_KEYS = frozenset({"published", "printed", "statement", "note", "location", "origin", "source",
                            "severity"})


@dataclass(frozen=True)
class Rule:
    """One refinement rule ``P^{j+1}_{a i + residue} = sum_l coeff[l] P^j_{i+l}``."""

    residue: int
    coefficients: dict[int, Any]  # offset l -> element of QQ[param]


@dataclass(frozen=True)
class SchemeDefinition:
    key: str
    name: str
    arity: int
    parameter: str
    rules: tuple[Rule, ...]
    #: a scheme given by its symbol (``symbol = "..."``): the parameter names and the mask
    #: ``{n: coefficient}`` over ``QQ[parameters]``; ``rules`` is then empty
    parameters: tuple[str, ...] = ()
    symbol_mask: dict[int, Any] | None = None
    #: a family ``factor * z^(shift*index) * base(z)^index`` in a symbolic integer ``index``
    #: (Sun and Qi's ``2 z^(-j/2) ((1+z)/2)^j``): ``{"index", "shift", "factor", "base"}``
    family: dict[str, Any] | None = None


@dataclass(frozen=True)
class Question:
    """What a claim asks: its id, its kind, its scheme and kind-specific options (e.g. a level)."""

    id: str
    kind: str
    scheme: str
    options: dict[str, Any]


@dataclass(frozen=True)
class Definitions:
    paper: str
    schemes: dict[str, SchemeDefinition]
    questions: tuple[Question, ...]




def parse_coefficient(text: str, ring: Any, where: str) -> Any:
    """A rational polynomial expression in the ring's variable, e.g. ``1/2 + theta``."""
    return parse_expression(text, ring, where)


def parse_rational(text: str, field: Any, where: str) -> Any:
    """An expression in a fraction field over QQ whose generators are the allowed names (negative
    exponents allowed); used for symbols ``a(z)`` given directly."""
    return parse_expression(text, field, where)


def laurent_mask(text: str, parameters: tuple[str, ...], where: str) -> tuple[Any, dict[int, Any]]:
    """A symbol written as a Laurent polynomial in ``z`` over ``QQ[parameters]``:
    returns the coefficient ring and the mask ``{n: a_n}`` (non-zero entries)."""
    ring = PolynomialRing(QQ, list(parameters) or ["t"])
    big = PolynomialRing(QQ, len(parameters) + 1, list(parameters) + ["z"])
    value = parse_rational(text, big.fraction_field(), where)
    numerator, denominator = value.numerator(), value.denominator()
    z = big.gens()[-1]
    if denominator.is_constant():
        shift, constant = 0, QQ(denominator.constant_coefficient())
    else:
        monomials = denominator.monomials()
        if len(monomials) != 1 or any(monomials[0].degree(g) for g in big.gens()[:-1]):
            raise DefinitionError(f"{where}: {text!r} is not a Laurent polynomial in z over "
                                  f"QQ[{', '.join(parameters)}]")
        shift, constant = monomials[0].degree(z), QQ(denominator.monomial_coefficient(monomials[0]))
    mask: dict[int, Any] = {}
    zring = PolynomialRing(ring, "z")
    as_z = zring(0)
    for exponents, c in numerator.dict().items():
        exponents = [int(e) for e in exponents]
        term = ring(QQ(c) / constant)
        for g, e in zip(ring.gens() if parameters else [], exponents[:-1]):
            term *= g ** e
        as_z += term * zring.gen() ** exponents[-1]
    for e, c in enumerate(as_z.list()):
        if c != 0:
            mask[e - shift] = ring(c)
    return ring, mask


def _symbol_scheme(path: Path, key: str, entry: dict[str, Any]) -> SchemeDefinition:
    where = f"{path}: schemes.{key}"
    try:
        arity = int(entry.get("arity", 2))
        raw = entry.get("parameters", [entry["parameter"]] if "parameter" in entry else [])
        parameters = tuple(str(p) for p in raw)
    except (TypeError, ValueError) as error:
        raise DefinitionError(f"{where}: malformed field ({error})") from None
    if arity < 2:
        raise DefinitionError(f"{where}: arity must be at least 2")
    if "z" in parameters or len(set(parameters)) != len(parameters):
        raise DefinitionError(f"{where}: parameters must be distinct and not 'z'")
    name = str(entry.get("name", key))
    if "family" in entry:
        family = entry["family"]
        try:
            index = str(family["index"])
            names = list(parameters) + ["z"]
            field = PolynomialRing(QQ, len(names), names).fraction_field()
            data = {"index": index,
                    "shift": QQ(parse_rational(str(family["shift"]), field, f"{where}.family.shift")),
                    "factor": QQ(parse_rational(str(family["factor"]), field, f"{where}.family.factor")),
                    "base": laurent_mask(str(family["base"]), parameters, f"{where}.family.base")[1]}
        except (KeyError, TypeError) as error:
            raise DefinitionError(f"{where}: family needs index, shift, factor, base ({error})") from None
        if index in parameters:
            raise DefinitionError(f"{where}: the family index {index!r} is also a parameter")
        return SchemeDefinition(key, name, arity, index, (), (index,) + parameters, None, data)
    _, mask = laurent_mask(str(entry["symbol"]), parameters, f"{where}.symbol")
    if not mask:
        raise DefinitionError(f"{where}: the symbol is zero")
    return SchemeDefinition(key, name, arity, parameters[0] if parameters else "t", (), parameters, mask)


def scheme_definition(path: Path, key: str, entry: dict[str, Any]) -> SchemeDefinition:
    """One ``[schemes.<key>]`` entry: refinement rules, a symbol or a family."""
    where = f"{path}: schemes.{key}"
    if "symbol" in entry or "family" in entry:
        return _symbol_scheme(path, key, entry)
    try:
        arity = int(entry["arity"])
        parameter = str(entry.get("parameter", "t"))
        raw_rules = entry["rules"]
    except (KeyError, TypeError, ValueError) as error:
        raise DefinitionError(f"{where}: missing or malformed field ({error})") from None
    if arity < 2:
        raise DefinitionError(f"{where}: arity must be at least 2")
    ring = PolynomialRing(QQ, parameter)
    rules = []
    for index, rule in enumerate(raw_rules):
        rule_where = f"{where}.rules[{index}]"
        try:
            residue = int(rule["residue"])
            terms = {int(offset): parse_coefficient(str(c), ring, f"{rule_where}.offsets[{offset}]")
                     for offset, c in rule["offsets"].items()}
        except (KeyError, TypeError, ValueError, AttributeError) as error:
            if isinstance(error, DefinitionError):
                raise
            raise DefinitionError(f"{rule_where}: malformed rule ({error})") from None
        rules.append(Rule(residue, terms))
    residues = sorted(rule.residue % arity for rule in rules)
    if residues != list(range(arity)):
        raise DefinitionError(f"{where}: the rules must give each residue class mod {arity} exactly "
                              f"once; they give {residues}")
    return SchemeDefinition(key, str(entry.get("name", key)), arity, parameter, tuple(rules))


def load_definitions(path: Path) -> Definitions:
    """Read a transcription's definitions; every published value is dropped here."""
    try:
        data = tomllib.loads(path.read_text(encoding="utf-8"))
    except (OSError, tomllib.TOMLDecodeError) as error:
        raise DefinitionError(f"{path}: {error}") from None
    paper = str(data.get("paper", {}).get("id", path.stem))
    schemes = {}
    for key, entry in sorted(data.get("schemes", {}).items()):
        definition = entry.get("corrected", entry)  # a printed rule set with an erratum has a fix
        schemes[key] = scheme_definition(path, key, {**entry, **definition})
    questions = []
    for index, claim in enumerate(data.get("claims", [])):
        options = {k: v for k, v in claim.items() if k not in PUBLISHED_KEYS}
        try:
            qid, kind = str(options.pop("id")), str(options.pop("kind"))
            scheme = str(options.pop("scheme", ""))
        except KeyError as error:
            raise DefinitionError(f"{path}: claims[{index}]: missing field {error}") from None
        if scheme and scheme not in schemes:
            raise DefinitionError(f"{path}: claim {qid}: unknown scheme {scheme!r}")
        questions.append(Question(qid, kind, scheme, options))
    return Definitions(paper, schemes, tuple(questions))
