"""The prover (Sage): it reads definitions only, rejects bad definitions without touching its
output, and its library agrees with textbook facts."""
from __future__ import annotations

import filecmp
import os
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
PY = sys.executable
pytestmark = pytest.mark.sage  # every test here runs the prover


def derive(out: Path, transcription: Path) -> subprocess.CompletedProcess:
    env = {**os.environ, "DOT_SAGE": str(ROOT / ".sage")}
    return subprocess.run([PY, str(ROOT / "sage" / "sagerun.py"), str(ROOT / "sage" / "huang2006.sage"),
                           str(out), str(transcription)], capture_output=True, text=True, env=env)


def test_published_values_never_reach_the_prover(tmp_path):
    """Altering published values leaves the certificates byte-identical. Only the claims whose
    entries the alteration changes are derived (the others are `make reproduce`'s business)."""
    source = (ROOT / "checks" / "papers" / "huang2006.toml").read_text()
    head, *originals = source.split("\n[[claims]]\n")  # the definitions stay as they are
    blocks = [b.replace("1/4", "1/5").replace('"1/16"', '"1/17"').replace("k = 1", "k = 9") for b in originals]
    changed = [b for b, o in zip(blocks, originals) if b != o]
    assert len(changed) >= 10
    (tmp_path / "huang2006.toml").write_text(head + "".join("\n[[claims]]\n" + b for b in changed))
    result = derive(tmp_path / "proofs", tmp_path / "huang2006.toml")
    assert result.returncode == 0, result.stderr
    comparison = filecmp.dircmp(ROOT / "proofs" / "huang2006", tmp_path / "proofs" / "huang2006")
    assert len(comparison.common_files) == len(changed) and not comparison.right_only
    for name in comparison.common_files:
        assert filecmp.cmp(ROOT / "proofs" / "huang2006" / name, tmp_path / "proofs" / "huang2006" / name, shallow=False)


def test_bad_definition_leaves_output_untouched(tmp_path):
    shutil.copytree(ROOT / "proofs", tmp_path / "proofs")
    source = (ROOT / "checks" / "papers" / "huang2006.toml").read_text()
    (tmp_path / "bad.toml").write_text(source.replace('"-1" = "-theta"', '"-1" = "-theta)"'))
    result = derive(tmp_path / "proofs", tmp_path / "bad.toml")
    assert result.returncode == 1
    assert "bad.toml" in result.stderr and "schemes.four_point.rules[1]" in result.stderr
    assert not filecmp.dircmp(ROOT / "proofs" / "huang2006", tmp_path / "proofs" / "huang2006").diff_files


def test_library_against_textbook_schemes():
    """Cubic B-spline (Chaikin's corner cutting is the quadratic one): the symbol (1+z)^4/8 has
    k = 3 factors beyond the first; the 4-point scheme at theta = 1/16 reproduces cubics
    (Dyn, Gregory, Levin 1987)."""
    sys.path.insert(0, str(ROOT / "sage"))
    from sage.all__sagemath_modules import QQ, PolynomialRing

    from subdivlib.definitions import Rule, SchemeDefinition
    from subdivlib.factorization import factorize
    from subdivlib.reproduction import degree
    from subdivlib.scheme import Scheme

    R = PolynomialRing(QQ, "t")
    cubic = Scheme.from_definition(SchemeDefinition("cubic", "cubic B-spline", 2, "t", (
        Rule(0, {-1: R(1) / 8, 0: R(6) / 8, 1: R(1) / 8}), Rule(1, {0: R(1) / 2, 1: R(1) / 2}))))
    assert factorize(cubic).k == 3
    chaikin = Scheme.from_definition(SchemeDefinition("chaikin", "Chaikin", 2, "t", (
        Rule(0, {0: R(3) / 4, -1: R(1) / 4}), Rule(1, {0: R(3) / 4, 1: R(1) / 4}))))
    assert factorize(chaikin).k == 2
    theta = QQ(1) / 16
    four = Scheme.from_definition(SchemeDefinition("dd4", "Dubuc-Deslauriers", 2, "t", (
        Rule(0, {0: R(1)}), Rule(1, {-1: -R(theta), 0: R(1) / 2 + theta, 1: R(1) / 2 + theta, 2: -R(theta)}))))
    assert degree(four) == 3
