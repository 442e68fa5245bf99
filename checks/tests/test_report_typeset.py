"""The report's typesetting of exact values and printed text, and its drawing helpers (no TeX
needed): what the tables and figures show is the exact value, or the text literally."""
from __future__ import annotations

import math
import re
from fractions import Fraction

import pytest

from subdivcheck import figures as F
from subdivcheck import report_certs as C
from subdivcheck import report_tables as R
from subdivcheck import report_tex as T
from subdivcheck import report_values as V


@pytest.mark.parametrize("printed, expected", [
    (r"当 -\frac{1}{2} < \theta < \frac{1}{2} 时", r"当 $-\frac{1}{2}<\theta <\frac{1}{2}$ 时"),
    (r"\overline{M} = [a_0 a_1 0]", r"$\overline{M}=[a_0\ a_1\ 0]$"),
    (r"宽度 w=7, 重数 a=2", r"宽度 $w=7$, 重数 $a=2$"),
])
def test_printed_latex_is_typeset(printed: str, expected: str) -> None:
    assert T.printed(printed).replace(r"\allowbreak ", "") == expected


@pytest.mark.parametrize("bad", [r"x^2^3", r"{x", r"\left( x", r"\bad{1}", r"\frac{1}", "x^",
                                 r"a & b", "100%", r"\\", "$x$"])
def test_printed_latex_that_could_break_the_build_is_shown_literally(bad: str) -> None:
    assert T.checked_math(bad) is None
    assert T.printed(bad).startswith(r"\texttt{")


@pytest.mark.parametrize("value, tex", [
    ("(-1/2, 1/2)", r"(-\frac{1}{2}, \frac{1}{2})"),
    ("((-601 + sqrt(189841))/4374, 13/243)", r"(\frac{-601 + \sqrt{189841}}{4374}, \frac{13}{243})"),
    ("[-1, oo) U (2, 3]", r"[-1, \infty) \cup (2, 3]"),
    ("M2 = -(10*A4 + A5)/240", r"M_{2} = -\frac{10 A_{4} + A_{5}}{240}"),
    ("-(z + 1)**4/(16*z**5)", r"-\frac{\left(z + 1\right)^{4}}{16 z^{5}}"),
    ("{}", r"\emptyset"),
])
def test_values_are_typeset_as_mathematics(value: str, tex: str) -> None:
    assert T.grammar_tex(value) == tex


def test_a_sentence_is_not_an_expression() -> None:
    assert T.grammar_tex("does not follow") is None


def test_algebraic_numbers_as_fractions_radicals_or_roots() -> None:
    f = Fraction
    assert T.algebraic([f(1, 2), f(1)], f(-1, 2), f(-1, 2)) == r"-\frac{1}{2}"
    # x^2 - x/2 - 1/4: (1 + sqrt 5)/4 is in [0, 1], (1 - sqrt 5)/4 in [-1, 0]
    assert T.algebraic([f(-1, 4), f(-1, 2), f(1)], f(0), f(1)) == r"\frac{1 + \sqrt{5}}{4}"
    assert T.algebraic([f(-1, 4), f(-1, 2), f(1)], f(-1), f(0)) == r"\frac{1 - \sqrt{5}}{4}"
    root = T.algebraic([f(-5, 262144), f(64, 262144), f(768, 262144), f(-16384, 262144), f(1)],
                       f(0), f(1, 10), "0.0123456789")
    words, decimal, poly = re.fullmatch(r"(\\text\{the real root\}\\approx) ([0-9.]+)"
                                        r"\\text\{ of \}\\allowbreak (.*)", root).groups()
    assert poly == "262144x^{4} - 16384x^{3} + 768x^{2} + 64x - 5"
    p = lambda x: 262144 * x**4 - 16384 * x**3 + 768 * x**2 + 64 * x - 5  # noqa: E731
    d = Fraction(decimal)  # 7 significant digits: the root is within one unit of the last
    unit = Fraction(1, 10 ** (len(decimal.split(".")[1])))
    assert p(d - unit) < 0 < p(d + unit)


