"""Mutation sweep: does the checker notice one changed number in a certificate?

For each kind of certificate (one certificate per claim kind, the first claim of that kind by id,
or all with ``--all``), every *field kind* (a JSON path with the list indices left out, e.g.
``pieces[].gamma``) that holds a number (an integer, a rational string ``"p/q"``, a decimal, or a
string of space-separated rationals such as a polytope vertex) is changed once, at its first
occurrence: the numerator plus one. The changed certificate is checked alone (in a worker
process, one per core):

- ``caught``: the check failed with a message naming a check ("does not verify");
- ``defect``: the check crashed (reported as a checker defect: caught, but by no check);
- ``changed``: accepted, but the verdict, the derived value or the note changed;
- ``survived``: accepted with the same entry: the number is not checked, or the changed
  certificate is still a valid proof (a polytope vertex, a cover's end); the kind's owner decides.

Usage: ``PYTHONPATH=checks python bench/mutation_sweep.py [--kinds K1,K2] [--all] [--timeout S]
[--json FILE] [--jobs N]``; prints one line per mutant and a summary per kind (survivors listed).
"""
from __future__ import annotations

import argparse
import copy
import json
import multiprocessing
import os
import re
import signal
import sys
import tempfile
import time
from collections import defaultdict
from fractions import Fraction
from pathlib import Path
from typing import Any, Iterator

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "checks"))

from subdivcheck import verdicts  # noqa: E402
from subdivcheck.notes import written  # noqa: E402
from subdivcheck.transcription import load  # noqa: E402

ENVELOPE = {"format", "claim", "kind", "scheme"}
RATIONAL = re.compile(r"-?\d+(/\d+)?")
DECIMAL = re.compile(r"-?\d+\.\d+")
REFERENCE = re.compile(r"[a-z_0-9]+:[\w.]*?(\d+)[a-z_.]*")  # another claim's id: its number is changed
Path_ = tuple  # a path into the JSON: keys and list indices


def numeric_leaves(value: Any, path: Path_ = ()) -> Iterator[tuple[Path_, Any]]:
    if isinstance(value, dict):
        for key in sorted(value):
            if not (path == () and key in ENVELOPE):
                yield from numeric_leaves(value[key], path + (key,))
    elif isinstance(value, list):
        for i, item in enumerate(value):
            yield from numeric_leaves(item, path + (i,))
    elif isinstance(value, bool):
        return
    elif isinstance(value, int):
        yield path, value
    elif isinstance(value, str) and value.split() and all(
            RATIONAL.fullmatch(t) or DECIMAL.fullmatch(t) for t in value.split()):
        yield path, value
    elif isinstance(value, str) and REFERENCE.fullmatch(value):
        yield path, value


def field_kind(path: Path_) -> str:
    return "".join("[]" if isinstance(p, int) else ("." if i else "") + p for i, p in enumerate(path))


def bump(value: Any) -> Any:
    """The numerator (or integer part) plus one: for an int, a rational string, a decimal, the
    first of several space-separated numbers, or the number in another claim's id."""
    if isinstance(value, int):
        return value + 1
    reference = REFERENCE.fullmatch(value)
    if reference:
        return value[:reference.start(1)] + str(int(reference.group(1)) + 1) + value[reference.end(1):]
    first, *rest = value.split(" ")
    if DECIMAL.fullmatch(first):
        whole, _, digits = first.partition(".")
        first = f"{int(whole) + 1}.{digits}"
    else:
        first = str(Fraction(first) + Fraction(1, Fraction(first).denominator))
    return " ".join([first, *rest])


def set_at(data: Any, path: Path_, value: Any) -> None:
    for p in path[:-1]:
        data = data[p]
    data[path[-1]] = value


class Timeout(Exception):
    pass


def _alarm(*_: object) -> None:
    raise Timeout


def check(claim, scheme, data: dict, timeout: int) -> tuple[str, Any]:
    """``("ok", entry)`` or ``("error", message)`` or ``("timeout", None)``: the claim checked with
    ``data`` as its certificate, beside the committed certificates of the same paper (linked, for the
    kinds that re-verify the certificates of other claims)."""
    with tempfile.TemporaryDirectory() as folder:
        path = verdicts.certificate_path(Path(folder), claim.id)
        path.parent.mkdir(parents=True)
        for committed in sorted(verdicts.certificate_path(ROOT / "proofs", claim.id).parent.glob("*.json")):
            if committed.name != path.name:
                (path.parent / committed.name).symlink_to(committed)
        path.write_text(json.dumps(data))
        signal.signal(signal.SIGALRM, _alarm)
        signal.alarm(timeout)
        try:
            entry = written(verdicts.check_claim(claim, scheme, Path(folder)))
        except verdicts.CheckError as error:
            return "error", str(error).replace(folder, "proofs")
        except Timeout:
            return "timeout", None
        except Exception as error:  # noqa: BLE001 (escaped the checker's own handling)
            return "error", f"checker defect (uncaught): {type(error).__name__}: {error}"
        finally:
            signal.alarm(0)
    entry.pop("certificate")
    return "ok", entry


