"""The analyzer (issue #7): `subdivcheck analyze` against published results on schemes outside the
two papers, bad input, and tampered certificates.

Literature values (each test names its source; none is taken from this code's output):
- binary B-spline of degree n, symbol (1+z)^(n+1)/2^n: C^(n-1), not C^n, Hoelder exponent exactly n
  (Curry and Schoenberg; Dyn and Levin 2002, "Subdivision schemes in geometric modelling", Acta
  Numerica 11, Section 4); Chaikin 1974 is n = 2; it reproduces linear polynomials only, with the
  dual parametrization (tau = 1/2) for even degree placed as here (Dyn, Hormann, Sabin, Shen 2008);
- ternary quadratic B-spline (1+z+z^2)^3/9: C^1, Hoelder exponent 2 (Hassan and Dodgson 2003);
- Dubuc-Deslauriers interpolatory schemes, binary, 4, 6 and 8 points: Hoelder exponents 2,
  6 - 2 log_2 3 = 2.830075 and 3.551131 (Daubechies and Lagarias 1992, "Two-scale difference
  equations II", SIAM J. Math. Anal. 23, Section 7; Rioul 1992, SIAM J. Math. Anal. 23), polynomial
  reproduction of degree 3, 5, 7 (Dubuc 1986; Deslauriers and Dubuc 1989);
- the ternary Dubuc-Deslauriers 4-point scheme: Hoelder exponent 4 - log_3 11 = 1.817342, so C^1
  and not C^2 (the exact formula of Rioul 1992 applies since its symbol is (1+z+z^2)^4 r(z) with
  r > 0 on the circle; Muntingh 2017, "Symbols and exact regularity of symmetric pseudo-splines of
  any arity", BIT 57);
- the binary pseudo-spline of type (3, 1): Hoelder exponent 6 - log_2 5 = 3.678072 (Floater and
  Muntingh 2012, "Exact regularity of pseudo-splines", arXiv:1209.2692; Dong and Shen 2007);
- the four-point family: C^1 exactly for 0 < theta < theta*, theta* the real root of
  32 theta^3 + 4 theta - 1 (Hechler, Moessner and Reif 2009).
"""
from __future__ import annotations

import contextlib
import functools
import json
import math
import os
import subprocess
import sys
import tempfile
from fractions import Fraction
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]


def run(*args: str) -> subprocess.CompletedProcess:
    """``subdivcheck ARGS`` in this process (``analyze`` runs the prover in a subprocess of its own,
    whose output is captured with this process's); an ``analyze`` once per session for the same
    arguments (its answers are deterministic; a run that writes a file names a path of its test's
    own), a ``check`` each time (it reads a file a test may change)."""
    return _analyze(args) if args[0] == "analyze" else _run(args)


def _run(args: tuple[str, ...]) -> subprocess.CompletedProcess:
    from subdivcheck import cli

    with tempfile.TemporaryFile("w+") as out, tempfile.TemporaryFile("w+") as err:
        sys.stdout.flush()
        sys.stderr.flush()
        saved = os.dup(1), os.dup(2)
        os.dup2(out.fileno(), 1)
        os.dup2(err.fileno(), 2)
        try:
            with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
                try:
                    status = cli.main(list(args))
                except SystemExit as exit_:  # argparse's usage errors
                    status = exit_.code if isinstance(exit_.code, int) else 2
        finally:
            out.flush()
            err.flush()
            os.dup2(saved[0], 1)
            os.dup2(saved[1], 2)
            os.close(saved[0])
            os.close(saved[1])
        out.seek(0)
        err.seek(0)
        return subprocess.CompletedProcess(["subdivcheck", *args], status, out.read(), err.read())


_analyze = functools.cache(_run)


def analyze(arity: int, mask: str, *extra: str) -> dict:
    result = run("analyze", "--arity", str(arity), "--mask", mask, "--json", *extra)
    assert result.returncode == 0, result.stderr
    return json.loads(result.stdout)


def contains(answer: dict, value: float) -> bool:
    return Fraction(answer["holder_lower"]) <= Fraction(value) <= Fraction(answer["holder_upper"])


pytestmark = pytest.mark.sage  # the analyzer runs the prover


