"""The front of the report: key findings, the one corrections table, the exact sets, the counts
by origin, and the worked certificate of the appendix.

Reads, when the verdicts have them, the fields ``origin`` (printed, implied, cited,
reconstructed, example), ``source`` (author, text) and ``severity`` (result, misprint, artefact)
of an erratum, ``transcriber_note`` and ``truth`` (exact smoothness sets); without them it falls
back: no origin -> counted as "not recorded", no severity -> "unclassified" (sorted last), no
truth -> the exact sets derived from the continuity certificate (report_exact.exact_sets).
"""
from __future__ import annotations

import hashlib
import re
from fractions import Fraction
from pathlib import Path
from typing import Any

from . import report_certs as C
from . import report_exact as E
from . import report_tex as T
from .report_tables import anchor, natural, place
from .report_tex import location_head
from .report_values import matrix_anchor, printed_tex, shown, structured_tex

SEVERITIES = ("result", "misprint", "artefact", "unclassified")
SEVERITY_TEXT = {"result": "changes a result", "misprint": "misprint", "artefact":
                 "artefact of the text", "unclassified": "not classified"}
SOURCE_TEXT = {"author": "author", "text": "source text (check against the printed paper)",
               "implied": "author (implied, not printed)"}
ORIGINS = ("printed", "implied", "cited", "reconstructed", "example")
SET_KINDS = ("continuity",)
# Without severities in the verdicts, the errata of these kinds (a parameter set, the criterion,
# a spectrum) are the key findings among the errata.
RESULT_KINDS = ("criterion", "step4", "special_eigenvalues")
# The kinds of the central statements: the two directions of Theorems 1 and 2, Step 4's
# sufficiency, Section 1.2's "exactly the maximal range", Remark 1.
CENTRAL_KINDS = ("sufficiency", "necessity", "romani")
WORKED = "huang2006:thm3.2"  # the worked certificate of the appendix, when the verdicts have it
RECHECK = "PYTHONPATH=checks .venv/bin/python -m subdivcheck.verdicts --only"


def link(claim: dict[str, Any], text: str) -> str:
    return rf"\hyperlink{{{anchor(claim['id'])}}}{{{text}}}"


def severity(claim: dict[str, Any]) -> str:
    """A refutation always changes a result; an erratum says its severity, or is unclassified."""
    if claim["verdict"] == "refuted":
        return "result"
    s = claim.get("severity")
    return s if s in SEVERITIES else "unclassified"


def source(claim: dict[str, Any]) -> str:
    """The source of a refutation (the erratum's is recorded): a refuted printed statement is
    the author's own; another is named by its origin (implied: the paper relies on it)."""
    origin = claim.get("origin", "printed")
    if claim["verdict"] != "refuted":
        return ""
    return "author" if origin == "printed" else origin


def first_sentence(s: str) -> str:
    """Up to the first full stop that ends a sentence (not one of "w.r.t.", "e.g.")."""
    s = " ".join(s.split())
    m = re.search(r"(?<!w\.r\.t)(?<!e\.g)(?<!i\.e)\.\s+(?=[A-Z])", s)
    return s[:m.start() + 1] if m else s


def conclusion(note: str | None) -> str:
    """The checker's conclusion: the note's first clause (to the first "; " or sentence end),
    without the detail after a colon when that clause is long."""
    clause = re.split(r";\s|\.\s+(?=[A-Z])", " ".join((note or "").split()), maxsplit=1)[0]
    return clause.split(": ")[0] if len(clause) > 100 else clause


# ------------------------------------------------------------------ key findings

def grouped(claims: list[dict[str, Any]]) -> str:
    """Links to several claims by their locations, with their number; a first part common to
    all locations is said once ("Section 4: Table 1, row 2; Table 1, row 3 (2 claims)"), and a place
    several claims share is linked once."""
    heads = [location_head(c) for c in claims]
    first = {h.split(", ", 1)[0] for h in heads}
    common = len(claims) > 1 and len(first) == 1 and all(", " in h for h in heads)
    distinct = {h: c for c, h in reversed(list(zip(claims, heads)))}  # one link per place, the first claim
    links = [link(c, T.text(h.split(", ", 1)[1] if common else h)) for h, c in
             sorted(distinct.items(), key=lambda hc: heads.index(hc[0]))]
    return ((T.text(first.pop()) + ": " + "; ".join(links)) if common else ", ".join(links)) \
        + f" ({len(claims)} claim{'s' if len(claims) > 1 else ''})"


