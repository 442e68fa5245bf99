"""Every kind of published value: altering the transcription changes the verdict."""
from __future__ import annotations

import pytest

C = "huang2006:"

ALTERATIONS = {
    "mask": (C + "sec2.2.four_point.mask", '"1", "1/2 + theta", "0", "-theta"] }', '"1", "1/2 - theta", "0", "-theta"] }'),
    "width": (C + "sec2.2.four_point.width", "published = { width = 7, arity = 2 }", "published = { width = 8, arity = 2 }"),
    "order": (C + "sec2.2.four_point.order", "published = { orders = [7] }", "published = { orders = [5] }"),
    "matrix entry": (C + "sec2.2.four_point.local_matrix", '["0", "0", "1", "0", "0", "0", "0"],',
                     '["0", "0", "1", "a0", "0", "0", "0"],'),
    "eigenvalue": (C + "sec2.2.four_point.eigenvalues", '"2*theta", "-theta"', '"3*theta", "-theta"'),
    "factorization d_k": (C + "sec2.2.four_point.factorization", "(1 - 4*theta)*z^2", "(1 - 3*theta)*z^2"),
    "factorization k": (C + "sec2.2.four_point.at_most_c1", "published = { k = 1 }", "published = { k = 2 }"),
    "criterion endpoint": (C + "thm3.2.criterion", 'published = { set = "(0, 1/4)" }',
                           'published = { set = "(0, (-1 + sqrt(5))/8)" }'),
    "special value": (C + "remark2.factorization", 'published = { at = "1/16", k = 3',
                      'published = { at = "1/8", k = 3'),
    "special criterion level": (C + "remark2.continuity.criterion", 'published = { at = "1/16", level = 1 }',
                                'published = { at = "1/16", level = 2 }'),
    "precision": (C + "remark2.precision", 'published = { at = "1/16", degree = 3 }',
                  'published = { at = "1/16", degree = 5 }'),
}


@pytest.mark.parametrize("name", sorted(ALTERATIONS))
def test_altered_value_is_an_erratum(workspace, name):
    claim_id, old, new = ALTERATIONS[name]
    assert workspace.check(claim_id) == 0
    assert workspace.verdicts()[claim_id]["verdict"] == "confirmed"
    workspace.edit_transcription(old, new)
    workspace.judge_erratum(claim_id)
    assert workspace.check(claim_id) == 0
    assert workspace.verdicts()[claim_id]["verdict"] == "erratum"


def test_corrected_eigenvalue_list_is_confirmed(workspace):
    """Remark 2 prints 1/8 twice; with one 1/8 the list is the spectrum."""
    claim_id = C + "remark2.eigenvalues"
    assert workspace.check(claim_id) == 0
    assert workspace.verdicts()[claim_id]["verdict"] == "erratum"
    workspace.edit_transcription('"1/4", "1/8", "1/8", "-1/16"', '"1/4", "1/8", "-1/16"')
    assert workspace.check(claim_id) == 0
    assert workspace.verdicts()[claim_id]["verdict"] == "confirmed"
