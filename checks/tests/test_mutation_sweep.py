"""The mutation sweep (bench/mutation_sweep.py): one changed number per field kind, in one
certificate of every claim kind. It reports every mutant the checker does not notice (as a pytest
warning, per kind) and every mutant caught only by a crash; both lists must become empty (issue 15,
item 6: each field verified, used as a witness, or removed), so those tests are expected to fail
until then, and fail loudly (strict) once they pass."""
from __future__ import annotations

import json
import sys
import warnings
from collections import defaultdict
from pathlib import Path

import pytest

from conftest import ROOT, sweep_result


@pytest.fixture(scope="module")
def sweep() -> list[dict]:
    """The sweep's rows (conftest starts it in the background when the session begins)."""
    status, stderr, out = sweep_result(timeout=3600)
    assert status == 0, stderr[-3000:]
    return json.loads(out.read_text())


def by_kind(rows: list[dict], outcome: str) -> dict[str, list[str]]:
    found: dict[str, list[str]] = defaultdict(list)
    for row in rows:
        if row["outcome"] == outcome:
            found[row["kind"]].append(f"{row['claim']} {row['field']}")
    return dict(found)


@pytest.mark.slow
def test_the_sweep_covers_every_kind_and_reports_survivors(sweep: list[dict]) -> None:
    from subdivcheck.transcription import load

    kinds = {c.kind for path in (ROOT / "checks" / "papers").glob("*.toml") for c in load(path).claims
             if (ROOT / "proofs" / c.paper / f"{c.id.split(':', 1)[1]}.json").exists()}
    assert {row["kind"] for row in sweep} == kinds
    assert not [row for row in sweep if row["outcome"] == "timeout"]
    for kind, fields in sorted(by_kind(sweep, "survived").items()):
        warnings.warn(f"mutation survivors, kind {kind}: {'; '.join(fields)}", stacklevel=1)


@pytest.mark.slow
def test_no_mutant_is_caught_only_by_a_crash(sweep: list[dict]) -> None:
    assert by_kind(sweep, "defect") == {}


@pytest.mark.slow
@pytest.mark.xfail(strict=True, reason="the survivors left are still-valid proofs in the smoothness family "
                   "(another polytope vertex, a sample in the same cell, a word with the same characteristic "
                   "polynomial), each re-verified by the checker")
def test_every_number_in_a_certificate_is_checked(sweep: list[dict]) -> None:
    assert by_kind(sweep, "survived") == {}


def test_the_sweep_recognises_a_change_it_should() -> None:
    """The sweep's own classification, on a mutant every check must catch (a mask coefficient)."""
    sys.path.insert(0, str(ROOT / "bench"))
    import mutation_sweep

    assert mutation_sweep.bump("3/7") == "4/7" and mutation_sweep.bump(-2) == -1
    assert mutation_sweep.bump("1/3 3/4") == "2/3 3/4" and mutation_sweep.bump("0.19") == "1.19"
    assert mutation_sweep.field_kind(("pieces", 3, "gamma")) == "pieces[].gamma"
    assert mutation_sweep.classify("error", "x: checker defect while checking y", {}) == "defect"
    assert mutation_sweep.classify("ok", {"verdict": "confirmed"}, {"verdict": "erratum"}) == "changed"
    assert Path(mutation_sweep.__file__).parent == ROOT / "bench"