def reason(claim: dict[str, Any]) -> str:
    """Why a claim without an exact set has its verdict: the certified counterexample of a
    refutation, else the checker's conclusion (an open claim: what could not be decided)."""
    if claim.get("counterexample"):
        return "Counterexample: " + T.text(T.scheme_words(str(claim["counterexample"]))) + "."
    said = conclusion(claim["note"])
    return T.text(said + ("" if said.endswith(".") else "."))


def claim_lines(claims: list[dict[str, Any]], certs: dict[str, dict]) -> list[str]:
    """The refuted statements (with their exact true sets, or their counterexample), the open
    statements with exact sets (what is known, and the undecided sliver), the central statements (Theorems 1 and 2 both ways, Step 4, Remark 1: kinds sufficiency,
    necessity and romani) with their verdicts and reasons, the other statements of
    equivalence ("iff"), and the errata that change a result;
    refuted (or open) claims of one kind and section without exact sets form one line."""
    lines, groups = [], {}
    order = sorted(claims, key=lambda c: (not (c["verdict"] in ("refuted", "open") and "truth" in c),
                                          c["verdict"] == "open",
                                          c["kind"] not in CENTRAL_KINDS, c["kind"] == "romani",
                                          not place(c["id"]).startswith("thm")))
    for c in order:
        sets = E.exact_sets(c) if c["verdict"] in ("refuted", "open") else None
        head = rf"\verdict{{{c['verdict']}}} {link(c, T.text(location_head(c)))}: "
        if sets is not None and c["verdict"] == "open":  # what is left undecided, and where
            lines.append(head + rf"{T.text(c['statement'])} Known: {E.sets_text(sets)}.")
        elif sets is not None:
            lines.append(head + rf"{T.text(c['statement'])} True: {E.sets_text(sets)}.")
        elif c["kind"] in CENTRAL_KINDS:
            lines.append(head + T.text(first_sentence(c["statement"])) + " " + reason(c))
        elif re.search(r"\biff\b|if and only if", c["statement"]):
            lines.append(head + T.text(re.sub(r"\s*\([^()]*\)\.?$", ".",  # a closing remark dropped
                                              first_sentence(c["statement"]))))
        elif c["verdict"] in ("refuted", "open"):
            groups.setdefault((c["verdict"], c["kind"], location_head(c).split(",")[0]), []).append(c)
    for (verdict, kind, head), members in groups.items():
        lines.append(rf"\verdict{{{verdict}}} {T.text(head)}: "
                     rf"{T.text(first_sentence(members[0]['statement']))} "
                     rf"{reason(members[0])} In {grouped(members)}."
                     + (" Their exact sets, one per axis slice of the free parameters, are in "
                        "their rows." if any(m.get("slice_truths") for m in members) else ""))
    for c in claims:
        if c["verdict"] == "erratum" and (severity(c) == "result" if any(
                "severity" in m for m in claims) else c["kind"] in RESULT_KINDS):
            lines.append(rf"\verdict{{erratum}} {link(c, T.text(location_head(c)))}: "
                         rf"printed {printed_tex(c, certs.get(c['id']))}, "
                         + (short_fix(c) or rf"exact {shown(c, 'derived', certs.get(c['id']))}") + ".")
    return lines