def test_decimals_are_rounded_inwards() -> None:
    assert C.decimal(0.192729249, up=False) == "0.1927"
    assert C.decimal(0.192729249, up=True) == "0.1928"
    assert C.decimal(-0.0592388, up=True) == "-0.05923"


def test_a_simplified_curve_keeps_its_ends_corners_and_gaps() -> None:
    pts = [(x / 100, abs(x / 100)) for x in range(-100, 101)] + [(1.5, math.nan), (2.0, 1.0),
                                                               (3.0, 1.0)]
    out = F.simplify(pts, 3.0, 1.0)
    assert out[0] == (-1.0, 1.0) and (0.0, 0.0) in out and (1.0, 1.0) in out
    assert any(y != y for _, y in out) and out[-1] == (3.0, 1.0)
    assert len(out) < 10


def test_claims_are_placed_in_the_papers_sections_in_order() -> None:
    sections = [R.Section("2.2", "Even arity", "", ["sec2.2", "sec2.2.four_point", "thm3"]),
                R.Section("3", "Construction", "", ["sec3", "thm7"])]
    claims = [{"id": f"p:{place}", "kind": kind} for place, kind in (
        ("thm3.2", "criterion"), ("sec2.2.four_point.width", "width"),
        ("sec2.2.four_point.mask", "mask"), ("thm31", "mask"), ("thm7.1", "continuity"),
        ("sec2.2.dyn_c0", "continuity"), ("thm3.10", "criterion"))]
    others = R.assign(sections, claims)
    assert [c["id"] for c in others] == ["p:thm31"]
    assert [c["id"] for c in sections[0].claims] == [
        "p:sec2.2.dyn_c0", "p:sec2.2.four_point.mask", "p:sec2.2.four_point.width", "p:thm3.2",
        "p:thm3.10"]


def test_checker_lists_are_labelled_by_kind() -> None:
    claim = {"kind": "factorization", "published_tex": r"[3,\allowbreak \frac{1}{8},\allowbreak z^{4}]",
             "published": "[3, 1/8, z**4]", "published_value": [
                 3, {"rational": "1/8"}, {"polynomial": {"var": "z", "coeffs": ["0", "0", "0", "0", "1"]}}]}
    shown = V.shown(claim, "published", None)
    assert "k = 3" in shown and r"d_{3}(z) = z^{4}" in shown


def test_a_published_list_comes_from_the_structured_value_not_from_its_latex() -> None:
    """The LaTeX is never split at its separators: without ``published_value`` a list in
    ``published_tex`` is shown whole, with it the items are the value's."""
    claim = {"kind": "factorization", "published_tex": r"[3,\allowbreak \frac{1}{8},\allowbreak z^{4}]",
             "published": "[3, 1/8, z**4]"}
    assert "k = " not in V.shown(claim, "published", None)
    claim["published_value"] = [5, {"rational": "1/32"}, {"expr": "w", "tex": "w"}]
    assert V.shown(claim, "published", None).replace(r"\allowbreak ", "") \
        == r"$k = 5,\ a^{-k} = \frac{1}{32},\ d_{5}(z) = w$"


def test_truth_ends_are_read_from_poly_and_interval_not_from_exact() -> None:
    from subdivcheck import report_exact as E
    end = {"exact": "not read", "decimal": "0.19", "closed": False, "poly": [-1, 4, 0, 32],
           "interval": ["0", "1/2"]}
    tex = E.truth_end(end, "theta").tex
    assert r"32\theta^{3} + 4\theta - 1" in tex and "0.1927292" in tex
    assert E.truth_end({**end, "poly": [-1, 3], "interval": ["1/3", "1/3"]}, "t").tex == r"\frac{1}{3}"


def test_published_expressions_are_read_by_the_grammar_parser() -> None:
    """``report_tex`` has no parser of its own: what ``subdivcheck.expr`` refuses is not typeset."""
    assert T.grammar_tex("a(z) = sum a_n z^n") is None  # not the grammar
    assert T.grammar_tex("Eq(alpha1, -1/2)") is None  # sympy's form: the structured value is used
    assert T.grammar_tex("alpha1 + 4*alpha2 = -A2/4") == r"\alpha_{1} + 4 \alpha_{2} = -\frac{A_{2}}{4}"


