"""The ``subdivcheck`` command (issue #7).

``subdivcheck analyze`` runs the prover (``sage/analyze.sage``, in a subprocess: the checker imports
nothing from ``sage/``) on a mask or on refinement rules, then re-verifies the certificate with the
checker (``analysis.verify``) and prints only what was re-verified. ``subdivcheck check FILE``
re-verifies a certificate written by ``analyze --certificate FILE``.

Exit status: 0 for an answer (a non-convergent scheme is an answer), 2 for bad input, 1 for a
certificate that does not verify (or a prover failure).
"""
from __future__ import annotations

import argparse
import json
import os
import shutil
import subprocess
import sys
import tempfile
from pathlib import Path
from typing import Any

from . import analysis, figures_region, region
from .exact import CertificateError

ROOT = Path(__file__).resolve().parents[2]


def _parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(prog="subdivcheck", description="Certified analysis of univariate subdivision schemes.")
    commands = parser.add_subparsers(dest="command", required=True)
    a = commands.add_parser("analyze", help="analyze a scheme given by its mask or its refinement rules")
    source = a.add_mutually_exclusive_group(required=True)
    source.add_argument("--mask", help='coefficients "c0,c1,..." (rationals; polynomials in the --param)')
    source.add_argument("--rules", type=Path, help="a TOML file with arity, parameter and rules (transcription format)")
    a.add_argument("--arity", type=int, help="the arity a >= 2 (with --mask)")
    a.add_argument("--param", help="the name of the parameter in the coefficients, or two names a,b (a region)")
    a.add_argument("--box", help="with two parameters: the studied box x_lo,x_hi,y_lo,y_hi (default: searched)")
    a.add_argument("--plot", type=Path, help="with two parameters: write the region's figure (.pdf or .png)")
    a.add_argument("--center", type=int, help="the index of the mask's centre (default: the middle entry)")
    a.add_argument("--json", action="store_true", help="print the answers as JSON")
    a.add_argument("--certificate", type=Path, help="write the certificate to this file")
    a.add_argument("--max-level", type=int, default=6, help="highest continuity level examined (default 6)")
    a.add_argument("--word-length", type=int, default=8, help="exhaustive product search depth (default 8)")
    a.add_argument("--polytopes", type=int, default=260, help="polytope constructions per level (default 260)")
    a.add_argument("--scan-points", type=int, default=160, help="parameter values scanned per level (default 160)")
    c = commands.add_parser("check", help="re-verify a certificate written by analyze --certificate")
    c.add_argument("file", type=Path)
    c.add_argument("--json", action="store_true", help="print the answers as JSON")
    return parser


def _joined(argv: list[str]) -> list[str]:
    """``--mask -1/16,0,...`` as ``--mask=-1/16,0,...`` (argparse takes a leading minus for an option);
    the same for ``--box``."""
    out, i = [], 0
    while i < len(argv):
        if argv[i] in ("--mask", "--box") and i + 1 < len(argv):
            out.append(f"{argv[i]}={argv[i + 1]}")
            i += 2
        else:
            out.append(argv[i])
            i += 1
    return out


def _fail(message: str, status: int) -> int:
    print(f"subdivcheck: {message}", file=sys.stderr)
    return status


def _prove(args: argparse.Namespace, out: Path) -> int:
    command = [sys.executable, str(ROOT / "sage" / "sagerun.py"), str(ROOT / "sage" / "analyze.sage"),
               "--out", str(out), "--max-level", str(args.max_level), "--word-length", str(args.word_length),
               "--polytopes", str(args.polytopes), "--scan-points", str(args.scan_points)]
    if args.rules is not None:
        command += ["--rules", str(args.rules.resolve())]
    else:
        if args.arity is None:
            raise ValueError("--arity is required with --mask")
        command += ["--arity", str(args.arity), f"--mask={args.mask}"]
        if args.param is not None:
            command += ["--param", args.param]
        if args.center is not None:
            command += ["--center", str(args.center)]
        if args.box is not None:
            command += [f"--box={args.box}"]
    env = {**os.environ, "DOT_SAGE": os.environ.get("DOT_SAGE", str(ROOT / ".sage"))}
    return subprocess.run(command, env=env).returncode


def _load(path: Path) -> dict:
    try:
        return json.loads(path.read_text(encoding="utf-8"))
    except (OSError, UnicodeDecodeError, json.JSONDecodeError) as error:
        raise CertificateError(f"unreadable certificate: {error}") from None


def _verified(path: Path) -> dict[str, Any]:
    try:
        certificate = _load(path)
        if isinstance(certificate, dict) and certificate.get("format") == region.ANALYSIS_FORMAT:
            return region.analysis_answers(certificate)
        return analysis.answers(analysis.verify(certificate))
    except (CertificateError, KeyError, TypeError, ValueError, IndexError, AttributeError) as error:
        raise CertificateError(f"{path}: the certificate does not verify: {error}") from None