def origin_counts(data: dict[str, Any], pid: str) -> str:
    """"19 implied (7 confirmed, 12 refuted), ...": the claims that are not printed, by origin."""
    table = (data.get("summary_by_origin") or {}).get(pid)
    if table is None:
        table = {}
        for c in data["claims"]:
            if c["paper"] == pid and c.get("origin", "printed") != "printed":
                row = table.setdefault(c["origin"], {})
                row[c["verdict"]] = row.get(c["verdict"], 0) + 1
    parts = []
    for o in ORIGINS[1:]:
        row = {v: n for v, n in (table.get(o) or {}).items() if n}
        if row:
            parts.append(f"{sum(row.values())} {o} ("
                         + ", ".join(rf"{n} \verdict{{{v}}}" for v, n in row.items()) + ")")
    return ", ".join(parts)


def findings(data: dict[str, Any], certs: dict[str, dict]) -> list[tuple[str, list[str]]]:
    """Per paper, the key findings as lines of LaTeX: first the printed claims (claim_lines and
    a count of the other errata), then, apart, the claims the paper does not print (counts by
    origin, and their refutations)."""
    out = []
    for paper in data["papers"]:
        claims = [c for c in data["claims"] if c["paper"] == paper["id"]]
        printed = [c for c in claims if c.get("origin", "printed") == "printed"]
        lines = claim_lines(printed, certs)
        further = {v: sum(c["verdict"] == v and not any("{" + anchor(c["id"]) + "}" in ln for ln in lines)
                          for c in printed) for v in ("erratum", "supported")}  # not on a line above
        lines.append(rf"{further['erratum']} further printed value{'s are' if further['erratum'] != 1 else ' is'} "
                     r"corrected (\verdict{erratum}, Table~\ref{tab:corrections})"
                     + (rf"; {further['supported']} further general statement"
                        rf"{'s are' if further['supported'] != 1 else ' is'} \verdict{{supported}}"
                        if further["supported"] else "") + ".")
        others = [c for c in claims if c.get("origin", "printed") != "printed"]
        counted = origin_counts(data, paper["id"])
        if counted:
            lines.append(r"\emph{Not printed, counted apart:} " + counted + ".")
            lines += [r"\emph{(not printed)} " + ln for ln in claim_lines(
                [c for c in others if c["verdict"] == "refuted"], certs)]
        out.append((paper["id"], lines))
    return out


def findings_tex(data: dict[str, Any], certs: dict[str, dict]) -> str:
    names = {p["id"]: p for p in data["papers"]}
    out = []
    for pid, lines in findings(data, certs):
        out.append(rf"\paragraph{{\protect\hyperlink{{paper.{pid}}}{{{T.text(names[pid]['title_en'])}}}.}}")
        out.append(r"\begin{itemize}\setlength{\itemsep}{1pt}\small")
        out += [rf"\item {ln}" for ln in lines]
        out.append(r"\end{itemize}")
    return "\n".join(out) + "\n"


# ------------------------------------------------------------------ the corrections table

def correction(claim: dict[str, Any], cert: dict | None) -> str:
    """The corrected value: the exact sets, else the derived value; a generating function that is
    a constant multiple of the printed one says so first (``factor``, checks/FORMAT.md)."""
    sets = E.exact_sets(claim)
    if sets is not None:
        return E.sets_text(sets)
    factor = claim.get("factor")
    if factor is None or isinstance(factor, (str, list)):
        return shown(claim, "derived", cert)
    return short_fix(claim) or rf"${structured_tex(factor)}$ times the printed value: " + shown(claim, "derived", cert)


def short_fix(claim: dict[str, Any]) -> str | None:
    """The fix of a printed constant ``n/d`` (as written, ``printed_constant``) when the exact
    value is ``c = factor`` times the printed one: the denominator ``d -> d/c`` where that is an
    integer, else the numerator ``n -> c n``, else the constant ``n/d -> c n/d``."""
    factor, written = claim.get("factor"), claim.get("printed_constant")
    if not written or factor is None or isinstance(factor, (str, list)):
        return None
    c = Fraction(factor if isinstance(factor, int) else factor["rational"])
    n, d = written
    why = rf" (the exact value is ${structured_tex(factor)}$ times the printed one)"
    if (d / c).denominator == 1:
        return rf"denominator ${d} \to {d / c}$" + why
    if (n * c).denominator == 1:
        return rf"factor ${n} \to {n * c}$" + why
    return rf"constant $\frac{{{n}}}{{{d}}} \to {structured_tex({'rational': str(c * n / d)})}$" + why


