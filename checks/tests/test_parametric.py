"""Parametric invariant polytopes (issue #12): the exact ends of the four-point scheme's C^0 and C^1 sets,
and one corruption per part of a segment certificate, each caught by the check that names it.

Pinned facts (the literature, not this code): the four-point scheme is C^1 exactly for
0 < theta < theta*, theta* the real root of 32 theta^3 + 4 theta - 1 (Hechler, Moessner and Reif 2009),
and C^0 for theta < 1/2 up to 1/2 (Dyn, Gregory and Levin 1987: the JSR of the C^0 difference scheme is
2 theta near 1/2).
"""
from __future__ import annotations

from fractions import Fraction

import pytest

C = "huang2006:"


def _segment(d: dict, side: str) -> dict:
    return next(e for e in d["ends"] if e["side"] == side)


def _shift_coefficient(poly: dict, value: str = "1/3") -> None:
    """Change the first non-zero coefficient of a polynomial in [mu, t]."""
    for row in poly["coeffs"]:
        for j, c in enumerate(row):
            if c != "0":
                row[j] = value if c != value else "1/5"
                return


def _times_rho_minus_two(poly: dict) -> None:
    """``p (rho - 2)``: still monic in ``rho``, no longer irreducible."""
    from fractions import Fraction
    rows = [[Fraction(c) for c in row] for row in poly["coeffs"]] + [[]]
    width = max(len(r) for r in rows)
    rows = [r + [Fraction(0)] * (width - len(r)) for r in rows]
    product = [[(rows[i - 1][j] if i else 0) - 2 * rows[i][j] for j in range(width)] for i in range(len(rows))]
    poly["coeffs"] = [[str(c) for c in row] for row in product]


def _first_nonzero(polys: list[dict]) -> dict:
    return next(p for p in polys if p["coeffs"])


def test_four_point_ends_are_closed(workspace):
    assert workspace.check(C + "thm3.1", C + "thm3.2", C + "sec2.2.dyn_c1") == 0
    v = workspace.verdicts()
    c1 = v[C + "thm3.2"]["truth"]
    assert c1["undecided"] == []
    (holds,) = c1["holds"]
    assert (holds["lo"]["exact"], holds["lo"]["closed"]) == ("0", False)
    assert holds["hi"]["exact"].startswith("the root of 32*theta^3 + 4*theta - 1 in [") and not holds["hi"]["closed"]
    assert v[C + "thm3.2"]["verdict"] == "refuted"  # printed (0, 1/4), exact (0, theta*)
    assert v[C + "sec2.2.dyn_c1"]["verdict"] == "confirmed"
    c0 = v[C + "thm3.1"]["truth"]
    assert c0["holds"][0]["hi"] == {"exact": "1/2", "decimal": "0.5", "closed": False,
                                    "poly": [-1, 2], "interval": ["1/2", "1/2"]}


CORRUPTIONS = {  # name -> (claim, side of the segment, change, the check that must catch it)
    "a vertex": ("thm3.2", "hi", lambda s: _shift_coefficient(_first_nonzero(s["vertices"][3]["u"])),
                 "the identity sum N_j W_j = D T_e v_i fails"),
    "a vertex's power of mu": ("thm3.2", "lo", lambda s: s["vertices"][2].__setitem__("k", 0),
                               "the identity sum N_j W_j = D T_e v_i fails"),
    "a coefficient N_j": ("thm3.2", "hi", lambda s: _shift_coefficient(_first_nonzero(s["combinations"][1][2]["N"])),
                          "T_1 v_2: the identity sum N_j W_j = D T_e v_i fails"),
    "the denominator D": ("thm3.1", "hi", lambda s: _shift_coefficient(s["combinations"][0][4]["D"]),
                          "T_0 v_4: the identity sum N_j W_j = D T_e v_i fails"),
    "p altered": ("thm3.2", "hi", lambda s: _shift_coefficient(s["p"], "-33"), "s mu^L is no eigenvalue of T_w"),
    "p reducible": ("thm3.2", "hi", lambda s: _times_rho_minus_two(s["p"]), "p is not irreducible"),
    "the branch index": ("thm3.2", "hi", lambda s: s.__setitem__("branch", 0), "mu(c) is not in (0, 1)"),
    "the isolating interval of b": ("thm3.2", "hi", lambda s: s["b"].__setitem__("interval", ["0", "1/8"]),
                                    "does not isolate one root"),
    "c beyond b": ("thm3.2", "lo", lambda s: s.__setitem__("c", "-1/64"), "c does not lie on the stated side of b"),
    "a support": ("thm3.2", "hi", lambda s: s["combinations"][0][5].__setitem__("support", [0, 0, 1, 2]),
                  "T_0 v_5: support [0, 0, 1, 2] is malformed"),
    "the product word": ("thm3.2", "hi", lambda s: s.__setitem__("word", [0, 0]), "s mu^L is no eigenvalue of T_w"),
    "the eigenvalue's sign": ("thm3.1", "hi", lambda s: s.__setitem__("sign", -1), "s mu^L is no eigenvalue of T_w"),
    "a segment dropped": ("thm3.2", None, lambda d: d["ends"].remove(_segment(d, "lo")), None),
}


