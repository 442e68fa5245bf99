"""How a claim's published and derived values are shown: as mathematics, labelled by kind.

The checker gives a derived value in the structured form of ``subdivcheck.values`` (lists,
rationals, sets with exact ends, polynomials as coefficient lists, matrices, equations,
expressions with their LaTeX; checks/FORMAT.md, "Structured values") or as its own words; it is
typeset here from that structure, never by parsing text. A published value is its structured
form ``published_value`` where the checker compared exact values, else the transcription's text
read by the grammar's one parser (``subdivcheck.expr``), else the checker's LaTeX of it. A list
is labelled by what the kind's list means (``[k, a^-k, d_k]`` becomes ``k = 3, a^{-k} = 1/8,
d_3(z) = ...``). Whatever does not have the expected shape is shown as the checker wrote it.
"""
from __future__ import annotations

import re

from typing import Any, Callable

from fractions import Fraction

from . import report_certs as C
from . import report_exact as E
from . import report_tex as T

Items = list  # a list whose leaves are math strings (no $), nested as the value's lists


def structured_tex(value: Any, var: str = "x") -> str:
    """A structured value (``subdivcheck.values``) as math (no $); ``var`` names the parameter
    of a set's ends."""
    if isinstance(value, bool):
        return r"\text{%s}" % ("true" if value else "false")
    if isinstance(value, int):
        return str(value)
    if isinstance(value, str):  # the checker's words: text that may break across lines
        return r"\)" + T.text(value) + r"\("
    if isinstance(value, list):
        return "[" + r",\ ".join(structured_tex(v, var) for v in value) + "]"
    if "rational" in value:
        return T.frac(Fraction(value["rational"]))
    if "set" in value:
        return E.union_tex([E.Span(E.truth_end(i["lo"], var), E.truth_end(i["hi"], var))
                            for i in value["set"]])
    if "polynomial" in value:
        p = value["polynomial"]
        return T.polynomial_tex([Fraction(c) for c in p["coeffs"]],
                                T.name_tex(p["var"]) or T.text(p["var"]))
    if "matrix" in value:
        return (r"\begin{pmatrix}" + r" \\ ".join(" & ".join(structured_tex(e, var) for e in row)
                                                  for row in value["matrix"]) + r"\end{pmatrix}")
    if "equation" in value:
        lhs, rhs = value["equation"]
        return f"{structured_tex(lhs, var)} = {structured_tex(rhs, var)}"
    return str(value["tex"])


def leaves(value: Any, var: str = "x") -> Items | str:
    """A structured value as nested lists of math strings (its lists kept as lists)."""
    return [leaves(v, var) for v in value] if isinstance(value, list) else structured_tex(value, var)


def flat(item: Items | str) -> str:
    return item if isinstance(item, str) else "[" + r",\ ".join(flat(i) for i in item) + "]"


def braces(items: list[str]) -> str:
    return r"\{" + ", ".join(items) + r"\}"


def eigenvalue_lists(items: Items, cert: dict | None) -> str | None:
    if not all(isinstance(lst, list) for lst in items):
        return None
    return r";\quad ".join(braces([flat(x) for x in lst]) for lst in items)


def factorization(items: list[str], cert: dict | None) -> str | None:
    if len(items) == 1:
        return f"k = {items[0]}"
    if len(items) == 3:
        return rf"k = {items[0]},\ a^{{-k}} = {items[1]},\ d_{{{items[0]}}}(z) = {items[2]}"
    return None


def special_level(items: list[str], cert: dict | None) -> str | None:
    if len(items) != 2:
        return None
    name = C.param_tex(str((cert or {}).get("parameter") or "t"))
    return rf"\text{{level }} {items[1]} \text{{ at }} {name} = {items[0]}"


def scaled_sequence(items: Items, cert: dict | None) -> str | None:
    """``[p, [s_0, ...]]`` (a construction's sequence with its prefactor) as ``p {s_0, ...}``."""
    if len(items) != 2 or not isinstance(items[1], list) or not isinstance(items[0], str):
        return None
    return ("" if items[0].strip() == "1" else items[0] + r"\,") + braces(
        [flat(x) for x in items[1]])


TRUTH = {r"\text{true}": True, r"\text{false}": False}