@pytest.mark.parametrize("degree", [1, 2, 3, 4])
def test_binary_bsplines(degree):
    mask = ",".join(f"{math.comb(degree + 1, i)}/{2**degree}" for i in range(degree + 2))
    a = analyze(2, mask)
    assert (a["smooth_k"], a["not_smooth_k"]) == (degree - 1, degree)
    assert a["holder_lower"] == a["holder_upper"] == str(degree) and a["holder_exact"]
    assert a["sum_rules"] == degree + 1 and a["generation_degree"] == degree
    assert a["reproduction_degree"] == 1
    assert a["tau"] == ("1/2" if degree % 2 == 0 else "0")


def test_ternary_quadratic_bspline():
    a = analyze(3, "1/9,3/9,6/9,7/9,6/9,3/9,1/9")
    assert (a["smooth_k"], a["not_smooth_k"]) == (1, 2)
    assert a["holder_lower"] == a["holder_upper"] == "2"


@pytest.mark.parametrize("mask,holder,smooth,degree", [
    ("-1/16,0,9/16,1,9/16,0,-1/16", 2.0, 1, 3),
    ("3/256,0,-25/256,0,150/256,1,150/256,0,-25/256,0,3/256", 6 - 2 * math.log2(3), 2, 5),
    ("-5/2048,0,49/2048,0,-245/2048,0,1225/2048,1,1225/2048,0,-245/2048,0,49/2048,0,-5/2048", 3.551131, 3, 7),
])
def test_dubuc_deslauriers_binary(mask, holder, smooth, degree):
    a = analyze(2, mask)
    assert contains(a, holder)
    assert float(a["holder_upper"]) - float(a["holder_lower"]) < 0.001
    assert (a["smooth_k"], a["not_smooth_k"]) == (smooth, smooth + 1)
    assert a["reproduction_degree"] == degree and a["convergent"] is True


def test_exact_hoelder_values_of_dubuc_deslauriers():
    """An extremal polytope at rho(T_w): the exponent is exact. Pinned (Rioul 1992; Daubechies and
    Lagarias 1992): 6-point log_2(64/9) = 2.830075, 8-point 3.551131 (an algebraic JSR)."""
    six = analyze(2, "3/256,0,-25/256,0,150/256,1,150/256,0,-25/256,0,3/256")
    assert six["holder_value"]["exact"] == "-log_2(9/64)"
    eight = analyze(2, "-5/2048,0,49/2048,0,-245/2048,0,1225/2048,1,1225/2048,0,-245/2048,0,49/2048,0,-5/2048")
    assert eight["holder_value"]["exact"].startswith("-log_2(x), x the root of ")
    assert abs(float(eight["holder_value"]["decimal"]) - 3.551131) < 1e-6


def test_dubuc_deslauriers_ternary():
    a = analyze(3, "-4/81,-5/81,0,30/81,60/81,1,60/81,30/81,0,-5/81,-4/81")
    assert contains(a, 4 - math.log(11, 3))
    assert (a["smooth_k"], a["not_smooth_k"]) == (1, 2)


def test_pseudo_spline_3_1():
    a = analyze(2, "-3/128,-8/128,12/128,72/128,110/128,72/128,12/128,-8/128,-3/128")
    assert contains(a, 6 - math.log2(5))
    assert a["smooth_k"] == 3


def test_non_convergent_scheme_is_an_answer():
    result = run("analyze", "--arity", "2", "--mask", "2,-1,0,1")
    assert result.returncode == 0, result.stderr
    assert "not convergent" in result.stdout


def test_non_convergent_scheme_has_class_zero_and_a_negative_exponent():
    """Arity 3, mask -6, 2/7, 1, 7, 5/7: T_1 of q_0 has an eigenvalue of modulus > 1, so the scheme
    diverges; it is not C^0 (never 'C^-1'), and its Hoelder exponent is negative."""
    a = analyze(3, "-6,2/7,1,7,5/7")
    assert (a["convergent"], a["not_smooth_k"], a["smooth_k"]) == (False, 0, None)
    assert Fraction(a["holder_upper"]) < 0
    text = run("analyze", "--arity", "3", "--mask", "-6,2/7,1,7,5/7").stdout
    assert "not convergent: C^0 is certified false" in text and "C^-1" not in text
    assert "Hoelder exponent -" in text  # the negative exponent, as such


