"""Statements of the introductions, Section 1.1 and Remark 6 (kinds/background.py, and the ``mask``
kind's ``at``): a corrupted certificate is caught by the named check, and an altered published value
changes the verdict with the note saying why."""
from __future__ import annotations

import pytest

from test_huang_kinds import keep_only, set_in

C = "huang2006:"

CORRUPTIONS = {
    "bspline coefficient": (C + "intro.chaikin", set_in(["splines", 0, "coefficients", 1], "1/2"),
                            "the two-scale relation fails on [1/2, 1]"),
    "bspline piece": (C + "intro.chaikin", set_in(["splines", 0, "pieces", 0, "coeffs"], ["0", "0", "1"]),
                      "the pieces are not those of the cardinal B-spline of degree 2"),
    "stencil sum": (C + "sec1.1.stencil_sums", set_in(["schemes", 0, "sums", 1], {"vars": ["theta"], "coeffs": ["2"]}),
                    "the stencil sums of four_point differ from its mask"),
    "stencil mask": (C + "sec1.1.stencil_sums", set_in(["schemes", 2, "mask", "coeffs", 0], ["2"]),
                     "the certificate's mask is not the mask of the printed rules"),
    "tradeoff instances": (C + "sec4.tradeoff", set_in(["instances", 0, "precision"], C + "remark6.special_precision"),
                           "the certificate's instances are not the claim's"),
}


@pytest.mark.parametrize("name", sorted(CORRUPTIONS))
def test_corrupt_certificate_is_rejected(workspace, capsys, name):
    claim_id, change, message = CORRUPTIONS[name]
    workspace.reject(claim_id, change, message, capsys)


def test_tradeoff_reads_the_named_certificates(workspace, capsys):
    """Naming another scheme's precision claim is caught where that certificate is loaded."""
    keep_only(workspace, {C + "sec4.tradeoff"})
    workspace.edit_certificate(C + "sec4.tradeoff", set_in(["instances", 0, "precision"], C + "remark5.precision"))
    assert workspace.check() == 1
    err = capsys.readouterr().err
    assert f"{workspace.certificate(C + 'remark5.precision')}: certificate field 'scheme' is not 'six_point_ternary'" in err, err


ALTERATIONS = {
    # the published symbol 2((1+z)/2)^3 is the Chaikin mask; 2((1+2z)/3)^3 is not
    "chaikin symbol": (C + "intro.chaikin", 'base = "(1+z)/2"', 'base = "(1+2*z)/3"', "erratum",
                       "the published symbol gives [2/27, 4/9, 8/9, 16/27]"),
    "dd4 member": (C + "intro.dd4.mask", '"9/16", "1"', '"8/16", "1"', "erratum",
                   "The printed mask differs from the mask of the printed rules at theta = 1/16."),
    "dd6 degree": (C + "intro.dd6.reproduction", "degree = 5,", "degree = 4,", "erratum",
                   "The scheme reproduces polynomials of degree 5 at theta = 3/256."),
    "stencil sums": (C + "sec1.1.stencil_sums", "holds = true", "holds = false", "erratum",
                     "sum_i m_(ai+l) = 1 for every l"),
    "tradeoff precision": (C + "sec4.tradeoff", "precision = [4, 5]", "precision = [4, 4]", "erratum",
                           "Reproduction by refining samples"),
    "tradeoff continuity": (C + "sec4.tradeoff", "continuity = [3, 2]", "continuity = [3, 3]", "erratum",
                            "the product T_"),
}


@pytest.mark.parametrize("name", sorted(ALTERATIONS))
def test_altered_published_value_changes_the_verdict(workspace, name):
    claim_id, old, new, verdict, message = ALTERATIONS[name]
    keep_only(workspace, {claim_id})
    assert workspace.check() == 0
    assert workspace.verdicts()[claim_id]["verdict"] == "confirmed"
    workspace.edit_claim(claim_id, old, new)
    workspace.judge_erratum(claim_id)
    assert workspace.check() == 0
    entry = workspace.verdicts()[claim_id]
    assert entry["verdict"] == verdict and message in entry["note"], entry


def test_necessity_of_the_stencil_sums_is_a_citation(workspace):
    keep_only(workspace, {C + "sec1.1.stencil_necessity"})
    assert workspace.check() == 0
    entry = workspace.verdicts()[C + "sec1.1.stencil_necessity"]
    assert entry["verdict"] == "open" and entry["origin"] == "cited" and entry["certificate"] is None


def test_column_indexing(workspace, capsys):
    """As printed (row ak+1) an erratum naming two entries the row would merge; ak+i+2 (another origin)
    is right; a certificate of another width is rejected."""
    claim_id = C + "sec1.1.indexing"
    keep_only(workspace, {claim_id})
    assert workspace.check() == 0
    entry = workspace.verdicts()[claim_id]
    assert entry["verdict"] == "erratum" and entry["source"] == "text" and entry["derived"] == "a*k + i"
    assert "m_0 = -theta and m_1 = 0 of four_point would both be the entry M_(1, 0)" in entry["note"], entry
    workspace.edit_claim(claim_id, 'row = "a*k+1"', 'row = "a*k+i+2"')
    assert workspace.check() == 0
    assert workspace.verdicts()[claim_id]["verdict"] == "confirmed"
    workspace.reject(claim_id, set_in(["width"], 6), "width differs from the mask", capsys)


def test_general_statements_are_supported(workspace):
    """Riesenfeld's B-splines of every degree (checked for n = 1..5: binomial masks over 2^n) and the
    pseudo-splines' degree 2l + 1 are general statements: `supported` on their instances."""
    riesenfeld, pseudo = "sun_qi2023:intro.riesenfeld", "sun_qi2023:intro.pseudo_spline.l2"
    assert workspace.check(riesenfeld, pseudo) == 0
    v = workspace.verdicts()
    assert v[riesenfeld]["verdict"] == "supported" and v[riesenfeld]["origin"] == "cited"
    assert "[1/8, 1/2, 3/4, 1/2, 1/8]" in v[riesenfeld]["derived"]
    assert v[pseudo]["verdict"] == "supported" and v[pseudo]["derived"] == 5
