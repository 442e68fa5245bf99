"""Generate the LaTeX report from the checker's verdicts and build it into a PDF.

Usage: ``python -m subdivcheck.report VERDICTS_JSON OUT_DIR [--proofs DIR]``.
Writes the fragments (summary, key findings, the corrections table, the exact sets, one part per
paper with its figures, the claim macros, the worked certificate and the reproducibility appendix) and the figures' data tables into OUT_DIR, builds the hand-written
frame ``paper/report.tex`` with latexmk in OUT_DIR/latex, and moves the result to
OUT_DIR/report.pdf only when the build succeeded. The certificates that the verdicts name are
read from the --proofs folder for the figures and for typesetting exact sets.
"""
from __future__ import annotations

import argparse
import hashlib
import importlib.metadata
import json
import os
import re
import shutil
import subprocess
import sys
from pathlib import Path
from typing import Any

from . import figures as F
from . import report_findings as K
from . import report_tables as R
from . import report_tex as T
from .report_tables import VERDICTS, counts

FORMAT = "subdivcheck-verdicts/1"
PAPER_KEYS = ("id", "title_en", "title_zh", "authors", "venue")
CLAIM_KEYS = ("id", "paper", "location", "statement", "kind", "verdict")
OPTIONAL_CLAIM_KEYS = ("printed", "published", "published_tex", "derived_tex",
                       "certificate", "note", "transcriber_note", "origin", "source", "severity")
ROOT = Path(__file__).resolve().parents[2]
PAPER = ROOT / "paper"
FRAME = PAPER / "report.tex"
SOURCE_DATE_EPOCH = "946684800"  # 2000-01-01; with FORCE_SOURCE_DATE=1 the PDF is byte-stable
COMMAND = "make verify"


class ReportError(Exception):
    """A malformed verdicts file, a missing input, or a failed LaTeX build."""


def load(path: Path) -> dict[str, Any]:
    """Read and validate a verdicts file; raise ReportError saying what is wrong and where."""
    try:
        data = json.loads(path.read_text(encoding="utf-8"))
    except (OSError, UnicodeDecodeError, json.JSONDecodeError) as e:
        raise ReportError(f"{path}: cannot read verdicts: {e}") from None

    def need(ok: bool, where: str, what: str) -> None:
        if not ok:
            raise ReportError(f"{path}: {where}: {what}")

    need(isinstance(data, dict), "top level", "not a JSON object")
    need(data.get("format") == FORMAT, "format", f"expected {FORMAT!r}, got {data.get('format')!r}")
    need(data.get("complete", True) is True, "complete",
         "a partial verdicts file (written by `--only`): run `make check` for the full one")
    for key in ("papers", "claims"):
        need(isinstance(data.get(key), list), key, "missing or not a list")
    for i, p in enumerate(data["papers"]):
        for key in PAPER_KEYS:
            need(isinstance(p, dict) and isinstance(p.get(key), str), f"papers[{i}].{key}",
                 "missing or not a string")
    papers = [p["id"] for p in data["papers"]]
    need(all(re.fullmatch(r"[A-Za-z0-9_.-]+", pid) for pid in papers), "papers",
         "a paper id must be a plain file-name part ([A-Za-z0-9_.-]+)")
    need(len(set(papers)) == len(papers), "papers", "duplicate paper ids")
    for i, c in enumerate(data["claims"]):
        need(isinstance(c, dict), f"claims[{i}]", "not an object")
        for key in CLAIM_KEYS:
            need(isinstance(c.get(key), str), f"claims[{i}].{key}", "missing or not a string")
        for key in OPTIONAL_CLAIM_KEYS:
            need(isinstance(c.get(key), (str, type(None))), f"claims[{i}].{key}",
                 "not a string or null")
        for key in ("derived", "published_value", "factor"):
            need(structured(c.get(key)), f"claims[{i}].{key}",
                 "not text, null or a structured value (checks/FORMAT.md, \"Structured values\")")
        written = c.get("printed_constant")
        need(written is None or (isinstance(written, list) and len(written) == 2 and all(
            isinstance(x, int) and not isinstance(x, bool) and x > 0 for x in written)),
             f"claims[{i}].printed_constant", "not a pair of positive integers [n, d]")
        need(c["paper"] in papers, f"claims[{i}].paper", f"unknown paper {c['paper']!r}")
        need(c["verdict"] in VERDICTS, f"claims[{i}].verdict",
             f"{c['verdict']!r} is not one of {', '.join(VERDICTS)}")
    ids = [c["id"] for c in data["claims"]]
    need(len(set(ids)) == len(ids), "claims", "duplicate claim ids")
    summary = data.get("summary")
    if summary is not None:
        def nonzero(table: dict[str, dict[str, int]]) -> dict[str, dict[str, int]]:
            return {pid: {v: n for v, n in row.items() if n} for pid, row in table.items()}
        need(isinstance(summary, dict) and all(isinstance(r, dict) for r in summary.values())
             and nonzero(summary) == nonzero(counts(data)), "summary",
             "disagrees with the verdicts of the claims")
    env = data.get("environment", {})
    need(isinstance(env, dict) and all(isinstance(v, str) for v in env.values()), "environment",
         "not an object of name -> version strings")
    return data