def summary(a: dict[str, Any]) -> str:
    """The readable answer."""
    lines = [f"arity {a['arity']}, mask {', '.join(a['mask'])} (first index {a['mask_low']})"
             + (f", parameter {a['parameter']}" if a["parameter"] else "")]
    lines.append(f"sum rules (factors sigma_a): {a['sum_rules']}; generation degree {a['generation_degree']}")
    lines.append(f"reproduction degree {a['reproduction_degree']} for the parametrization shift tau = {a['tau']}")
    k = a["huang_criterion_k"]
    lines.append("Huang's local-matrix criterion: " + ("not applicable to this mask" if k is None else
                 "fails at every level" if k < 0 else f"admits at most C^{k}"))
    if a["parameter"] is None:
        if a["convergent"] is False:
            lines.append("not convergent: C^0 is certified false")
        else:
            smooth = "nothing certified" if a["smooth_k"] is None else f"C^{a['smooth_k']} certified"
            fails = "" if a["not_smooth_k"] is None else f", C^{a['not_smooth_k']} certified false"
            lines.append(f"smoothness (exact criterion): {smooth}{fails}")
        lines.append(f"  how: {a['reason']}")
        if a.get("holder_value"):
            value = a["holder_value"]
            lines.append(f"Hoelder exponent {value['exact']} = {value['decimal']} (exact: the joint spectral radius "
                         f"is attained), in [{a['holder_lower']}, {a['holder_upper']}]")
        elif a["holder_lower"] is not None:
            lines.append(f"Hoelder exponent in [{a['holder_lower']}, {a['holder_upper']}]")
    for r in a.get("ranges", []):
        holds = " U ".join(_interval(i) for i in r["truth"]["holds"]) or "nowhere"
        fails = " U ".join(f"({_end(lo, '-oo')}, {_end(hi, 'oo')})" for lo, hi in r["fails"]) or "nowhere"
        undecided = " U ".join(_interval(i) for i in r["truth"]["undecided"]) or "nowhere"
        lines.append(f"C^{r['k']}: certified on {holds}; certified false on {fails}; undecided on {undecided}")
        if r.get("unclosed_reason"):
            lines.append(f"  ends not closed ({undecided}): {r['unclosed_reason']}")
    return "\n".join(lines)


def _interval(i: dict) -> str:
    """An interval of an exact set, with decimal ends."""
    return (("[" if i["lo"]["closed"] else "(") + i["lo"]["decimal"] + ", " + i["hi"]["decimal"]
            + ("]" if i["hi"]["closed"] else ")"))


def _end(value: Any, infinite: str) -> str:
    return infinite if value is None else value["decimal"]


def _print(answers: dict[str, Any], as_json: bool) -> None:
    text = region.summary(answers) if "region" in answers else summary(answers)
    print(json.dumps(answers, indent=1, sort_keys=True) if as_json else text)


def _plot(path: Path, answers: dict[str, Any], certificate: Path) -> None:
    """The two-parameter figure, as PDF or (by the extension) PNG."""
    entry = {"id": "the given mask", "region": answers["region"]}
    cert = _load(certificate)
    if path.suffix.lower() == ".pdf":
        figures_region.write_region_pdf(entry, cert, path)
        return
    with tempfile.TemporaryDirectory(prefix="subdivcheck-plot-") as tmp:
        pdf = Path(tmp) / "region.pdf"
        figures_region.write_region_pdf(entry, cert, pdf)
        subprocess.run(["pdftoppm", "-png", "-r", "200", "-singlefile", str(pdf), str(Path(tmp) / "region")], check=True)
        shutil.copyfile(Path(tmp) / "region.png", path)


def main(argv: list[str] | None = None) -> int:
    args = _parser().parse_args(_joined(list(sys.argv[1:] if argv is None else argv)))
    if args.command == "check":
        try:
            _print(_verified(args.file), args.json)
        except CertificateError as error:
            return _fail(str(error), 1)
        return 0
    if args.plot is not None and (args.plot.suffix.lower() not in (".pdf", ".png") or "," not in (args.param or "")):
        return _fail("--plot: needs two parameters (--param a,b) and a .pdf or .png file name", 2)
    with tempfile.TemporaryDirectory(prefix="subdivcheck-") as tmp:
        out = Path(tmp) / "analysis.json"
        try:
            status = _prove(args, out)
        except ValueError as error:
            return _fail(str(error), 2)
        if status != 0:
            return status if status == 2 else _fail("the prover failed", 1)
        try:
            answers = _verified(out)
        except CertificateError as error:
            return _fail(str(error), 1)
        if args.certificate is not None:
            args.certificate.parent.mkdir(parents=True, exist_ok=True)
            shutil.copyfile(out, args.certificate)
        if args.plot is not None:
            _plot(args.plot, answers, out)
    _print(answers, args.json)
    return 0


if __name__ == "__main__":
    sys.exit(main())
