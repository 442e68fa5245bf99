"""The report builds from a verdicts file, with its figures, byte-reproducibly, and refuses
malformed input while keeping the previous PDF."""
from __future__ import annotations

import json
import os
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

CHECKS = Path(__file__).resolve().parents[1]
pytestmark = pytest.mark.tex  # every test here builds the report with latexmk


def claim(cid: str, verdict: str, **fields: str | None) -> dict[str, str | None]:
    """A claim entry with every optional field null unless given."""
    entry = dict.fromkeys(("printed", "published", "derived", "published_tex", "derived_tex",
                           "certificate", "note"))
    entry.update(id=cid, paper=cid.split(":")[0], location="Theorem 4, item 2",
                 statement="For 0 < theta < 1/8 the scheme is C^1.", kind="continuity",
                 verdict=verdict)
    return {**entry, **fields}


def rational(v: str) -> dict:
    """A rational as a certificate's algebraic number."""
    from fractions import Fraction
    return {"poly": [str(-Fraction(v)), "1"], "interval": [v, v], "approx": str(float(Fraction(v)))}


# A made-up one-parameter scheme whose certificates have the shapes of checks/FORMAT.md: the
# local matrix has the eigenvalues 1 and t, the mask is the hat function's at t = 0.
MASK = {"vars": ["z", "t"], "low": -1, "coeffs": [["1/2", "1"], ["1", "-2"], ["1/2", "1"]]}
CERTIFICATES = {
    "toy2000/thm1.1.criterion.json": {
        "format": "subdivcheck-certificate/1", "claim": "toy2000:thm1.1.criterion",
        "kind": "criterion", "scheme": "toy", "arity": 2, "parameter": "t", "mask": MASK,
        "level": 0, "radius": "1", "generic": True, "k_generic": 1, "empty_reason": None,
        "matrices": [{"mark": "vertex", "order": 2,
                      "charpoly": {"vars": ["x", "t"], "coeffs": [["0", "1"], ["-1", "-1"], ["1"]]}}],
        "candidates": [rational("-1"), rational("1")], "points": [],
        "cells": [{"lower": None, "upper": 0, "sample": "-2", "holds": False},
                  {"lower": 0, "upper": 1, "sample": "0", "holds": True},
                  {"lower": 1, "upper": None, "sample": "2", "holds": False}],
        "crossings": [], "special": [{"k": 1, "value": "0"}]},
    "toy2000/thm1.1.json": {
        "format": "subdivcheck-certificate/1", "claim": "toy2000:thm1.1", "kind": "continuity",
        "scheme": "toy", "arity": 2, "parameter": "t", "level": 0, "divisible": True,
        "pieces": [{"interval": ["-1/2", "0"], "gamma": "3/4"},
                   {"interval": ["0", "1/2"], "gamma": "7/8"}],
        "certified": [["-1/2", "1/2"]],
        "refutations": [{"word": [0], "everywhere": False,
                         "charpoly": {"vars": ["x", "t"], "coeffs": [["0", "-2"], ["1"]]},
                         "candidates": [rational("-1/2"), rational("1/2")],
                         "cells": [{"sample": "-1", "refuted": True, "outside": 1},
                                   {"sample": "0", "refuted": False, "outside": None},
                                   {"sample": "1", "refuted": True, "outside": 1}]}],
        "holder": [], "search": {}},
    "toy2000/remark1.json": {
        "format": "subdivcheck-certificate/1", "claim": "toy2000:remark1",
        "kind": "special_criterion", "scheme": "toy", "arity": 2, "parameter": "t",
        "mask": MASK, "special": [{"k": 1, "value": "0", "levels": [
            {"level": 0, "holds": True}, {"level": 1, "holds": False}]}]},
}


