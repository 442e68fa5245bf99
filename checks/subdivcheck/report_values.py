"""How a claim's published and derived values are shown: as mathematics, labelled by kind.

The checker gives each value as a canonical string and, mostly, as LaTeX (lists joined by
``,\\allowbreak``). Here a list is read back into its items and labelled by what the kind's list
means (``[k, a^-k, d_k]`` becomes ``k = 3, a^{-k} = 1/8, d_3(z) = ...``); a set of a
``criterion`` claim is typeset from its certificate (exact endpoints as fractions, radicals or
"the root of p in [lo, hi]"); a published set without LaTeX is typeset from the transcription
grammar. Whatever does not have the expected shape is shown as the checker wrote it.
"""
from __future__ import annotations

import re

from typing import Any, Callable

from . import report_certs as C
from . import report_exact as E
from . import report_tex as T

SEPARATOR = r",\allowbreak "


def split_list(tex: str) -> list[str] | None:
    """The items of a checker list ``[a,\\allowbreak b]``, or None if ``tex`` is not one."""
    tex = tex.strip()
    if not (tex.startswith("[") and tex.endswith("]")):
        return None
    body, items, depth, start, i = tex[1:-1], [], 0, 0, 0
    while i < len(body):
        if depth == 0 and body.startswith(SEPARATOR, i):
            items.append(body[start:i])
            i = start = i + len(SEPARATOR)
            continue
        if body[i] == "\\" and i + 1 < len(body) and not body[i + 1].isalpha():
            i += 2  # \{ \} \, ...
            continue
        depth += (body[i] in "{[") - (body[i] in "}]")
        i += 1
    items.append(body[start:])
    return [s.strip() for s in items] if depth == 0 else None


def braces(items: list[str]) -> str:
    return r"\{" + ", ".join(items) + r"\}"


def eigenvalue_lists(items: list[str], cert: dict | None) -> str | None:
    lists = [split_list(it) for it in items]
    if any(lst is None for lst in lists):
        return None
    return r";\quad ".join(braces(lst) for lst in lists)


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


def scaled_sequence(items: list[str], cert: dict | None) -> str | None:
    """``[p, [s_0, ...]]`` (a construction's sequence with its prefactor) as ``p {s_0, ...}``."""
    inner = split_list(items[1]) if len(items) == 2 else None
    if inner is None:
        return None
    return ("" if items[0].strip() == "1" else items[0] + r"\,") + braces(inner)


def windows(items: list[str], cert: dict | None) -> str | None:
    """``[[N, N-1], True]`` (the orders of the windows at the mark points, whether they are
    invariant neighbourhoods) in words."""
    orders = split_list(items[0]) if len(items) == 2 else None
    if orders is None or items[1] not in (r"\text{True}", r"\text{False}"):
        return None
    return (r"\text{order%s } %s:\ \text{%sinvariant}" % ("s" if len(orders) > 1 else "",
            ", ".join(orders), "" if items[1] == r"\text{True}" else "not "))


def difference_spectrum(items: list[str], cert: dict | None) -> str | None:
    """``[N - k - 1, (N - k - 2,) True]`` (the orders of the local matrices of d_k, whether the
    spectrum of the scheme's local matrix is {1, ..., a^-k} and a^-k times theirs) in words."""
    if len(items) < 2 or items[-1] not in (r"\text{True}", r"\text{False}"):
        return None
    return (r"\text{order%s } %s;\ \text{spectra related: %s}" % (
        "s" if len(items) > 2 else "", ", ".join(items[:-1]),
        "yes" if items[-1] == r"\text{True}" else "no"))


LABELS: dict[str, Callable[[list[str], dict | None], str | None]] = {
    "construction": scaled_sequence,
    "mask": lambda items, cert: braces(items),
    "width": lambda items, cert: rf"w = {items[0]},\ a = {items[1]}" if len(items) == 2
    else None,
    "local_order": lambda items, cert: f"N = {items[0]}" if len(items) == 1
    else rf"N = {items[0]},\ N - 1 = {items[1]}" if len(items) == 2 else None,
    "local_matrix": lambda items, cert: r"\quad ".join(items),
    "eigenvalues": eigenvalue_lists,
    "special_eigenvalues": eigenvalue_lists,
    "factorization": factorization,
    "special_criterion": special_level,
    "windows": windows,
    "difference_spectrum": difference_spectrum,
}