def truth_item(item: Items | str) -> bool | None:
    return TRUTH.get(item.lower()) if isinstance(item, str) else None


def windows(items: Items, cert: dict | None) -> str | None:
    """``[[N, N-1], True]`` (the orders of the windows at the mark points, whether they are
    invariant neighbourhoods) in words."""
    if len(items) != 2 or not isinstance(items[0], list) or truth_item(items[1]) is None:
        return None
    orders = [flat(x) for x in items[0]]
    return (r"\text{order%s } %s:\ \text{%sinvariant}" % ("s" if len(orders) > 1 else "",
            ", ".join(orders), "" if truth_item(items[1]) else "not "))


def difference_spectrum(items: Items, cert: dict | None) -> str | None:
    """``[N - k - 1, (N - k - 2,) True]`` (the orders of the local matrices of d_k, whether the
    spectrum of the scheme's local matrix is {1, ..., a^-k} and a^-k times theirs) in words."""
    if len(items) < 2 or truth_item(items[-1]) is None:
        return None
    return (r"\text{order%s } %s;\ \text{spectra related: %s}" % (
        "s" if len(items) > 2 else "", ", ".join(flat(x) for x in items[:-1]),
        "yes" if truth_item(items[-1]) else "no"))


def endpoint(items: Items, cert: dict | None) -> str | None:
    """``[p, n]`` (a polynomial whose root is a criterion's endpoint, its number of positive
    real roots) in words."""
    if len(items) != 2 or not all(isinstance(x, str) for x in items):
        return None
    return rf"{items[0]} = 0:\ \text{{{items[1]} positive real root{'s' * (items[1] != '1')}}}"


def system(items: Items, cert: dict | None) -> str | None:
    """A list of equations or values (a system of Sun and Qi's proofs, a base symbol's
    conditions) without brackets, one item after another."""
    return r",\quad ".join(flat(x) for x in items)


def rules(items: Items, cert: dict | None) -> str | None:
    """``[r_0, ..., r_(a-1)]`` (the residues mod a of the rules' left-hand sides) as the
    left-hand sides ``P_(ai + r)``."""
    if not all(isinstance(x, str) and x.isdigit() for x in items):
        return None
    a = len(items)
    return r"\text{left-hand sides }" + r",\ ".join(
        rf"P_{{{a}i{'' if x == '0' else '+' + x}}}" for x in items)


LABELS: dict[str, Callable[[Items, dict | None], str | None]] = {
    "rules": rules,
    "construction": scaled_sequence,
    "criterion_endpoint": endpoint,
    "proof": system,
    "base_symbol": system,
    "pseudo_spline": lambda items, cert: rf"l = {items[0]},\ \text{{type {items[1]}}}" if len(items) == 2
    and all(isinstance(x, str) and x.isdigit() for x in items) else system(items, cert),  # [l, type]
    "mask": lambda items, cert: braces([flat(x) for x in items]),
    "width": lambda items, cert: rf"w = {items[0]},\ a = {items[1]}" if len(items) == 2
    else None,
    "local_order": lambda items, cert: f"N = {items[0]}" if len(items) == 1
    else rf"N = {items[0]},\ N - 1 = {items[1]}" if len(items) == 2 else None,
    "local_matrix": lambda items, cert: r"\quad ".join(flat(x) for x in items),
    "eigenvalues": eigenvalue_lists,
    "special_eigenvalues": eigenvalue_lists,
    "factorization": factorization,
    "special_criterion": special_level,
    "windows": windows,
    "difference_spectrum": difference_spectrum,
}


def row_slices_tex(claim: dict[str, Any]) -> str | None:
    """A row's exact sets (the verdicts' ``slice_truths``), one line per axis slice and level, in the
    words of every continuity claim (``report_exact.sets_text``), after the slice's fixed values."""
    lines = []
    try:
        for piece in claim.get("slice_truths") or []:
            for i, truth in enumerate(piece["levels"]):
                head = T.text(str(piece["slice"])) + ": " if i == 0 and piece["slice"] != "the row" else ""
                lines.append(head + E.sets_text(E.from_truth(truth)))
    except (KeyError, TypeError, ValueError, IndexError) as e:
        raise ValueError(f"claim {claim['id']}: field 'slice_truths': {e}") from None
    return r"\newline ".join(lines) or None


