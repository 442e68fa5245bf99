"""The kinds added for Huang 2006 beyond the four-point scheme (Theorems 1-2, Remark 1, Step 4,
theta_0/theta_1, Section 3, Section 4): a corrupted certificate of each kind is rejected, and an
altered published value changes the verdict. Each test checks a transcription cut down to the claims
it needs (the schemes are kept), so that it runs in seconds."""
from __future__ import annotations

import re

import pytest


C = "huang2006:"


def keep_only(workspace, ids: set[str]) -> None:
    """Reduce the workspace's Huang transcription to the given claims; drop the other papers."""
    path = workspace.papers / "huang2006.toml"
    head, *blocks = path.read_text().split("\n[[claims]]\n")
    kept = [b for b in blocks if re.search(r'^id = "([^"]+)"', b, re.M).group(1) in ids]
    assert len(kept) == len(ids), f"claims not found: {ids}"
    path.write_text(head + "".join("\n[[claims]]\n" + b for b in kept))
    for other in workspace.papers.glob("*.toml"):
        if other.name != "huang2006.toml":
            other.unlink()


def set_in(path: list, value):
    def change(data: dict) -> None:
        target = data
        for key in path[:-1]:
            target = target[key]
        target[path[-1]] = value
    return change


CORRUPTIONS = {
    "difference: an entry of D_k": (C + "thm2.three_point_ternary",
                                    lambda d: d["matrices"][0]["relations"][1]["d_matrix"]["entries"][0].__setitem__(0, ["1"])),
    "difference: the window of D_k": (C + "thm1.six_point",
                                      set_in(["matrices", 0, "relations", 2, "d_offsets2"], [-8, -6, -4, -2, 0, 2, 4])),
    "difference: identity decision": (C + "thm1.four_point", set_in(["matrices", 0, "relations", 1, "identity"], False)),
    "difference: d_k": (C + "thm2.six_point_ternary",
                        lambda d: d["matrices"][1]["relations"][3]["d"]["coeffs"][0].__setitem__(0, "1")),
    "difference: special value block": (C + "thm1.four_point", lambda d: d["special"].clear()),
    # Remark 1: one claim, the schemes in the order listed (four_point, six_point, three_point_ternary, ...)
    "romani: window": (C + "remark1",
                       set_in(["schemes", 2, "levels", 1, "matrices", 0, "romani_offsets2"], [-4, -2, 0])),
    "romani: transition matrix": (C + "remark1", lambda d: d["schemes"][1]["levels"][2]["romani_transition"]
                                  ["matrices"][1]["entries"][0].__setitem__(0, ["5"])),
    "romani: Romani's d_k": (C + "remark1", lambda d: d["schemes"][3]["levels"][0]["romani"].__setitem__(
        "low", d["schemes"][3]["levels"][0]["romani"]["low"] + 1)),
    "romani: mixed invariance": (C + "remark1", set_in(["schemes", 0, "levels", 1, "matrices", 0, "mixed_invariant"], True)),
    "romani: a scheme's mask": (C + "remark1", lambda d: d["schemes"][0]["mask"]["coeffs"][0].__setitem__(0, "1")),
    "romani: a scheme dropped": (C + "remark1", lambda d: d["schemes"].pop(4)),
    "windows: invariance": (C + "thm2.windows.four_point_ternary", set_in(["orders", 1, "invariant"], False)),
    "windows: mark point": (C + "thm2.windows.three_point_ternary", set_in(["orders", 0, "mark"], "midpoint")),
    "rules: symmetry": (C + "sec2.3.four_point_ternary.rules", set_in(["symmetric"], False)),
    "rules: residues": (C + "sec2.3.four_point_ternary.rules", set_in(["residues"], [0, 1])),
    "step4: printed-bound emptiness": (C + "sec2.1.step4", set_in(["printed", "empty_reason"], None)),
    "step4: corrected-bound cell": (C + "sec2.1.step4", set_in(["corrected", "cells", 3, "holds"], False)),
    "step4: radius": (C + "sec2.1.step4.odd", set_in(["printed", "radius"], "1/9")),
    "endpoint: candidate": (C + "thm4.theta1",
                            lambda d: d["candidates"][-2].update({"poly": ["-1/50", "1"], "interval": ["1/50", "1/50"],
                                                                  "approx": "0.02"})),
    "max level: witness": (C + "sec4.six_point.criterion", set_in(["witness"], "1/5")),
    "mask: support": (C + "intro.dd4.mask", set_in(["support"], [-3, 4])),
    "order: width": (C + "sec2.2.four_point.order", set_in(["width"], 8)),
    "factorization: obstruction": (C + "remark2.factorization",
                                   lambda d: d["obstruction"]["coeffs"][0].__setitem__(0, "3/2")),
    "max level: claimed level": (C + "sec4.six_point_ternary.criterion", set_in(["level"], 4)),
    "max level: a higher set dropped": (C + "sec4.six_point_ternary.criterion", set_in(["higher"], [])),
    "max level: special decision": (C + "sec4.six_point.criterion", set_in(["special", 0, "levels", 0, "holds"], True)),
    "construction: solved value": (C + "sec3.a4",
                                   lambda d: d["steps"][3]["value"]["terms"][0].__setitem__(1, "-5/81")),
    "construction: sequence entry": (C + "sec3.m3",
                                     lambda d: d["sequences"][3][4]["terms"][0].__setitem__(1, "-1/3")),
    "construction: final values": (C + "sec3.mu_7_729", lambda d: d["final"].__setitem__(4, "-56/243")),
    "construction: family": (C + "sec3.family",
                             lambda d: d["family"]["coefficients"][0]["terms"][0].__setitem__(1, "3/243")),
    "construction: remainder": (C + "sec3.condition",
                                lambda d: d["steps"][0]["remainder"][0].update({"terms": [[[0, 0, 0, 0, 0, 0], "1"]]})),
    "construction: d_k": (C + "sec3.dk", lambda d: d["dk"][2]["d"][0]["terms"][0].__setitem__(1, "2")),
}


