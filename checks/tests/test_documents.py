"""The documents the code cites are in the repository: every ``docs/DESIGN.md, "<section>"``
reference names a section of it, and the transcriptions cite the papers, not a file elsewhere."""
from __future__ import annotations

import re
import tomllib

from conftest import ROOT

DESIGN = ROOT / "docs" / "DESIGN.md"


def test_design_references_name_its_sections() -> None:
    headings = [line.lstrip("#").strip().lower() for line in DESIGN.read_text().splitlines() if line.startswith("#")]
    sources = sorted((ROOT / "checks" / "subdivcheck").rglob("*.py")) + sorted((ROOT / "sage").rglob("*.py"))
    cited = 0
    for path in sources:
        text = re.sub(r"\s+", " ", path.read_text())
        assert not re.search(r"(?<![/\w])DESIGN\.md", text), f"{path}: cite docs/DESIGN.md"
        for section in re.findall(r'docs/DESIGN\.md, "?([^")]+)"?\)', text):
            cited += 1
            assert any(h.startswith(section.strip().lower()) for h in headings), f"{path}: {section!r}"
    assert cited >= 5


def test_transcriptions_cite_the_papers() -> None:
    for path in sorted((ROOT / "checks" / "papers").glob("*.toml")):
        paper = tomllib.loads(path.read_text())["paper"]
        assert "shared/" not in path.read_text(), path
        assert paper["authors"].split()[0] in paper["source"] and "20" in paper["source"], path