def matrix_anchor(claim_id: str, mark: str) -> str:
    return "matrix." + claim_id.encode().hex() + "." + mark.encode().hex()


def labelled(items: Items, kind: str, cert: dict | None) -> str:
    """A list labelled by what the kind's list means (LABELS), else as a list."""
    label = LABELS.get(kind)
    if label is not None:
        try:
            typeset = label(items, cert)
        except (IndexError, KeyError):
            typeset = None
        if typeset is not None:
            return typeset
    return flat(items)


def romani_words(factor: str, in_error: Any) -> str:
    """Remark 1's pair (the factor Romani's d_k lacks, whether that is an error) in words."""
    return (rf"Romani's $d_k$ lacks ${factor}$ in each factor; "
            + ("in error" if in_error is True else "not in error on the invariant window of his $d_k$"))


def shown(claim: dict[str, Any], which: str, cert: dict | None) -> str:
    """The published or derived value of a claim as text-mode LaTeX."""
    tex, plain, kind = claim.get(f"{which}_tex"), claim.get(which), claim["kind"]
    if kind == "romani" and isinstance(plain, list) and len(plain) == 2:
        return romani_words(structured_tex(plain[0]), plain[1])  # (missing factor, in error)
    romani = re.fullmatch(r"\[(.+), (True|False)\]", plain or "") if kind == "romani" else None
    if romani:  # the transcription's pair, as the checker normalised it
        factor = T.grammar_tex(romani.group(1), sets=False) or T.text(romani.group(1))
        return romani_words(factor, romani.group(2) == "True")
    if kind == "lemma" and isinstance(plain, list) and len(plain) == 2:  # (the lemma's test, refinement)
        return f"degree {plain[0]} by the lemma's test, {plain[1]} by direct refinement"
    if kind == "local_matrix" and cert and cert.get("matrices"):  # in the appendix, linked
        return ", ".join(rf"\hyperlink{{{matrix_anchor(claim['id'], m['mark'])}}}{{the "
                         rf"{len(m['matrix']['entries'])}$\times${len(m['matrix']['entries'])} "
                         rf"matrix at the {T.text(str(m['mark']))}}}"
                         for m in cert["matrices"]) + r" (Appendix~\ref{sec:matrices})"
    if which == "derived" and kind == "continuity" and claim.get("truth"):  # undecided named
        return E.sets_text(E.exact_sets(claim))
    if which == "derived" and kind == "row_continuity":
        typeset = row_slices_tex(claim)
        if typeset:
            return typeset
    if which == "published" and claim.get("published_text"):  # as transcribed, not re-normalised
        typeset = T.grammar_tex(claim["published_text"], False)
        if typeset is not None:
            return T.math(typeset)
    value = claim.get("published_value") if which == "published" else plain
    if value is not None and not isinstance(value, str):  # a structured value (values.py)
        var = str((cert or {}).get("parameter") or "x")
        items = leaves(value, var)
        if not isinstance(items, list) and kind == "proof" and (cert or {}).get("case") == "moments":
            items = rf"S^{{({int(cert['degree'])})}}(1) = {items}"  # a derivative of S at 1
        return T.math(labelled(items, kind, cert) if isinstance(items, list) else items)
    sets = kind in ("criterion", "continuity", "row_continuity")
    if sets and plain and (which == "published" or not tex):
        typeset = T.grammar_tex(plain)
        if typeset is not None:
            return T.math(typeset)
    if tex:
        return T.math(tex)
    if plain:
        typeset = T.grammar_tex(plain, sets)
        if typeset is not None and kind in LABELS and typeset.startswith("[") \
                and typeset.endswith("]"):
            typeset = typeset[1:-1].replace(r",\ ", r",\quad ")  # a system, as derived ones
        return T.math(typeset) if typeset is not None else T.text(plain)
    return "---"


def printed_tex(claim: dict[str, Any], cert: dict | None) -> str:
    """The paper's text typeset; where its LaTeX does not pass the structural check, the value
    as transcribed (never raw markup)."""
    if claim["printed"]:
        typeset = T.printed(claim["printed"])
        if typeset != T.literal(claim["printed"]):
            return typeset
    return shown(claim, "published", cert) + (r" \emph{(as transcribed: the printed LaTeX "
                                              r"could not be typeset)}" if claim["printed"] else "")
