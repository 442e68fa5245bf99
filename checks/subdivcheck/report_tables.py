"""The generated parts of the report: counts, one part per paper following the
paper's own sections (a table of every claim, hand-written notes, figures), and the macros by
which hand-written prose refers to claims without typing their verdicts or values.
"""
from __future__ import annotations

import re
import sys
import tomllib
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from . import report_tex as T
from .figures import Figure
from .report_values import printed_tex, shown

VERDICTS = ("confirmed", "erratum", "refuted", "supported", "open")
# Within one place of a section, claims about a scheme follow Huang's Steps 1-3.
KIND_ORDER = {k: i for i, k in enumerate(("mask", "width", "local_order", "local_matrix",
                                          "eigenvalues", "factorization"))}


def anchor(claim_id: str) -> str:
    """A hyperref destination name safe for any id."""
    return "claim." + claim_id.encode().hex()


def place(claim_id: str) -> str:
    return claim_id.split(":", 1)[1] if ":" in claim_id else claim_id


# A claim named in prose: "huang2006:sec1.1.stencil_sums", or its place ("thm1.only_if").
CLAIM_NAME = re.compile(r"(?<![\w.:/])(?:([A-Za-z0-9_]+):)?([a-z][\w.]*\w)")


def linked(s: str, paper: str, known: set[str] | frozenset[str]) -> str:
    """Prose as LaTeX (:func:`report_tex.text`) with each claim it names, if a claim of the
    verdicts, set as its place in the tables, linked to its row."""
    out, last = [], 0
    for m in CLAIM_NAME.finditer(s):
        full = (m[1] or paper) + ":" + m[2]
        if full not in known or not (m[1] or re.search(r"[\d.]", m[2])):
            continue
        name = m[2] if full.startswith(paper + ":") else full
        out += [T.spaced(s[last:m.start()]), rf"\hyperlink{{{anchor(full)}}}{{{T.code(name)}}}"]
        last = m.end()
    return "".join(out) + T.spaced(s[last:]) if out else T.text(s)


def natural(s: str) -> list[Any]:
    """Sort key: numbers inside the id by value (thm3.10 after thm3.9)."""
    return [(0, int(p), "") if p.isdigit() else (1, 0, p) for p in re.split(r"(\d+)", s) if p]


# ------------------------------------------------------------------ counts and papers

def counts(data: dict[str, Any]) -> dict[str, dict[str, int]]:
    """Number of printed claims (``origin`` printed; all claims of an older verdicts file) per paper
    and verdict: the headline counts (checks/FORMAT.md, "Origins and verdicts")."""
    table = {p["id"]: dict.fromkeys(VERDICTS, 0) for p in data["papers"]}
    for c in data["claims"]:
        if c.get("origin", "printed") == "printed":
            table[c["paper"]][c["verdict"]] += 1
    return table


def summary_tex(data: dict[str, Any]) -> str:
    """Counts of the printed claims by verdict, one row per paper (the others are counted by
    origin in the key findings)."""
    table = counts(data)
    head = " & ".join([r"\textbf{Printed claims}", *(rf"\verdict{{{v}}}" for v in VERDICTS),
                       "total"])
    rows = [" & ".join([rf"\hyperlink{{paper.{pid}}}{{{cite_name(p)}}}",
                        *(str(table[pid][v]) for v in VERDICTS), str(sum(table[pid].values()))])
            + r" \\" for p in data["papers"] for pid in [p["id"]]]
    total = " & ".join(["total", *(str(sum(n[v] for n in table.values())) for v in VERDICTS),
                        str(sum(sum(n.values()) for n in table.values()))]) + r" \\"
    return "\n".join([r"\begin{center}\small", r"\begin{tabular}{@{}l*{6}{r}@{}}", r"\toprule",
                      head + r" \\", r"\midrule", *rows, r"\midrule", total, r"\bottomrule",
                      r"\end{tabular}", r"\end{center}", ""])