def correction_groups(data: dict[str, Any]) -> list[list[dict[str, Any]]]:
    """Every erratum and refutation, by severity then paper and place; refutations of one kind
    without exact sets (one remark on several schemes, one column of several table rows) form
    one group."""
    rows = [c for c in data["claims"] if c["verdict"] in ("erratum", "refuted")]
    rows.sort(key=lambda c: (SEVERITIES.index(severity(c)), c["paper"], natural(place(c["id"]))))
    groups: list[list[dict[str, Any]]] = []
    by_key: dict[tuple[str, str], list[dict[str, Any]]] = {}
    for c in rows:
        if (c["verdict"] == "refuted" and "truth" not in c and c["kind"] not in SET_KINDS
                and c["kind"] not in CENTRAL_KINDS):
            key = (c["paper"], c["kind"])
            if key in by_key:
                by_key[key].append(c)
                continue
            by_key[key] = [c]
            groups.append(by_key[key])
        else:
            groups.append([c])
    return groups


def corrections_tex(data: dict[str, Any], certs: dict[str, dict]) -> str:
    """The corrections table: per erratum or group of refutations the location (linked to the
    claim's row), what the paper prints as printed, the correction, its source and severity."""
    groups = correction_groups(data)
    if not groups:
        return "No claim has the verdict \\verdict{erratum} or \\verdict{refuted}.\n"
    cols = "Location & As printed & Correction & Source & Severity \\\\ \\midrule"
    head = [r"\Needspace{16\baselineskip}",
            r"{\footnotesize\setlength{\tabcolsep}{3pt}\renewcommand{\arraystretch}{1.1}",
            r"\begin{longtable}{@{}P{2.4cm}P{4.8cm}P{5.5cm}P{1.6cm}P{1.4cm}@{}}",
            r"\caption{Corrections, most severe first. Each location links to the claim's row, "
            r"where the note gives the reasons.}\label{tab:corrections}\\",
            r"\toprule " + cols + r"\endfirsthead", r"\toprule " + cols + r"\endhead",
            r"\midrule\multicolumn{5}{r@{}}{\emph{continued}}\endfoot", r"\bottomrule\endlastfoot"]
    body, last = [], None
    for group in groups:
        c = group[0]
        sev, cert = severity(c), certs.get(c["id"])
        if sev != last:
            if last is not None:
                body.append(r"\midrule")
            body.append(rf"\multicolumn{{5}}{{@{{}}l}}{{\emph{{{SEVERITY_TEXT[sev].capitalize()}}}}}"
                        r" \\*")
            last = sev
        src = SOURCE_TEXT.get(c.get("source") or source(c), "---")
        who = "Huang" if c["paper"].startswith("huang") else "Sun \\& Qi"
        loc = f"{who}: " + link(c, T.text(location_head(c)))
        if len(group) > 1:
            printed = list(dict.fromkeys(printed_tex(m, certs.get(m["id"])) for m in group))
            fixed = reason(c) + " In " + grouped(group) + "."
            body.append(" & ".join([loc, "; ".join(printed),
                                    r"\verdict{refuted}: " + fixed, T.text(src), T.text(sev)])
                        + r" \\")
            continue
        if c["verdict"] == "refuted" and E.exact_sets(c) is None:
            fixed = reason(c)
        else:
            fixed = correction(c, cert)
        body.append(" & ".join([loc, printed_tex(c, cert), rf"\verdict{{{c['verdict']}}}: " + fixed,
                                T.text(src), T.text(sev)]) + r" \\")
    return "\n".join([*head, *body, r"\end{longtable}}", ""])


# ------------------------------------------------------------------ counts by origin

