"""Benchmark of the two-parameter regions (issue 13): per family the derive time and the checker's
re-verification time (CPU seconds, one process), with the areas per level (``make derive`` runs
the families on two worker processes).

Run from the repository root with the project's Python (Sage, python-flint):
    DOT_SAGE=.sage .venv/bin/python bench/region.py
Targets: all regions within 3 minutes of derive time on 2 cores; re-verification within 5 s;
at most 1 % of the box undecided at every level.
"""
from __future__ import annotations

import json
import sys
import time
from fractions import Fraction
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path[:0] = [str(ROOT / "sage"), str(ROOT / "checks")]

from subdivlib import region, sunqi  # noqa: E402
from subdivlib.definitions import load_definitions  # noqa: E402
from subdivcheck.kinds import row_smoothness  # noqa: E402
from subdivcheck.transcription import load  # noqa: E402

PAPER = ROOT / "checks" / "papers" / "sun_qi2023.toml"


def main() -> None:
    definitions = load_definitions(PAPER)
    bases = {key: sunqi.Base(d) for key, d in definitions.schemes.items()}
    schemes = {q.id: sunqi.region_scheme(q, bases[q.scheme]) for q in definitions.questions if q.kind == "row_continuity"}
    regions, derive_cpu = {}, {}
    for row_id in sorted(k for k, s in schemes.items() if s is not None):
        started = time.process_time()
        regions[row_id] = region.region(schemes[row_id])
        derive_cpu[row_id] = time.process_time() - started
    transcription = load(PAPER)
    check = 0.0
    for row_id, data in regions.items():  # the row's certificate gives the solved parameters
        data = json.loads(json.dumps(sunqi._plain(data)))
        claim = next(c for c in transcription.claims if c.id == row_id)
        scheme = transcription.schemes[claim.scheme]
        name = claim.id.split(":")[1]
        certificate = json.loads((ROOT / "proofs" / "sun_qi2023" / f"{name}.json").read_text())
        s, free = row_smoothness.row_symbol(scheme, int(claim.options["perturbation"]), int(claim.options["target"]),
                                            certificate)
        started = time.process_time()
        field = row_smoothness.verify_region(scheme, s, free, data)
        spent = time.process_time() - started
        check += spent
        (x0, x1), (y0, y1) = [[Fraction(v) for v in side] for side in data["box"]]
        area = (x1 - x0) * (y1 - y0)
        print(f"{claim.id}: derive {derive_cpu[row_id]:.1f} s CPU, check {spent:.2f} s CPU; box {field['box']}, "
              f"cells {sum(len(lv['cells']) for lv in data['levels'])}, smoothest {field['smoothest']}")
        for k, lv in enumerate(data["levels"]):
            shares = {name: float(Fraction(v) / area) for name, v in lv["areas"].items()}
            print(f"  C^{k}: holds {shares['holds']:.2%}, fails {shares['fails']:.2%}, "
                  f"undecided {shares['undecided']:.2%} (of which not contractive "
                  f"{shares['noncontractive']:.2%}; {len(lv['cells'])} cells, {len(lv['polytopes'])} polytopes, "
                  f"{len(lv['words'])} words)")
    print(f"derive {sum(derive_cpu.values()):.1f} s CPU (target 180 s wall on 2 cores), check {check:.1f} s CPU (target 5 s)")


if __name__ == "__main__":
    main()