STRUCTURED_KEYS = {"rational": str, "set": list, "polynomial": dict, "matrix": list,
                   "equation": list, "expr": str}


def structured(v: Any) -> bool:
    """Whether ``v`` is text, null or a value in the structured form of ``subdivcheck.values``
    (checked in depth enough that typesetting it cannot fail on its shape)."""
    if v is None or isinstance(v, (str, bool, int)):
        return True
    if isinstance(v, list):
        return all(structured(x) for x in v)
    if not isinstance(v, dict) or not v or not set(v) <= {*STRUCTURED_KEYS, "tex"}:
        return False
    key = next(k for k in STRUCTURED_KEYS if k in v) if set(v) & set(STRUCTURED_KEYS) else None
    if key is None or not isinstance(v[key], STRUCTURED_KEYS[key]):
        return False
    if key == "set":
        return all(isinstance(i, dict) and isinstance(i.get("lo"), dict)
                   and isinstance(i.get("hi"), dict) for i in v[key])
    if key == "polynomial":
        return isinstance(v[key].get("var"), str) and isinstance(v[key].get("coeffs"), list)
    if key == "matrix":
        return all(isinstance(row, list) and all(structured(e) for e in row) for row in v[key])
    if key == "equation":
        return len(v[key]) == 2 and all(structured(e) for e in v[key])
    return key != "expr" or isinstance(v.get("tex"), str)


def certificates(data: dict[str, Any], proofs: Path) -> tuple[dict[str, dict], list[str]]:
    """The certificates the verdicts name (``proofs/<paper>/<place>.json``, read from the
    proofs folder), by claim id; and a message for each that cannot be read."""
    certs, messages = {}, []
    for c in data["claims"]:
        if not c["certificate"]:
            continue
        path = proofs / c["certificate"].removeprefix("proofs/")
        try:
            cert = json.loads(path.read_text(encoding="utf-8"))
        except (OSError, UnicodeDecodeError, json.JSONDecodeError) as e:
            messages.append(f"{c['id']}: certificate {path} unreadable ({e.__class__.__name__})")
            continue
        if isinstance(cert, dict) and cert.get("claim") == c["id"]:
            certs[c["id"]] = cert
        else:
            messages.append(f"{c['id']}: {path} is not its certificate")
    return certs, messages


def tree_hash(root: Path) -> tuple[str, int]:
    """sha256 of the lines "<sha256 of file>  <relative path>" of all files, sorted by path."""
    if not root.is_dir():
        raise ReportError(f"{root}: proofs folder not found")
    files = sorted((p.relative_to(root).as_posix(), p) for p in root.rglob("*") if p.is_file())
    manifest = "".join(f"{hashlib.sha256(p.read_bytes()).hexdigest()}  {rel}\n"
                       for rel, p in files)
    return hashlib.sha256(manifest.encode()).hexdigest(), len(files)


