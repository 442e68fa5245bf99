"""Benchmark of `make report` from existing verdicts (issue 14: target <= 15 s).

Run from the repository root:  .venv/bin/python bench/report.py [build/verdicts.json]
Builds the report twice into temporary folders: a cold build (figures compiled) and a warm one
into the same folder (the figures document reused when its inputs are the same bytes, as `make
report` does after a first build); prints both times, the page count, and whether the two PDFs
are byte-identical.
"""
from __future__ import annotations

import os
import re
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
TARGET = 15.0  # seconds, from existing verdicts


def build(verdicts: Path, out: Path) -> float:
    env = {**os.environ, "PYTHONPATH": str(ROOT / "checks")}
    start = time.perf_counter()
    subprocess.run([sys.executable, "-m", "subdivcheck.report", str(verdicts), str(out),
                    "--proofs", str(ROOT / "proofs")], cwd=ROOT, env=env, check=True,
                   stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    return time.perf_counter() - start


def pages(pdf: Path) -> str:
    info = subprocess.run(["pdfinfo", str(pdf)], capture_output=True, text=True).stdout
    match = re.search(r"Pages:\s+(\d+)", info)
    return match.group(1) if match else "?"


def main() -> int:
    verdicts = Path(sys.argv[1] if len(sys.argv) > 1 else ROOT / "build" / "verdicts.json")
    verdicts = verdicts.resolve()
    with tempfile.TemporaryDirectory() as tmp:
        out = Path(tmp) / "build"
        cold = build(verdicts, out)
        first = (out / "report.pdf").read_bytes()
        warm = build(verdicts, out)
        same = first == (out / "report.pdf").read_bytes()
        print(f"report: cold {cold:.1f} s, warm {warm:.1f} s (target {TARGET:.0f} s), "
              f"{pages(out / 'report.pdf')} pages, rebuild byte-identical: {same}")
        return 0 if same and warm <= TARGET else 1


if __name__ == "__main__":
    sys.exit(main())
