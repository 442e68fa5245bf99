"""The reusable polytope-norm verification (subdivcheck.polytope), on hand-made matrices: the
cross-polytope absconv(e1, e2) has the norm |x1| + |x2|, so diag(1/2, 1/3) has norm 1/2 in it and
[[1/2, 1/2], [0, 1/2]] norm 1 (its column sums: 1/2 and 1)."""
from __future__ import annotations

import flint
import pytest

from subdivcheck.exact import CertificateError
from subdivcheck.polytope import verify_polytope_norm


def mat(rows: list[list[str]]) -> flint.fmpq_mat:
    return flint.fmpq_mat([[flint.fmpq(*map(int, x.split("/"))) if "/" in x else flint.fmpq(int(x)) for x in r]
                           for r in rows])


DIAG = mat([["1/2", "0"], ["0", "1/3"]])
SHEAR = mat([["1/2", "1/2"], ["0", "1/2"]])
VERTICES = ["1 0", "0 1"]
BASES = [["0 1,0 1"]]  # one matrix, one instance, each vertex image on the vertices 0 and 1


def test_norm_of_a_contraction():
    assert verify_polytope_norm([[DIAG]], VERTICES, BASES, "1/2", "at t = 0") == flint.fmpq(1, 2)


@pytest.mark.parametrize("matrices,vertices,bases,gamma,message", [
    ([[DIAG]], VERTICES, BASES, "1/3", r"gamma at t = 0 is 1/2, not 1/3"),
    ([[SHEAR]], VERTICES, BASES, "1", r"at t = 0: T_0 maps vertex 1 to norm 1 >= 1"),
    ([[DIAG]], ["1 0", "2 0"], BASES, "1/2", "the vertices do not span"),
    ([[DIAG]], VERTICES, [["0 0,0 1"]], "1/2", r"basis \(0, 0\) is singular"),
    ([[DIAG]], VERTICES, [["0 1"]], "1/2", "one basis per vertex"),
    ([[DIAG, DIAG]], VERTICES, BASES, "1/2", "one list of bases per Bernstein coefficient"),
])
def test_a_bad_certificate_names_its_check(matrices, vertices, bases, gamma, message):
    with pytest.raises(CertificateError, match=message):
        verify_polytope_norm(matrices, vertices, bases, gamma, "at t = 0")


def test_reach_one_allows_norm_one_only():
    """``reach_one`` (the matrices at a closed end): norm exactly 1 passes, above 1 is named."""
    assert verify_polytope_norm([[SHEAR]], VERTICES, BASES, "1", "at t = 1", reach_one=True) == 1
    with pytest.raises(CertificateError, match=r"at t = 1: T_0 maps vertex 0 to norm 3/2 > 1"):
        verify_polytope_norm([[mat([["1", "1"], ["1/2", "0"]])]], VERTICES, BASES, "3/2", "at t = 1", reach_one=True)