def test_non_affine_mask_says_which_ends_it_could_not_close():
    """The four-point scheme with w = t^2 is polynomial, not affine, in t: the segment method
    (Bernstein coefficients) certifies closed pieces, and the answer names the ends left open."""
    result = run("analyze", "--arity", "2", "--param", "t", "--mask", "-t^2,0,1/2+t^2,1,1/2+t^2,0,-t^2",
                 "--max-level", "0", "--json")
    assert result.returncode == 0, result.stderr
    level0 = json.loads(result.stdout)["ranges"][0]
    assert level0["truth"]["undecided"] and "the mask is not affine in t" in level0["unclosed_reason"]
    text = run("analyze", "--arity", "2", "--param", "t", "--mask", "-t^2,0,1/2+t^2,1,1/2+t^2,0,-t^2",
               "--max-level", "0").stdout
    assert "ends not closed ((" in text and "Bernstein coefficients" in text


def test_expressions_are_echoed_in_the_input_grammar():
    result = run("analyze", "--arity", "2", "--param", "t", "--mask", "-t^2,0,1/2+t^2,1,1/2+t^2,0,-t^2",
                 "--max-level", "0")
    assert result.returncode == 0, result.stderr
    assert "-t^2" in result.stdout and "**" not in result.stdout


def test_four_point_family_ranges(tmp_path):
    certificate = tmp_path / "four_point.json"
    a = analyze(2, "-t,0,1/2+t,1,1/2+t,0,-t", "--param", "t", "--certificate", str(certificate))
    c1 = next(r for r in a["ranges"] if r["k"] == 1)
    ends = [e for pair in c1["fails"] for e in pair if e is not None]
    assert any(e["polynomial"] == ["-1/32", "1/8", "0", "1"] for e in ends)  # theta^3 + theta/8 - 1/32
    assert any(Fraction(lo) <= Fraction(1, 10) and Fraction(19, 100) <= Fraction(hi) for lo, hi in c1["holds"])
    truth = c1["truth"]  # the exact sets, as in verdicts.json: C^1 fails from theta* on
    assert truth["level"] == 1 and truth["fails"][-1]["lo"]["exact"].startswith("the root of 32*t^3 + 4*t - 1 in [")
    # the parametric ends close the set (Hechler, Moessner and Reif: C^1 exactly on (0, theta*))
    assert truth["undecided"] == [] and [i["lo"]["exact"] for i in truth["holds"]] == ["0"]
    assert truth["holds"][0]["hi"]["exact"].startswith("the root of 32*t^3 + 4*t - 1 in [")
    checked = run("check", str(certificate), "--json")
    assert checked.returncode == 0 and json.loads(checked.stdout) == a


BAD = {
    "malformed coefficient": (["--arity", "2", "--mask", "1/2,1/*2,1/2"], "entry 1"),
    "non-rational coefficient": (["--arity", "2", "--mask", "1/2,sqrt(2),1/2"], "not a rational number"),
    "empty mask": (["--arity", "2", "--mask", ""], "empty"),
    "sum is not the arity": (["--arity", "2", "--mask", "1/2,1/2"], "sums to 1, not to the arity 2"),
    "arity below 2": (["--arity", "1", "--mask", "1"], "at least 2"),
    "parameter that does not occur": (["--arity", "2", "--param", "t", "--mask", "1/2,1,1/2"], "does not occur"),
    "unknown symbol": (["--arity", "2", "--param", "t", "--mask", "1/2,1+s,1/2-t"], "unknown symbol 's'"),
    "centre outside the mask": (["--arity", "2", "--mask", "1/2,1,1/2", "--center", "3"], "--center"),
    "missing rules file": (["--rules", "/nonexistent/rules.toml"], "rules.toml"),
    "missing arity": (["--mask", "1/2,1,1/2"], "--arity is required"),
}


@pytest.mark.parametrize("name", sorted(BAD))
def test_bad_input_is_a_clear_error(name):
    args, message = BAD[name]
    result = run("analyze", *args)
    assert result.returncode == 2, (result.stdout, result.stderr)
    assert message in result.stderr and "Traceback" not in result.stderr, result.stderr