def test_a_printed_root_is_typeset_from_its_polynomial_when_the_interval_isolates_it() -> None:
    assert T.grammar_tex("(0, root(x^2 - 2, 0, 2))") == r"(0, \sqrt{2})"
    assert "the root of" in T.grammar_tex("root(x^2 - 1, -2, 2)")  # no sign change: as printed


def test_remark1_pair_in_words() -> None:
    claim = {"id": "p:remark1.s", "kind": "romani", "published": "[z**2, True]",
             "published_tex": None}
    assert V.shown(claim, "published", None) == r"Romani's $d_k$ lacks $z^{2}$ in each factor; in error"


def test_notes_print_sets_and_equations_readably() -> None:
    import sympy

    from subdivcheck.outcome import prose
    x = sympy.Symbol("x")
    assert prose(sympy.Interval.open(-sympy.Rational(1, 2), 1)) == "(-1/2, 1)"
    assert prose(sympy.EmptySet) == "the empty set"
    assert prose(sympy.Union(sympy.Interval(0, 1), sympy.Interval.Lopen(2, 3))) == "[0, 1] U (2, 3]"
    assert prose([sympy.Eq(x - 2, 0)]) == "[x - 2 = 0]"
    root = prose(sympy.CRootOf(x**3 - 2, 0))  # 2^(1/3) = 1.259921049...
    assert root.startswith("(root of x**3 - 2 near 1.2599210")


def test_lemma_degrees_in_words() -> None:
    claim = {"id": "p:lemma1", "kind": "lemma", "derived": [3, 1], "derived_tex": None}
    assert V.shown(claim, "derived", None) == "degree 3 by the lemma's test, 1 by direct refinement"


def test_a_printed_text_with_words_typesets_each_formula_clause() -> None:
    tex = T.printed(r"\alpha_1 = \frac{1}{12}(3a - 1), plus the conditions of case 2; \alpha_2 = 0")
    assert r"\frac" not in tex.split("$")[0] and tex.count("$") == 4  # two formulas as math
    assert ", plus the conditions of case 2; " in tex


def test_checker_prose_in_words_and_formulas() -> None:
    assert T.text("1 instance(s), 2 eigenvalue(s)") == "1 instance, 2 eigenvalues"
    assert T.text("root of 32*theta**3 - 1") == r"root of \(32 \theta^{3} - 1\)"
    assert T.text("rho(Dbar_k) < 1") == r"\(\rho\)(\(\bar D_k\)) \textless{} 1"
    assert T.text("a^-k") == r"\(a^{-k}\)"


def test_scheme_words_leave_claim_ids_alone() -> None:
    assert T.scheme_words("four_point (huang2006:sec4.six_point)") == \
        "the four-point scheme (huang2006:sec4.six_point)"


def test_checker_algebraic_numbers_in_prose_are_typeset_as_roots() -> None:
    tex = T.text("on (0, 0.19272925 (root of 32*theta**3 + 4*theta - 1)) U (2, oo)")
    assert tex == (r"on (0, \(\text{the real root }\approx 0.19272925\text{ of }\allowbreak "
                   r"32\theta^{3} + 4\theta - 1\)) \(\cup\) (2, \(\infty\))")
    assert "root of" not in T.text("(root of alpha3**2 - 2 near 1.4142136...)")
    tex = T.text("the end (minimal polynomial x**2 - 2, in [1, 2]) is a root")
    assert "minimal polynomial" not in tex and r"\sqrt{2}" in tex  # a quadratic's closed form


def test_remark1_not_in_error_names_the_window() -> None:
    claim = {"id": "p:remark1", "kind": "romani", "derived_tex": None,
             "derived": [{"polynomial": {"var": "z", "coeffs": ["0", "0", "1"]}}, False]}
    assert V.shown(claim, "derived", None).endswith("not in error on the invariant window of his $d_k$")


