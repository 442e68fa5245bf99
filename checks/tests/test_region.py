"""Two-parameter regions (issue 13): the committed certificate re-verifies, and each corrupted piece
(a polytope corner, coefficient or basis, a failing product, its polynomial's degree or cell, overlapping cells, an area, the
box, the smoothest member) is caught by the check that names it; the figure is drawn from the
certificate; the two-parameter analyzer rejects bad input with a message."""
from __future__ import annotations

import copy
import json
import os
import subprocess
import sys
from fractions import Fraction

import flint
import pytest
import sympy

from conftest import ROOT
from subdivcheck import region as region_check
from subdivcheck.exact import CertificateError
from subdivcheck.figures_region import _curve_segments, boundary_words, curve_label, region_figure
from subdivcheck.kinds import row_smoothness
from subdivcheck.transcription import load

CLAIM = "sun_qi2023:table2.row3.continuity"


@pytest.fixture(scope="module")
def row() -> tuple:
    transcription = load(ROOT / "checks" / "papers" / "sun_qi2023.toml")
    claim = next(c for c in transcription.claims if c.id == CLAIM)
    scheme = transcription.schemes[claim.scheme]
    certificate = json.loads((ROOT / "proofs" / "sun_qi2023" / "table2.row3.continuity.json").read_text())
    s, free = row_smoothness.row_symbol(scheme, int(claim.options["perturbation"]), int(claim.options["target"]),
                                        certificate)
    return scheme, s, free, certificate


def _level_with(region: dict, kind: str) -> dict:
    return next(lv for lv in region["levels"] if any(c.split()[3] == kind for c in lv["cells"]))


def _drop_corner(region: dict) -> None:
    """A polytope loses a corner that a holds cell uses."""
    level = _level_with(region, "h")
    d, i, j, _, r = next(c.split() for c in level["cells"] if c.split()[3] == "h")
    (x0, x1), (y0, y1) = [[Fraction(v) for v in side] for side in region["box"]]
    corner = [str(x0 + int(i) * (x1 - x0) / 2 ** int(d)), str(y0 + int(j) * (y1 - y0) / 2 ** int(d))]
    polytope = level["polytopes"][int(r)]
    polytope["corners"] = [c for c in polytope["corners"] if [str(Fraction(v)) for v in c["point"]] != corner]


def _vertex(region: dict) -> None:
    """A polytope coefficient: the first coordinate of the first vertex."""
    polytope = _level_with(region, "h")["polytopes"][0]
    first = polytope["vertices"][0].split()
    first[0] = str(int(first[0]) + 7)
    polytope["vertices"][0] = " ".join(first)


def _repeat_basis(region: dict) -> None:
    corner = _level_with(region, "h")["polytopes"][0]["corners"][0]
    groups = corner["bases"][0].split(",")
    first = groups[0].split()
    groups[0] = " ".join([first[0]] * len(first))
    corner["bases"][0] = ",".join(groups)


def _flip_word(region: dict) -> None:
    word = _level_with(region, "f")["words"][0]
    word["sign"] = -word["sign"]


def _word_coefficient(region: dict) -> None:
    word = _level_with(region, "f")["words"][0]
    word["g"][0][1] = str(Fraction(word["g"][0][1]) + 1)


def _high_term(region: dict) -> None:
    """A term ``x^(d + 1)`` added to a one-letter word's ``g`` of ``x``-degree ``d``: within ``n |w|``,
    beyond ``rank X_0`` (the bound the checker's points rely on; ``d`` reaches it for these masks)."""
    word = next(w for w in region["levels"][0]["words"] if len(w["word"]) == 1)
    word["g"].append([[max(i for (i, _), _ in word["g"]) + 1, 0], "1"])


def _zero_polynomial(region: dict) -> None:
    _level_with(region, "f")["words"][0]["g"] = [[[0, 0], "0"]]


def _negative_exponent(region: dict) -> None:
    _level_with(region, "f")["words"][0]["g"].append([[-1, 0], "1"])


def _failing_cell(region: dict) -> None:
    """A holds cell relabelled as failing by the first word."""
    level = region["levels"][0]
    k = next(n for n, c in enumerate(level["cells"]) if c.split()[3] == "h")
    d, i, j, _, _ = level["cells"][k].split()
    level["cells"][k] = f"{d} {i} {j} f 0"