def _apply(side: str | None, change):
    if side is None:
        return change
    return lambda d: change(_segment(d, side))


@pytest.mark.parametrize("name", sorted(n for n, v in CORRUPTIONS.items() if v[3] is not None))
def test_corrupt_segment_is_rejected(workspace, capsys, name):
    claim, side, change, check = CORRUPTIONS[name]
    workspace.reject(C + claim, _apply(side, change), check, capsys)


OPEN_END_CORRUPTIONS = {  # an end left open must be an end of a refuted cell, on its side
    "moved": (lambda e: e.__setitem__("b", {"poly": ["1/4", "1"], "interval": ["-1/4", "-1/4"]}),
              "open end 0: b is not the upper end of a refuted cell"),
    "other side": (lambda e: e.__setitem__("side", "hi"), "open end 0: b is not the lower end of a refuted cell"),
    "no reason": (lambda e: e.__setitem__("reason", ""), "open end 0: side must be lo or hi"),
}


@pytest.mark.parametrize("name", sorted(OPEN_END_CORRUPTIONS))
def test_corrupt_open_end_is_rejected(workspace, capsys, name):
    change, check = OPEN_END_CORRUPTIONS[name]
    workspace.reject(C + "thm3.1", lambda d: change(d["open_ends"][0]), check, capsys)


def test_a_dropped_segment_leaves_the_end_undecided(workspace):
    """Without its segment an end is undecided again, and the verdict of a statement up to it is open."""
    claim, side, change, _ = CORRUPTIONS["a segment dropped"]
    workspace.edit_certificate(C + "sec2.2.dyn_c1", _apply(side, change))
    assert workspace.check(C + "sec2.2.dyn_c1") == 0
    entry = workspace.verdicts()[C + "sec2.2.dyn_c1"]
    assert entry["verdict"] == "open" and entry["truth"]["undecided"]


def test_the_report_says_how_each_end_was_closed():
    """The exact-sets table names, per end, the parametric polytope (product, vertices) or why the end is
    left undecided, from the certificate."""
    import json
    from pathlib import Path

    from subdivcheck.report_exact import ends_tex

    root = Path(__file__).resolve().parents[2]
    text = ends_tex(json.loads((root / "proofs" / "huang2006" / "thm3.2.json").read_text()))
    assert text.count("by a parametric polytope") == 2 and "$T_{01}$" in text and "$T_{0}$" in text
    text = ends_tex(json.loads((root / "proofs" / "huang2006" / "thm3.1.json").read_text()))
    assert "by a parametric polytope" in text and "undecided" in text
    text = ends_tex(json.loads((root / "proofs" / "huang2006" / "thm4.2.json").read_text()))
    assert text.count("by a parametric polytope in ball arithmetic") == 2 and "cells" in text


# Perturbation segments (ball arithmetic; transition matrices of order 8): the six-point scheme's C^1
# set. Pinned fact (the paper, Theorem 4 item 2, as transcribed): C^1 for
# (-6 + 3 sqrt 2)/32 < theta < (-1 + sqrt 19)/32; both ends are where the criterion's eigenvalue (and the
# JSR) reaches 1, so with both ends closed the printed range is the exact set: `confirmed`.


def _perturbation(d: dict, side: str) -> dict:
    return next(e for e in d["perturbations"] if e["side"] == side)