def run(cmd: list[str], cwd: Path = ROOT) -> str | None:
    """First line of a command's output, or None if it fails."""
    try:
        out = subprocess.run(cmd, cwd=cwd, capture_output=True, text=True, timeout=20,
                             stdin=subprocess.DEVNULL)
    except (OSError, subprocess.SubprocessError):
        return None
    return out.stdout.strip() if out.returncode == 0 else None


def commit() -> str:
    """The commit of this checkout, and whether tracked files differ from it."""
    head = run(["git", "rev-parse", "HEAD"])
    if not head:
        return "not a git checkout"
    dirty = run(["git", "status", "--porcelain", "--untracked-files=no"])
    return head + (" (with uncommitted changes to tracked files)" if dirty else "")


def versions(data: dict[str, Any]) -> list[tuple[str, str, str]]:
    """(tool, version, where it was read) for the checker's and the report's tools."""
    rows = [(k, v, "verdicts file") for k, v in sorted(data.get("environment", {}).items())]
    for dist in ("passagemath-modules", "python-flint", "sympy"):
        try:
            rows.append((dist, importlib.metadata.version(dist), "report's Python environment"))
        except importlib.metadata.PackageNotFoundError:
            rows.append((dist, "not installed", "report's Python environment"))
    for tool, cmd in (("pdfTeX", ["pdflatex", "--version"]), ("latexmk", ["latexmk", "-v"]),
                      ("BibTeX", ["bibtex", "--version"])):
        line = (run(cmd) or "not found").splitlines()
        rows.append((tool, next((ln for ln in line if ln.strip()), "not found").strip(),
                     f"{cmd[0]} {cmd[1]}"))
    return rows


def reproducibility_tex(data: dict[str, Any], verdicts: Path, proofs: Path) -> str:
    """The command, the commit, the hashes of the inputs and the tool versions."""
    digest, n = tree_hash(proofs)
    verdicts_digest = hashlib.sha256(verdicts.read_bytes()).hexdigest()
    rows = [("command", T.code(COMMAND) + r" (the report alone: \texttt{make report})"),
            ("commit", T.code(commit())),
            (rf"\texttt{{proofs/}}, {n} file{'s' * (n != 1)}: manifest sha256",
             r"{\footnotesize %s}" % T.code(digest)),
            ("verdicts file: sha256", r"{\footnotesize %s}" % T.code(verdicts_digest)),
            ("verdicts format", T.code(data["format"]))]
    tools = [(T.text(k), T.code(v), T.text(w)) for k, v, w in versions(data)]
    revision = run(["kpsewhich", "pgfplots.revision.tex"])
    match = re.search(r"pgfplotsversion\{([^}]*)\}", Path(revision).read_text(
        errors="replace")) if revision else None
    tools.append(("pgfplots", T.code(match.group(1) if match else "not found"),
                  "pgfplots.revision.tex"))
    return "\n".join([
        r"\begin{center}\small", r"\begin{tabular}{@{}lp{10.5cm}@{}}", r"\toprule",
        *(rf"{a} & {b} \\" for a, b in rows), r"\bottomrule", r"\end{tabular}", r"\end{center}",
        r"\begin{center}\small", r"\begin{tabular}{@{}lp{7.2cm}l@{}}", r"\toprule",
        r"Tool & Version & Read from \\", r"\midrule",
        *(rf"{a} & {b} & {c} \\" for a, b, c in tools), r"\bottomrule", r"\end{tabular}",
        r"\end{center}", ""])


