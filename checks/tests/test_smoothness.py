"""The exact smoothness criterion (issue #5): textbook pins, corrupted certificates, altered
published ranges.

Textbook facts pinned here (each derived by the prover and re-verified by the checker):
- the binary B-spline of degree n (symbol (1+z)^{n+1}/2^n) is C^{n-1} and not C^n (Curry and
  Schoenberg; Chaikin 1974 is n = 2); the ternary quadratic B-spline (symbol (1+z+z^2)^3/9) is C^1, not C^2;
- the Dubuc-Deslauriers four-point scheme (theta = 1/16) is C^1 and not C^2: its Hoelder exponent is
  exactly 2, the un-scaled fourth difference scheme having JSR 1/4 (Daubechies and Lagarias 1992,
  "Two-scale difference equations II", Section 7; Dubuc 1986);
- the four-point scheme is C^1 exactly for 0 < theta < theta*, theta* ~ 0.19273 the real root of
  32 theta^3 + 4 theta - 1 (Hechler, Moessner and Reif 2009, "C1-continuity of the generalized
  four-point scheme"), so Theorem 3.2 (0 < theta < 1/4) is refuted at that boundary.
"""
from __future__ import annotations

import json
import os
import re
import subprocess
import sys
from fractions import Fraction
from pathlib import Path

import pytest
import sympy


ROOT = Path(__file__).resolve().parents[2]
C = "huang2006:"

TEXTBOOK = '''
[paper]
id = "textbook"
mask_convention = "centred"

[schemes.chaikin]
arity = 2
rules = [{ residue = 0, offsets = { "-1" = "1/4", "0" = "3/4" } }, { residue = 1, offsets = { "0" = "3/4", "1" = "1/4" } }]

[schemes.cubic]
arity = 2
rules = [{ residue = 0, offsets = { "-1" = "1/8", "0" = "6/8", "1" = "1/8" } }, { residue = 1, offsets = { "0" = "1/2", "1" = "1/2" } }]

[schemes.ternary_quadratic]
arity = 3
rules = [{ residue = 0, offsets = { "1" = "1/9", "0" = "7/9", "-1" = "1/9" } },
         { residue = 1, offsets = { "1" = "3/9", "0" = "6/9" } },
         { residue = 2, offsets = { "1" = "6/9", "0" = "3/9" } }]

[schemes.dd4]
arity = 2
rules = [{ residue = 0, offsets = { "0" = "1" } }, { residue = 1, offsets = { "-1" = "-1/16", "0" = "9/16", "1" = "9/16", "2" = "-1/16" } }]
'''

PINS = {  # (scheme, level) -> verdict on the closed parameter window [-1, 1]
    ("chaikin", 1): "confirmed", ("chaikin", 2): "refuted",
    ("cubic", 2): "confirmed", ("cubic", 3): "refuted",
    ("ternary_quadratic", 1): "confirmed", ("ternary_quadratic", 2): "refuted",
    ("dd4", 1): "confirmed", ("dd4", 2): "refuted",
}


def _claims() -> str:
    return "".join(f'''
[[claims]]
id = "textbook:{scheme}.c{level}"
kind = "continuity"
origin = "example"
scheme = "{scheme}"
level = {level}
location = "textbook"
printed = "C^{level}"
statement = "The scheme is C^{level} (a constant family: any parameter window)."
published = {{ set = "[-1, 1]" }}
''' for scheme, level in PINS)


@pytest.fixture(scope="module")
def textbook(tmp_path_factory) -> dict[str, dict]:
    base = tmp_path_factory.mktemp("textbook")
    (base / "papers").mkdir()
    (base / "papers" / "textbook.toml").write_text(TEXTBOOK + _claims())
    env = {**os.environ, "DOT_SAGE": str(ROOT / ".sage")}
    derived = subprocess.run([sys.executable, str(ROOT / "sage" / "sagerun.py"), str(ROOT / "sage" / "huang2006.sage"),
                              str(base / "proofs"), str(base / "papers" / "textbook.toml")],
                             capture_output=True, text=True, env=env)
    assert derived.returncode == 0, derived.stderr
    from subdivcheck import run

    out = base / "verdicts.json"
    assert run.main(["--papers", str(base / "papers"), "--proofs", str(base / "proofs"), "--out", str(out)]) == 0
    return {c["id"]: c for c in json.loads(out.read_text())["claims"]}


