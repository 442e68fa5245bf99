"""Benchmark of the exact smoothness sets (issues #5, #12): per continuity claim the prover's time,
the number of polytope pieces and the certified union; then the checker's time on every continuity
certificate in proofs/ (its share of `make check`).

Run from the repository root with the project's Python (Sage, python-flint):
    DOT_SAGE=.sage PYTHONPATH=checks .venv/bin/python bench/smoothness.py [--derive]
Without `--derive` only the checker is timed (no Sage needed). Targets (issue #12): `make derive`
<= 3 min on 2 cores with everything, the checker's share of the smoothness certificates <= 5 s.
"""
from __future__ import annotations

import sys
import time
from fractions import Fraction
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path[:0] = [str(ROOT / "sage"), str(ROOT / "checks")]

from subdivcheck.transcription import load  # noqa: E402
from subdivcheck.verdicts import check_claim  # noqa: E402

KINDS = ("continuity", "row_continuity", "max_continuity", "special_continuity")


def derive(transcription: Path) -> None:
    from subdivlib.definitions import load_definitions
    from subdivlib.derive import Analysis, continuity_certificate
    from subdivlib.scheme import Scheme

    definitions = load_definitions(transcription)
    analyses = {key: Analysis(Scheme.from_definition(d)) for key, d in definitions.schemes.items()}
    print(f"prover, per continuity claim ({transcription.name}):")
    total = 0.0
    for question in definitions.questions:
        if question.kind != "continuity":
            continue
        start = time.perf_counter()
        body = continuity_certificate(analyses[question.scheme], question)
        elapsed = time.perf_counter() - start
        total += elapsed
        union = " U ".join(f"[{float(Fraction(a)):.9g}, {float(Fraction(b)):.9g}]" for a, b in body.get("certified", []))
        print(f"  {question.id:32s} C^{question.options['level']} {elapsed:6.2f} s  pieces "
              f"{len(body.get('pieces', [])):3d}  holds {union or '{}'}")
    print(f"  total {total:.1f} s")


def check() -> None:
    """Per claim the wall-clock and the CPU time (``time.process_time``: what the target counts, and
    what other processes on the machine do not inflate as much)."""
    print("checker, continuity certificates (wall, CPU):")
    total = cpu = 0.0
    for paper in sorted((ROOT / "checks" / "papers").glob("*.toml")):
        transcription = load(paper)
        for claim in transcription.claims:
            if claim.kind not in KINDS:
                continue
            start, start_cpu = time.perf_counter(), time.process_time()
            check_claim(claim, transcription.schemes.get(claim.scheme), ROOT / "proofs")
            elapsed, used = time.perf_counter() - start, time.process_time() - start_cpu
            total, cpu = total + elapsed, cpu + used
            print(f"  {claim.id:40s} {elapsed:6.2f} s {used:6.2f} s")
    print(f"  total {total:.1f} s wall, {cpu:.1f} s CPU (one process; target: <= 5 s)")


if __name__ == "__main__":
    if "--derive" in sys.argv:
        derive(ROOT / "checks" / "papers" / "huang2006.toml")
    check()
