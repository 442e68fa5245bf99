"""Sun and Qi 2023: corrupted certificates are rejected, altered published values change the verdict,
Definition 2 agrees with textbook facts, and the prover never reads a published value."""
from __future__ import annotations

import filecmp
import os
import re
import shutil
import subprocess
import sys
from pathlib import Path

import pytest
import sympy

from conftest import Workspace

ROOT = Path(__file__).resolve().parents[2]
P = "sun_qi2023:"


@pytest.fixture
def sq(tmp_path: Path) -> Workspace:
    """A workspace with the Sun-Qi transcription alone (the other papers are checked elsewhere)."""
    ws = Workspace(tmp_path)
    for other in ws.papers.glob("*.toml"):
        if other.name != "sun_qi2023.toml":
            other.unlink()
    ws.drop_claims("sun_qi2023", 'kind = "row_continuity"')  # tested in test_smoothness.py
    return ws


def _bump_term(data: dict) -> None:
    data["terms"][0][1] = str(sympy.Rational(data["terms"][0][1]) + 1)


CORRUPTIONS = {
    "row: solved parameter": (P + "table2.row2.alphas", lambda d: _bump_term(d["alphas"]["alpha1"])),
    "row: singular pivots": (P + "table2.row2.alphas", lambda d: d["pivots"].__setitem__(0, 0)),
    "row: obstruction": (P + "sec4.2.no_i1", lambda d: _bump_term(d["obstruction"][1])),
    "row: pivots not the first": (P + "table2.row2", lambda d: d["pivots"].__setitem__(0, d["pivots"][0] + 1)),
    "row: cofactor": (P + "table1.row2", lambda d: _bump_term(d["cofactor"])),
    "row: family support": (P + "table1.row2", lambda d: d["support"][0].__setitem__(1, "-3")),
    "row: symbol": (P + "table2.row2", lambda d: _bump_term(d["symbol"])),
    "base: refinement degree": (P + "sec4.1.2", lambda d: d["refinement"].__setitem__("degree", 4)),
    "row: claimed solvable": (P + "sec4.2.no_i1", lambda d: d.__setitem__("solvable", True)),
    "row: generation degree": (P + "table3.row2", lambda d: d["generation"].__setitem__("offset", 7)),
    "row: refinement degree": (P + "table4.row2", lambda d: d["refinement"].__setitem__("degree", 5)),
    "row: special value": (P + "table3.row2.reproduction", lambda d: d["rise"][0].__setitem__("value", "1/8")),
    "row: family sample": (P + "table1.row1", lambda d: _bump_term(d["mask"]["samples"]["4"])),
    "base: derivative": (P + "sec4.1.2", lambda d: _bump_term(d["derivatives"][0])),
    "base: generation defect": (P + "sec4.1.1", lambda d: _bump_term(d["generation"]["next"][0])),
    "base: reproduction order": (P + "sec4.1.2", lambda d: d["reproduction"].__setitem__("order", 2)),
    "proof: arity": (P + "sec4.1.1.alpha", lambda d: d.__setitem__("arity", 3)),
    "proof: conditions on a": (P + "thm1", lambda d: _bump_term(d["conditions_on_a"][-1])),
    "pseudo-spline: arity": (P + "def2.substitution", lambda d: d.__setitem__("arity", 3)),
    "lemma: symbol": (P + "def1", lambda d: _bump_term(d["symbol"])),
    "proof: Leibniz system": (P + "thm2.i2", lambda d: _bump_term(d["system"][3])),
    "proof: Groebner basis": (P + "thm1", lambda d: _bump_term(d["groebner"][-1][2])),
    "proof: basis element dropped": (P + "thm1", lambda d: d["groebner"][-1].pop()),
    "proof: cofactor of a basis element": (P + "thm1", lambda d: _bump_term({"terms": d["witnesses"][-1]["from_system"][2][1]})),
    "proof: cofactor of an equation": (P + "thm1", lambda d: _bump_term({"terms": d["witnesses"][-1]["to_basis"][3][0]})),
    "pseudo-spline: sample mask": (P + "def2.type1", lambda d: _bump_term(d["samples"][4]["mask"])),
    "pseudo-spline: cofactor": (P + "sec4.2.pseudo_spline", lambda d: _bump_term(d["pseudo_cofactor"])),
    "lemma: refinement degree": (P + "lemma3", lambda d: d.__setitem__("refinement", 2)),
    "lemma: shift": (P + "lemma3.ex.chaikin", lambda d: d.__setitem__("tau", "0")),
}


