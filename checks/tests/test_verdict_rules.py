"""Origins and verdict rules (issue 11): every claim has an ``origin``; an erratum needs the
transcriber's ``source`` and ``severity``; a ``refuted`` verdict needs a certified counterexample; the
headline counts are of printed claims. Each failure names the claim."""
from __future__ import annotations

import json

import pytest

from subdivcheck import verdicts
from subdivcheck.outcome import Outcome

C = "huang2006:"


@pytest.mark.parametrize("old, new, message", [
    ('origin = "printed"\n', "", "missing field(s) origin"),
    ('origin = "printed"\n', 'origin = "quoted"\n', "origin must be one of"),
    ('source = "text"\nseverity = "artefact"\n', 'source = "text"\n', "needs both 'source' and 'severity'"),
    ('source = "text"\n', 'source = "ocr"\n', "source must be one of"),
    ('severity = "artefact"\n', 'severity = "typo"\n', "severity must be one of"),
])
def test_malformed_judgement_is_a_transcription_error(workspace, capsys, old, new, message):
    workspace.edit_claim(C + "sec3.a0", old, new)
    before = workspace.out.exists()
    assert workspace.check(C + "sec3.a0") == 1
    err = capsys.readouterr().err
    assert message in err and "huang2006.toml: claim huang2006:sec3.a0" in err, err
    assert workspace.out.exists() == before


def test_erratum_without_source_and_severity_fails(workspace, capsys):
    workspace.edit_claim(C + "sec3.a0", 'source = "text"\nseverity = "artefact"\n', "")
    assert workspace.check(C + "sec3.a0") == 1
    err = capsys.readouterr().err
    assert "huang2006:sec3.a0: verdict erratum, but the transcription gives no 'source' and 'severity'" in err, err


def test_refuted_without_counterexample_fails(workspace, monkeypatch, capsys):
    """A kind that said ``refuted`` without naming its counterexample is stopped by the checker."""
    real = verdicts.COMPARE["mask"]

    def refuting(claim, scheme, certificate):
        real(claim, scheme, certificate)
        return Outcome("refuted", "p", "d", None, None, "no witness given")

    monkeypatch.setitem(verdicts.COMPARE, "mask", refuting)
    assert workspace.check(C + "sec2.2.four_point.mask") == 1
    err = capsys.readouterr().err
    assert "huang2006:sec2.2.four_point.mask: verdict refuted without a counterexample" in err, err


def test_continuity_refutation_needs_a_refuted_cell(workspace, capsys):
    """For continuity certificates the counterexample is a refuted cell of a product: with every
    cell's decision cleared the certificate no longer verifies (the checker re-decides each cell)."""
    claim = C + "thm3.2"
    workspace.edit_certificate(claim, lambda d: [c.__setitem__("refuted", False)
                                                 for r in d["refutations"] for c in r["cells"]])
    assert workspace.check(claim) == 1
    assert "decision at sample" in capsys.readouterr().err


def test_entries_carry_origin_notes_and_judgement(workspace):
    ids = [C + "sec3.a0", C + "sec2.2.six_point.mask", "sun_qi2023:lemma1.ex.cubic", "sun_qi2023:lemma1"]
    assert workspace.check(*ids) == 0
    v = workspace.verdicts()
    assert v[C + "sec3.a0"]["verdict"] == "erratum"
    assert (v[C + "sec3.a0"]["source"], v[C + "sec3.a0"]["severity"]) == ("text", "artefact")
    assert "OCR misreading" in v[C + "sec3.a0"]["transcriber_note"]
    assert "Transcriber:" not in v[C + "sec3.a0"]["note"]
    assert v[C + "sec2.2.six_point.mask"]["origin"] == "reconstructed"
    assert "source" not in v[C + "sec2.2.six_point.mask"]
    # a cited lemma tried on an example is supported; the example itself is one decided instance
    assert (v["sun_qi2023:lemma1"]["origin"], v["sun_qi2023:lemma1"]["verdict"]) == ("cited", "supported")
    assert (v["sun_qi2023:lemma1.ex.cubic"]["origin"], v["sun_qi2023:lemma1.ex.cubic"]["verdict"]) == \
        ("example", "confirmed")
    data = json.loads(workspace.out.read_text())
    assert data["summary"]["huang2006"]["erratum"] == 1 and sum(data["summary"]["huang2006"].values()) == 1
    assert data["summary"]["sun_qi2023"] == dict.fromkeys(data["summary"]["sun_qi2023"], 0)
    assert data["summary_by_origin"]["sun_qi2023"]["cited"]["supported"] == 1
    assert data["summary_by_origin"]["sun_qi2023"]["example"]["confirmed"] == 1


