"""Every kind of certificate: a corrupted one is rejected by the check that names it (non-zero exit,
the file and the check named), and the previous verdicts file is left as it was."""
from __future__ import annotations

import pytest


C = "huang2006:"


def bump(value: str) -> str:
    return str(int(value.split("/")[0]) + 1) + ("/" + value.split("/")[1] if "/" in value else "")


CORRUPTIONS = {
    "mask coefficient": (C + "sec2.2.four_point.mask", lambda d: d["mask"]["coeffs"][0].__setitem__(1, "-2")),
    "width": (C + "sec2.2.four_point.width", lambda d: d.__setitem__("width", 9)),
    "local order": (C + "sec2.2.four_point.order", lambda d: d.__setitem__("orders", [5])),
    "local matrix entry": (C + "sec2.2.four_point.local_matrix",
                           lambda d: d["matrices"][0]["matrix"]["entries"][1].__setitem__(2, ["1", "1"])),
    "characteristic polynomial": (C + "sec2.2.four_point.eigenvalues",
                                  lambda d: d["matrices"][0]["charpoly"]["coeffs"][0].__setitem__(0, "1")),
    "eigenvalue factor multiplicity": (C + "sec2.2.four_point.eigenvalues",
                                       lambda d: d["matrices"][0]["factors"][0].__setitem__("multiplicity", 2)),
    "factorization k": (C + "sec2.2.four_point.factorization", lambda d: d.__setitem__("k", 2)),
    "factorization d_k": (C + "sec2.2.four_point.factorization",
                          lambda d: d["d"]["coeffs"][0].__setitem__(1, "-3")),
    "special value": (C + "remark2.factorization", lambda d: d["special"][0].__setitem__("value", "1/8")),
    "special spectrum": (C + "remark2.eigenvalues",
                         lambda d: d["special"][0]["matrices"][0]["factors"][0]["factor"]["coeffs"].__setitem__(
                             0, ["-1/3"])),
    "criterion endpoint": (C + "thm3.2.criterion",
                           lambda d: d["candidates"][3].update({"poly": ["-1/5", "1"], "interval": ["1/5", "1/5"],
                                                                 "approx": "0.2"})),
    "criterion missing candidate": (C + "thm3.2.criterion",
                                    lambda d: (d["candidates"].pop(), d["cells"].pop())),
    "criterion cell decision": (C + "thm3.1.criterion", lambda d: d["cells"][0].__setitem__("holds", True)),
    "criterion sample outside its cell": (C + "thm3.1.criterion", lambda d: d["cells"][3].__setitem__("sample", "1")),
    "criterion crossing polynomial": (C + "thm3.1.criterion",
                                      lambda d: d["crossings"][0][0]["plus"]["coeffs"].__setitem__(0, "7")),
    "special criterion decision": (C + "remark2.continuity.criterion",
                                   lambda d: d["special"][0]["levels"][2].__setitem__("holds", True)),
    "special criterion level": (C + "remark2.continuity.criterion",
                                lambda d: d["special"][0]["levels"][2].__setitem__("level", 3)),
    "special obstruction": (C + "remark2.eigenvalues",
                            lambda d: d["obstruction"]["coeffs"][0].__setitem__(0, "3/2")),
    "criterion candidate decimal": (C + "thm3.2.criterion", lambda d: d["candidates"][0].__setitem__("approx", "7.5")),
    "reproduction degree": (C + "remark2.precision", lambda d: d.__setitem__("generic_degree", 3)),
    "claim id": (C + "remark2.precision", lambda d: d.__setitem__("claim", C + "remark3")),
}


#: The check (its message) that must catch each corruption (conftest.Workspace.reject).
CAUGHT_BY = {
    'characteristic polynomial': 'characteristic polynomial differs from det(xI - M) at theta = 0',
    'claim id': "certificate field 'claim' is not 'huang2006:remark2.precision'",
    'criterion cell decision': 'decision at sample -3 differs',
    'criterion crossing polynomial': 'crossing polynomials of theta + x differ',
    'criterion endpoint': 'a candidate is not a crossing',
    'criterion missing candidate': 'the candidate list is incomplete',
    'criterion sample outside its cell': 'sample 1 is not inside its cell',
    'eigenvalue factor multiplicity': 'the factors do not multiply back to the characteristic polynomial',
    'factorization d_k': 'a^k z^((a-1)(k+1)) m(z) != sigma^(k+1) d_k(z)',
    'factorization k': 'k = 2 is not the number of factors that can be extracted (1)',
    'local matrix entry': "a local-matrix entry differs from m_{j - a j'}",
    'local order': 'orders differ from ceil(w/(a-1))',
    'mask coefficient': "the certificate's mask is not the mask of the printed rules",
    'reproduction degree': 'generic degree of reproduction differs',
    'special criterion decision': 'decisions at 1/16 differ',
    'special criterion level': 'the levels at 1/16 are not 0..',
    'special obstruction': 'the obstruction is not the remainder of m(z) / sigma_a^(k+1) modulo sigma_a',
    'criterion candidate decimal': 'algebraic number: the decimal 7.5 is not the root of',
    'special spectrum': 'the factors do not multiply back to the characteristic polynomial',
    'special value': 'special values [1/8] differ from [1/16]',
    'width': 'width differs from the mask',
}


@pytest.mark.parametrize("name", sorted(CORRUPTIONS))
def test_corrupt_certificate_is_rejected(workspace, capsys, name):
    claim_id, change = CORRUPTIONS[name]
    workspace.reject(claim_id, change, CAUGHT_BY[name], capsys)


def test_unreadable_certificate(workspace, capsys):
    workspace.certificate(C + "thm3.1.criterion").write_text("{ not json")
    assert workspace.check(C + "thm3.1.criterion") == 1
    assert "thm3.1.criterion.json: unreadable certificate" in capsys.readouterr().err
