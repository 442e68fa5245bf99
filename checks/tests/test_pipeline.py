"""The pipeline around the checks: a single-claim run never replaces the full verdicts, `make`
re-checks a partial verdicts file, the report refuses one, a crash while checking is reported as a
checker defect (not as a certificate that does not verify), and progress goes to stderr."""
from __future__ import annotations

import io
import json
import os
import shutil
import subprocess
import sys
from pathlib import Path

import pytest
import sympy

from conftest import ROOT
from subdivcheck import report, verdicts
from subdivcheck.progress import Progress
from subdivcheck.transcription import load

README_COMMAND = ["-m", "subdivcheck.verdicts", "--only", "huang2006:thm3.2"]
ENV = {**os.environ, "PYTHONPATH": str(ROOT / "checks")}


def test_readme_names_the_single_claim_command() -> None:
    assert "python -m subdivcheck.verdicts --only ID" in (ROOT / "README.md").read_text()


def test_a_single_claim_is_printed_and_nothing_is_written(tmp_path: Path) -> None:
    """The README's command, run where build/ would be written: the entry on stdout, no file."""
    (tmp_path / "checks").mkdir()
    (tmp_path / "checks" / "papers").symlink_to(ROOT / "checks" / "papers")
    (tmp_path / "proofs").symlink_to(ROOT / "proofs")
    run = subprocess.run([sys.executable, *README_COMMAND], cwd=tmp_path, env=ENV, capture_output=True,
                         text=True, timeout=300)
    assert run.returncode == 0, run.stderr
    entry = json.loads(run.stdout)
    assert entry["id"] == "huang2006:thm3.2" and entry["certificate"] == "proofs/huang2006/thm3.2.json"
    assert not (tmp_path / "build").exists()


def test_a_partial_file_is_marked_and_a_full_run_is_complete(workspace) -> None:
    assert workspace.check("huang2006:sec2.2.four_point.width") == 0
    assert json.loads(workspace.out.read_text())["complete"] is False
    (workspace.papers / "sun_qi2023.toml").unlink()  # a full run over a one-claim transcription
    path = workspace.papers / "huang2006.toml"
    head, *blocks = path.read_text().split("\n[[claims]]\n")
    path.write_text(head + "".join("\n[[claims]]\n" + b for b in blocks
                                   if b.startswith('id = "huang2006:sec2.2.four_point.width"')))
    assert workspace.check() == 0
    result = json.loads(workspace.out.read_text())
    assert result["complete"] is True and [c["id"] for c in result["claims"]] == ["huang2006:sec2.2.four_point.width"]


def make_dry_run(tmp_path: Path, verdicts_text: str) -> str:
    """What `make -n build/verdicts.json` would do with the given verdicts file, all else up to date."""
    shutil.copy(ROOT / "Makefile", tmp_path / "Makefile")
    (tmp_path / "build").mkdir()
    (tmp_path / "build" / "derive.stamp").touch()
    (tmp_path / "build" / "verdicts.json").write_text(verdicts_text)
    run = subprocess.run(["make", "-n", "-o", ".venv/.installed", "-o", "build/derive.stamp",
                          "build/verdicts.json"], cwd=tmp_path, capture_output=True, text=True, timeout=60)
    assert run.returncode == 0, run.stderr
    return run.stdout


def test_make_checks_again_over_a_partial_verdicts_file(tmp_path: Path) -> None:
    assert "subdivcheck.run" in make_dry_run(tmp_path, '{\n "claims": [],\n "complete": false,\n}\n')


def test_make_keeps_a_complete_verdicts_file(tmp_path: Path) -> None:
    assert "subdivcheck.run" not in make_dry_run(tmp_path, '{\n "claims": [],\n "complete": true,\n}\n')


def test_the_report_refuses_a_partial_verdicts_file(tmp_path: Path) -> None:
    path = tmp_path / "verdicts.json"
    path.write_text(json.dumps({"format": report.FORMAT, "complete": False, "papers": [], "claims": []}))
    with pytest.raises(report.ReportError, match="partial verdicts file"):
        report.load(path)


def test_a_missing_field_is_a_checker_defect_not_a_verdict(workspace, capsys) -> None:
    """A certificate without a field the check reads crashes the check (KeyError): the run stops,
    and the message says it is a defect of the checker, with the exception's type."""
    claim_id = "huang2006:sec3.m3"
    workspace.edit_certificate(claim_id, lambda d: d.pop("steps"))
    assert workspace.check(claim_id) == 1
    message = capsys.readouterr().err
    assert f"{workspace.certificate(claim_id)}: checker defect while checking {claim_id}: KeyError" in message
    assert "does not verify" not in message


