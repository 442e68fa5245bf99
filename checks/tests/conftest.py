"""Shared fixtures: a private copy of the transcriptions and certificates for each test, a
runner for the checker's command line (each transcription text loaded once per session), and the
mutation sweep started in the background."""
from __future__ import annotations

import dataclasses
import importlib.util
import json
import os
import shutil
import subprocess
import sys
import tempfile
from pathlib import Path
from typing import Callable

import pytest

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT / "checks"))
# the Makefile's reproducible-build settings, so that pytest run by hand builds the same bytes
os.environ.setdefault("SOURCE_DATE_EPOCH", "946684800")
os.environ.setdefault("FORCE_SOURCE_DATE", "1")

from subdivcheck import run, transcription  # noqa: E402

_TRANSCRIPTIONS: dict[bytes, transcription.Transcription] = {}


def _load_once(path: Path) -> transcription.Transcription:
    """``transcription.load``, once per text in a session: the checker's front end loads every
    transcription on each run, and most tests check an unchanged copy. The same bytes give the same
    transcription (given the path asked for); a changed text is loaded, and its errors raised, anew."""
    try:
        text = path.read_bytes()
    except OSError:
        return transcription.load(path)  # its own message
    if text not in _TRANSCRIPTIONS:
        _TRANSCRIPTIONS[text] = transcription.load(path)
    return dataclasses.replace(_TRANSCRIPTIONS[text], path=path)


run.load = _load_once


class Workspace:
    """``papers/`` copied and ``proofs/`` linked into a temporary folder (a certificate is copied
    when a test asks for its path: ``certificate``), and ``build/``."""

    def __init__(self, base: Path):
        self.papers = base / "papers"
        self.proofs = base / "proofs"
        self.out = base / "build" / "verdicts.json"
        shutil.copytree(ROOT / "checks" / "papers", self.papers)
        for source in sorted((ROOT / "proofs").rglob("*")):  # 19 MB: linked, not copied, per test
            target = self.proofs / source.relative_to(ROOT / "proofs")
            if source.is_dir():
                target.mkdir(parents=True)
            else:
                target.parent.mkdir(parents=True, exist_ok=True)
                target.symlink_to(source)

    def check(self, *only: str) -> int:
        """Run the checker on the copy: on the given claims only (fast), or on all of them."""
        selection = [arg for claim_id in only for arg in ("--only", claim_id)]
        return run.main(["--papers", str(self.papers), "--proofs", str(self.proofs), "--out",
                         str(self.out), "--jobs", "1", *selection])

    def verdicts(self) -> dict[str, dict]:
        return {c["id"]: c for c in json.loads(self.out.read_text())["claims"]}

    def certificate(self, claim_id: str) -> Path:
        """The path of a claim's certificate in the copy, made a file of its own (no longer a link
        to the repository's proofs/) so that a test may change it."""
        paper, place = claim_id.split(":", 1)
        path = self.proofs / paper / f"{place}.json"
        if path.is_symlink():
            data = path.read_bytes()
            path.unlink()
            path.write_bytes(data)
        return path

    def reject(self, claim_id: str, change: Callable[[dict], None], check: str,
               capsys: pytest.CaptureFixture[str]) -> None:
        """The certificate of ``claim_id``, changed, fails the named check (``assert_caught``) and
        leaves the previous verdicts file as it was."""
        self.out.parent.mkdir(parents=True, exist_ok=True)
        self.out.write_text("previous verdicts\n")
        self.edit_certificate(claim_id, change)
        assert self.check(claim_id) == 1
        assert_caught(capsys.readouterr().err, self.certificate(claim_id), check)
        assert self.out.read_text() == "previous verdicts\n"

    def edit_certificate(self, claim_id: str, change: Callable[[dict], None]) -> None:
        path = self.certificate(claim_id)
        data = json.loads(path.read_text())
        change(data)
        path.write_text(json.dumps(data))

    def drop_claims(self, paper: str, marker: str) -> None:
        """Remove the claims of a transcription whose text contains ``marker``."""
        path = self.papers / f"{paper}.toml"
        head, *blocks = path.read_text().split("\n[[claims]]\n")
        path.write_text(head + "".join("\n[[claims]]\n" + b for b in blocks if marker not in b))

    def edit_claim(self, claim_id: str, old: str, new: str) -> None:
        """Replace ``old`` by ``new`` inside one claim's entry of its transcription."""
        path = self.papers / f"{claim_id.split(':')[0]}.toml"
        head, *blocks = path.read_text().split("\n[[claims]]\n")
        marker = f'id = "{claim_id}"\n'
        matches = [i for i, b in enumerate(blocks) if b.startswith(marker)]
        assert len(matches) == 1 and old in blocks[matches[0]], f"{old!r} not in {claim_id}"
        blocks[matches[0]] = blocks[matches[0]].replace(old, new, 1)
        path.write_text(head + "".join("\n[[claims]]\n" + b for b in blocks))

    def judge_erratum(self, claim_id: str) -> None:
        """Give a claim the transcriber's erratum judgement (``source``, ``severity``) if it has none:
        the checker requires it of every erratum (checks/FORMAT.md, "Origins and verdicts")."""
        path = self.papers / f"{claim_id.split(':')[0]}.toml"
        head, *blocks = path.read_text().split("\n[[claims]]\n")
        marker = f'id = "{claim_id}"\n'
        for i, b in enumerate(blocks):
            if b.startswith(marker) and "\nsource = " not in b:
                blocks[i] = b.replace("\norigin = ", '\nsource = "author"\nseverity = "result"\norigin = ', 1)
        path.write_text(head + "".join("\n[[claims]]\n" + b for b in blocks))

    def edit_transcription(self, old: str, new: str, paper: str = "huang2006") -> None:
        path = self.papers / f"{paper}.toml"
        text = path.read_text()
        assert old in text, f"{old!r} not in the transcription"
        path.write_text(text.replace(old, new, 1))