@pytest.mark.sage
@pytest.mark.parametrize("scheme,level", sorted(PINS))
def test_textbook_smoothness(textbook, scheme, level):
    entry = textbook[f"textbook:{scheme}.c{level}"]
    assert entry["verdict"] == PINS[(scheme, level)], entry["note"]


def test_four_point_verdicts(workspace):
    assert workspace.check(C + "thm3.1", C + "thm3.2") == 0
    v = workspace.verdicts()
    assert v[C + "thm3.1"]["verdict"] == "open"  # certified up to near +-1/2, the ends left undecided
    assert "exactly 2" in v[C + "thm3.1"]["note"]  # Hoelder exponent at theta = 1/16
    thm32 = v[C + "thm3.2"]
    assert thm32["verdict"] == "refuted"
    assert "0.19272925 (root of 32*theta**3 + 4*theta - 1)" in thm32["note"]


def _ends(truth: dict, key: str) -> list[tuple[str, bool, str, bool]]:
    return [(i["lo"]["exact"], i["lo"]["closed"], i["hi"]["exact"], i["hi"]["closed"]) for i in truth[key]]


def test_four_point_exact_sets(workspace):
    """C^0 fails exactly for |theta| >= 1/2 (Dyn, Gregory and Levin 1987), C^1 for theta <= 0 and for
    theta >= theta*, the real root of 32 theta^3 + 4 theta - 1 (Hechler, Moessner and Reif 2009); what
    is neither certified to hold nor to fail is undecided, and the three sets tile the line."""
    assert workspace.check(C + "thm3.1", C + "thm3.2") == 0
    v = workspace.verdicts()
    c0, c1 = v[C + "thm3.1"]["truth"], v[C + "thm3.2"]["truth"]
    assert (c0["level"], c0["parameter"], c1["level"]) == (0, "theta", 1)
    assert _ends(c0, "fails") == [("-oo", False, "-1/2", True), ("1/2", True, "oo", False)]
    fails = _ends(c1, "fails")
    assert fails[0] == ("-oo", False, "0", True)
    assert fails[1][0].startswith("the root of 32*theta^3 + 4*theta - 1 in [") and fails[1][1:] == (True, "oo", False)
    assert c1["fails"][1]["lo"]["decimal"].startswith("0.192729")
    for truth in (c0, c1):
        intervals = sorted((i for key in ("holds", "fails", "undecided") for i in truth[key]),
                           key=lambda i: float(i["lo"]["decimal"]))
        for left, right in zip(intervals, intervals[1:]):  # consecutive, sharing an end closed on one side
            assert left["hi"]["exact"] == right["lo"]["exact"] and left["hi"]["closed"] != right["lo"]["closed"]
        assert all(not i["lo"]["closed"] and not i["hi"]["closed"] for i in truth["undecided"])


def _first_refutation(d: dict) -> dict:
    return next(r for r in d["refutations"] if r["word"] == [0, 1])