def test_identity_line_that_uses_earlier_lines_is_an_erratum(workspace):
    """Sun and Qi's S'''(1) line is not an identity (it silently uses S'(1) = 0): an erratum, not
    ``confirmed``; with the exact Leibniz value printed it is confirmed."""
    claim = "sun_qi2023:thm1.proof.s3"
    assert workspace.check(claim) == 0
    entry = workspace.verdicts()[claim]
    assert entry["verdict"] == "erratum" and entry["note"].startswith("Not an identity")
    # by hand: S''' = a''' b + 3 a'' b' + 3 a' b'' + a b''' with b(1) = 1, b'(1) = 0, b''(1) = 2 M2,
    # b'''(1) = -6 M2
    workspace.edit_claim(claim, 'value = "A0*(-6*M2) + A3"', 'value = "A0*(-6*M2) + 6*A1*M2 + A3"')
    assert workspace.check(claim) == 0
    assert workspace.verdicts()[claim]["verdict"] == "confirmed"


def test_unavailable_statement_is_open_without_certificate(workspace, capsys):
    claim = C + "intro.kobbelt"
    assert workspace.check(claim) == 0
    entry = workspace.verdicts()[claim]
    assert (entry["verdict"], entry["certificate"], entry["origin"]) == ("open", None, "cited")
    assert entry["note"].startswith("Kobbelt's refinement and boundary rules are not printed")
    workspace.edit_claim(claim, "published = { reason = ", "published = { why = ")
    assert workspace.check(claim) == 1
    assert "claim huang2006:intro.kobbelt: 'published' must have reason" in capsys.readouterr().err


def test_unreadable_cell_is_open_with_the_derived_value(workspace):
    claim = "sun_qi2023:table5.row3.alphas"
    assert workspace.check(claim) == 0
    entry = workspace.verdicts()[claim]
    assert entry["verdict"] == "open" and entry["published"] == "unreadable in the source text"
    solved = [eq["equation"][0]["polynomial"]["var"] for eq in entry["derived"]]  # values.py equations
    assert solved == ["alpha1", "alpha2"] and "alpha1 = " in entry["note"]


def test_interpolation_of_a_table_row(workspace):
    """Table 2, row 1 is the four-point scheme: S(z) + S(-z) = 2; printed as not interpolatory the
    claim becomes an erratum (with the judgement the rule asks for)."""
    claim = "sun_qi2023:table2.row1.interpolatory"
    assert workspace.check(claim) == 0
    assert workspace.verdicts()[claim]["verdict"] == "confirmed"
    workspace.edit_claim(claim, "published = { interpolatory = true }",
                         'source = "author"\nseverity = "result"\npublished = { interpolatory = false }')
    assert workspace.check(claim) == 0
    assert workspace.verdicts()[claim]["verdict"] == "erratum"


def test_every_kind_registers_its_check_once():
    """Each kind module registers its checks itself (kinds.kind); together they cover every kind
    the transcriptions may use, and a second registration of a name is refused."""
    import pytest

    from subdivcheck import kinds, verdicts
    from subdivcheck.transcription import KINDS, NO_CERTIFICATE

    assert set(verdicts.COMPARE) == set(KINDS) - NO_CERTIFICATE
    with pytest.raises(RuntimeError, match="claim kind 'mask' is registered twice"):
        kinds.kind("mask")(lambda claim, scheme, certificate: None)
