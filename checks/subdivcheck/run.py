"""``python -m subdivcheck.run`` (or ``python -m subdivcheck.verdicts``): re-verify every certificate,
compare it with the paper, and write ``build/verdicts.json`` (docs/DESIGN.md, "Claim identifiers and
verdicts"). The command-line front end above the trusted core: the run over all claims, its worker
processes, the progress display, the summary counts and the file; each verdict is
``verdicts.check_claim``'s, its note written by ``notes.py`` from the facts the check established.

Any malformed transcription entry or certificate that fails to verify stops the run with a message
naming the file and the entry and a non-zero exit; the previous verdicts file is left untouched
(the new one is written to a temporary file and renamed only when complete).
"""
from __future__ import annotations

import argparse
import json
import os
import platform
import sys
import tempfile
from collections import Counter
from concurrent.futures import ProcessPoolExecutor, as_completed
from pathlib import Path

import flint
import sympy

from .exact import CertificateError
from .expr import ParseError
from .notes import written
from .outcome import VERDICTS
from .progress import Progress
from .transcription import ORIGINS, Claim, Transcription, TranscriptionError, load
from .verdicts import CheckError, certificate_path, check_claim, schemes_of


def verdict_entry(claim: Claim, transcription: Transcription, proofs: Path) -> dict:
    """A claim's verdict entry as written: the core's verdict, its note written from the facts."""
    return written(check_claim(claim, schemes_of(claim, transcription.schemes), proofs))


_LOADED: dict[str, Transcription] = {}


def _check_in_worker(path: str, claim_ids: list[str], proofs: Path) -> list[dict]:
    """A group of claims, in a worker process that loads (once) the transcription they belong to."""
    transcription = _LOADED.get(path) or _LOADED.setdefault(path, load(Path(path)))
    claims = {c.id: c for c in transcription.claims}
    return [verdict_entry(claims[i], transcription, proofs) for i in claim_ids]


def _named(value: object) -> list[str]:
    """Every string inside a claim's options (the claim ids it names among them)."""
    if isinstance(value, dict):
        return [s for v in value.values() for s in _named(v)]
    if isinstance(value, list):
        return [s for v in value for s in _named(v)]
    return [value] if isinstance(value, str) else []


def check_groups(claims: list[Claim]) -> list[list[Claim]]:
    """The claims in groups checked by one worker each: a claim and the claims its options name (a
    necessity claim and its criterion and continuity claims), and the claims about one scheme (a
    table row's, a family's), share one group, so that a certificate or a scheme's analysis they
    share is verified once (``kinds.verified_once``, ``algebra.analyse``); the largest groups first."""
    parent = {c.id: c.id for c in claims}
    first: dict[str, str] = {}

    def root(i: str) -> str:
        while parent[i] != i:
            i = parent[i]
        return i

    for claim in claims:
        topic = claim.scheme or claim.kind  # the scheme, or for a claim about formulas its kind
        for name in [*_named(claim.options), first.setdefault(topic, claim.id)]:
            if name in parent and root(name) != root(claim.id):
                parent[root(name)] = root(claim.id)
    members: dict[str, list[Claim]] = {}
    for claim in claims:
        members.setdefault(root(claim.id), []).append(claim)
    return sorted(members.values(), key=len, reverse=True)


def certificate_bytes(group: list[Claim], proofs: Path) -> int:
    """The size of a group's certificates, the measure of its checking time by which the groups of
    every paper are handed to the workers, the largest first (so that the workers finish together)."""
    return sum(path.stat().st_size for path in (certificate_path(proofs, c.id) for c in group) if path.is_file())


