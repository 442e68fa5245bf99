"""Shared fixtures: a private copy of the transcriptions and certificates for each test, and a
runner for the checker's command line."""
from __future__ import annotations

import json
import shutil
import sys
from pathlib import Path
from typing import Callable

import pytest

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT / "checks"))

from subdivcheck import verdicts  # noqa: E402


class Workspace:
    """``papers/``, ``proofs/`` and ``build/`` copied into a temporary folder."""

    def __init__(self, base: Path):
        self.papers = base / "papers"
        self.proofs = base / "proofs"
        self.out = base / "build" / "verdicts.json"
        shutil.copytree(ROOT / "checks" / "papers", self.papers)
        shutil.copytree(ROOT / "proofs", self.proofs)

    def check(self, *only: str) -> int:
        """Run the checker on the copy: on the given claims only (fast), or on all of them."""
        selection = [arg for claim_id in only for arg in ("--only", claim_id)]
        return verdicts.main(["--papers", str(self.papers), "--proofs", str(self.proofs), "--out",
                              str(self.out), "--jobs", "1", *selection])

    def verdicts(self) -> dict[str, dict]:
        return {c["id"]: c for c in json.loads(self.out.read_text())["claims"]}

    def certificate(self, claim_id: str) -> Path:
        paper, place = claim_id.split(":", 1)
        return self.proofs / paper / f"{place}.json"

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


@pytest.fixture
def workspace(tmp_path: Path) -> Workspace:
    return Workspace(tmp_path)