def _first_support(s: dict) -> tuple[int, int]:
    return next((e, i) for e, per_e in enumerate(s["edges"]) for i, x in enumerate(per_e) if "support" in x)


def _first_definitional(s: dict) -> tuple[int, int]:
    return next((e, i) for e, per_e in enumerate(s["edges"]) for i, x in enumerate(per_e) if "vertex" in x)


def test_six_point_c1_ends_are_closed(workspace):
    assert workspace.check(C + "thm4.2") == 0
    entry = workspace.verdicts()[C + "thm4.2"]
    truth = entry["truth"]
    assert truth["undecided"] == []
    (holds,) = truth["holds"]
    assert holds["lo"]["exact"].startswith("the root of ") and not holds["lo"]["closed"]
    assert holds["hi"]["exact"].startswith("the root of ") and not holds["hi"]["closed"]
    assert entry["verdict"] == "confirmed"


def _unit_support(s: dict) -> None:
    """The support of the first combination replaced by the small unit vertices: the coefficients grow."""
    e, i = _first_support(s)
    size = len(s["cells"][0]["centre"])
    s["edges"][e][i]["support"] = list(range(2, 2 + size))


def _flip_factor(s: dict) -> None:
    e, i = _first_definitional(s)
    s["edges"][e][i]["factor"] *= -1


def _merge_first_cells(s: dict) -> None:
    """The first two cells as one, with the second's eigenpair box: twice as wide (and about the true
    eigenpair throughout), the first-order term of some combination no longer fits in its margin."""
    first, second = s["cells"][:2]
    s["cells"][:2] = [dict(second, radius=str(8 * Fraction(second["radius"])))]


PERTURBATIONS = {  # name -> (side, change, the check that must catch it)
    "the centre of a cell": ("hi", lambda s: s["cells"][0]["centre"].__setitem__(0, "1/3"),
                             "cell 0: the eigenpair is not enclosed at the start (Krawczyk)"),
    "a cell beyond b": ("hi", lambda s: s["cells"].append(dict(s["cells"][-1], end=str(
        Fraction(s["cells"][-1]["end"]) + Fraction(1, 2**50)))), "s x < 1 at the start is not shown"),
    "a radius": ("lo", lambda s: s["cells"][-1].__setitem__("radius", "1/1180591620717411303424"),
                 "the eigenpair is not enclosed"),
    "the last cell dropped": ("lo", lambda s: s["cells"].pop(), "the cells do not reach b"),
    "two cells merged": ("lo", _merge_first_cells, "sum |lambda| <= 1 is not shown"),
    "a support": ("hi", _unit_support, "sum |lambda| <= 1 is not shown"),
    "a definitional factor": ("lo", _flip_factor, "the image is not the stated vertex by definition"),
    "a vertex path": ("lo", lambda s: s["vertices"][-1].__setitem__(1, s["vertices"][-1][1] + "1"),
                      "the image is not the stated vertex by definition"),
    "the mirror flag": ("lo", lambda s: s.__setitem__("mirror", False), "a vertex is malformed"),
    "the unit vertices": ("hi", lambda s: s["vertices"].pop(2), "the unit vertices are missing"),
    "the product word": ("hi", lambda s: s.__setitem__("word", [1]), "no refutation of T_w has a refuted cell starting at b"),
    "the eigenvalue's sign": ("lo", lambda s: s.__setitem__("sign", -1), "the image is not the stated vertex by definition"),
    "c past a crossing": ("hi", lambda s: s.__setitem__("c", "-1/5"), "det(s I - T_w) has a root on [c, b)"),
    "the unit": ("hi", lambda s: s.__setitem__("unit", "4"), "is not shown"),
    "c beyond b": ("lo", lambda s: s.__setitem__("c", "-1/16"), "c does not lie on the stated side of b"),
}


@pytest.mark.parametrize("name", sorted(PERTURBATIONS))
def test_corrupt_perturbation_is_rejected(workspace, capsys, name):
    side, change, check = PERTURBATIONS[name]
    workspace.reject(C + "thm4.2", lambda d: change(_perturbation(d, side)), check, capsys)