def assert_caught(message: str, certificate: Path, check: str) -> None:
    """A run failed on ``certificate`` through the named check: the message names the file and the
    check, and is not the checker-defect message of a crash (KeyError, TypeError, ...)."""
    assert str(certificate) in message, message
    assert "checker defect" not in message, message
    assert check in message, message


@pytest.fixture
def workspace(tmp_path: Path) -> Workspace:
    return Workspace(tmp_path)


HAVE = {"sage": importlib.util.find_spec("sage") is not None and
        importlib.util.find_spec("sage.all__sagemath_modules") is not None,
        "tex": shutil.which("latexmk") is not None and shutil.which("pdftotext") is not None}


def pytest_collection_modifyitems(items: list[pytest.Item]) -> None:
    """Skip a test marked ``sage`` or ``tex`` where that tool is missing (markers in pytest.ini);
    a test with neither marker never needs them."""
    for item in items:
        for tool, present in HAVE.items():
            if item.get_closest_marker(tool) and not present:
                item.add_marker(pytest.mark.skip(reason=f"{tool} is not installed"))


SWEEP = [sys.executable, str(ROOT / "bench" / "mutation_sweep.py")]
_background: list[tuple[subprocess.Popen, Path]] = []  # the sweep started for this session, its folder


def pytest_collection_finish(session: pytest.Session) -> None:
    """When the session runs the mutation sweep's tests (marked ``slow``), start the sweep
    (bench/mutation_sweep.py) at once in a process of its own: most tests use one core, so it runs
    beside them on the other (one worker; one per core if the session has no other tests); its
    tests wait for it (``sweep_result``)."""
    sweep_file = [item.path.name == "test_mutation_sweep.py" for item in session.items]
    if session.config.option.collectonly or not any(
            in_file and item.get_closest_marker("slow") for in_file, item in zip(sweep_file, session.items)):
        return
    jobs = 1 if not all(sweep_file) else os.cpu_count() or 1
    folder = Path(tempfile.mkdtemp(prefix="subdivcheck-sweep-"))
    with (folder / "stderr").open("w") as log:
        process = subprocess.Popen([*SWEEP, "--jobs", str(jobs), "--json", str(folder / "sweep.json")],
                                   stdout=subprocess.DEVNULL, stderr=log)
    _background.append((process, folder))


def sweep_result(timeout: float) -> tuple[int, str, Path]:
    """The background sweep's exit status, stderr and JSON file, once it has ended."""
    process, folder = _background[0]
    return process.wait(timeout=timeout), (folder / "stderr").read_text(), folder / "sweep.json"


def pytest_sessionfinish(session: pytest.Session) -> None:
    """Stop the background sweep if it still runs (the session ended early); remove its folder."""
    for process, folder in _background:
        if process.poll() is None:
            process.kill()
            process.wait()
        shutil.rmtree(folder, ignore_errors=True)