#: The check (its message) that must catch each corruption (conftest.Workspace.reject).
CAUGHT_BY = {
    'base: derivative': 'derivatives a^(k)(1) differ',
    'base: generation defect': 'generation defect differs',
    'base: reproduction order': 'order of a - 2 at 1 differs',
    'proof: arity': 'arity differs (Theorems 1 and 2: binary schemes)',
    'proof: conditions on a': 'the conditions on a (the basis elements in A0..A5 alone) differ',
    'pseudo-spline: arity': 'arity differs (Definition 2: binary schemes)',
    'lemma: symbol': "the example's symbol differs from the transcription",
    'lemma: refinement degree': 'refinement degree differs',
    'lemma: shift': 'refinement degree differs',
    'proof: Groebner basis': 'the Groebner basis of the first 4 equations: the cofactors of element 2 do not give it',
    'proof: basis element dropped': 'the Groebner basis of the first 4 equations: one row of cofactors per basis '
                                    'element and per equation is needed',
    'proof: cofactor of a basis element': 'the Groebner basis of the first 4 equations: the cofactors of element 2 '
                                          'do not give it',
    'proof: cofactor of an equation': 'the Groebner basis of the first 4 equations: the cofactors of equation 3 do '
                                      'not give it',
    'proof: Leibniz system': 'the Leibniz system differs',
    'pseudo-spline: cofactor': 'the pseudo-spline cofactor differs',
    'pseudo-spline: sample mask': 'the type-II mask at (m, l) = (3, 1) differs from the reference',
    'row: family sample': 'the family at j = 4 differs from the transcription',
    'row: generation degree': 'generation degree differs',
    'row: refinement degree': 'refinement degree differs',
    'row: solved parameter': "the certificate's values do not solve the pivot equations",
    'row: singular pivots': 'the pivot equations do not determine the unknowns (singular coefficient matrix)',
    'row: obstruction': 'the obstruction differs',
    'row: pivots not the first': 'the pivots are not the first independent equations',
    'row: cofactor': 'the cofactor b(z) with the solved parameters differs',
    'row: family support': 'support differs (per index j and constant)',
    'row: symbol': 'the symbol S with the solved parameters differs',
    'base: refinement degree': 'refinement degree differs',
    'row: claimed solvable': 'solvability differs',
    'row: special value': 'special values differ',
}


@pytest.mark.parametrize("name", sorted(CORRUPTIONS))
def test_corrupt_certificate_is_rejected(sq, capsys, name):
    claim_id, change = CORRUPTIONS[name]
    sq.reject(claim_id, change, CAUGHT_BY[name], capsys)