def origins_tex(data: dict[str, Any]) -> str:
    """Claims per origin and verdict (one row per origin present); a note if none is recorded."""
    rows: dict[str, dict[str, int]] = {}
    for c in data["claims"]:
        o = c.get("origin") if c.get("origin") in ORIGINS else "not recorded"
        rows.setdefault(o, {}).setdefault(c["verdict"], 0)
        rows[o][c["verdict"]] += 1
    if list(rows) == ["not recorded"]:
        return ("The verdicts file does not record the origin of the claims; all are counted "
                "together above.\n")
    verdicts = ("confirmed", "erratum", "refuted", "supported", "open")
    order = [o for o in (*ORIGINS, "not recorded") if o in rows]
    lines = [r"\begin{center}\small", r"\begin{tabular}{@{}l*{6}{r}@{}}", r"\toprule",
             "Origin & " + " & ".join(rf"\verdict{{{v}}}" for v in verdicts) + r" & total \\",
             r"\midrule"]
    for o in order:
        lines.append(T.text(o) + " & " + " & ".join(str(rows[o].get(v, 0)) for v in verdicts)
                     + f" & {sum(rows[o].values())}" + r" \\")
    return "\n".join([*lines, r"\bottomrule", r"\end{tabular}", r"\end{center}", ""])


# ------------------------------------------------------------------ the exact sets

def criterion_tex(claim: dict[str, Any], certs: dict[str, dict]) -> str:
    """The exact set where Huang's criterion holds, from the claim's ``.criterion`` twin."""
    cert = certs.get(claim["id"] + ".criterion")
    if not cert or cert.get("kind") != "criterion":
        return "---"
    spans = [E.Span(None if lo is None else E.brief_end(lo, lo is hi),
                    None if hi is None else E.brief_end(hi, lo is hi))
             for lo, hi in C.criterion_set(cert)]
    return "$" + E.union_tex(spans) + "$"


def exact_sets_tex(data: dict[str, Any], certs: dict[str, dict],
                   figures: frozenset[str] = frozenset()) -> str:
    """Per scheme family (a heading row pointing to its overview figure), one row per
    continuity claim: the printed range, Huang's criterion set, where the scheme is certified
    not to be C^k (exact ends, from ``truth``), where C^k is certified."""
    families: dict[tuple[str, str], list[str]] = {}
    for c in data["claims"]:
        sets = E.exact_sets(c)
        if sets is None:
            continue
        scheme = str((certs.get(c["id"]) or {}).get("scheme") or "")
        var = C.param_tex(sets.parameter)
        families.setdefault((c["paper"], scheme), []).append(" & ".join([
            link(c, T.text(location_head(c))) + rf" ($C^{{{sets.level}}}$)",
            shown(c, "published", certs.get(c["id"])), criterion_tex(c, certs),
            rf"${var} \in {E.union_tex(sets.fails)}$" if sets.fails else "---",
            (rf"${E.compact_tex(sets.holds)}$" if sets.holds else "---")
            + (rf"; undecided on ${E.compact_tex(sets.undecided, outward=True)}$"
               if sets.undecided else "")
            + ("; ends: " + E.ends_tex(certs.get(c["id"])) if E.ends_tex(certs.get(c["id"])) else ""),
            rf"\verdict{{{c['verdict']}}}"]) + r" \\")
    if not families:
        return ""
    rows = []
    for (paper, scheme), lines in families.items():
        label = f"fig:overview:{paper}:{scheme}"
        figure = rf", Figure~\ref{{{label}}}" if label in figures else ""
        words = T.scheme_words(scheme or paper)  # "the four-point ternary scheme"
        words = words[4:] if words.startswith("the ") else words.replace("_", " ") + " scheme"
        rows += [rf"\multicolumn{{6}}{{@{{}}l}}{{\emph{{{T.text(words)}}}{figure}}} \\*",
                 *lines, r"\addlinespace"]
    head = (r"\toprule Statement & Printed & Huang's criterion & Fails (exact) & Certified & "
            r"Verdict \\ \midrule")
    return "\n".join([
        r"{\footnotesize\setlength{\tabcolsep}{3pt}",
        r"\begin{longtable}{@{}P{2.0cm}P{2.3cm}P{2.3cm}P{3.6cm}P{4.1cm}l@{}}",
        r"\caption{Exact smoothness sets of the continuity statements, by scheme family: the "
        r"printed range, the exact set where Huang's criterion (Step 4) holds, where the scheme "
        r"is certified not to be $C^k$ (exact ends), and where $C^k$ is certified (ends rounded "
        r"inwards), with what lies between (undecided).}\label{tab:exactsets}\\",
        head + r"\endfirsthead", head + r"\endhead", r"\bottomrule\endlastfoot",
        *rows, r"\end{longtable}}", ""])