def row_slices_tex(cert: dict[str, Any]) -> str | None:
    """A row's convergence certificate (kinds/row_smoothness.py), one line per axis slice: the
    fixed values (``j`` of the family, the other free parameters 0) and what the slice certifies."""
    lines = []
    try:
        for entry in cert["slices"]:
            fixed = ([rf"j = {int(entry['j'])}"] if entry.get("j") is not None else []) + \
                [rf"{(T.name_tex(str(o)) or str(o))} = 0" for o in entry["fixed"]]
            results = [C.certified_tex({**level, "kind": "continuity"}) for level in [entry] + entry.get("classes", [])]
            if any(r is None for r in results):
                return None
            lines.append(T.math((r",\ ".join(fixed) + r":\ " if fixed else "") + results[0]))
            lines += [T.math(r) for r in results[1:]]
    except (KeyError, TypeError, ValueError, IndexError, ZeroDivisionError):
        return None
    return r"\newline ".join(lines) or None


def matrix_anchor(claim_id: str, mark: str) -> str:
    return "matrix." + claim_id.encode().hex() + "." + mark.encode().hex()


def shown(claim: dict[str, Any], which: str, cert: dict | None) -> str:
    """The published or derived value of a claim as text-mode LaTeX."""
    tex, plain, kind = claim.get(f"{which}_tex"), claim.get(which), claim["kind"]
    romani = re.fullmatch(r"\[(.+), (True|False)\]", plain or "") if kind == "romani" else None
    if romani:  # the checker's pair (missing factor, in error) of Remark 1, in words
        factor = T.grammar_tex(romani.group(1), sets=False) or T.text(romani.group(1))
        return (rf"Romani's $d_k$ lacks ${factor}$ in each factor; "
                + ("in error" if romani.group(2) == "True" else
                   "not in error on the invariant window of his $d_k$"))
    degrees = re.fullmatch(r"test (\d+), refinement (\d+)", plain or "") if kind == "lemma" else None
    if degrees:  # the checker's pair of reproduction degrees (the lemma's test, refinement)
        return (f"degree {degrees.group(1)} by the lemma's test, {degrees.group(2)} by direct "
                "refinement")
    if kind == "local_matrix" and cert and cert.get("matrices"):  # in the appendix, linked
        return ", ".join(rf"\hyperlink{{{matrix_anchor(claim['id'], m['mark'])}}}{{the "
                         rf"{len(m['matrix']['entries'])}$\times${len(m['matrix']['entries'])} "
                         rf"matrix at the {T.text(str(m['mark']))}}}"
                         for m in cert["matrices"]) + r" (Appendix~\ref{sec:matrices})"
    if kind == "criterion" and which == "derived" and cert and cert.get("kind") == "criterion":
        try:
            return T.math(C.set_tex(C.criterion_set(cert)))
        except (KeyError, TypeError, ValueError, IndexError):
            pass
    if which == "derived" and kind == "continuity" and claim.get("truth"):  # undecided named
        return E.sets_text(E.exact_sets(claim, cert))
    if which == "derived" and not tex and cert and cert.get("kind") == "continuity":
        try:
            typeset = C.certified_tex(cert)
        except (KeyError, TypeError, ValueError, IndexError, ZeroDivisionError):
            typeset = None
        if typeset:
            return T.math(typeset)
    if which == "derived" and cert and cert.get("kind") == "row_continuity":
        typeset = row_slices_tex(cert)
        if typeset:
            return typeset
    sets = kind in ("criterion", "continuity", "row_continuity")
    if sets and plain and (which == "published" or not tex):
        typeset = T.grammar_tex(plain)
        if typeset is not None:
            return T.math(typeset)
    if tex:
        items = split_list(tex)
        label = LABELS.get(kind)
        if items is not None and label is not None:
            try:
                typeset = label(items, cert)
            except (IndexError, KeyError):
                typeset = None
            if typeset is not None:
                return T.math(typeset)
        return T.math(tex)
    if plain:
        typeset = T.grammar_tex(plain, sets)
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