ALTERATIONS = {
    # claim, old text, new text, verdict before, verdict after
    "row symbol": (P + "table2.row1", '"-(1+z)^4*(1-4*z+z^2)/(16*z^3)" }', '"-(1+z)^4*(1-4*z+z^2)/(32*z^3)" }', "confirmed", "erratum"),
    "row alphas": (P + "table6.row1.alphas", '{ alpha1 = "-9/4", alpha2 = "3/8" }', '{ alpha1 = "-9/4", alpha2 = "3/7" }', "confirmed", "erratum"),
    "row degree": (P + "table5.row1.reproduction", "published = { degree = 5 }\n\n[[claims]]\nid = \"sun_qi2023:table5.row2.form\"",
                   "published = { degree = 7 }\n\n[[claims]]\nid = \"sun_qi2023:table5.row2.form\"", "confirmed", "erratum"),
    "corrected table 3 denominator": (P + "table3.row2", "alpha2*z^2)/128\" }", "alpha2*z^2)/64\" }", "erratum", "confirmed"),
    "theorem condition": (P + "thm2.i2", '"alpha2 = -(A3/2 - A3^2/12 - A5/40)/12"] }', '"alpha2 = -(A3/2 - A3^2/12 - A5/30)/12"] }', "confirmed", "erratum"),
    "Leibniz line": (P + "thm1.proof.s2", 'published = { value = "A0*2*M2 + A2" }', 'published = { value = "A0*4*M2 + A2" }', "confirmed", "erratum"),
    "equation (8) corrected": (P + "thm2.proof.eq8", 'published = { equation = "M4 = -(10*A4 + A5)/240" }', 'published = { equation = "M2 = -(10*A4 + A5)/240" }', "erratum", "confirmed"),
    "definition lhs": (P + "def2.type1", 'published = { lhs = "abs2"', 'published = { lhs = "plain"', "confirmed", "erratum"),
    "type II without the square": (P + "def2.type2", 'published = { lhs = "square"', 'published = { lhs = "plain"', "erratum", "confirmed"),
    "base generation": (P + "sec4.1.1.j4", 'published = { generation = "3"', 'published = { generation = "5"', "confirmed", "erratum"),
    "pseudo-spline order": (P + "sec4.2.pseudo_spline", "published = { l = 2, type = 2 }", "published = { l = 3, type = 2 }", "confirmed", "erratum"),
    "substitution": (P + "def2.substitution", 'sin2_half = "(2 - z - z^(-1))/4"', 'sin2_half = "(2 + z - z^(-1))/4"', "confirmed", "erratum"),
    "lemma": (P + "lemma1.ex.cubic", "statement = \"Lemma 1 on the cubic B-spline: divisibility and direct refinement agree.\"\npublished = { holds = true }",
              "statement = \"Lemma 1 on the cubic B-spline: divisibility and direct refinement agree.\"\npublished = { holds = false }", "confirmed", "open"),
}


@pytest.mark.parametrize("name", sorted(ALTERATIONS))
def test_altered_value_changes_the_verdict(sq, name):
    claim_id, old, new, before, after = ALTERATIONS[name]
    assert sq.check(claim_id) == 0
    assert sq.verdicts()[claim_id]["verdict"] == before
    sq.edit_transcription(old, new, paper="sun_qi2023")
    if after == "erratum":
        sq.judge_erratum(claim_id)
    assert sq.check(claim_id) == 0
    assert sq.verdicts()[claim_id]["verdict"] == after


def test_bad_symbol_names_file_and_entry(sq, capsys):
    sq.edit_transcription('symbol = "2*z^(-2)*((1+z)/2)^4"', 'symbol = "2*z^(-2)*((1+z)/2)^4/(1+z)"', paper="sun_qi2023")
    assert sq.check(P + "sec4.1.1.j4") == 1
    message = capsys.readouterr().err
    assert "sun_qi2023.toml" in message and "schemes.bspline4" in message, message


def test_definition2_against_textbook_facts():
    """Independent facts: the [m,0] primal pseudo-spline is the B-spline of order 2m, symbol
    2 z^-m ((1+z)/2)^(2m); the [2,1] one is the four-point scheme (-1, 0, 9, 16, 9, 0, -1)/16
    (Dubuc 1986; Dyn, Gregory and Levin 1987)."""
    from subdivcheck.kinds.pseudo_spline import COS2, SIN2, REFERENCE_RHS, C, L, M, S, Z, _at

    reference_z = REFERENCE_RHS.subs({C: COS2, S: SIN2})
    for m in range(1, 6):
        assert sympy.expand(2 * _at(reference_z, m, 0) - 2 * Z**-m * ((1 + Z) / 2)**(2 * m)) == 0
    four_point = sum(c * Z**n for n, c in zip(range(-3, 4), [-1, 0, 9, 16, 9, 0, -1])) / 16
    assert sympy.expand(2 * _at(reference_z, 2, 1) - four_point) == 0