def _overlap(region: dict) -> None:
    level = region["levels"][0]
    level["cells"].insert(1, level["cells"][0])


def _below_noncontractive(region: dict) -> None:
    """A level-1 noncontractive cell claimed again at level 2 (``q_2`` cannot contract where ``q_1`` does not)."""
    cell = next(c for c in region["levels"][1]["cells"] if c.split()[3] == "n")
    level = region["levels"][2]
    level["cells"] = sorted(level["cells"] + [cell], key=lambda c: tuple(int(v) for v in c.split()[:3]))


def _bump_area(region: dict) -> None:
    region["levels"][0]["areas"]["holds"] = "1/3"


def _flat_box(region: dict) -> None:
    region["box"][1][1] = region["box"][1][0]


def _far_member(region: dict) -> None:
    region["smoothest"]["point"] = [region["box"][0][0], region["box"][1][0]]


CORRUPTIONS = {
    "corner": (_drop_corner, "is not shown to contract at a corner"),
    "polytope coefficient": (_vertex, "at the corners"),
    "polytope basis": (_repeat_basis, "is singular"),
    "failing product": (_flip_word, "differs from det(r I - s T_w)"),
    "failing polynomial": (_word_coefficient, "differs from det(r I - s T_w)"),
    "failing polynomial degree": (_high_term, "the word's polynomial has too high a degree"),
    "failing polynomial zero": (_zero_polynomial, "is zero"),
    "failing polynomial exponent": (_negative_exponent, "has a negative exponent"),
    "failing cell": (_failing_cell, "the word's polynomial is not negative on it"),
    "overlapping cells": (_overlap, "overlaps another"),
    "noncontractive below": (_below_noncontractive, "overlaps a failing cell of level 0 or a noncontractive cell below"),
    "area": (_bump_area, "the holds area differs"),
    "box": (_flat_box, "zero area"),
    "smoothest member": (_far_member, "in no cell certified"),
}


def test_region_verifies(row: tuple) -> None:
    scheme, s, free, certificate = row
    field = row_smoothness.verify_region(scheme, s, free, certificate["region"])
    assert field["parameters"] == ["alpha2", "alpha3"]
    assert set(field["levels"]) == {"0", "1", "2", "3"}
    assert field["smoothest"] is not None
    assert "tikzpicture" in region_figure({"id": CLAIM, "region": field}, certificate)


def test_slice_of_a_symbol_with_another_parameter(row: tuple) -> None:
    """An axis slice must be a Laurent polynomial in z over QQ[parameter]: a third symbol is named."""
    scheme, s, free, _ = row
    other = s + sympy.Symbol("w") * sympy.Symbol("z")
    with pytest.raises(CertificateError, match=r"the row: not a Laurent polynomial in z over QQ\[alpha2\]: w\*z"):
        row_smoothness.slice_scheme(scheme, other, free[0], [free[1]], None, "the row")


@pytest.mark.parametrize("name", sorted(CORRUPTIONS))
def test_corruption_is_caught(row: tuple, name: str) -> None:
    scheme, s, free, certificate = row
    corrupt, message = CORRUPTIONS[name]
    region = copy.deepcopy(certificate["region"])
    corrupt(region)
    with pytest.raises(CertificateError) as caught:
        row_smoothness.verify_region(scheme, s, free, region)
    assert message in str(caught.value), str(caught.value)


def test_class_from_the_hoelder_certificate(row: tuple) -> None:
    """The smoothest member's class: its Hoelder certificate at power 4 bounds ``JSR(m / sigma^4) <=
    scale * gamma``; below ``1/8`` (binary) the level-3 difference scheme ``8 m / sigma^4`` contracts
    (C^3); at ``a^-(power-1)`` or above the class is its cell's level."""
    scheme, s, free, certificate = row
    holder = certificate["region"]["smoothest"]["holder"]
    assert holder["power"] == 4 and Fraction(holder["scale"]) * Fraction(holder["piece"]["gamma"]) < Fraction(1, 8)
    assert row_smoothness.verify_region(scheme, s, free, certificate["region"])["smoothest"]["class"] == 3
    assert region_check.holder_class(1, 3, 2, flint.fmpq(1, 4)) == 1
    assert region_check.holder_class(1, 3, 2, flint.fmpq(1, 4) - flint.fmpq(1, 10**9)) == 2
    assert region_check.holder_class(1, 2, 2, flint.fmpq(1, 8)) == 1  # power 2 says C^1 at most