def test_region_hook_is_called_only_for_claims_with_a_region(monkeypatch: pytest.MonkeyPatch) -> None:
    seen: list[str] = []
    monkeypatch.setattr(F, "region_figures", lambda c, cert: seen.append(c["id"]) or [])
    data = {"papers": [], "claims": [{"id": "p:a", "paper": "p"},
                                     {"id": "p:b", "paper": "p", "region": {"parameters": []}}]}
    assert F.make(data, {}) == ([], []) and seen == ["p:b"]


def test_window_orders_in_words() -> None:
    claim = {"id": "p:w", "kind": "windows", "published": "[[6, 5], True]",
             "published_tex": r"[[6,\allowbreak 5],\allowbreak \text{True}]",
             "published_value": [[6, 5], True]}
    shown = V.shown(claim, "published", None).replace(r"\allowbreak ", "")
    assert shown == r"$\text{orders } 6, 5:\ \text{invariant}$"


def test_formulas_of_the_prose_are_read_by_the_grammar_parser() -> None:
    assert T.text("equivalence with (1-z)^4 | S - 2 for i >= 3") == \
        r"equivalence with \((1 - z)^{4} \mid S - 2\) for \(i \ge 3\)"
    assert T.text("[A0 - 2 = 0, 3*A2 + A3 = 0]") == r"[\(A_{0} - 2 = 0\), \(3 A_{2} + A_{3} = 0\)]"
    assert T.text("of order N-k-1 here") == r"of order \(N - k - 1\) here"
    for glued in ("the level-1 difference", "see sec2.2.dyn_c1"):
        assert r"\(" not in T.text(glued)
    assert T.text("x = 0.5") == r"\(x\) = 0.5"  # a decimal point is not the end of a formula


def test_a_one_letter_variable_of_the_prose_is_set_in_math() -> None:
    assert T.text("(every k, every mask)") == r"(every \(k\), every mask)"
    assert T.text("e.g. the B-spline, i.e. a type I") == "e.g. the B-spline, i.e. a type I"


def test_a_label_of_stars_is_not_a_power() -> None:
    assert T.text("condition (**) on m") == r"condition (**) on \(m\)"


def test_a_sum_in_prose_is_a_summation_sign() -> None:
    assert T.text("as sum_{k=2}^i k, (sum_j a)") == r"as \(\sum_{k=2}^{i}\) \(k\), (\(\sum_{j}\) a)"


def test_the_checkers_prose_sets_its_formulas_in_math() -> None:
    """Scripts in brackets and braces, orders and derivatives, indexed capitals, functions and
    sums of the checker's notes come out as mathematics, never as raw ASCII."""
    assert T.text("a m_i^(k) = m_(i-a+1)^(k+1)") == r"a \(m_{i}^{(k)}\) = \(m_{i-a+1}^{(k+1)}\)"
    assert T.text("a^(5)(1) and z^(a-1)") == r"\(a^{(5)}\)(1) and \(z^{a - 1}\)"
    assert T.text("-6 A0 M2") == r"\(-6\) \(A_{0}\) \(M_{2}\)"  # a minus sign, not a hyphen
    assert T.text("N = ceil(w/(a-1))") == r"\(N\) = \(\lceil w/(a-1)\rceil\)"
    assert T.text("(-3 + sqrt(21))/128") == r"\(\frac{-3 + \sqrt{21}}{128}\)"
    assert T.text("(z^(a-1))^(k+1)") == r"\((z^{a - 1})^{k + 1}\)"
    assert T.text("x (and (z - 1))") == r"\(x\) (and \((z - 1)\))"
    assert T.text("prod_(i<=k) x") == r"\(\prod_{i\le k}\) \(x\)"
    assert T.text("Hoelder exponent -log_2 JSR") == r"Hölder exponent \(-\)\(\log_{2}\) JSR"  # a minus
    assert T.text("see sec2.2.dyn_c1") == r"see sec2.2.dyn\_c1"  # identifiers stay text


