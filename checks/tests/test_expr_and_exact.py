"""The checker's grammar and its exact comparison of closed forms with algebraic numbers."""
from __future__ import annotations

import flint
import pytest
import sympy

from subdivcheck.algebra import taylor, zero_order
from subdivcheck.exact import Algebraic, CertificateError, algebraic, equal, schur_stable, sturm_count
from subdivcheck.expr import ParseError, parse, to_sympy
from subdivcheck.kinds.spectrum import X, roots_of
from subdivcheck.local import at_parameter, in_parameter, verify_charpoly
from subdivcheck.outcome import equals_algebraic

THETA = sympy.Symbol("theta")


@pytest.mark.parametrize("text, value", [
    ("1/2 + theta", sympy.Rational(1, 2) + THETA),
    ("-theta^2", -THETA**2),
    ("2^-1", sympy.Rational(1, 2)),
    ("(1 - sqrt(1 - 16*theta))/4", (1 - sympy.sqrt(1 - 16 * THETA)) / 4),
    ("1/2^3", sympy.Rational(1, 8)),
])
def test_grammar(text, value):
    assert sympy.simplify(to_sympy(parse(text, {"theta"})) - value) == 0


@pytest.mark.parametrize("text", ["__import__('os')", "theta theta", "1 +", "sqrt(2, 3)", "2^theta", "1/(1-1)", "x"])
def test_grammar_rejects(text):
    with pytest.raises((ParseError, ZeroDivisionError)):
        to_sympy(parse(text, {"theta"}))


SQRT2 = {"poly": ["-2", "0", "1"], "interval": ["1", "3/2"]}


def test_closed_form_equals_algebraic_exactly():
    number = algebraic(SQRT2)
    assert equals_algebraic(parse("sqrt(2)", set()), number)
    assert equals_algebraic(parse("2/sqrt(2)", set()), number)
    assert not equals_algebraic(parse("-sqrt(2)", set()), number)  # same polynomial, other root
    assert not equals_algebraic(parse("14142136/10000000", set()), number)  # a decimal is not sqrt(2)
    assert not equals_algebraic(parse("sqrt(3)", set()), number)
    assert equals_algebraic(parse("root(x^2 - 2, 1, 2)", set()), number)


@pytest.mark.parametrize("data", [
    {"poly": ["-2", "0", "1"], "interval": ["2", "3"]},  # no root inside
    {"poly": ["-2", "0", "1"], "interval": ["-2", "2"]},  # two roots inside
    {"poly": ["-4", "0", "1"], "interval": ["1", "3"]},  # reducible
    {"poly": ["-4", "0", "2"], "interval": ["1", "3"]},  # not monic
])
def test_bad_algebraic_numbers_are_rejected(data):
    with pytest.raises(CertificateError):
        algebraic(data)


@pytest.mark.parametrize("approx,valid", [
    ("1.41421356237310", True), ("1.414", True), ("1.4142135623731", True), ("2", True),  # to the last digit
    ("1.41421356237307", False), ("1.412", False), ("1.6", False), ("x", False),
])
def test_the_decimal_of_an_algebraic_number_is_checked(approx, valid):
    """sqrt(2) = 1.41421356237309504...: a decimal must be it to within one unit of its last digit."""
    if valid:
        algebraic({**SQRT2, "approx": approx})
    else:
        with pytest.raises(CertificateError, match="decimal"):
            algebraic({**SQRT2, "approx": approx})


def test_schur_cohn_against_known_roots():
    q = flint.fmpq
    assert schur_stable([q(1, 4), q(0), q(1)]) is True  # roots +-i/2
    assert schur_stable([q(-1), q(0), q(1)]) is False  # roots +-1 on the circle
    assert schur_stable([q(1, 2), q(-3, 2), q(1)]) is False  # roots 1/2 and 1
    assert sturm_count(flint.fmpq_poly([-2, 0, 1]), q(0), q(2)) == 1


def test_algebraic_equality_needs_a_common_root_not_overlapping_intervals():
    """x^2 - 2: [0, 3/2] isolates sqrt 2 and [-3/2, 1/2] isolates -sqrt 2; they overlap but differ."""
    plus = algebraic({"poly": ["-2", "0", "1"], "interval": ["0", "3/2"]})
    minus = algebraic({"poly": ["-2", "0", "1"], "interval": ["-3/2", "1/2"]})
    narrow = algebraic({"poly": ["-2", "0", "1"], "interval": ["7/5", "3/2"]})
    assert not equal(plus, minus) and equal(plus, narrow) and equal(narrow, plus)


def test_taylor_coefficients_of_a_laurent_polynomial():
    """p = a (z^-2 + z^2 - 2)/3 + z^3: p(1) = 1, p'(1) = 3, p''(1) = 6 + 8a/3; at z = -1 the
    Taylor coefficients are -1, 3, -3 + 4a/3 (by hand, (z^k)^(n) = k (k-1) ... (k-n+1) z^(k-n))."""
    z, a = sympy.symbols("z alpha1")
    p = a * (z**-2 + z**2 - 2) / 3 + z**3
    assert taylor(p, 1, 3, factorial=True) == [1, 3, 6 + 8 * a / 3]
    assert taylor(p, -1, 3) == [-1, 3, -3 + 4 * a / 3]
    assert zero_order((1 + z)**3 * (2 + a * z), -1) == (3, 2 - a)
    with pytest.raises(CertificateError, match="not a Laurent polynomial with rational coefficients"):
        taylor(sympy.sqrt(2) * z, 1, 2)


def test_bivariate_evaluation_and_the_charpoly_check():
    """``det(xI - M(t))`` for M = [[t, 1], [0, 2]] is x^2 - (t + 2) x + 2t; a changed coefficient is
    caught at the first evaluation point where it differs (2t and 2t^2 agree at t = 0, 1)."""
    x, t = sympy.symbols("x t")
    chi = sympy.Poly(x**2 - (t + 2) * x + 2 * t, x, t, domain=sympy.QQ)
    assert at_parameter(in_parameter(chi, t), sympy.Rational(1, 2)) == flint.fmpq_poly([1, -flint.fmpq(5, 2), 1])
    entries = [[sympy.Poly(t, t, domain=sympy.QQ), sympy.Poly(1, t, domain=sympy.QQ)],
               [sympy.Poly(0, t, domain=sympy.QQ), sympy.Poly(2, t, domain=sympy.QQ)]]
    verify_charpoly(entries, chi)
    with pytest.raises(CertificateError, match="differs from det\\(xI - M\\) at t = 2"):
        verify_charpoly(entries, sympy.Poly(x**2 - (t + 2) * x + 2 * t**2, x, t, domain=sympy.QQ))


def test_closed_form_eigenvalues_without_a_solver():
    """The roots of x^2 - x - 1 are (1 +- sqrt(5))/2, of 2x - 1 the value 1/2 (kinds/spectrum.py)."""
    golden = sympy.Poly(X**2 - X - 1, X, domain=sympy.QQ)
    assert roots_of(golden, 1) == sorted([(1 - sympy.sqrt(5)) / 2, (1 + sympy.sqrt(5)) / 2], key=sympy.default_sort_key)
    assert roots_of(sympy.Poly(2 * X - 1, X, domain=sympy.QQ), 2) == [sympy.Rational(1, 2)] * 2