def cite_name(paper: dict[str, Any]) -> str:
    """"Huang (2006)" from the authors and the year in the venue or the id."""
    authors = paper["authors"]
    names = [a.strip() for a in re.split(r",| and ", authors) if a.strip()]
    surname = names[0].split()[0] if names and re.search(r"[A-Z][a-z]+ [A-Z]", names[0]) else (
        names[0].split()[-1] if names else paper["id"])
    if len(names) == 2:
        second = names[1].split()
        surname += " and " + (second[0] if re.search(r"[A-Z][a-z]+ [A-Z]", names[1])
                              else second[-1])
    elif len(names) > 2:
        surname += " et al."
    year = re.findall(r"(?:19|20)\d\d", paper["venue"]) or re.findall(r"(?:19|20)\d\d",
                                                                     paper["id"])
    return T.text(surname) + (f" ({year[-1]})" if year else "")


def papers_list_tex(data: dict[str, Any]) -> str:
    """The papers verified, with their titles in the original and in English, and counts."""
    table = counts(data)
    items = []
    for p in data["papers"]:
        n = table[p["id"]]
        said = ", ".join(rf"{n[v]} \verdict{{{v}}}" for v in VERDICTS if n[v])
        items.append(rf"\item {T.text(p['authors'])}, {T.text(p['title_zh'])} "
                     rf"(\emph{{{T.text(p['title_en'])}}}), {T.text(p['venue'])}: "
                     rf"{sum(n.values())} printed claims" + (f": {said}." if said else "."))
    return "\n".join([r"\begin{itemize}", *items, r"\end{itemize}", ""])


# ------------------------------------------------------------------ the paper's sections

@dataclass
class Section:
    number: str
    title: str
    title_zh: str
    places: list[str]
    claims: list[dict[str, Any]] = field(default_factory=list)


def outline(paper: str, root: Path) -> list[Section]:
    """The paper's sections from ``paper/outline/<paper>.toml`` (none if there is no file)."""
    path = root / "outline" / f"{paper}.toml"
    if not path.is_file():
        return []
    try:
        entries = tomllib.loads(path.read_text(encoding="utf-8"))["sections"]
        return [Section(str(e["number"]), e["title"], e.get("title_zh", ""), list(e["places"]))
                for e in entries]
    except (tomllib.TOMLDecodeError, KeyError, TypeError) as e:
        raise ValueError(f"{path}: malformed outline: {e}") from None


def matches(prefix: str, claim_place: str) -> bool:
    return claim_place == prefix or claim_place.startswith(prefix + ".")


def assign(sections: list[Section], claims: list[dict[str, Any]]) -> list[dict[str, Any]]:
    """Put each claim into the section with its longest matching place; return the others."""
    others = []
    for c in claims:
        best = max(((len(p), s, i) for s in sections for i, p in enumerate(s.places)
                    if matches(p, place(c["id"]))), key=lambda x: x[0], default=None)
        if best is None:
            others.append(c)
        else:
            best[1].claims.append((best[2], c))
    for s in sections:
        s.claims = [c for _, c in sorted(s.claims, key=lambda ic: (
            ic[0], KIND_ORDER.get(ic[1]["kind"], len(KIND_ORDER)), natural(ic[1]["id"])))]
    return others


def note_file(root: Path, paper: str, key: str) -> str | None:
    path = root / "notes" / paper / f"{key}.tex"
    return path.read_text(encoding="utf-8").strip() if path.is_file() else None


# kinds confirmed when the derived value is equivalent to the published one, not equal to it
EQUIVALENT = ("proof", "base_symbol")