# First-order cells (mean value form of the combination coefficients): ends that need thousands of
# whole-cell ball solves close with a few cells. Pinned fact (the paper, Theorem 4 item 1, as
# transcribed): the six-point scheme's C^0 range ends at (-1 + 3 sqrt 2)/16, the root of
# 256 theta^2 + 32 theta - 17, where the criterion's eigenvalue reaches 1.


def test_six_point_c0_upper_end_is_closed(workspace):
    assert workspace.check(C + "thm4.1") == 0
    truth = workspace.verdicts()[C + "thm4.1"]["truth"]
    top = max(truth["holds"], key=lambda piece: float(piece["hi"]["decimal"]))["hi"]
    assert top["exact"].startswith("the root of 256*theta^2 + 32*theta - 17 in ") and not top["closed"]
    assert all(float(piece["hi"]["decimal"]) < -0.18 for piece in truth["undecided"])  # only near -3/16


def test_six_point_c3_lower_end_is_closed(workspace):
    """The C^3 set's lowest piece starts where a refuted cell ends: nothing undecided between."""
    assert workspace.check(C + "thm4.4") == 0
    truth = workspace.verdicts()[C + "thm4.4"]["truth"]
    bottom = min(truth["holds"], key=lambda piece: float(piece["lo"]["decimal"]))["lo"]
    assert bottom["exact"].startswith("the root of ") and not bottom["closed"]
    assert any(piece["hi"]["exact"] == bottom["exact"] and piece["hi"]["closed"] for piece in truth["fails"])
    assert all(float(piece["hi"]["decimal"]) <= float(bottom["decimal"]) or float(piece["lo"]["decimal"])
               > float(bottom["decimal"]) for piece in truth["undecided"])


# Closed-end pieces (a fixed polytope norm reaching 1 at a rational end). Pinned facts (the paper, as
# transcribed): Huang's ternary schemes are C^0 on (0, 2/3) (three-point, Theorem 5), (-1, 1) (four-point,
# Theorem 6) and up to 13/243 (six-point, Theorem 7); at these ends the difference scheme is degenerate
# (T_0, T_2 have the eigenvalue 1, T_1 the eigenvalue -1) and the l1 norm of every T_e is 1 there.


def _end_piece(d: dict) -> dict:
    (piece,) = d["end_pieces"]
    return piece


@pytest.mark.parametrize("claim, end", [("thm5.1", "2/3"), ("thm6.1", "-1"), ("thm7.1", "13/243")])
def test_ternary_c0_ends_are_closed(workspace, claim, end):
    assert workspace.check(C + claim) == 0
    entry = workspace.verdicts()[C + claim]
    assert entry["verdict"] == "confirmed" and entry["truth"]["undecided"] == []
    ends = [e for piece in entry["truth"]["holds"] for e in (piece["lo"], piece["hi"])]
    assert any(e["exact"] == end and not e["closed"] for e in ends)
    assert any(e["exact"] == end and e["closed"] for piece in entry["truth"]["fails"]
               for e in (piece["lo"], piece["hi"]))


def _to_the_upper_end(piece: dict) -> None:
    """The four-point ternary piece moved to the other end of (-1, 1), where the l1 norm exceeds 1."""
    piece.update(b={"poly": ["-1", "1"], "interval": ["1", "1"]}, side="hi", c=str(-Fraction(piece["c"])))


END_PIECES = {  # name -> (claim, change, the check that must catch it)
    "a vertex": ("thm5.1", lambda p: p["vertices"].__setitem__(0, "2 0 0"),
                 "end piece 0 at b = 2/3: T_0 maps vertex 0"),
    "a basis": ("thm5.1", lambda p: p["bases"][1].__setitem__(1, "0 0 1,0 1 2,0 1 2"),
                "basis (0, 0, 1) is singular"),
    "gamma_b": ("thm5.1", lambda p: p.__setitem__("gamma_b", "2"), "gamma end piece 0 at b = 2/3 is 1, not 2"),
    "gamma": ("thm5.1", lambda p: p.__setitem__("gamma", "1/2"), "2/3] without b is"),
    "the norm at b above 1": ("thm6.1", _to_the_upper_end, "end piece 0 at b = 1: T_"),
    "the end b": ("thm5.1", lambda p: p["b"].update(poly=["-7/10", "1"], interval=["7/10", "7/10"], approx="0.7"),
                  "end piece 0: b is not the lower end of a refuted cell"),
    "an irrational end": ("thm5.1", lambda p: p["b"].update(poly=["-1/2", "0", "1"], interval=["7/10", "3/4"],
                                                                   approx="0.707106781186548"),
                          "end piece 0: the end b must be rational"),
    "the side": ("thm5.1", lambda p: p.__setitem__("side", "lo"),
                 "end piece 0: c does not lie on the stated side of b"),
}