@pytest.mark.parametrize("key", ["bspline4", "bspline6", "bspline_j", "dd4", "ex_cubic"])
def test_derivatives_of_symmetric_symbols_satisfy_the_conditions_on_a(key):
    """The checker's derivatives a^(k)(1) (kinds/symbol.py) of the transcription's symmetric
    binary symbols a(z) = a(1/z), a(1) = 2: the odd derivatives of a(e^s) vanish, so a'(1) = 0,
    a''(1) = -a'''(1)/3 and a'''(1) = -(10 a''''(1) + a^(5)(1))/20 (the conditions of Theorem 2)."""
    from subdivcheck.kinds.symbol import derivatives
    from subdivcheck.transcription import load

    scheme = load(ROOT / "checks" / "papers" / "sun_qi2023.toml").schemes[key]
    d = derivatives(scheme, sympy.Integer(1), 6)
    assert d[0] == 2 and d[1] == 0
    assert sympy.expand(d[2] + d[3] / 3) == 0
    assert sympy.expand(d[3] + (10 * d[4] + d[5]) / 20) == 0


def _derive(out: Path, transcription: Path) -> subprocess.CompletedProcess:
    env = {**os.environ, "DOT_SAGE": str(ROOT / ".sage")}
    return subprocess.run([sys.executable, str(ROOT / "sage" / "sagerun.py"), str(ROOT / "sage" / "sun_qi2023.sage"),
                           str(out), str(transcription)], capture_output=True, text=True, env=env)


@pytest.mark.sage
def test_published_values_never_reach_the_prover(tmp_path):
    source = (ROOT / "checks" / "papers" / "sun_qi2023.toml").read_text()
    altered = (source.replace('"-j/8"', '"-j/9"').replace("published = { degree = 3", "published = { degree = 9")
               .replace('"A2 = -A3/3"', '"A2 = -A3/4"').replace('lhs = "abs2"', 'lhs = "plain"'))
    assert altered != source
    # only the claims whose entries the alteration changes are derived (the definitions stay as they
    # are; the others are `make reproduce`'s business)
    head, *blocks = altered.split("\n[[claims]]\n")
    kept = [b for b, o in zip(blocks, source.split("\n[[claims]]\n")[1:]) if b != o]
    assert altered.split("\n[[claims]]\n")[0] == source.split("\n[[claims]]\n")[0] and len(kept) >= 4
    (tmp_path / "sun_qi2023.toml").write_text(head + "".join("\n[[claims]]\n" + b for b in kept))
    result = _derive(tmp_path / "proofs", tmp_path / "sun_qi2023.toml")
    assert result.returncode == 0, result.stderr
    comparison = filecmp.dircmp(ROOT / "proofs" / "sun_qi2023", tmp_path / "proofs" / "sun_qi2023")
    assert len(comparison.common_files) == len(kept) and not comparison.right_only
    for name in comparison.common_files:
        assert filecmp.cmp(ROOT / "proofs" / "sun_qi2023" / name, tmp_path / "proofs" / "sun_qi2023" / name,
                           shallow=False), name


@pytest.mark.sage
def test_prover_pseudo_spline_textbook():
    sys.path.insert(0, str(ROOT / "sage"))
    from subdivlib import pseudo_spline

    L = pseudo_spline.laurent_ring([])
    z = L.gen()
    for m in range(1, 5):
        assert 2 * pseudo_spline.type2_mask(L, m, 0) == 2 * z ** (-m) * ((1 + z) / 2) ** (2 * m)
    assert 16 * 2 * pseudo_spline.type2_mask(L, 2, 1) == -z ** -3 + 9 * z ** -1 + 16 + 9 * z - z ** 3


def test_ideals_are_checked_not_completed():
    """The checker's Groebner bases of printed systems come from inter-reduction and Buchberger's
    criterion only: an ideal whose inter-reduced generators are no Groebner basis is reported, not
    completed; radical membership outside ideals of the shape x - f(smaller variables) is reported too."""
    from subdivcheck.exact import CertificateError
    from subdivcheck.kinds import proof

    a1, a2, m2 = proof.G["alpha1"], proof.G["alpha2"], proof.G["M2"]
    assert proof.basis([2 * a1 - 4 * m2, a2 + a1]) == sorted([a1 - 2 * m2, a2 + 2 * m2], key=str)
    assert proof.contains(proof.basis([a1 - m2]), a1**2 - m2**2) and not proof.contains(proof.basis([a1 - m2]), a1)
    with pytest.raises(CertificateError, match="Buchberger's criterion fails"):
        proof.basis([a1**2 - a2, a1 * a2 - 1])
    with pytest.raises(CertificateError, match="radical membership is not decided"):
        proof.in_radical([a1**2], a1)