def sample() -> dict:
    """Verdicts like the checker's, with the awkward cases: escapes, Chinese, long math, nulls,
    unbalanced printed LaTeX, and a paper whose certificates give one figure of each kind."""
    claims = [
        claim("huang2006:remark2.eigenvalues", "erratum", location="Remark 2",
              printed=r"但此时特征值为 \{1, \frac{1}{2}, \frac{1}{4}, \frac{1}{8}, \frac{1}{8}\}",
              published="[1, 1/2, 1/4, 1/8, 1/8]", derived="[1, 1/2, 1/4, 1/8]",
              published_tex=r"\{1, \tfrac{1}{2}, \tfrac{1}{4}, \tfrac{1}{8}, \tfrac{1}{8}\}",
              derived_tex=r"\{1, \tfrac{1}{2}, \tfrac{1}{4}, \tfrac{1}{8}\}",
              certificate="proofs/huang2006/remark2.eigenvalues.json",
              note="The 4x4 matrix has 4 eigenvalues; 1/8 is printed twice (typo)."),
        claim("huang2006:thm4.2.criterion.lower_endpoint", "supported",
              printed="当 \\overline{M}_{6} 的特征值 {\\lambda_i 满足\n  |\\lambda| < \\frac{1}{4",
              published="root(64 t^3 - 12 t + 1, [0, 1/8])",
              published_tex=r"\operatorname{root}\left(64t^3 - 12t + 1, \left[0, \tfrac18\right]"
                            r"\right) = 0.0848\ldots",
              derived_tex=r"\left(\tfrac{1}{2} - \tfrac{\sqrt{5}}{4}, "
                          + ", ".join(rf"\tfrac{{{k}}}{{{k + 1}}}" for k in range(1, 20))
                          + r"\right] \cup [0, 1]",
              certificate="proofs/huang2006/thm4.2.criterion.lower_endpoint.json",
              note=r"Certified on [1/100, 1/9]; left: 10_000 cells, 5% of θ ≤ μ − 1 & "
                   r"{a} #2 ~x \ 连续 ^ ✓ 鴨 end."),
        claim("sun_qi2023:table5.row2", "refuted", location="Table 5, row 2",
              published="C^2", derived="C^1",
              note="rho(T_0 T_1)^(1/2) > 1 at t = 1/20."),
        claim("toy2000:thm1.1.criterion", "confirmed", kind="criterion", published="(-1, 1)",
              derived="Interval.open(-1, 1)", derived_tex=r"\left(-1, 1\right)",
              certificate="proofs/toy2000/thm1.1.criterion.json"),
        claim("toy2000:thm1.1", "supported", published="(-1, 1)",
              derived="C^0 certified on [-1/2, 1/2]",
              certificate="proofs/toy2000/thm1.1.json"),
        claim("toy2000:remark1", "confirmed", kind="special_criterion", published="[0, 0]",
              derived="[0, 0]", published_tex=r"[0,\allowbreak 0]",
              derived_tex=r"[0,\allowbreak 0]", certificate="proofs/toy2000/remark1.json"),
    ]
    papers = [{"id": "huang2006", "title_en": "Continuity Analysis of Univariate Subdivision",
               "title_zh": "单变量均匀静态细分格式的连续性分析和构造", "authors": "Huang Zhang-Jin",
               "venue": "Journal of Software (软件学报), 17(3):559–567, 2006"},
              {"id": "sun_qi2023", "title_en": "Polynomial Reproduction", "title_zh": "多项式再生",
               "authors": "Sun and Qi", "venue": "2023"},
              {"id": "toy2000", "title_en": "A Toy Scheme", "title_zh": "玩具格式",
               "authors": "Nobody", "venue": "2000"}]
    summary = {p["id"]: {v: sum(c["paper"] == p["id"] and c["verdict"] == v for c in claims)
                         for v in ("confirmed", "erratum", "refuted", "supported", "open")}
               for p in papers}
    return {"format": "subdivcheck-verdicts/1", "papers": papers, "claims": claims,
            "summary": summary, "environment": {"python-flint": "0.9.0", "sympy": "1.14.0"}}


def build(tmp: Path, name: str, verdicts: str) -> subprocess.CompletedProcess[str]:
    """Run the report module on the given verdicts text into tmp/name."""
    proofs = tmp / "proofs"
    (proofs / "huang2006").mkdir(parents=True, exist_ok=True)
    (proofs / "huang2006" / "remark2.eigenvalues.json").write_text(
        '{"claim": "huang2006:remark2"}\n')
    for rel, cert in CERTIFICATES.items():
        (proofs / rel).parent.mkdir(parents=True, exist_ok=True)
        (proofs / rel).write_text(json.dumps(cert, sort_keys=True, indent=1) + "\n")
    (tmp / f"{name}.json").write_text(verdicts, encoding="utf-8")
    env = {**os.environ, "PYTHONPATH": str(CHECKS)}
    return subprocess.run([sys.executable, "-m", "subdivcheck.report", f"{name}.json", name,
                           "--proofs", "proofs"], cwd=tmp, env=env, capture_output=True,
                          text=True)


@pytest.fixture(scope="module")
def two_builds(tmp_path_factory: pytest.TempPathFactory) -> tuple[Path, Path, str]:
    """The sample built twice, into folders of different names (each with its own figures)."""
    tmp = tmp_path_factory.mktemp("report")
    errors = ""
    for name in ("first", "second"):
        run = build(tmp, name, json.dumps(sample(), ensure_ascii=False, indent=1))
        assert run.returncode == 0, run.stderr
        errors = run.stderr
    return tmp / "first", tmp / "second", errors


def test_builds_a_pdf(two_builds: tuple[Path, Path, str]) -> None:
    out = two_builds[0]
    assert (out / "report.pdf").read_bytes().startswith(b"%PDF")
    for fragment in ("summary", "findings", "corrections", "claims-huang2006", "claims-sun_qi2023",
                     "claims-toy2000", "reproducibility", "macros", "papers-list"):
        assert (out / f"{fragment}.tex").is_file()
    assert r"\hyperlink" in (out / "corrections.tex").read_text()