# ------------------------------------------------------------------ the worked certificate

def worked_tex(data: dict[str, Any], certs: dict[str, dict], proofs: Path) -> str:
    """The appendix's worked continuity certificate: what it holds (counted from the file),
    its sha256, and the command that re-checks its claim."""
    claim = next((c for c in data["claims"] if c["id"] == WORKED), None) or next(
        (c for c in data["claims"] if (certs.get(c["id"]) or {}).get("kind") == "continuity"),
        None)
    if claim is None or claim["id"] not in certs:
        return "No continuity certificate is named by the verdicts.\n"
    cert = certs[claim["id"]]
    path = proofs / claim["certificate"].removeprefix("proofs/")
    digest = hashlib.sha256(path.read_bytes()).hexdigest()
    sets = E.exact_sets(claim)
    refs = cert.get("refutations") or []
    pieces = cert.get("pieces") or []
    words = ", ".join("$T_{%s}$" % "".join(str(e) for e in r.get("word", [])) for r in refs)
    items = [
        (r"\texttt{mask}, \texttt{arity}, \texttt{parameter}",
         rf"the scheme's symbol over $\mathbb{{Q}}[{C.param_tex(cert['parameter'])}]$ "
         rf"(arity {cert['arity']}), so that the file can be read on its own"),
        (r"\texttt{level}, \texttt{divisible}, \texttt{difference}",
         rf"$k = {cert['level']}$; whether $\sigma_a^{{k+1}}$ divides the symbol, and the quotient "
         r"$q_k$ with its index range, which defines the transition matrices "
         r"$(T_e)_{ij} = q_{a i - j + e}$"),
        (r"\texttt{pieces}, \texttt{certified}",
         rf"{len(pieces)} parameter intervals with rational ends; on each, the integer vertices "
         r"of a symmetric polytope (the unit ball of a norm) and, for every Bernstein "
         r"coefficient $B$ of each $T_e$ on the interval and every vertex $v$, a basis of "
         r"vertices in which $Bv$ has coefficients of absolute sum at most $\gamma < 1$. Since "
         r"$T_e$ is a convex combination of its Bernstein coefficients, every $T_e$ maps the "
         r"ball into $\gamma$ times itself on the whole interval: the joint spectral radius is "
         r"at most $\gamma$ and the scheme is $C^k$ there. \texttt{certified} is the union of "
         r"the intervals"),
        (r"\texttt{refutations}",
         rf"{len(refs)} product(s) {words}: the characteristic polynomial of $T_w$ over "
         r"$\mathbb{Q}[\theta]$, its factors, the polynomials where an eigenvalue crosses the "
         r"unit circle (\texttt{crossings}), their real roots as minimal polynomial and "
         r"isolating interval (\texttt{candidates}) and, per cell between them, a rational "
         r"sample where $\rho(T_w) > 1$: not $C^k$ on the whole cell"),
        (r"\texttt{holder}", r"at a special value, a polytope and a scale giving bounds of the "
         r"H\"older exponent"),
    ]
    var = C.param_tex(sets.parameter) if sets else "t"
    example = cells_tex(refs[-1], str(cert.get("parameter") or "t")) if refs else ""
    result = (rf"Together: not $C^{{{sets.level}}}$ for ${var} \in {E.union_tex(sets.fails)}$, "
              rf"$C^{{{sets.level}}}$ on ${E.compact_tex(sets.holds)}$." if sets else "")
    return "\n".join([
        rf"The certificate of {link(claim, T.code(claim['id']))} "
        rf"({T.text(location_head(claim))}: {T.text(claim['statement'])}) is the file",
        r"\begin{quote}\small", T.code(claim["certificate"]) + r"\\",
        rf"sha256 {{\footnotesize{T.code(digest)}}}", r"\end{quote}",
        r"in the repository's \texttt{proofs/} folder, next to every other certificate (the "
        r"manifest hash of the folder is in Appendix~\ref{sec:reproducibility}). It holds:",
        r"\begin{description}\small\setlength{\itemsep}{1pt}",
        *(rf"\item[{k}] {v}" for k, v in items), r"\end{description}",
        result, example,
        r"The checker does not search again. It rebuilds $q_k$ from the transcribed refinement "
        r"rules and compares it, and the index range, with \texttt{difference}. For every piece "
        r"it forms the Bernstein coefficients of each $T_e$ exactly, checks that the vertices "
        r"span, inverts each named basis, computes every absolute sum, requires each below 1 "
        r"and the largest equal to $\gamma$, and requires the union of the pieces to be "
        r"\texttt{certified}. For every refutation it recomputes the characteristic "
        r"polynomial of $T_w$ at more rational parameters than its degree, multiplies the "
        r"factors back out, recomputes each factor's values at $\pm 1$ and its resultant with "
        r"the circle, checks that the candidates are exactly the real roots of these crossing "
        r"polynomials (isolating intervals, Sturm counts), and decides each cell at its "
        r"rational sample by the Schur--Cohn test. The command",
        r"\begin{quote}\small", T.code(f"{RECHECK} {claim['id']}"), r"\end{quote}",
        r"re-checks one claim and prints its verdict.", ""])