def test_a_transcribed_greek_name_with_an_index_is_typeset_as_greek() -> None:
    tex = T.printed("再生数为 3 时的扰动参数取值和生成函数; alpha2, alpha3 为任意值")
    assert "mathrm" not in tex and r"\alpha_{2}" in tex and r"\alpha_{3}" in tex


def test_an_undecided_gap_is_rounded_outwards_so_its_ends_stay_ordered() -> None:
    from subdivcheck import report_exact as E
    root = E.End(r"\text{the real root}\approx -1.985667", -1.985667331, False)
    rational = E.End(r"-\frac{1040867}{524288}", -1040867 / 524288, False)  # -1.985296...
    gap = E.compact_tex([E.Span(root, rational)], outward=True)
    assert gap.endswith(", -1.985)")  # not -1.986, which would lie left of the root
    assert E.compact_tex([E.Span(E.End(rational.tex, rational.value, True), None)]) == \
        r"[-1.985, \infty)"  # a certified piece: rounded inwards, meeting the gap


def test_a_claim_named_in_a_note_links_to_its_row() -> None:
    known = {"p:sec1.sums", "q:thm1"}
    tex = R.linked("See p:sec1.sums and claim thm2 and q:thm1.", "p", known)
    assert rf"\hyperlink{{{R.anchor('p:sec1.sums')}}}" in tex and "p:sec1" not in tex
    assert rf"\hyperlink{{{R.anchor('q:thm1')}}}" in tex  # another paper's: named in full
    assert "claim thm2" in tex  # no such claim: left as text


def test_derivative_panels_are_divided_differences_at_a_coarser_step() -> None:
    level, first = 10, -3 * 2**10
    values = [((first + i) / 2**level) ** 3 for i in range(6 * 2**10 + 1)]  # x^3 on [-3, 3]
    pts = F.derivative_points(level, first, values, 2, 2)
    assert len(pts) <= 3 * F.DRAWN_POINTS
    assert all(abs(y - 6 * x) < 1e-6 for x, y in pts)  # (x^3)'' = 6x at each stencil's middle


def test_many_certificates_are_named_by_their_folder() -> None:
    few = F.cert_names(["proofs/p/a.json", "proofs/p/b.json"])
    assert "a.json" in few.replace(r"\allowbreak{}", "")
    many = F.cert_names([f"proofs/p/c{i}.json" for i in range(40)]).replace(r"\allowbreak{}", "")
    assert "40 certificate files" in many and "proofs/p/" in many and "c7.json" not in many


def test_a_derivative_of_the_symbol_is_labelled_with_its_order() -> None:
    claim = {"id": "p:s3", "kind": "proof", "published": "A3", "derived": {"expr": "A3", "tex": "A_{3}"}}
    cert = {"case": "moments", "degree": "3"}
    assert V.shown(claim, "derived", cert) == r"$S^{(3)}(1) = A_{3}$"


def test_a_level_too_narrow_for_the_shared_axis_is_enlarged_below() -> None:
    """C^0 printed on [-1, 1], C^3 on [0.01, 0.011]: a thousandth of the axis, drawn again on its
    own axis around [0.01, 0.011]; C^0 (the whole axis) is not."""
    wide = [F.Lane("published", "Theorem 1", [(-1.0, 1.0)], "p:thm1.1")]
    thin = [F.Lane("published", "Theorem 1, item 4", [(0.01, 0.011)], "p:thm1.4")]
    rows = {0: wide, 3: thin}
    assert F.narrow_levels(rows, []) == [3]
    fig = F.overview_figure("p", "four_point", rows, "theta", [], [])
    assert fig.picture.count(r"\begin{axis}") == 2 and "$C^{3}$ enlarged" in fig.picture
    assert r"$C^{3}$ enlarged to $\theta \in [" in fig.caption
    assert F.narrow_levels({0: wide}, []) == []