def write_fragments(data: dict[str, Any], verdicts: Path, proofs: Path, out: Path) -> None:
    """Write every generated fragment and the figures' data into out."""
    certs, messages = certificates(data, proofs)
    figures, figure_messages = F.make(data, certs)
    for page, fig in enumerate(figures, 1):
        fig.page = page
    try:
        parts = {f"claims-{p['id']}.tex": R.paper_tex(
            p, [c for c in data["claims"] if c["paper"] == p["id"]], certs,
            [f for f in figures if f.label.split(":")[2] == p["id"]
             and not f.label.startswith("fig:summary:")], PAPER)
            for p in data["papers"]}
        fragments = {"summary.tex": R.summary_tex(data), "papers-list.tex": R.papers_list_tex(data),
                     "findings.tex": K.findings_tex(data, certs) + "".join(
                         f.tex() for f in figures if f.label.startswith("fig:summary:")),
                     "corrections.tex": K.corrections_tex(data, certs),
                     "origins.tex": K.origins_tex(data), "exactsets.tex": K.exact_sets_tex(
                         data, certs, frozenset(f.label for f in figures)),
                     "worked.tex": K.worked_tex(data, certs, proofs),
                     "matrices.tex": K.matrices_tex(data, certs),
                     "macros.tex": R.macros_tex(data, certs),
                     "papers.tex": "".join(rf"\input{{claims-{p['id']}}}" + "\n"
                                           for p in data["papers"]),
                     "figure-notes.tex": figure_notes_tex(figures, messages + figure_messages),
                     "reproducibility.tex": reproducibility_tex(data, verdicts, proofs), **parts}
    except ValueError as e:
        raise ReportError(str(e)) from None
    out.mkdir(parents=True, exist_ok=True)
    for name, tex in fragments.items():
        (out / name).write_text(tex, encoding="utf-8")
    write_figures(figures, out / "figures")
    for m in messages + figure_messages:
        print(f"report: note: {m}", file=sys.stderr)


def write_figures(figures: list[F.Figure], folder: Path) -> None:
    """The figures document's body and data tables; stale files of an earlier build go."""
    folder.mkdir(parents=True, exist_ok=True)
    files = {"figures-body.tex": "".join(f"% page {f.page}: {f.label}\n{f.picture}\n"
                                         for f in figures)}
    for fig in figures:
        files.update(fig.data)
    for old in folder.iterdir():
        if old.is_file() and old.suffix == ".dat" and old.name not in files:
            old.unlink()
    for name, text in files.items():
        path = folder / name
        if not path.is_file() or path.read_text(encoding="utf-8") != text:
            path.write_text(text, encoding="utf-8")


def figure_notes_tex(figures: list[F.Figure], messages: list[str]) -> str:
    """What the figures are drawn from, and what could not be drawn (said in the report)."""
    kinds = {"summary": ("summary", "summaries"), "overview": ("family overview", "family overviews"),
             "eig": ("figure of eigenvalue moduli", "figures of eigenvalue moduli"),
             "jsr": ("figure of JSR bounds", "figures of JSR bounds"),
             "limit": ("figure of basic limit functions", "figures of basic limit functions"),
             "fail": ("derivative inside and outside a true range",
                      "derivatives inside and outside a true range"),
             "rows": ("figure of row ranges", "figures of row ranges"),
             "region": ("figure of a two-parameter region", "figures of two-parameter regions")}
    made = [kinds[f.label.split(":")[1]][1] for f in figures]
    said = ", ".join(f"{made.count(k[1])} {k[made.count(k[1]) != 1]}" for k in kinds.values()
                     if k[1] in made) or "none"
    out = [rf"Figures drawn from the certificates: {said}."]
    if kinds["jsr"][1] not in made:
        out.append(r"No certificate of kind \texttt{continuity} (certified bounds of the joint "
                   r"spectral radius) is named by the verdicts yet, so there is no figure of JSR "
                   r"bounds.")
    if messages:
        out.append(r"Not drawn: " + "; ".join(T.text(m) for m in messages) + ".")
    return " ".join(out) + "\n"


def tex_env(out: Path) -> dict[str, str]:
    return {**os.environ, "SOURCE_DATE_EPOCH": SOURCE_DATE_EPOCH, "FORCE_SOURCE_DATE": "1",
            "max_print_line": "10000",  # unwrapped log lines, for the error report
            "MKTEXTFM": "0", "MKTEXPK": "0", "MKTEXMF": "0",  # never generate fonts
            "TEXINPUTS": f".{os.pathsep}{out.resolve()}{os.pathsep}",
            "BIBINPUTS": f".{os.pathsep}"}