def cells_tex(refutation: dict[str, Any], name: str) -> str:
    """The cells of one refutation: between consecutive candidates, the rational sample, the
    decision and the number of eigenvalues of T_w outside the unit circle there."""
    var = C.param_tex(name)
    ends = [E.candidate_end(c, name, False) for c in refutation.get("candidates") or []]
    rows = []
    for i, cell in enumerate(refutation.get("cells") or []):
        span = E.Span(ends[i - 1] if i > 0 else None, ends[i] if i < len(ends) else None)
        rows.append(rf"${span.tex()}$ & ${T.frac(Fraction(str(cell['sample'])))}$ & "
                    + (rf"yes, {cell.get('outside', '')} outside" if cell.get("refuted") else "no")
                    + r" \\")
    word = "".join(str(e) for e in refutation.get("word", []))
    return "\n".join([
        rf"For the product $T_{{{word}}}$ the cells of the parameter line are:",
        r"\begin{center}\small\begin{tabular}{@{}P{9.4cm}ll@{}}\toprule",
        rf"Cell of ${var}$ (ends: the candidates) & Sample & $\rho(T_{{{word}}}) > 1$ \\ \midrule",
        *rows, r"\bottomrule\end{tabular}\end{center}"])


# ------------------------------------------------------------------ the appendix of long values

def matrices_tex(data: dict[str, Any], certs: dict[str, dict]) -> str:
    """Every local matrix the certificates carry, at a readable size (the claims' rows link
    here instead of printing them)."""
    out = []
    for c in data["claims"]:
        cert = certs.get(c["id"]) or {}
        if c["kind"] != "local_matrix" or not cert.get("matrices"):
            continue
        var = C.param_tex(str(cert.get("parameter") or "t"))
        for m in cert["matrices"]:
            n = len(m["matrix"]["entries"])
            out += [rf"\par\medskip\noindent\hypertarget{{{matrix_anchor(c['id'], m['mark'])}}}{{}}"
                    rf"{link(c, T.code(c['id']))}, at the {T.text(str(m['mark']))} (order {n}):",
                    r"\begin{center}\footnotesize\setlength{\arraycolsep}{2.4pt}",
                    rf"$\displaystyle {E.matrix_tex(m['matrix'], var)}$", r"\end{center}"]
    return "\n".join(out) + "\n" if out else "The certificates carry no local matrix.\n"