#: The check (its message) that must catch each corruption (conftest.Workspace.reject).
CAUGHT_BY = {
    'construction: d_k': 'd_2 differs',
    'construction: family': "the family's coefficients differ",
    'construction: final values': 'the final coefficients differ',
    'construction: remainder': 'step 0: the remainder of a m^(0) / sigma is not zero',
    'construction: sequence entry': 'a sequence m^(k) differs',
    'construction: solved value': 'step 3: the solution for a4 differs',
    'difference: an entry of D_k': "an entry of D_1 differs from d_(j - a j')",
    'difference: d_k': 'd_3 differs',
    'difference: identity decision': 'the spectral identity for k = 1: decision differs',
    'difference: special value block': 'special values differ',
    'difference: the window of D_k': 'the window of D_2 is not the first N-k-1 offsets',
    'endpoint: candidate': 'candidates are not sorted with disjoint intervals',
    'max level: a higher set dropped': 'the certificate must give the sets of every level above the claim',
    'max level: claimed level': 'the certificate must give the sets of every level above the claim',
    'max level: special decision': 'decision at 3/256, level 4 differs',
    'max level: witness': 'Step 4 does not hold at the witness 1/5',
    'mask: support': 'support differs from the mask',
    'order: width': 'width differs from the mask',
    'factorization: obstruction': 'the obstruction (remainder of d_k modulo sigma_a) differs',
    "romani: Romani's d_k": "Romani's d_0 differs",
    "romani: a scheme's mask": "scheme four_point: the certificate's mask is not the mask of the printed rules",
    "romani: a scheme dropped": "one entry per listed scheme, in order",
    'romani: mixed invariance': 'window invariance decisions differ',
    'romani: transition matrix': "a transition matrix of romani's d_2 differs",
    'romani: window': 'windows of D_k',
    'rules: residues': 'residues of the rule set differ',
    'rules: symmetry': 'symmetry decision differs',
    'step4: corrected-bound cell': 'decision at sample 0 differs',
    'step4: printed-bound emptiness': 'empty_reason is wrong',
    'step4: radius': 'radius is not 1/3',
    'windows: invariance': 'invariance of the window of order 5',
    'windows: mark point': 'order 5 is a vertex window',
}


@pytest.mark.parametrize("name", sorted(CORRUPTIONS))
def test_corrupt_certificate_is_rejected(workspace, capsys, name):
    claim_id, change = CORRUPTIONS[name]
    workspace.reject(claim_id, change, CAUGHT_BY[name], capsys)


