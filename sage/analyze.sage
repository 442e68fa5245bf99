# Prover driver of `subdivcheck analyze` (issue #7): derives the analysis certificate of one scheme
# (a mask or refinement rules) and writes it as canonical JSON. Exit status 2 on bad input.
# Run: python sage/sagerun.py sage/analyze.sage --arity A --mask=c0,c1,... [--param t] [--center i]
#      [--rules FILE] --out FILE [--max-level K] [--word-length L] [--polytopes P] [--scan-points S]
import argparse
import sys
from pathlib import Path

from subdivlib import encode
from subdivlib.analyze import analyze, analyze_region, scheme_from_mask, scheme_from_rules
from subdivlib.definitions import DefinitionError
from subdivlib.smoothness import Limits

parser = argparse.ArgumentParser(prog="analyze.sage")
parser.add_argument("--arity", type=int)
parser.add_argument("--mask")
parser.add_argument("--param")
parser.add_argument("--center", type=int)
parser.add_argument("--rules", type=Path)
parser.add_argument("--out", type=Path, required=True)
parser.add_argument("--max-level", type=int, default=6)
parser.add_argument("--word-length", type=int, default=Limits.word_length)
parser.add_argument("--polytopes", type=int, default=Limits.max_polytopes)
parser.add_argument("--scan-points", type=int, default=Limits.scan_points)
parser.add_argument("--box")
args = parser.parse_args()
try:
    if args.rules is not None:
        scheme = scheme_from_rules(args.rules)
    else:
        scheme = scheme_from_mask(args.arity, (args.mask or "").split(","), args.center, args.param)
    limits = Limits(scan_points=args.scan_points, word_length=args.word_length, max_polytopes=args.polytopes)
    if scheme.ring.ngens() == 2:
        box = None
        if args.box is not None:
            from subdivlib.expression import parse_expression
            ends = [parse_expression(v, QQ, "--box") for v in args.box.split(",")]
            if len(ends) != 4:
                raise DefinitionError("--box: four numbers x_lo,x_hi,y_lo,y_hi")
            if ends[1] <= ends[0] or ends[3] <= ends[2]:
                raise DefinitionError(f"--box: the box {args.box} has zero area")
            box = [ends[:2], ends[2:]]
        body = analyze_region(scheme, box)
    else:
        body = analyze(scheme, limits, args.max_level)
except DefinitionError as error:
    print(f"analyze: {error}", file=sys.stderr)
    sys.exit(2)
encode.write(args.out, body)
