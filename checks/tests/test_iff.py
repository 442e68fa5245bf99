"""Huang's central claims (kinds/iff.py): the witness of a sufficiency counterexample and the
instances of a necessity check are re-verified; corrupting either is caught by the named check, and
an altered published value changes the verdict (ALTERATIONS in test_huang_kinds.py)."""
from __future__ import annotations

import copy
import json

import pytest
from subdivcheck.exact import CertificateError
from subdivcheck.kinds import smoothness
from subdivcheck.transcription import load
from subdivcheck.run import check_groups

from conftest import ROOT
from test_huang_kinds import keep_only, set_in

C = "huang2006:"


def _witness(index: int, **change):
    def edit(d: dict) -> None:
        d["instances"][index]["witness"].update(change)
    return edit


CORRUPTIONS = {
    # at 1/3 Step 4 fails at level 1 (Theorem 3.2's set is (0, 1/4))
    "witness value": (C + "thm1.if", _witness(1, value="1/3"), "Step 4 does not hold at the witness 1/3"),
    # T_0 alone has spectral radius < 1 at 1/5 (only T_0 T_1 reaches 1 there)
    "witness word": (C + "sec2.1.step4.sufficiency", _witness(0, word=[0]), "rho(T_0) < 1 at the witness 1/5"),
    "witness mask": (C + "sec1.2.maximal_range",
                     lambda d: d["instances"][0]["mask"]["coeffs"].__setitem__(3, ["2"]),
                     "the certificate's mask is not the mask of the printed rules"),
    "instances": (C + "thm2.if", lambda d: d["instances"].pop(0), "the certificate's instances are not the claim's"),
    "necessity instances": (C + "thm1.only_if", set_in(["instances", 0, "continuity"], "huang2006:thm3.2"),
                            "the certificate's instances are not the claim's"),
}


@pytest.mark.parametrize("name", sorted(CORRUPTIONS))
def test_corrupt_certificate_is_rejected(workspace, capsys, name):
    claim_id, change, message = CORRUPTIONS[name]
    keep_only(workspace, {claim_id})
    assert workspace.check() == 0
    workspace.edit_certificate(claim_id, change)
    assert workspace.check() == 1
    err = capsys.readouterr().err
    assert str(workspace.certificate(claim_id)) in err and message in err, err


def test_necessity_reads_the_referenced_certificates(workspace, capsys):
    """A corrupted continuity certificate of Theorem 3.2 makes Theorem 1's 'only if' fail to verify."""
    keep_only(workspace, {C + "thm1.only_if"})
    workspace.edit_certificate(C + "thm3.2", lambda d: d["pieces"].pop(0))
    assert workspace.check() == 1
    assert "the certified union differs" in capsys.readouterr().err


def test_verdicts_and_counterexample(workspace):
    ids = {C + "thm1.if", C + "thm1.only_if", C + "thm2.if", C + "sec2.1.step4.sufficiency"}
    keep_only(workspace, ids)
    assert workspace.check() == 0
    v = workspace.verdicts()
    assert v[C + "thm1.if"]["verdict"] == "refuted"
    assert v[C + "thm1.if"]["counterexample"].startswith("four_point at theta = 1/5: Step 4 holds at level 1")
    assert v[C + "sec2.1.step4.sufficiency"]["verdict"] == "refuted"
    assert v[C + "thm1.only_if"]["verdict"] == "supported"
    assert v[C + "thm2.if"]["verdict"] == "open" and "Searched: three_point_ternary C^0" in v[C + "thm2.if"]["note"]


def test_shared_certificates_are_verified_once_per_group():
    """Theorem 1's 'only if' and the continuity and criterion claims it names are one worker's group;
    there a certificate verified for one claim is not verified again for the other, while a copy
    with any change (other content) is verified anew and caught."""
    transcription = load(ROOT / "checks/papers/huang2006.toml")
    group = next(g for g in check_groups(transcription.claims) if C + "thm1.only_if" in {c.id for c in g})
    assert {C + "thm3.2", C + "thm3.2.criterion", C + "thm4.4"} <= {c.id for c in group}
    scheme = transcription.schemes[next(c for c in group if c.id == C + "thm3.2").scheme]
    certificate = json.loads((ROOT / "proofs/huang2006/thm3.2.json").read_text())
    facts = smoothness.verify(scheme, certificate)
    assert smoothness.verify(scheme, copy.deepcopy(certificate)) is facts
    certificate["pieces"].pop(0)
    with pytest.raises(CertificateError, match="the certified union differs"):
        smoothness.verify(scheme, certificate)