# claim, text in the transcription, replacement, verdict before, verdict after. The replacements are
# values printed in the paper, or deliberately wrong ones; none is a value the code produced.
ALTERATIONS = {
    "difference orders": (C + "thm2.four_point_ternary", 'orders = ["N-k-1", "N-k-2"]', 'orders = ["N-k-1", "N-k-1"]',
                          "confirmed", "erratum"),
    "windows orders": (C + "thm1.windows.six_point", "published = { orders = [11], invariant = true }",
                       "published = { orders = [9], invariant = true }", "confirmed", "erratum"),
    "romani factor": (C + "remark1", 'published = { missing = "z^(a-1)"',
                      'source = "author"\nseverity = "misprint"\npublished = { missing = "z^a"', "open", "erratum"),
    "romani: no error claimed": (C + "remark1", "in_error = true", "in_error = false", "open", "confirmed"),
    # the central claims (kinds/iff.py), the direction read the other way round
    "if, as not holding": (C + "thm1.if", "published = { holds = true }", "published = { holds = false }",
                           "refuted", "confirmed"),
    "only if, as not holding": (C + "thm1.only_if", "published = { holds = true }",
                                "published = { holds = false }", "supported", "open"),
    "rules as corrected": (C + "sec2.3.four_point_ternary.rules", "published = { residues = [0, 1, 1] }",
                           "published = { residues = [0, 1, 2] }", "erratum", "confirmed"),
    "step4 with j": (C + "sec2.1.step4", 'published = { radius = "1/a^k", set = "(-1/2, 1/2)" }',
                     'published = { radius = "1/a^j", set = "(-1/2, 1/2)" }', "erratum", "confirmed"),
    "endpoint root count": (C + "thm4.theta0", '16384*x^3 + 262144*x^4", positive_roots = 1 }',
                            '16384*x^3 + 262144*x^4", positive_roots = 2 }', "confirmed", "erratum"),
    "endpoint polynomial": (C + "thm4.theta1", 'published = { poly = "-1 + 32*x', 'published = { poly = "-2 + 32*x',
                            "confirmed", "erratum"),
    "max level": (C + "sec4.six_point.criterion", "published = { level = 3 }\nnote = \"Whether the scheme is truly C^3 there is the continuity claim huang2006:thm4.4.\"",
                  "published = { level = 4 }\nnote = \"Whether the scheme is truly C^3 there is the continuity claim huang2006:thm4.4.\"",
                  "confirmed", "erratum"),
    "sequence entry": (C + "sec3.m3", '"1/3 + 6*a4 + 18*a5"', '"1/3 + 6*a4 + 17*a5"', "confirmed", "erratum"),
    "solved value": (C + "sec3.a4", 'published = { value = "-4/81 + a0 - 4*a5" }',
                     'published = { value = "-4/81 + a0 - 5*a5" }', "confirmed", "erratum"),
    "family": (C + "sec3.family", 'coefficients = ["5/243 - mu"', 'coefficients = ["4/243 - mu"', "confirmed", "erratum"),
    "last sequence": (C + "sec3.no_m7", "published = { last = 6 }", "published = { last = 7 }", "confirmed", "erratum"),
    "d_k divisor": (C + "sec3.dk", 'published = { divisor = "a" }', 'published = { divisor = "a^2" }',
                    "confirmed", "erratum"),
    "recurrence shift": (C + "sec3.recurrence", "published = { shift = 0 }", "published = { shift = 2 }",
                         "confirmed", "erratum"),
    "a_0 as in the family": (C + "sec3.a0", 'published = { value = "3/243 - a5" }',
                             'published = { value = "5/243 - a5" }', "erratum", "confirmed"),
    "m6 symmetric": (C + "sec3.m6", '"57", "-34", "-7"]', '"57", "-34", "7"]', "erratum", "confirmed"),
    "m1 with the prefactor of the pattern": (C + "sec3.m1", 'published = { prefactor = "1", sequence = ["a5", "a0 - a5"',
                                             'published = { prefactor = "3", sequence = ["a5", "a0 - a5"',
                                             "erratum", "confirmed"),
    "m4 with the separator restored": (C + "sec3.m4", '"11/81 - 8*a0 + 2*a5 - 4/81 + 7*a0 - 4*a5"',
                                       '"11/81 - 8*a0 + 2*a5", "-4/81 + 7*a0 - 4*a5"', "erratum", "confirmed"),
}


@pytest.mark.parametrize("name", sorted(ALTERATIONS))
def test_altered_published_value_changes_the_verdict(workspace, name):
    claim_id, old, new, before, after = ALTERATIONS[name]
    keep_only(workspace, {claim_id})
    assert workspace.check() == 0
    assert workspace.verdicts()[claim_id]["verdict"] == before
    workspace.edit_transcription(old, new)
    if after == "erratum":
        workspace.judge_erratum(claim_id)
    assert workspace.check() == 0
    assert workspace.verdicts()[claim_id]["verdict"] == after


def test_construction_from_an_altered_template_is_rejected(workspace, capsys):
    """The checker re-runs the construction from the transcription's template: a certificate derived
    from another template does not verify."""
    keep_only(workspace, {C + "sec3.a3"})
    assert workspace.check() == 0
    workspace.edit_transcription('eliminate = ["a2", "a3", "a1", "a4", "a0", "a5"]',
                                 'eliminate = ["a2", "a1", "a3", "a4", "a0", "a5"]')
    assert workspace.check() == 1
    message = capsys.readouterr().err
    assert "sec3.a3.json" in message and "does not verify: template header differs" in message, message


def test_bad_construction_item(workspace, capsys):
    keep_only(workspace, {C + "sec3.m0"})
    workspace.edit_transcription('item = "sequence"\nindex = 0', 'item = "sequences"\nindex = 0')
    assert workspace.check() == 1
    assert "unknown construction item" in capsys.readouterr().err