def claim_rows(claims: list[dict[str, Any]], certs: dict[str, dict], notes: dict[str, str],
               figure_refs: dict[str, list[str]], in_paper: str,
               known: set[str] | frozenset[str] = frozenset()) -> str:
    """The table of claims: id and location, published, derived, verdict, certificate; then a
    full-width line with the statement, the text as printed, the checker's note and links."""
    lines = [r"{\small",
             r"\begin{longtable}{@{}P{3.1cm}%sP{1.45cm}P{2.55cm}@{}}" % (
                 r"P{\dimexpr(\linewidth-7.1cm-8\tabcolsep)/2\relax}" * 2),
             # the header on the first page only, no feet: a table that ends where a page ends
             # would otherwise carry its repeated header alone to the next page (longtable)
             r"\toprule",
             rf"Claim & Published & Derived & Verdict & Certificate \\",
             r"\midrule\endfirsthead", r"\endhead"]
    rows = []
    for c in claims:
        cert = certs.get(c["id"])
        published, derived = shown(c, "published", cert), shown(c, "derived", cert)
        equal = "".join(derived.split()) == "".join(published.split()) or (
            c["verdict"] == "confirmed" and not isinstance(c["derived"], str)  # values.py: equal
            and c["kind"] not in EQUIVALENT)
        if equal and c["derived"] is not None:
            derived = r"\emph{as published}"
        detail = [linked(c["statement"], in_paper, known)]
        if c["printed"]:
            detail.append(r"\emph{Printed:} " + printed_tex(c, cert))
        if c["note"]:
            detail.append(r"\emph{Checker:} " + linked(T.scheme_words(c["note"]), in_paper, known))
        if c.get("transcriber_note"):
            detail.append(r"\emph{Transcriber:} " + linked(c["transcriber_note"], in_paper, known))
        links = [rf"\hyperlink{{note.{anchor(c['id'])}}}{{note below}}"] if c["id"] in notes \
            else []
        links += [rf"Figure~\ref{{{label}}}" for label in figure_refs.get(c["id"], [])]
        if links:
            detail.append(r"\emph{See:} " + ", ".join(links) + ".")
        certificate = (c["certificate"] or "").removeprefix(f"proofs/{in_paper}/")
        rows.append(" & ".join([
            rf"\hypertarget{{{anchor(c['id'])}}}{{{T.code(place(c['id']))}}}\newline"
            rf"{{\scriptsize {T.text(c['location'])}}}", published, derived,
            rf"\verdict{{{c['verdict']}}}", T.code(certificate) if certificate else "---"])
            + r" \\*" + "\n" + r"\multicolumn{5}{@{}>{\raggedright\arraybackslash"
            r"\footnotesize}p{\textwidth}@{}}{\leftskip=1em %s} \\" % r"\quad ".join(detail))
    if rows:  # the closing rule stays with the last row
        rows[-1] = rows[-1][:-2] + r"\\*\bottomrule"
    return "\n".join([*lines, "\n\\midrule[0.2pt]\n".join(rows), r"\end{longtable}}", ""])