def test_boundary_curves() -> None:
    """The figure's curves: one per product and sign among the level-0 words of threshold 1 (shortest
    first), labelled ``det(I -+ T_w) = 0``; the zero set of ``x^2 + y^2 - 1/4`` is drawn on the circle
    of radius 1/2 (within the grid's resolution)."""
    circle = [[[2, 0], "1"], [[0, 2], "1"], [[0, 0], "-1/4"]]
    words = [{"word": [0, 1], "sign": -1, "threshold": "1", "g": circle},
             {"word": [0], "sign": 1, "threshold": "5/4", "g": circle},
             {"word": [0, 1], "sign": -1, "threshold": "1", "g": circle},
             {"word": [1], "sign": 1, "threshold": "1", "g": circle}]
    chosen = boundary_words({"levels": [{"words": words}]})
    assert [(w["word"], w["sign"]) for w in chosen] == [([1], 1), ([0, 1], -1)]
    assert curve_label(chosen[0]) == r"$\det(I - T_{1}) = 0$"
    assert curve_label(chosen[1]) == r"$\det(I + T_{0} T_{1}) = 0$"
    box = [[Fraction(-1), Fraction(1)], [Fraction(-1), Fraction(1)]]
    segments = _curve_segments(circle, box)
    assert len(segments) > 50
    assert all(abs((x * x + y * y) ** 0.5 - 0.5) < 0.01 for segment in segments for x, y in segment)


MASK = "-a,b,1/2+a,1-2*b,1/2+a,b,-a"  # sums to 2, sigma divides it for all (a, b)
BAD = {
    "parameter that does not occur": (["--param", "a,b", "--mask=-a,0,1/2+a,1,1/2+a,0,-a"],
                                      "the parameter b does not occur"),
    "more than two parameters": (["--param", "a,b,c"], "at most two parameters"),
    "box of zero area": (["--param", "a,b", "--box", "0,1,1/2,1/2"], "has zero area"),
    "plot without two parameters": (["--param", "a", "--plot", "x.pdf"], "--plot: needs two parameters"),
}


@pytest.mark.sage
@pytest.mark.parametrize("name", sorted(BAD))
def test_two_parameter_bad_input(name: str) -> None:
    args, message = BAD[name]
    env = {**os.environ, "PYTHONPATH": str(ROOT / "checks"), "DOT_SAGE": str(ROOT / ".sage")}
    result = subprocess.run([sys.executable, "-m", "subdivcheck.cli", "analyze", "--arity", "2", f"--mask={MASK}", *args],
                            env=env, capture_output=True, text=True, timeout=600)
    assert result.returncode == 2, (result.stdout, result.stderr)
    assert message in result.stderr and "Traceback" not in result.stderr, result.stderr


@pytest.mark.sage
def test_two_parameter_analyzer_answers_and_plots(tmp_path) -> None:
    """``--param a,b`` gives the region in ``--json`` (the verdict entry's form) and ``--plot`` a PNG."""
    env = {**os.environ, "PYTHONPATH": str(ROOT / "checks"), "DOT_SAGE": str(ROOT / ".sage")}
    plot = tmp_path / "region.png"
    result = subprocess.run([sys.executable, "-m", "subdivcheck.cli", "analyze", "--arity", "2", f"--mask={MASK}",
                             "--param", "a,b", "--box", "-1/4,1/4,-1/4,1/4", "--json", "--plot", str(plot)],
                            env=env, capture_output=True, text=True, timeout=900)
    assert result.returncode == 0, result.stderr
    region = json.loads(result.stdout)["region"]
    assert region["parameters"] == ["a", "b"] and region["box"] == [["-0.25", "0.25"], ["-0.25", "0.25"]]
    assert sorted(region["levels"]) == ["0", "1", "2", "3"]
    for level in region["levels"].values():
        total = sum(float(level[f"{name}_area"]) for name in ("holds", "fails", "undecided"))
        assert abs(total - 0.25) < 1e-4
    assert plot.read_bytes()[:4] == b"\x89PNG"