def run(papers: Path, proofs: Path, only: set[str] | None = None, jobs: int = 1,
        show_progress: bool = False) -> dict:
    """Check every claim (or those in ``only``), in ``jobs`` processes; the result is sorted by id,
    so it does not depend on the number of processes. ``complete`` says whether every claim of
    every transcription was checked (a run restricted by ``only`` is partial)."""
    transcriptions = [load(path) for path in sorted(papers.glob("*.toml"))]
    if not transcriptions:
        raise CheckError(f"{papers}: no transcriptions (*.toml)")
    tasks = [(t, claim) for t in transcriptions for claim in t.claims if only is None or claim.id in only]
    if only is not None and len(tasks) != len(only):
        raise CheckError(f"unknown claim id(s): {', '.join(sorted(only - {c.id for _, c in tasks}))}")
    totals = Counter(claim.paper for _, claim in tasks)
    groups = {t.paper["id"]: totals[t.paper["id"]] for t in transcriptions if totals[t.paper["id"]]}
    progress = Progress("check", groups, enabled=show_progress and len(tasks) > 1)
    claims = []
    if jobs > 1 and len(tasks) > 1:
        # workers get the transcriptions by path: sympy polynomials do not survive pickling intact;
        # forked workers inherit the parent's (no second parse), spawned ones read them once each
        _LOADED.update((str(t.path), t) for t in transcriptions)
        chosen = {id(c) for _, c in tasks}
        work = sorted(((t, group) for t in transcriptions
                       for group in check_groups([c for c in t.claims if id(c) in chosen])),
                      key=lambda item: -certificate_bytes(item[1], proofs))
        with ProcessPoolExecutor(max_workers=jobs) as pool:
            futures = [pool.submit(_check_in_worker, str(t.path), [c.id for c in group], proofs) for t, group in work]
            try:
                for future in as_completed(futures):
                    for entry in future.result():
                        claims.append(entry)
                        progress.done(entry["paper"])
            except BaseException:
                for future in futures:
                    future.cancel()
                raise
    else:
        for t, claim in tasks:
            claims.append(verdict_entry(claim, t, proofs))
            progress.done(claim.paper)
    progress.close()
    claims.sort(key=lambda c: c["id"])
    summary = {t.paper["id"]: {v: 0 for v in VERDICTS} for t in transcriptions}
    for (paper, verdict), count in Counter((c["paper"], c["verdict"]) for c in claims if c["origin"] == "printed").items():
        summary[paper][verdict] = count
    by_origin = {t.paper["id"]: {o: {v: 0 for v in VERDICTS} for o in ORIGINS} for t in transcriptions}
    for (paper, origin, verdict), count in Counter((c["paper"], c["origin"], c["verdict"]) for c in claims).items():
        by_origin[paper][origin][verdict] = count
    return {"format": "subdivcheck-verdicts/1", "complete": only is None,
            "papers": [{k: t.paper.get(k, "") for k in ("id", "title_en", "title_zh", "authors", "venue")}
                       for t in transcriptions],
            "environment": {"python": platform.python_version(), "python-flint": flint.__version__,
                            "sympy": sympy.__version__},
            "summary": summary, "summary_by_origin": by_origin, "claims": claims}


def write_atomically(path: Path, text: str) -> None:
    path.parent.mkdir(parents=True, exist_ok=True)
    handle, temporary = tempfile.mkstemp(dir=path.parent, prefix=path.name, suffix=".tmp")
    with os.fdopen(handle, "w", encoding="utf-8") as stream:
        stream.write(text)
    os.replace(temporary, path)


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--papers", type=Path, default=Path("checks/papers"))
    parser.add_argument("--proofs", type=Path, default=Path("proofs"))
    parser.add_argument("--out", type=Path, default=None,
                        help="verdicts file (default: build/verdicts.json for a full run; with --only, "
                             "the entries are printed and nothing is written unless --out is given)")
    parser.add_argument("--only", action="append", metavar="CLAIM_ID",
                        help="check only this claim (repeatable): print its verdict entry as JSON")
    parser.add_argument("--jobs", type=int, default=os.cpu_count() or 1, help="worker processes")
    args = parser.parse_args(argv)
    out = args.out if args.out is not None or args.only else Path("build/verdicts.json")
    try:
        result = run(args.papers, args.proofs, set(args.only) if args.only else None, max(1, args.jobs),
                     show_progress=not args.only)
    except (TranscriptionError, CheckError, CertificateError, ParseError) as error:
        print(f"check: error: {error}", file=sys.stderr)
        return 1
    if out is None:  # a partial run never replaces the full verdicts: it prints its entries
        entries = result["claims"]
        print(json.dumps(entries[0] if len(entries) == 1 else entries, sort_keys=True, indent=1,
                         ensure_ascii=False))
        return 0
    write_atomically(out, json.dumps(result, sort_keys=True, indent=1, ensure_ascii=False) + "\n")
    counts = ", ".join(f"{paper}: " + ", ".join(f"{n} {v}" for v, n in s.items() if n)
                       for paper, s in result["summary"].items())
    others = sum(n for p in result["summary_by_origin"].values() for o, s in p.items() if o != "printed"
                 for n in s.values())
    scope = "" if result["complete"] else " (partial: --only)"
    print(f"check: {len(result['claims'])} claims verified (printed: {counts}; {others} of other origins) "
          f"-> {out}{scope}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