@pytest.mark.parametrize("name", sorted(END_PIECES))
def test_corrupt_end_piece_is_rejected(workspace, capsys, name):
    claim, change, check = END_PIECES[name]
    workspace.reject(C + claim, lambda d: change(_end_piece(d)), check, capsys)


def _drop_the_piece_at_c(d: dict) -> None:
    """The certified piece that holds the end piece's ``c`` removed (and the certified union with it)."""
    c = Fraction(_end_piece(d)["c"])
    d["pieces"] = [p for p in d["pieces"] if not Fraction(p["interval"][0]) <= c <= Fraction(p["interval"][1])]
    union: list[list[Fraction]] = []
    for lo, hi in sorted((Fraction(a), Fraction(b)) for a, b in (p["interval"] for p in d["pieces"])):
        if union and lo <= union[-1][1]:
            union[-1][1] = max(union[-1][1], hi)
        else:
            union.append([lo, hi])
    d["certified"] = [[str(lo), str(hi)] for lo, hi in union]


def test_an_end_piece_must_start_in_the_certified_set(workspace, capsys):
    workspace.reject(C + "thm6.1", _drop_the_piece_at_c, "does not start inside a certified piece", capsys)


def test_a_dropped_end_piece_leaves_the_end_undecided(workspace):
    workspace.edit_certificate(C + "thm5.1", lambda d: d["end_pieces"].clear())
    assert workspace.check(C + "thm5.1") == 0
    entry = workspace.verdicts()[C + "thm5.1"]
    assert entry["verdict"] == "open" and entry["truth"]["undecided"]


@pytest.mark.sage
def test_no_quadratic_norm_is_shown_only_where_none_exists():
    """Hand-checked: ``diag(1, 1/2)`` and ``diag(-1, 1/3)`` are non-expanding in the Euclidean norm; for
    ``[[1, 1], [0, 0]]`` and ``[[0, 0], [1, 1]]`` (eigenvalue 1, right eigenvectors ``e_1``, ``e_2``, both left
    eigenvectors ``(1, 1)``) every ``Q`` with ``Q e_i`` a multiple of ``(1, 1)`` is a multiple of the
    all-ones matrix, singular; their l1 norm is 1 all the same."""
    import sys
    from pathlib import Path

    sys.path.insert(0, str(Path(__file__).resolve().parents[2] / "sage"))
    from sage.all__sagemath_modules import QQ, matrix
    from subdivlib.parametric import no_quadratic_norm

    assert not no_quadratic_norm([matrix(QQ, [[1, 0], [0, QQ(1) / 2]]), matrix(QQ, [[-1, 0], [0, QQ(1) / 3]])])
    assert no_quadratic_norm([matrix(QQ, [[1, 1], [0, 0]]), matrix(QQ, [[0, 0], [1, 1]])])


def test_six_point_c2_lower_end_is_closed(workspace):
    """Pinned fact (Deslauriers and Dubuc; the six-point family at theta = 0 is their four-point scheme,
    Hoelder exponent exactly 2, so not C^2 there): the C^2 set starts at 0, open, with nothing undecided
    next to it, and the cited C^2 range (0, 1/50) (Weissman) lies inside it."""
    assert workspace.check(C + "thm4.3", C + "sec2.2.weissman_c2") == 0
    v = workspace.verdicts()
    truth = v[C + "thm4.3"]["truth"]
    bottom = min(truth["holds"], key=lambda piece: float(piece["lo"]["decimal"]))["lo"]
    assert (bottom["exact"], bottom["closed"]) == ("0", False)
    assert any(piece["hi"]["exact"] == "0" and piece["hi"]["closed"] for piece in truth["fails"])
    assert truth["undecided"] == [] and v[C + "sec2.2.weissman_c2"]["verdict"] == "confirmed"