@pytest.mark.parametrize("error", [KeyError("x"), TypeError("x"), IndexError("x"), ValueError("x"),
                                   sympy.PolynomialError("x"), ZeroDivisionError("x")])
def test_every_crash_is_a_checker_defect(workspace, capsys, monkeypatch, error) -> None:
    def crash(*_: object) -> None:
        raise error
    monkeypatch.setitem(verdicts.COMPARE, "width", crash)
    assert workspace.check("huang2006:sec2.2.four_point.width") == 1
    assert f"checker defect while checking huang2006:sec2.2.four_point.width: {type(error).__name__}" \
        in capsys.readouterr().err


class Terminal(io.StringIO):
    def isatty(self) -> bool:
        return True


def test_progress_lines_in_a_log_and_a_bar_on_a_terminal() -> None:
    log = io.StringIO()
    progress = Progress("check", {"a": 2, "b": 1}, stream=log, interval=0.0)
    for group in ("a", "b", "a"):
        progress.done(group)
    progress.close()
    assert log.getvalue().splitlines() == ["check: a 1/2, b 0/1", "check: a 1/2, b 1/1", "check: a 2/2, b 1/1"]
    terminal = Terminal()
    progress = Progress("check", {"a": 2}, stream=terminal)
    progress.done("a")
    assert terminal.getvalue() == "\rcheck: a [" + "#" * 10 + "." * 10 + "] 1/2"
    progress.close()
    assert terminal.getvalue().endswith("\r")


def test_progress_can_be_silent() -> None:
    log = Terminal()
    progress = Progress("check", {"a": 1}, stream=log, enabled=False)
    progress.done("a")
    progress.close()
    assert log.getvalue() == ""


def _copy_of_the_repository(target: Path) -> None:
    """The tracked files (modification times kept, so nothing looks newer than it is) and the venv.
    The figures of the repository's own report (`make test` builds it first) are copied too: the
    report reuses a figures PDF only when its sources hash the same (report.build_figures), so they
    save a pdflatex run and change nothing else; without them the figures are built here."""
    files = subprocess.run(["git", "ls-files"], cwd=ROOT, capture_output=True, text=True, check=True).stdout
    for name in files.splitlines():
        (target / name).parent.mkdir(parents=True, exist_ok=True)
        shutil.copy2(ROOT / name, target / name)
    (target / ".venv").symlink_to((ROOT / ".venv").resolve())
    (target / "build").mkdir()
    (target / "build" / "derive.stamp").touch()  # proofs/ are the committed derivation (make reproduce)
    if (ROOT / "build" / "figures" / "figures.sha256").is_file():
        shutil.copytree(ROOT / "build" / "figures", target / "build" / "figures")


@pytest.mark.tex
def test_make_verify_after_the_readme_single_claim_command_gives_the_full_report(tmp_path: Path) -> None:
    _copy_of_the_repository(tmp_path)
    command = [str(tmp_path / ".venv" / "bin" / "python"), *README_COMMAND]
    env = {**ENV, "PYTHONPATH": str(tmp_path / "checks")}
    assert subprocess.run(command, cwd=tmp_path, env=env, capture_output=True, timeout=300).returncode == 0
    assert not (tmp_path / "build" / "verdicts.json").exists()
    # even when told to write there, the partial file is not taken for the result
    assert subprocess.run([*command, "--out", "build/verdicts.json"], cwd=tmp_path, env=env,
                          capture_output=True, timeout=300).returncode == 0
    # the copy's .venv is the repository's: never remade from here (the launcher would name the copy)
    run = subprocess.run(["make", "--no-print-directory", "-o", ".venv/.installed", "-o", ".venv/bin/subdivcheck",
                          "verify"], cwd=tmp_path, capture_output=True, text=True, timeout=1800)
    assert run.returncode == 0, run.stdout + run.stderr
    result = json.loads((tmp_path / "build" / "verdicts.json").read_text())
    total = sum(len(load(path).claims) for path in (tmp_path / "checks" / "papers").glob("*.toml"))
    assert result["complete"] is True and len(result["claims"]) == total > 100
    assert (tmp_path / "build" / "report.pdf").read_bytes().startswith(b"%PDF")
    assert f"report: {total} claims" in run.stdout