def test_a_date_in_prose_is_not_a_formula() -> None:
    """A venue's dates stay text (not 2023 - 1 - 9 in math); a difference of numbers is math."""
    assert T.text("received 2023-01-09, published 2023-02-13") == "received 2023-01-09, published 2023-02-13"
    assert r"\(" in T.text("the degree N-k-1 here")


def test_the_residues_of_refinement_rules_are_set_as_their_left_hand_sides() -> None:
    """Huang's Section 2.3 prints P_{3i}, P_{3i+1}, P_{3i+1}: residues [0, 1, 1], not a code."""
    claim = {"kind": "rules", "published_value": [0, 1, 1], "derived": [0, 1, 2]}
    assert V.shown(claim, "published", None) == r"$\text{left-hand sides }P_{3i},\allowbreak \ P_{3i+1},\allowbreak \ P_{3i+1}$"
    assert "P_{3i+2}" in V.shown(claim, "derived", None)


def test_a_provers_reason_sets_its_norms_and_signs_in_math() -> None:
    """The reason an end is left undecided is the prover's ASCII ("max_e ||T_e(b)||_1 = 3/2",
    "<= 1", "+-1", "R^n"); the prose typesetter (and so the exact-sets table) sets each in math,
    never as code, and counts
    in the singular where there is one."""
    from subdivcheck import report_exact as E

    tex = T.text("the vertices do not span R^n; fixed norms: max_e ||T_e(b)||_1 = 3/2, and no "
                 "quadratic norm has every ||T_e(b)||_Q <= 1 (the eigenvalues +-1)")
    assert r"\(\mathbf{R}^{n}\)" in tex and r"\(\max_{e} \|T_e(b)\|_{1} = \frac{3}{2}\)" in tex
    assert r"\(\|T_e(b)\|_{Q} \le 1\)" in tex and r"\(\pm 1\)" in tex
    assert not re.search(r"max\\_|\\textbar|\+-|  ", tex), tex
    assert E.count([1], "vertex") == "1 vertex" and E.count([1, 2], "vertex") == "2 vertices"
    assert E.count([1, 2], "cell") == "2 cells"


def test_a_box_a_product_and_a_binomial_of_the_prose_are_set_as_math() -> None:
    """The checker's ASCII "[a, b] x [c, d]", "2 x (...)" and "binom(m+1, k)" reach the page as
    a product sign and a binomial coefficient, not as the letter x or a function name."""
    assert r"10.875] \(\times\) [" in T.text("within the box [-9.25, 10.875] x [-3.75, 3.25]")
    assert r"\(\times\) (the" in T.text("S = 2 x (the type-II mask)")
    tex = T.text("equals sum_(k=0)^1 binom(m+1, k) S^k exactly")
    assert r"\binom{m+1}{k}" in tex and "binom(" not in tex
    assert r"\(x\)" in T.text("the variable x in [0, 1]")  # a lone x is still a variable


def test_a_quadratic_root_in_prose_is_its_closed_form() -> None:
    """A root of a quadratic in the checker's prose is written with its square root, as the
    tables write it (Theorem 7.1's lower end), the root a decimal names, never its twin."""
    tex = T.text("C^0 certified on (-0.03778979 (root of 531441*mu**2 + 146043*mu + 4760), 13/243)")
    assert r"\frac{-601 + \sqrt{189841}}{4374}" in tex and "the real root" not in tex
    assert r"\frac{-601 - \sqrt{189841}}{4374}" in T.text("at -0.23701588 (root of 531441*mu**2 + 146043*mu + 4760)")
    assert "the real root" in T.text("at 0.19272925 (root of 32*theta**3 + 4*theta - 1)")  # a cubic: words


def test_captions_name_a_scheme_in_words_where_it_has_them() -> None:
    """Figure captions say "the four-point ternary scheme", not the identifier four_point_ternary;
    a scheme without such words keeps its identifier in typewriter type (never read as a script)."""
    assert F.scheme_name("four_point_ternary") == "the four-point ternary scheme"
    assert F.scheme_name("pseudo_spline_2_1").startswith(r"\texttt{pseudo\_")
