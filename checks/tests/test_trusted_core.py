"""The trusted core (the import closure of ``subdivcheck.verdicts``) imports nothing of the layers
above it (the front end, the notes, the progress display, the report), and every note a kind gives as
facts has its writer in the notes layer."""
from __future__ import annotations

import re
import subprocess
import sys

from conftest import ROOT
from subdivcheck import notes
from subdivcheck.outcome import Note

ABOVE = ("run", "notes", "progress", "cli", "analysis", "figures", "figures_region", "report", "report_certs",
         "report_exact", "report_findings", "report_tables", "report_tex", "report_values")


def test_the_core_imports_no_layer_above_it() -> None:
    probe = "import sys, subdivcheck.verdicts; print(' '.join(sorted(sys.modules)))"
    loaded = subprocess.run([sys.executable, "-c", probe], cwd=ROOT, capture_output=True, text=True, check=True,
                            env={"PYTHONPATH": str(ROOT / "checks"), "PATH": ""}).stdout.split()
    assert "subdivcheck.kinds.symbol" in loaded  # the probe sees the kinds the registry imports
    assert [m for m in ABOVE if f"subdivcheck.{m}" in loaded] == []


def test_every_note_a_kind_names_has_exactly_one_writer() -> None:
    named = {name for path in sorted((ROOT / "checks" / "subdivcheck" / "kinds").glob("*.py"))
             for name in re.findall(r'Note\("([a-z0-9_.]+)"', path.read_text(encoding="utf-8"))}
    assert named and named == set(notes.WRITERS)  # none missing, none unused


def test_a_note_given_as_facts_is_written_and_a_sentence_kept() -> None:
    facts = Note("construction.condition", {"necessary": True})
    assert notes.written({"id": "x", "note": facts})["note"].endswith(", so (**) is also necessary.")
    assert notes.written({"id": "x", "note": "As printed."}) == {"id": "x", "note": "As printed."}
