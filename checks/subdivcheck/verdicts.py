"""The trusted core's verdict on one claim: load its certificate, re-verify it with its kind's check,
compare with the published value and apply the verdict rules (docs/DESIGN.md, "Claim identifiers and
verdicts"). The run over all claims, its worker processes, progress and the verdicts file are the
front end's (``subdivcheck.run``; ``python -m subdivcheck.verdicts`` runs it).
"""
from __future__ import annotations

import dataclasses
import json
import sys
from pathlib import Path

from .exact import CertificateError
from .expr import ParseError
from .kinds import REFERENCES, registry
from .outcome import VERDICTS, Outcome
from .scheme import verify_mask
from .transcription import MULTI_SCHEME, NO_CERTIFICATE, Claim, SchemeEntry, TranscriptionError

FORMAT = "subdivcheck-certificate/1"
COMPARE = registry()  # claim kind -> its check (each kind module registers its own)


class CheckError(RuntimeError):
    pass


def certificate_path(proofs: Path, claim_id: str) -> Path:
    paper, place = claim_id.split(":", 1)
    return proofs / paper / f"{place}.json"


def load_certificate(path: Path, claim: Claim, scheme: SchemeEntry) -> dict:
    try:
        data = json.loads(path.read_text(encoding="utf-8"))
    except FileNotFoundError:
        raise CheckError(f"{path}: missing certificate for {claim.id} (run `make derive`)") from None
    except (OSError, json.JSONDecodeError, UnicodeDecodeError) as error:
        raise CheckError(f"{path}: unreadable certificate for {claim.id}: {error}") from None
    expected = {"format": FORMAT, "claim": claim.id, "kind": claim.kind, "scheme": claim.scheme}
    for key, value in expected.items():
        if not isinstance(data, dict) or data.get(key) != value:
            raise CheckError(f"{path}: certificate field {key!r} is not {value!r}")
    if scheme is not None:  # statements about formulas (kinds/proof.py) have no scheme
        verify_mask(data, scheme)
    return data


def counterexample(claim: Claim, outcome: Outcome, certificate: dict) -> object:
    """The certified counterexample a ``refuted`` verdict rests on: the kind's ``counterexample``
    field, or for continuity certificates (kinds/smoothness.py, point_smoothness.py) a refuted cell,
    a failed division or a failing level."""
    if outcome.extra.get("counterexample"):
        return outcome.extra["counterexample"]
    if claim.kind == "continuity":
        cells = [c for r in certificate.get("refutations", []) for c in r.get("cells", []) if c.get("refuted")]
        return cells or (certificate.get("divisible") is False)
    if claim.kind == "special_continuity":  # kinds/point_smoothness.py: the first level that fails
        return [v["fails"] for v in certificate.get("values", []) if v.get("fails")]
    return None


def check_claim(claim: Claim, scheme: SchemeEntry | dict[str, SchemeEntry], proofs: Path) -> dict:
    """One claim's verdict entry (``scheme``: the listed schemes for a kind in MULTI_SCHEME).

    A certificate that fails a check (CertificateError, or an expression that does not parse) does
    not verify; any other exception while checking (KeyError, TypeError, IndexError, an error
    inside sympy, ...) is a checker defect: the certificate was malformed in a way no check names,
    or the checker has a bug. Both stop the run; the message says which it was. Verdict rules beyond
    the kinds (checks/FORMAT.md, "Origins and verdicts"): an ``erratum`` needs the transcriber's
    ``source`` and ``severity``, a ``refuted`` a certified counterexample."""
    if claim.kind in NO_CERTIFICATE:
        return _entry(claim, Outcome("open", "", None, None, None, str(claim.published["reason"])), None)
    path = certificate_path(proofs, claim.id)
    try:
        certificate = load_certificate(path, claim, None if claim.kind in MULTI_SCHEME else scheme)
        if claim.kind in REFERENCES:
            certificate["referenced"] = {
                instance[key]: load_certificate(
                    certificate_path(proofs, str(instance[key])),
                    dataclasses.replace(claim, id=str(instance[key]), kind=key, scheme=str(instance["scheme"])),
                    scheme[str(instance["scheme"])])
                for instance in certificate["instances"] for key in REFERENCES[claim.kind]}
        outcome = COMPARE[claim.kind](claim, scheme, certificate)
    except (TranscriptionError, CheckError):
        raise
    except (CertificateError, ParseError) as error:
        raise CheckError(f"{path}: certificate for {claim.id} does not verify: {error}") from None
    except Exception as error:  # noqa: BLE001 (every other exception is a defect, named as such)
        raise CheckError(f"{path}: checker defect while checking {claim.id}: "
                         f"{type(error).__name__}: {error}") from None
    assert outcome.verdict in VERDICTS
    if outcome.verdict == "erratum" and not (claim.source and claim.severity):
        raise CheckError(f"{claim.id}: verdict erratum, but the transcription gives no 'source' and 'severity'")
    if outcome.verdict == "refuted" and not counterexample(claim, outcome, certificate):
        raise CheckError(f"{claim.id}: verdict refuted without a counterexample in {path}")
    return _entry(claim, outcome, path.as_posix())


def _entry(claim: Claim, outcome: Outcome, certificate: str | None) -> dict:
    judgement = {"source": claim.source, "severity": claim.severity} if outcome.verdict == "erratum" else {}
    return {"id": claim.id, "paper": claim.paper, "location": claim.location, "statement": claim.statement,
            "kind": claim.kind, "origin": claim.origin, "printed": claim.printed, "verdict": outcome.verdict,
            "published": outcome.published, "derived": outcome.derived,
            "published_tex": outcome.published_tex, "derived_tex": outcome.derived_tex,
            "certificate": certificate, "note": outcome.note, "transcriber_note": claim.note, **judgement,
            **outcome.extra}


def schemes_of(claim: Claim, schemes: dict[str, SchemeEntry]) -> SchemeEntry | dict[str, SchemeEntry] | None:
    """The scheme a claim is about, or for a kind in MULTI_SCHEME the listed schemes by key."""
    if claim.kind in MULTI_SCHEME:
        return {key: schemes[key] for key in claim.options["schemes"]}
    return schemes.get(claim.scheme)


if __name__ == "__main__":  # the front end, above the core (it imports this module, never the reverse)
    from .run import main

    sys.exit(main())