def _bump_piece_gamma(d: dict) -> None:
    piece = d["pieces"][len(d["pieces"]) // 2]
    num, _, den = piece["gamma"].partition("/")
    piece["gamma"] = f"{int(num) - 1}/{den or 1}"


def _shift_vertex(d: dict) -> None:
    """Vertex 0 of the first piece moved far out along itself: its image, a combination of the
    others, is then far outside the polytope (or the polytope degenerates)."""
    piece = d["pieces"][0]
    piece["vertices"][0] = " ".join(str(int(x) * 1000) for x in piece["vertices"][0].split())


CORRUPTIONS = {
    "wrong product word": (C + "thm3.2", lambda d: _first_refutation(d).__setitem__("word", [0, 0])),
    "wrong characteristic polynomial": (C + "thm3.2", lambda d: _first_refutation(d)["charpoly"]["coeffs"][0]
                                        .__setitem__(0, "1/7")),
    "wrong cell decision": (C + "thm3.2", lambda d: _first_refutation(d)["cells"][2].__setitem__("refuted", True)),
    "wrong count outside the circle": (C + "thm3.2", lambda d: _first_refutation(d)["cells"][3]
                                       .__setitem__("outside", 2)),
    "missing boundary candidate": (C + "thm3.2", lambda d: (_first_refutation(d)["candidates"].pop(2),
                                                           _first_refutation(d)["cells"].pop(2))),
    "norm bound too small": (C + "thm3.1", _bump_piece_gamma),
    "polytope vertex altered": (C + "thm3.1", _shift_vertex),
    "cover interval left out": (C + "thm3.1", lambda d: d["pieces"].pop(len(d["pieces"]) // 2)),
    "piece stretched": (C + "thm3.2", lambda d: d["pieces"][-1]["interval"].__setitem__(1, "1/4")),
    "difference scheme": (C + "thm3.1", lambda d: d["difference"]["q"]["coeffs"][0].__setitem__(1, "3")),
    "hoelder radius": (C + "thm3.1", lambda d: d["holder"][0].__setitem__("radius", "1/3")),
}


P = "sun_qi2023:"


def _slice(d: dict, index: int = 0) -> dict:
    return d["slices"][index]


CORRUPTIONS.update({
    "point: polytope norm": (C + "remark2.continuity", lambda d: _bump_gamma(d["values"][0]["proved"][1]["piece"])),
    "point: refuting word": (C + "remark3.continuity", lambda d: d["values"][0]["fails"].__setitem__("word", [1, 1, 1])),
    "point: divisibility": (C + "remark4.continuity", lambda d: d["values"][0]["fails"].__setitem__("divisible", False)),
    "point: a level skipped": (C + "remark5.continuity", lambda d: d["values"][0]["proved"].pop(0)),
    "reach: top-level cover": (C + "sec4.six_point", lambda d: d["continuity"]["pieces"].pop(0)),
    "reach: criterion level": (C + "sec4.six_point_ternary", lambda d: d["criterion"].__setitem__("level", 2)),
    "row: slice mask": (P + "table2.row2.continuity",
                        lambda d: _slice(d)["mask"]["coeffs"][0].__setitem__(0, "1/7")),
    "row: free parameters": (P + "table2.row3.continuity", lambda d: d.__setitem__("free", ["alpha2"])),
    "row: slice refutation": (P + "table4.row2.continuity",
                              lambda d: _slice(d)["refutations"][0].__setitem__("word", [0, 1])),
    "row: a higher class altered": (P + "table6.row2.continuity",
                                    lambda d: _slice(d)["classes"][1]["pieces"].pop(0)),
    "row: classes out of order": (P + "table2.row2.continuity",
                                  lambda d: _slice(d)["classes"].reverse()),
    "row: family member relabelled": (P + "table5.row2.continuity", lambda d: d["slices"][1].__setitem__("j", 10)),
    "row: solved parameter": (P + "table2.row2.continuity",
                              lambda d: d["alphas"]["alpha1"]["terms"][0].__setitem__(1, "7/2")),
})


def _bump_gamma(piece: dict) -> None:
    num, _, den = piece["gamma"].partition("/")
    piece["gamma"] = f"{int(num) - 1}/{den or 1}"


#: The check (its message) that must catch each corruption (conftest.Workspace.reject).
CAUGHT_BY = {
    'cover interval left out': 'the certified union differs from the union of the verified pieces',
    'difference scheme': 'the difference scheme q_k or its index range differs',
    'hoelder radius': 'rho(T_w) >= 1/3 does not hold',
    'missing boundary candidate': 'the candidate list is incomplete',
    'norm bound too small': 'gamma on',
    'piece stretched': 'T_0 maps vertex 0 to norm',
    'point: a level skipped': 'the proved levels must be 0, 1, ... in order',
    'point: divisibility': 'divisibility by sigma^2 at 2/9 differs',
    'point: polytope norm': 'gamma on',
    'point: refuting word': 'characteristic polynomial of T_[1, 1, 1] differs at theta = 0',
    'polytope vertex altered': 'T_0 maps vertex 0 to norm',
    'reach: criterion level': 'the certificate must give the sets of every level above the claim',
    'reach: top-level cover': 'the certified union differs from the union of the verified pieces',
    'row: a higher class altered': 'slice the row, C^2: the certified union differs',
    'row: classes out of order': 'the classes must be the levels above, in order',
    'row: family member relabelled': "slice j = 10: the certificate's mask is not the mask of the printed rules",
    'row: free parameters': 'the free parameters differ',
    'row: solved parameter': "the certificate's values do not solve the pivot equations",
    'row: slice mask': "slice the row: the certificate's mask is not the mask of the printed rules",
    'row: slice refutation': 'slice the row: characteristic polynomial of T_[0, 1] differs',
    'wrong cell decision': 'decision at sample 0 differs',
    'wrong characteristic polynomial': 'characteristic polynomial of T_[0, 1] differs at theta = 0',
    'wrong count outside the circle': 'count of roots outside the unit circle at 1/4 differs',
    'wrong product word': 'characteristic polynomial of T_[0, 0] differs at theta = 0',
}


@pytest.mark.parametrize("name", sorted(CORRUPTIONS))
def test_corrupt_smoothness_certificate_is_rejected(workspace, capsys, name):
    claim_id, change = CORRUPTIONS[name]
    workspace.reject(claim_id, change, CAUGHT_BY[name], capsys)


S31 = 'statement = "For -1/2 < theta < 1/2 the four-point scheme is C^0 for every initial polygon."\npublished = '
S32 = 'statement = "For 0 < theta < 1/4 the four-point scheme is C^1 for every initial polygon."\npublished = '


@pytest.mark.parametrize("claim,old,new,verdict", [
    ("thm3.2", S32 + '{ set = "(0, 1/4)" }', S32 + '{ set = "(0, 1/8)" }', "confirmed"),  # up to the exact end 0
    ("thm3.2", S32 + '{ set = "(0, 1/4)" }', S32 + '{ set = "(1/100, 3/16)" }', "confirmed"),
    ("thm3.2", S32 + '{ set = "(0, 1/4)" }', S32 + '{ set = "[1/100, 3/16]" }', "confirmed"),
    ("thm3.2", S32 + '{ set = "(0, 1/4)" }', S32 + '{ set = "(-1/8, 1/8)" }', "refuted"),
    ("thm3.1", S31 + '{ set = "(-1/2, 1/2)" }', S31 + '{ set = "(-1/2, 3/5)" }', "refuted"),
    ("thm3.1", S31 + '{ set = "(-1/2, 1/2)" }', S31 + '{ set = "(-1/2, 1/2) U (2, 3)" }', "refuted"),
    ("thm3.1", S31 + '{ set = "(-1/2, 1/2)" }', S31 + '{ set = "(-1/4, 1/4)" }', "confirmed"),
    ("thm3.1", S31 + '{ set = "(-1/2, 1/2)" }', S31 + '{ set = "(-1/4, 1/2)" }', "confirmed"),  # up to 1/2
    ("thm3.1", S31 + '{ set = "(-1/2, 1/2)" }', S31 + '{ set = "(-1/2, 1/4)" }', "open"),  # -1/2: undecided
])
def test_published_range_changes_verdict(workspace, claim, old, new, verdict):
    workspace.edit_transcription(old, new)
    assert workspace.check(C + claim) == 0
    assert workspace.verdicts()[C + claim]["verdict"] == verdict


R2 = 'statement = "At theta = 1/16 the four-point scheme is C^1 and not C^2 (by the exact criterion)."\npublished = '
REACH = 'statement = "The six-point binary scheme is C^3 for some theta (by the exact criterion), and C^4 for none."\npublished = '
ROW = 'published = { set = "(-oo, oo)" }'


@pytest.mark.parametrize("claim,old,new,before,after", [
    (C + "remark2.continuity", R2 + '{ at = "1/16", level = 1 }', R2 + '{ at = "1/16", level = 2 }', "confirmed", "refuted"),
    (C + "remark2.continuity", R2 + '{ at = "1/16", level = 1 }', R2 + '{ at = "1/8", level = 1 }', "confirmed", "refuted"),
    (C + "sec4.six_point", REACH + "{ level = 3 }", REACH + "{ level = 4 }", "confirmed", "refuted"),
    (C + "sec4.six_point", REACH + "{ level = 3 }", REACH + "{ level = 2 }", "confirmed", "refuted"),
    (P + "table2.row2.continuity", ROW, ROW.replace("(-oo, oo)", "(-1, 1)"), "refuted", "open"),
])
def test_published_point_reach_and_row_claims_change_verdict(workspace, claim, old, new, before, after):
    assert workspace.check(claim) == 0
    assert workspace.verdicts()[claim]["verdict"] == before
    workspace.edit_claim(claim, old, new)
    assert workspace.check(claim) == 0
    assert workspace.verdicts()[claim]["verdict"] == after


def test_row_convergence_boundaries(workspace):
    """Table 2, row 2 (the cubic B-spline times 1 + alpha_1 (z^-1 + z - 2) + alpha_2 (z^-2 + z^2 - 2)
    with alpha_1 = -4 alpha_2 - 1/2) converges only between two algebraic numbers: the ends the checker
    reports must be roots of det(I - T_0) det(I + T_0) for the difference scheme d = S / (1 + z),
    recomputed here from the printed row with plain sympy, (T_0)_ij = d_(2i-j) on [-4, 2]."""
    a, z = sympy.symbols("alpha2 z")
    s = 2 * z**-2 * (1 + z)**4 * (a * z**-2 + (-4 * a - sympy.Rational(1, 2)) * z**-1 + (2 + 6 * a)
                                  + (-4 * a - sympy.Rational(1, 2)) * z + a * z**2) / 16
    d = sympy.Poly(sympy.cancel(s * z**4 / (1 + z)), z)  # d(z) z^4, a polynomial of degree 7
    coefficient = {n - 4: d.coeff_monomial(z**n) for n in range(8)}
    t0 = sympy.Matrix(7, 7, lambda i, j: coefficient.get(2 * (i - 4) - (j - 4), 0))
    crossings = sympy.factor_list(sympy.expand((sympy.eye(7) - t0).det() * (sympy.eye(7) + t0).det()))[1]
    polynomials = {sympy.Poly(f, a).monic() for f, _ in crossings}
    assert workspace.check(P + "table2.row2.continuity") == 0
    v = workspace.verdicts()[P + "table2.row2.continuity"]
    assert v["verdict"] == "refuted"
    truth = v["truth"]  # the one slice's exact C^0 set: it fails from two algebraic ends outwards
    assert truth == v["slice_truths"][0]["levels"][0] and truth["level"] == 0
    fails = truth["fails"]
    assert [fails[0]["lo"]["exact"], fails[1]["hi"]["exact"]] == ["-oo", "oo"]
    ends = (fails[0]["hi"], fails[1]["lo"])
    assert len({tuple(end["poly"]) for end in ends}) == 2
    for end in ends:  # the structured end: integer coefficients (constant first) and an isolating interval
        poly = sympy.Poly(list(reversed(end["poly"])), a)
        lo, hi = (sympy.Rational(x) for x in end["interval"])
        assert end["closed"] and poly.monic() in polynomials
        assert poly.count_roots(lo, hi) == 1


def _candidate(d: dict) -> dict:
    return next(c for r in d["refutations"] for c in r["candidates"] if len(c["poly"]) > 2)


def _swap_basis(d: dict) -> None:
    piece = d["pieces"][0]
    groups = piece["bases"][0][1].split(",")
    indices = groups[0].split()
    indices[0] = indices[1]  # a repeated index: no basis
    groups[0] = " ".join(indices)
    piece["bases"][0][1] = ",".join(groups)


WHICH_CHECK = {  # corruption -> the message of the check that must catch it
    "vertex": (C + "thm3.1", _shift_vertex, r"T_\d maps vertex \d+ to norm|gamma on|do not span"),
    "end coefficient basis": (C + "thm3.1", _swap_basis, r"basis \(.*\) is singular"),
    "gamma": (C + "thm3.1", _bump_piece_gamma, r"gamma on \[.*\] is .*, not "),
    "piece stretched past the boundary": (C + "thm3.2", lambda d: d["pieces"][-1]["interval"].__setitem__(1, "1/4"),
                                          r"on \[.*, 1/4\]: T_\d maps vertex \d+ to norm"),
    "union claimed larger": (C + "thm3.1", lambda d: d["certified"][0].__setitem__(1, "1/2"),
                             "the certified union differs"),
    "minimal polynomial": (C + "thm3.2", lambda d: _candidate(d)["poly"].__setitem__(0, "-7"),
                           "algebraic number: .*(not irreducible|is not a root|does not isolate)"),
    "isolating interval": (C + "thm3.2", lambda d: _candidate(d)["interval"].__setitem__(1, "1"),
                           "does not isolate one root|not sorted with disjoint intervals"),
    "decimal of a candidate": (C + "thm3.2", lambda d: _candidate(d).__setitem__("approx", "0.3"),
                               r"algebraic number: the decimal 0\.3 is not the root of"),
}


@pytest.mark.parametrize("name", sorted(WHICH_CHECK))
def test_the_right_check_catches_a_corrupt_cover(workspace, capsys, name):
    claim_id, change, message = WHICH_CHECK[name]
    workspace.edit_certificate(claim_id, change)
    assert workspace.check(claim_id) == 1
    assert re.search(message, capsys.readouterr().err), name


def test_exact_sets_follow_the_published_range(workspace):
    """The published range only moves the verdict; the exact sets stay those of the certificate."""
    assert workspace.check(C + "thm3.2") == 0
    before = workspace.verdicts()[C + "thm3.2"]
    workspace.edit_transcription(S32 + '{ set = "(0, 1/4)" }', S32 + '{ set = "(1/100, 3/16)" }')
    assert workspace.check(C + "thm3.2") == 0
    after = workspace.verdicts()[C + "thm3.2"]
    assert (before["verdict"], after["verdict"]) == ("refuted", "confirmed")
    assert before["truth"] == after["truth"]


def test_a_slice_that_is_not_c0_is_not_ck_either(workspace) -> None:
    """C^k is contained in C^(k-1): every interval where a slice fails at a level fails at every higher
    level too (the higher classes of a row are only certified, so their fails come from below)."""
    assert workspace.check(P + "table2.row2.continuity") == 0
    v = workspace.verdicts()[P + "table2.row2.continuity"]
    value = lambda end: float(end["decimal"])  # noqa: E731  ("-inf"/"inf" included)
    for piece in v["slice_truths"]:
        levels = piece["levels"]
        assert len(levels) > 1
        for lower, higher in zip(levels, levels[1:]):
            assert lower["fails"]
            for a in lower["fails"]:
                assert any(value(b["lo"]) <= value(a["lo"]) and value(a["hi"]) <= value(b["hi"])
                           for b in higher["fails"]), (piece["slice"], higher["level"], a)