def latex(cmd: list[str], work: Path, env: dict[str, str], name: str) -> None:
    """Run a TeX command in work; raise ReportError with the log's errors if it fails."""
    try:
        proc = subprocess.run(cmd, cwd=work, env=env, stdin=subprocess.DEVNULL,
                              capture_output=True, text=True)
    except FileNotFoundError:
        raise ReportError(f"{cmd[0]} not found on PATH") from None
    if proc.returncode != 0:
        log = work / f"{name}.log"
        lines = log.read_text(errors="replace").splitlines() if log.exists() else []
        errors = [ln for ln in lines if ln.startswith("!")
                  or re.match(r"\S+:\d+: |l\.\d+ ", ln)]
        raise ReportError("LaTeX failed (log: %s):\n%s" % (
            log, "\n".join(errors) or proc.stdout[-2000:] + proc.stderr[-2000:]))


def build_figures(frame: Path, folder: Path) -> Path | None:
    """Compile the figures document once (pdflatex) in the figures folder; reuse the PDF of an
    earlier build when the frame, the body and the data are the same bytes."""
    body = folder / "figures-body.tex"
    if not body.is_file() or not body.read_text(encoding="utf-8").strip():
        return None
    digest = hashlib.sha256(frame.read_bytes())
    for path in sorted(folder.iterdir()):
        if path.suffix == ".dat" or path.name == "figures-body.tex":
            digest.update(path.name.encode() + b"\0" + path.read_bytes())
    stamp, pdf = folder / "figures.sha256", folder / "figures.pdf"
    if pdf.is_file() and stamp.is_file() and stamp.read_text() == digest.hexdigest():
        return pdf
    shutil.copyfile(frame, folder / "figures-frame.tex")
    cmd = ["pdflatex", "-interaction=nonstopmode", "-halt-on-error", "-file-line-error",
           "figures-frame.tex"]
    latex(cmd, folder, tex_env(folder), "figures-frame")
    os.replace(folder / "figures-frame.pdf", pdf)
    stamp.write_text(digest.hexdigest())
    return pdf


def build(frame: Path, out: Path) -> None:
    """Build the figures, then run latexmk on a copy of the frame in out/latex; move the PDF
    to out only on success."""
    if not frame.is_file():
        raise ReportError(f"{frame}: report frame not found")
    figures = build_figures(frame.parent / "figures.tex", out / "figures")
    work = out / "latex"
    shutil.rmtree(work, ignore_errors=True)
    work.mkdir(parents=True)
    shutil.copyfile(frame, work / "report.tex")
    if (frame.parent / "references.bib").is_file():
        shutil.copyfile(frame.parent / "references.bib", work / "references.bib")
    if figures:
        shutil.copyfile(figures, work / "figures.pdf")
    cmd = ["latexmk", "-norc", "-pdf", "-interaction=nonstopmode", "-halt-on-error",
           "-file-line-error", "report.tex"]
    latex(cmd, work, tex_env(out), "report")
    os.replace(work / "report.pdf", out / "report.pdf")
    log = (work / "report.log").read_text(errors="replace")
    overfull, missing = log.count("Overfull \\hbox"), log.count("Missing character")
    if overfull or missing:
        print(f"report: warning: {overfull} overfull lines, {missing} missing glyphs "
              f"(see {work / 'report.log'})", file=sys.stderr)


def main() -> int:
    """Command-line entry point; returns the exit status."""
    ap = argparse.ArgumentParser(prog="python -m subdivcheck.report", description=__doc__
                                 .splitlines()[0])
    ap.add_argument("verdicts", type=Path, help="build/verdicts.json")
    ap.add_argument("out", type=Path, help="folder for the fragments and report.pdf")
    ap.add_argument("--proofs", type=Path, default=Path("proofs"),
                    help="certificates folder: hashed, and read for the figures and exact sets "
                    "(default: proofs)")
    args = ap.parse_args()
    try:
        data = load(args.verdicts)
        write_fragments(data, args.verdicts, args.proofs, args.out)
        print(f"report: {len(data['claims'])} claims written as LaTeX; typesetting (latexmk)", file=sys.stderr)
        build(FRAME, args.out)
    except ReportError as e:
        print(f"report: {e}", file=sys.stderr)
        return 1
    print(f"report: {len(data['claims'])} claims -> {args.out / 'report.pdf'}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