def _as_sparse(p: sympy.Expr) -> dict:
    from subdivcheck.kinds import proof

    poly = sympy.Poly(p, *proof.GENS)
    return {"vars": proof.VARIABLES, "terms": [[list(m), str(c)] for m, c in poly.terms()]}


@pytest.mark.parametrize("equations, check", [
    ("alpha1*alpha2 - 1, alpha1*M2 - 1", "two leading monomials share a variable (the product criterion does not apply)"),
    ("2*alpha1", "an element is not monic"),
    ("alpha1 - M2, M2", "not reduced"),
])
def test_a_certified_basis_needs_the_product_criterion_and_to_be_reduced(equations, check):
    """A basis listed with valid cofactors (here the equations themselves, identity cofactors) is
    still rejected unless it is the reduced Groebner basis: leading monomials pairwise coprime (so
    Buchberger's product criterion applies), every element monic, no term divisible by another's
    leading monomial."""
    from subdivcheck.exact import CertificateError
    from subdivcheck.kinds import proof

    polys = [sympy.sympify(e, locals={str(g): g for g in proof.GENS}) for e in equations.split(", ")]
    identity = [[_as_sparse(sympy.Integer(int(i == j)))["terms"] for j in range(len(polys))] for i in range(len(polys))]
    with pytest.raises(CertificateError, match=re.escape(check)):
        proof.certified_basis(polys, [_as_sparse(p) for p in polys],
                              {"from_system": identity, "to_basis": identity}, len(polys) - 1)


def test_a_generating_function_off_by_a_constant_names_the_factor(sq):
    """Table 3, row 2 prints the denominator 128 where the caption's prefactor 2 z^-3 needs
    2^6 = 64 (transcriber's note): the exact S is twice the printed one, S(1) = 2 against 1."""
    assert sq.check("sun_qi2023:table3.row2", "sun_qi2023:table2.row1") == 0
    v = sq.verdicts()
    assert v["sun_qi2023:table3.row2"]["verdict"] == "erratum" and v["sun_qi2023:table3.row2"]["factor"] == 2
    assert "factor" not in v["sun_qi2023:table2.row1"]  # confirmed: no factor


def test_the_printed_denominator_and_its_fix_come_from_the_transcription(sq):
    """Rows 2 and 3 of Table 3 print the denominator 128. The expectation is read from the
    transcription itself: the printed LaTeX ends in ``}{128}``, and the exact S has S(1) = 2
    (the statement) where the printed one has S(1) = p, so the true denominator is 128 p / 2."""
    import tomllib
    from subdivcheck.expr import parse, to_sympy
    from subdivcheck.report_findings import correction
    claims = {c["id"]: c for c in tomllib.loads((ROOT / "checks" / "papers" / "sun_qi2023.toml").read_text())["claims"]}
    ids = ["sun_qi2023:table3.row2", "sun_qi2023:table3.row3"]
    assert sq.check(*ids) == 0
    v = sq.verdicts()
    for cid in ids:
        printed = int(re.search(r"\}\{(\d+)\}, \\alpha", claims[cid]["printed"]).group(1))
        names = {"z", "alpha1", "alpha2", "alpha3"}
        at_one = to_sympy(parse(claims[cid]["published"]["S"], names)).subs(sympy.Symbol("z"), 1)
        true = sympy.Integer(printed) * sympy.expand(at_one) / 2
        assert v[cid]["printed_constant"][1] == printed
        assert correction(v[cid], None).startswith(rf"denominator ${printed} \to {true}$")


def test_a_family_rows_reproduction_note_names_its_free_parameter(sq):
    """Table 1, row 2 (general j) leaves alpha_2 free ("alpha_2 为任意值"); its reproduction note
    names it and points to the row's continuity claim, where a row without one says so."""
    assert sq.check(P + "table1.row2.reproduction", P + "table1.row1.reproduction") == 0
    v = sq.verdicts()
    note = v[P + "table1.row2.reproduction"]["note"]
    assert "free parameters (alpha2)" in note and "decided by the row's continuity claim" in note
    assert "(no free parameter)" in v[P + "table1.row1.reproduction"]["note"]
