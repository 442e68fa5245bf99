"""The structured form of exact values in verdict entries (checks/FORMAT.md, "Structured values"),
and the report's reading of it: each form is typeset from its structure, a malformed one is
refused naming the entry."""
from __future__ import annotations

import json
from fractions import Fraction

import sympy

from subdivcheck import report, report_values as V
from subdivcheck.values import structured


def test_sets_polynomials_and_expressions_are_structured() -> None:
    t = sympy.Symbol("theta")
    root = sympy.CRootOf(32 * t**3 + 4 * t - 1, 0)
    value = structured(sympy.Union(sympy.Interval.open(-sympy.oo, 0),
                                   sympy.Interval.Lopen(root, sympy.Rational(1, 4))), "theta")
    (a, b), = [tuple(i.values()) for i in value["set"][1:]]
    lo = value["set"][1]["lo"]
    assert value["set"][0]["lo"] == {"exact": "-oo", "decimal": "-inf", "closed": False}
    assert lo["exact"].startswith("the root of 32*theta^3 + 4*theta - 1 in [") and not lo["closed"]
    assert lo["decimal"] == "0.1927292493"  # bisection of 32t^3 + 4t - 1 on [0, 1]
    assert lo["poly"] == [-1, 4, 0, 32]  # the integer minimal polynomial, ascending
    a, b = (Fraction(v) for v in lo["interval"])
    assert a <= Fraction(1927, 10000) <= b and 32 * a**3 + 4 * a - 1 <= 0 <= 32 * b**3 + 4 * b - 1
    assert value["set"][1]["hi"] == {"exact": "1/4", "decimal": "0.25", "closed": True,
                                     "poly": [-1, 4], "interval": ["1/4", "1/4"]}
    x = sympy.Symbol("x")
    assert structured([x**2 - sympy.Rational(1, 2), 3, sympy.true]) == [
        {"polynomial": {"var": "x", "coeffs": ["-1/2", "0", "1"]}}, 3, True]
    assert structured(sympy.Eq(x, sympy.Rational(2, 3))) == {
        "equation": [{"polynomial": {"var": "x", "coeffs": ["0", "1"]}}, {"rational": "2/3"}]}
    assert structured(sympy.sqrt(x) + 1) == {"expr": "sqrt(x) + 1", "tex": r"\sqrt{x} + 1"}
    json.dumps(value)  # plain JSON


def test_the_report_typesets_each_form_from_its_structure() -> None:
    assert V.structured_tex({"rational": "-3/8"}) == r"-\frac{3}{8}"
    assert V.structured_tex({"polynomial": {"var": "alpha2", "coeffs": ["5/243", "-1"]}}) \
        == r"-\alpha_{2} + \frac{5}{243}"
    assert V.structured_tex({"set": [{"lo": {"exact": "0", "decimal": "0", "closed": False,
                                             "poly": [0, 1], "interval": ["0", "0"]},
                                      "hi": {"exact": "1/4", "decimal": "0.25", "closed": True,
                                             "poly": [-1, 4], "interval": ["1/4", "1/4"]}}]},
                            "theta") == r"(0, \frac{1}{4}]"
    assert V.structured_tex({"equation": [{"expr": "A1", "tex": "A_{1}"}, 0]}) == "A_{1} = 0"
    claim = {"kind": "criterion_endpoint", "derived": [
        {"polynomial": {"var": "x", "coeffs": ["-1", "4", "0", "32"]}}, 1]}
    assert V.shown(claim, "derived", None) == r"$32 x^{3} + 4 x - 1 = 0:\ \text{1 positive real root}$"
    assert Fraction(V.structured_tex(7)) == 7


def test_a_malformed_structured_value_is_refused_naming_the_entry(tmp_path) -> None:
    entry = {"id": "p:c", "paper": "p", "location": "here", "statement": "s", "kind": "mask",
             "verdict": "confirmed", "derived": {"rational": 3}}
    data = {"format": report.FORMAT, "papers": [{"id": "p", "title_en": "T", "title_zh": "T",
                                                 "authors": "A", "venue": "V"}],
            "claims": [entry]}
    path = tmp_path / "verdicts.json"
    path.write_text(json.dumps(data))
    try:
        report.load(path)
    except report.ReportError as e:
        assert "claims[0].derived" in str(e) and "structured value" in str(e)
    else:
        raise AssertionError("a rational given as a number was accepted")
