"""The size of the trusted checker: the import closure of ``subdivcheck.verdicts`` (what a verdict
depends on), in non-blank lines per module, and the solvers it still calls.

Usage: ``PYTHONPATH=checks python bench/trusted_core.py [--json]``. The closure is taken from a fresh
interpreter's ``sys.modules`` after ``import subdivcheck.verdicts``, so it counts exactly the modules
that are loaded, not those that merely exist in the package.
"""
from __future__ import annotations

import json
import re
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
PACKAGE = ROOT / "checks" / "subdivcheck"
#: Calls that solve or search instead of checking a witness (issue 15: none should remain), and
#: sympy's multivariate division ``reduced``, listed because it still does more than check a witness
#: where it inter-reduces a printed system (kinds/proof.py).
SOLVERS = re.compile(r"\b(solve|solveset|nonlinsolve|linsolve|groebner|GroebnerBasis|linprog|roots|reduced)\s*\(")


def closure() -> list[Path]:
    probe = ("import sys, subdivcheck.verdicts; "
             "print('\\n'.join(sorted(m.__file__ for n, m in sys.modules.items() "
             "if n.split('.')[0] == 'subdivcheck' and getattr(m, '__file__', None))))")
    out = subprocess.run([sys.executable, "-c", probe], cwd=ROOT, capture_output=True, text=True, check=True,
                         env={"PYTHONPATH": str(ROOT / "checks"), "PATH": ""}).stdout
    return [Path(line) for line in out.split()]


def non_blank(path: Path) -> int:
    return sum(1 for line in path.read_text(encoding="utf-8").splitlines() if line.strip())


def main() -> int:
    inside = closure()
    rows = {p.relative_to(PACKAGE).as_posix(): non_blank(p) for p in inside}
    outside = {p.relative_to(PACKAGE).as_posix(): non_blank(p) for p in sorted(PACKAGE.rglob("*.py"))
               if p not in inside}
    solvers = {p.relative_to(PACKAGE).as_posix(): sorted(set(SOLVERS.findall(p.read_text(encoding="utf-8"))))
               for p in inside if SOLVERS.search(p.read_text(encoding="utf-8"))}
    result = {"trusted_lines": sum(rows.values()), "trusted_modules": rows,
              "outside_lines": sum(outside.values()), "outside_modules": outside, "solver_calls": solvers}
    if "--json" in sys.argv[1:]:
        print(json.dumps(result, indent=1, sort_keys=True))
        return 0
    for name, lines in sorted(rows.items(), key=lambda kv: -kv[1]):
        print(f"{lines:6d}  {name}")
    print(f"{result['trusted_lines']:6d}  trusted core: import closure of subdivcheck.verdicts ({len(rows)} modules)")
    print(f"{result['outside_lines']:6d}  outside it (report, notes, front ends): {', '.join(outside)}")
    for name, calls in sorted(solvers.items()):
        print(f"solver calls in {name}: {', '.join(calls)}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