def classify(status: str, result: Any, original: dict) -> str:
    if status == "timeout":
        return "timeout"
    if status == "error":
        return "defect" if "checker defect" in result else "caught"
    same = all(result.get(k) == original.get(k) for k in ("verdict", "derived", "note", "published"))
    return "survived" if same else "changed"


_SHARED: dict[str, Any] = {}  # the chosen claims and the timeout, in this process and each worker


def _share(chosen: list, timeout: int) -> None:
    _SHARED.update(chosen=chosen, timeout=timeout)


def _run_task(task: tuple[int, str | None, dict]) -> tuple[str, Any, float]:
    """Check one certificate (as committed, or a mutant) of the chosen claim ``task[0]``."""
    t, claim, _ = _SHARED["chosen"][task[0]]
    start = time.monotonic()
    status, result = check(claim, verdicts.schemes_of(claim, t.schemes), task[2], _SHARED["timeout"])
    return status, result, round(time.monotonic() - start, 2)


def _collect(tasks: list[tuple[int, str | None, dict]], outputs: Iterator[tuple[str, Any, float]]
             ) -> tuple[list[dict] | None, dict]:
    """The rows of the mutants, printed as they come; ``None`` if a committed certificate fails."""
    results: list[dict] = []
    by_kind: dict = defaultdict(lambda: defaultdict(list))
    original: Any = None
    for (index, kind, _), (status, result, seconds) in zip(tasks, outputs):
        claim = _SHARED["chosen"][index][1]
        if kind is None:
            if status != "ok":
                print(f"{claim.id}: the committed certificate does not check: {result}", file=sys.stderr)
                return None, by_kind
            original = result
            continue
        outcome = classify(status, result, original)
        results.append({"claim": claim.id, "kind": claim.kind, "field": kind, "outcome": outcome,
                        "message": result if status == "error" else None, "seconds": seconds})
        by_kind[claim.kind][outcome].append(kind)
        print(f"{outcome:8s} {claim.id} {kind}" + (f"  [{result[-90:]}]" if status == "error" else ""),
              flush=True)
    return results, by_kind


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--kinds", help="comma-separated claim kinds (default: every kind)")
    parser.add_argument("--all", action="store_true", help="every certificate of a kind, not the first")
    parser.add_argument("--timeout", type=int, default=120, help="seconds per mutant")
    parser.add_argument("--json", type=Path, help="write the results here")
    parser.add_argument("--jobs", type=int, default=os.cpu_count() or 1,
                        help="worker processes (default: one per core)")
    args = parser.parse_args(argv)
    claims = sorted(((t, c) for path in sorted((ROOT / "checks" / "papers").glob("*.toml"))
                     for t in [load(path)] for c in t.claims), key=lambda tc: tc[1].id)
    wanted = set(args.kinds.split(",")) if args.kinds else None
    chosen, seen = [], set()
    for t, c in claims:
        path = verdicts.certificate_path(ROOT / "proofs", c.id)
        if (wanted and c.kind not in wanted) or not path.exists() or (c.kind in seen and not args.all):
            continue
        seen.add(c.kind)
        chosen.append((t, c, json.loads(path.read_text())))
    # each chosen certificate as committed, then its mutants: one check each, in forked workers
    # with --jobs > 1; the results come back in this order, so the output does not depend on --jobs
    tasks: list[tuple[int, str | None, dict]] = []
    for index, (_, _, data) in enumerate(chosen):
        tasks.append((index, None, data))
        first: dict[str, Path_] = {}
        for path, _ in numeric_leaves(data):
            first.setdefault(field_kind(path), path)
        for kind, path in sorted(first.items()):
            mutant = copy.deepcopy(data)
            old = mutant
            for p in path:
                old = old[p]
            set_at(mutant, path, bump(old))
            tasks.append((index, kind, mutant))
    _share(chosen, args.timeout)
    if args.jobs > 1:
        with multiprocessing.get_context("fork").Pool(args.jobs, _share, (chosen, args.timeout)) as pool:
            results, by_kind = _collect(tasks, pool.imap(_run_task, tasks))
    else:
        results, by_kind = _collect(tasks, map(_run_task, tasks))
    if results is None:
        return 1
    print("\nper kind: caught / defect / changed / survived / timeout; survivors listed")
    for kind, outcomes in sorted(by_kind.items()):
        counts = " / ".join(str(len(outcomes.get(o, []))) for o in
                            ("caught", "defect", "changed", "survived", "timeout"))
        print(f"{kind}: {counts}" + (f"; survived: {', '.join(outcomes['survived'])}"
                                     if outcomes.get("survived") else ""))
    total = defaultdict(int)
    for row in results:
        total[row["outcome"]] += 1
    print(f"mutation sweep: {len(results)} mutants in {len(chosen)} certificates: "
          + ", ".join(f"{n} {o}" for o, n in sorted(total.items())))
    if args.json:
        args.json.write_text(json.dumps(results, indent=1, sort_keys=True) + "\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