def test_figures_of_each_kind_are_drawn_and_included(two_builds: tuple[Path, Path, str]) -> None:
    out = two_builds[0]
    body = (out / "figures" / "figures-body.tex").read_text()
    labels = ("fig:eig:toy2000:toy", "fig:overview:toy2000:toy", "fig:jsr:toy2000:toy",
              "fig:limit:toy2000:0", "fig:summary:toy2000:all")
    for label in labels:
        assert label in body
    assert body.count(r"\begin{tikzpicture}") == len(labels)
    assert (out / "figures" / "figures.pdf").read_bytes().startswith(b"%PDF")
    assert list((out / "figures").glob("*.dat"))
    toy = (out / "claims-toy2000.tex").read_text()
    assert toy.count(r"\includegraphics[page=") == 4  # the summary is in the key findings
    assert "fig:summary:toy2000:all" in (out / "findings.tex").read_text()
    assert r"\ref{fig:eig:toy2000:toy}" in toy  # the criterion claim's row points to it
    # the eigenvalue moduli of (x - 1)(x - t), sorted: max(1, |t|) and min(1, |t|)
    rows = [r.split() for r in (out / "figures" / "toy2000-toy-eig0.dat").read_text()
            .splitlines()[1:]]
    ts = {float(x): float(y) for x, y in rows if y != "nan"}
    assert ts[-1.0] == pytest.approx(1.0)


def test_builds_are_byte_identical(two_builds: tuple[Path, Path, str]) -> None:
    first, second, _ = two_builds
    assert (first / "report.pdf").read_bytes() == (second / "report.pdf").read_bytes()
    assert str(first).encode() not in (first / "report.pdf").read_bytes()
    assert (first / "figures" / "figures.pdf").read_bytes() == \
        (second / "figures" / "figures.pdf").read_bytes()


def test_a_second_build_reuses_the_figures(two_builds: tuple[Path, Path, str]) -> None:
    out = two_builds[0]
    before = (out / "figures" / "figures.pdf").stat().st_mtime_ns
    run = build(out.parent, "first", json.dumps(sample(), ensure_ascii=False, indent=1))
    assert run.returncode == 0, run.stderr
    assert (out / "figures" / "figures.pdf").stat().st_mtime_ns == before


def test_an_unreadable_certificate_is_reported_not_fatal(two_builds: tuple[Path, Path, str]
                                                         ) -> None:
    _, _, stderr = two_builds
    # the sample names certificates that do not exist or are not the claim's
    assert "huang2006:thm4.2.criterion.lower_endpoint: certificate" in stderr
    assert "huang2006:remark2.eigenvalues" in stderr


def test_manifest_hash_matches_the_documented_command(two_builds: tuple[Path, Path, str]
                                                      ) -> None:
    proofs = two_builds[0].parent / "proofs"
    shell = ("find . -type f -printf '%P\\0' | LC_ALL=C sort -z | xargs -0 sha256sum "
             "| sha256sum")
    digest = subprocess.run(shell, shell=True, cwd=proofs, capture_output=True, text=True,
                            check=True).stdout.split()[0]
    assert digest in (two_builds[0] / "reproducibility.tex").read_text()


def test_text_of_the_pdf_has_the_verdicts_and_the_titles(two_builds: tuple[Path, Path, str]
                                                         ) -> None:
    if shutil.which("pdftotext") is None:
        pytest.skip("pdftotext not on PATH")
    text = subprocess.run(["pdftotext", str(two_builds[0] / "report.pdf"), "-"],
                          capture_output=True, text=True, check=True).stdout
    for expected in ("Key findings", "Corrections", "Methods", "Reproducibility", "Continuity Analysis",
                     "toy2000:thm1.1", "erratum", "References"):
        assert expected in text


def broken_latex() -> str:
    data = sample()
    data["claims"][0]["derived_tex"] = r"\nosuchmacro{1}"
    return json.dumps(data)


def unknown_verdict() -> str:
    data = sample()
    data["claims"][1]["verdict"] = "plausible"
    return json.dumps(data)


def wrong_summary() -> str:
    data = sample()
    data["summary"]["huang2006"]["confirmed"] = 7
    return json.dumps(data)


def bad_truth() -> str:
    data = sample()
    data["claims"][4]["truth"] = {"level": 0, "parameter": "t", "holds": [
        {"lo": {"exact": "sqrt(2)", "decimal": "1.41", "closed": True},
         "hi": {"exact": "2", "decimal": "2", "closed": True}}]}
    return json.dumps(data)


@pytest.mark.parametrize("verdicts, message", [
    ('{"format": "subdivcheck-verdicts/1", "claims": [', "cannot read verdicts"),
    (bad_truth(), "claim toy2000:thm1.1: field 'truth': truth end 'sqrt(2)'"),
    (unknown_verdict(), "claims[1].verdict: 'plausible' is not one of"),
    (wrong_summary(), "summary: disagrees with the verdicts"),
    (broken_latex(), "Undefined control sequence"),
])
def test_malformed_input_fails_and_keeps_the_old_pdf(tmp_path: Path, verdicts: str,
                                                     message: str) -> None:
    (tmp_path / "out").mkdir()
    old = tmp_path / "out" / "report.pdf"
    old.write_bytes(b"%PDF previous report")
    run = build(tmp_path, "out", verdicts)
    assert run.returncode != 0
    assert message in run.stderr
    assert old.read_bytes() == b"%PDF previous report"