def test_rules_file(tmp_path):
    rules = tmp_path / "dd4.toml"
    rules.write_text('arity = 2\nrules = [{ residue = 0, offsets = { "0" = "1" } },\n'
                     '  { residue = 1, offsets = { "-1" = "-1/16", "0" = "9/16", "1" = "9/16", "2" = "-1/16" } }]\n')
    result = run("analyze", "--rules", str(rules), "--json")
    assert result.returncode == 0, result.stderr
    assert json.loads(result.stdout)["holder_lower"] == "2"
    bad = tmp_path / "bad.toml"
    bad.write_text('arity = 2\nrules = [{ residue = 0, offsets = { "0" = "1+" } }]\n')
    result = run("analyze", "--rules", str(bad))
    assert result.returncode == 2 and "bad.toml" in result.stderr and "Traceback" not in result.stderr


def _tamper(path: Path, change) -> None:
    data = json.loads(path.read_text())
    change(data)
    path.write_text(json.dumps(data))


TAMPER = {
    "sum rules": lambda d: d.__setitem__("sum_rules", d["sum_rules"] + 1),
    "reproduction degree": lambda d: d["reproduction"].__setitem__("degree", 5),
    "tau": lambda d: d["reproduction"].__setitem__("tau", "1/3"),
    "hoelder radius": lambda d: d["holder"].__setitem__("radius", "1/3"),
    "polytope norm": lambda d: d["class"]["proved"][0]["piece"].__setitem__("gamma", "1/100"),
    "refuting word": lambda d: d["class"]["fails"].__setitem__("word", [0, 1, 1]),
    "criterion cell": lambda d: d["huang"][1]["cells"][0].__setitem__("holds", not d["huang"][1]["cells"][0]["holds"]),
    "mask": lambda d: d["mask"]["coeffs"][0].__setitem__(0, "-1/8"),
    "format": lambda d: d.__setitem__("format", "something-else/1"),
    "extremal centre": lambda d: d["holder"]["extremal"]["cells"][0]["centre"].__setitem__(0, "1/3"),
    "extremal unit vertices": lambda d: d["holder"]["extremal"]["vertices"][
        d["holder"]["extremal"]["vertices"].index([2, ""])].__setitem__(1, "0"),
}

#: The check (its message) that must catch each change.
CAUGHT_BY = {
    "criterion cell": "decision at sample 0 differs",
    "extremal centre": "the extremal polytope of the Hoelder bound: the point: the eigenpair is not enclosed",
    "extremal unit vertices": "the extremal polytope of the Hoelder bound: the unit vertices are missing",
    "format": "not an analysis certificate",
    "hoelder radius": "rho(T_w) >= 1/3 does not hold",
    "mask": "the mask does not sum to the arity 2",
    "polytope norm": "gamma on [0, 0] is",
    "refuting word": "characteristic polynomial of T_[0, 1, 1] differs",
    "reproduction degree": "the reproduction degree differs",
    "sum rules": "sigma_2^5 is not the exact power of sigma_a dividing the symbol",
    "tau": "tau differs",
}


@pytest.fixture(scope="module")
def dd4_certificate(tmp_path_factory) -> Path:
    path = tmp_path_factory.mktemp("analysis") / "dd4.json"
    result = run("analyze", "--arity", "2", "--mask", "-1/16,0,9/16,1,9/16,0,-1/16", "--certificate", str(path))
    assert result.returncode == 0, result.stderr
    return path


@pytest.mark.parametrize("name", sorted(TAMPER))
def test_tampered_certificate_is_rejected(dd4_certificate, tmp_path, name):
    path = tmp_path / "tampered.json"
    path.write_bytes(dd4_certificate.read_bytes())
    assert run("check", str(path)).returncode == 0
    _tamper(path, TAMPER[name])
    result = run("check", str(path))
    assert result.returncode == 1 and str(path) in result.stderr and "Traceback" not in result.stderr, result.stderr
    assert "does not verify: " + CAUGHT_BY[name] in result.stderr, result.stderr


def test_unreadable_certificate(tmp_path):
    path = tmp_path / "broken.json"
    path.write_text("{ not json")
    result = run("check", str(path))
    assert result.returncode == 1 and "unreadable" in result.stderr


def test_installed_command(dd4_certificate):
    """`make setup` writes .venv/bin/subdivcheck; it runs the same checker."""
    launcher = ROOT / ".venv" / "bin" / "subdivcheck"
    if not launcher.exists():
        pytest.skip("make setup has not written the launcher")
    result = subprocess.run([str(launcher), "check", str(dd4_certificate), "--json"], capture_output=True, text=True)
    assert result.returncode == 0, result.stderr
    assert json.loads(result.stdout)["smooth_k"] == 1