def heading_space(claims: list[dict[str, Any]], prose: bool) -> int:
    """Lines to keep free for a section heading: with its table's header and first claim (an
    estimate from the length of that claim's texts), so the heading never ends a page alone."""
    if prose or not claims:
        return 8
    c = claims[0]
    chars = sum(len(str(c.get(k) or "")) for k in ("statement", "printed", "note",
                                                   "transcriber_note"))
    return min(30, 6 + chars // 150)


def paper_tex(paper: dict[str, Any], claims: list[dict[str, Any]], certs: dict[str, dict],
              figures: list[Figure], root: Path) -> str:
    """One paper's part: titles, then each of its sections with claims or prose."""
    pid = paper["id"]
    lines = [rf"\section[{T.text(paper['title_en'])}]{{\hypertarget{{paper.{pid}}}{{}}"
             rf"{T.text(paper['title_en'])}\\*\normalfont\large {T.text(paper['title_zh'])}}}",
             rf"{T.text(paper['authors'])}. {T.text(paper['venue'])}. "
             rf"Claims are identified as {T.code(pid + ':')}\emph{{place}}; the tables give the "
             rf"place, and certificates are in {T.code(f'proofs/{pid}/')}.", ""]
    sections = outline(pid, root)
    others = assign(sections, claims)
    if others:
        sections.append(Section("", "Other claims", "", [], others))
    notes = {c["id"]: n for c in claims if (n := note_file(root, pid, place(c["id"])))}
    known = {c["id"] for c in claims}
    for f in sorted((root / "notes" / pid).glob("*.tex")) if (root / "notes" / pid).is_dir() \
            else []:
        if not f.stem.startswith("section-") and f"{pid}:{f.stem}" not in known:
            print(f"report: warning: note {f} is for no claim of the verdicts", file=sys.stderr)
    # each figure goes to the section of the first claim it illustrates
    home = {c["id"]: s.number for s in sections for c in s.claims}
    placed: dict[str, list[Figure]] = {}
    figure_refs: dict[str, list[str]] = {}
    for fig in figures:
        target = next((home[c] for c in fig.claims if c in home), None)
        if target is not None:
            placed.setdefault(target, []).append(fig)
            for c in fig.claims:
                figure_refs.setdefault(c, []).append(fig.label)
    empty = []
    for s in sections:
        prose = note_file(root, pid, f"section-{s.number}")
        parent = s.number and any(t.claims and t.number.startswith(s.number + ".") for t in sections)
        if not s.claims and not prose and not parent:
            empty.append(s)
            continue
        heading = (f"\\S{s.number}\\quad " if s.number else "") + s.title
        zh = rf"\quad{{\normalfont {s.title_zh}}}" if s.title_zh else ""
        bookmark = f"{s.number} " + re.sub(r"[$^{}]", "", s.title)
        lines += [rf"\needspace{{{heading_space(s.claims, bool(prose))}\baselineskip}}",
                  rf"\subsection*{{\texorpdfstring{{{heading}{zh}}}{{{bookmark}}}}}",
                  rf"\addcontentsline{{toc}}{{subsection}}{{{heading}}}"]
        if prose:
            lines += [prose, ""]
        # the table is cut after the last claim of each figure, which follows with the notes
        here = placed.get(s.number, [])
        index = {c["id"]: i for i, c in enumerate(s.claims)}
        after: dict[int, list[Figure]] = {}
        for fig in here:
            after.setdefault(max(index[c] for c in fig.claims if c in index), []).append(fig)
        start = 0
        for i in range(len(s.claims)):
            if i not in after and i != len(s.claims) - 1:
                continue
            chunk = s.claims[start:i + 1]
            lines.append(claim_rows(chunk, certs, notes, figure_refs, pid, known))
            for c in chunk:
                if c["id"] in notes:
                    lines += [rf"\paragraph{{Note on \claimref{{{c['id']}}}.}}"
                              rf"\hypertarget{{note.{anchor(c['id'])}}}{{}}%", notes[c["id"]], ""]
            lines += [fig.tex() for fig in after.get(i, [])]
            start = i + 1
    if empty:
        lines.append(r"\paragraph{Sections without transcribed claims.} "
                     + "; ".join(f"\\S{s.number}~{s.title}" for s in empty) + ".")
    if not claims:
        lines.append("No claims are recorded for this paper.")
    return "\n".join(lines) + "\n"


# ------------------------------------------------------------------ macros for prose

def macros_tex(data: dict[str, Any], certs: dict[str, dict]) -> str:
    r"""``\claimdefine{id}{verdict}{anchor}{derived}{place}`` for every claim, read by \claimref,
    \claimplace (the place as a link, for captions), \claimverdict and \claimvalue."""
    out = []
    for c in data["claims"]:
        cert = certs.get(c["id"])
        out.append(rf"\claimdefine{{{c['id']}}}{{{c['verdict']}}}{{{anchor(c['id'])}}}"
                   rf"{{{shown(c, 'derived', cert)}}}{{{T.text(T.location_head(c))}}}")
    return "\n".join(out) + "\n"
