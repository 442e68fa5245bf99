"""Figures of the report, drawn by pgfplots from data tables written here (vector graphics).

Every figure is computed from the certificates that the verdicts name, the same files as the
tables cite, so a figure cannot disagree with a table:

- eigenvalue moduli: for each one-parameter scheme with ``criterion`` certificates, the moduli
  of the roots of the exact characteristic polynomials of its local matrices, ordered by size,
  sampled against the parameter, with the thresholds ``1/a^j``, the exact sets on which Step 4
  holds (derived: thick) and the published sets (thin);
- JSR bounds: for each scheme with ``continuity`` certificates, one panel per level ``k``: the
  certified upper bounds (a polytope norm on each parameter piece) and lower bounds (products
  ``T_w`` with ``rho(T_w)^(1/|w|)``) of the joint spectral radius of the level-``k`` difference
  scheme against the parameter, beside the proved, refuted and published ranges;
- basic limit functions: for each scheme at its special parameter values (the certificates'
  ``special`` lists) or without a parameter, the limit of the delta sequence and its divided
  differences, up to the order the certificates support.

The pictures go into one standalone document (``paper/figures.tex`` inputs ``figures-body.tex``,
one page per picture), compiled once; the report includes its pages with their captions.
Floating point is used for drawing only: sampled parameter values are exact rationals, roots are
rigorous enclosures (python-flint) whose midpoints are drawn, limit functions are float iterates.
"""
from __future__ import annotations

import math
import re
from dataclasses import dataclass, field
from fractions import Fraction
from typing import Any

from . import figures_region
from . import report_certs as C
from . import report_tex as T

SAMPLES = 200  # parameter samples per eigenvalue figure (between this and twice)
JSR_SAMPLES = 100  # parameter samples per lower-bound curve
MAX_WORDS = 3  # refuting products drawn per level
LIMIT_POINTS = 20000  # at least this many points of the last subdivision level
DRAWN_POINTS = 400  # at most this many drawn per limit-function curve
LEVEL_COLORS = ("lvl0", "lvl1", "lvl2", "lvl3", "lvl4", "lvl5")


@dataclass
class Figure:
    label: str
    claims: list[str]  # the claims it illustrates; it is placed beside the first
    picture: str  # a tikzpicture, typeset in the figures document
    caption: str
    short: str
    data: dict[str, str] = field(default_factory=dict)  # file name -> table text
    page: int = 0  # its page in the figures document, from 1

    def tex(self) -> str:
        """The figure in the report, where it is placed (not floating: beside its claims): the
        page of the figures document, its caption and label, kept on one page."""
        return "\n".join([r"\par\medskip\noindent\begin{minipage}{\linewidth}\centering",
                          rf"\includegraphics[page={self.page}]{{figures.pdf}}",
                          rf"\captionof{{figure}}[{self.short}]{{{self.caption}}}"
                          rf"\label{{{self.label}}}", r"\end{minipage}\par\medskip", ""])


# ------------------------------------------------------------------ certificate data

# ------------------------------------------------------------------ shared helpers

def num(v: float) -> str:
    """A coordinate for pgfplots (fixed, reproducible text)."""
    if v != v or math.isinf(v):
        return "nan"
    return f"{v:.6g}"


def simplify(points: list[tuple[float, float]], sx: float, sy: float, logy: bool = False,
             tol: float = 0.0012) -> list[tuple[float, float]]:
    """Drop points within ``tol`` (a fraction of the axis size ``sx`` by ``sy``) of the polyline
    through the others (Ramer-Douglas-Peucker, per run between gaps): fewer coordinates for
    pgfplots, the same drawing. A gap (NaN) is kept as one NaN point."""
    def key(p: tuple[float, float]) -> tuple[float, float]:
        return p[0] / sx, (math.log(p[1]) if logy else p[1]) / sy

    out: list[tuple[float, float]] = []
    run: list[tuple[float, float]] = []
    for p in points + [(math.nan, math.nan)]:
        if p[1] == p[1] and (not logy or p[1] > 0):
            run.append(p)
            continue
        if run:
            keep = [False] * len(run)
            keep[0] = keep[-1] = True
            stack = [(0, len(run) - 1)]
            while stack:
                i, j = stack.pop()
                (x0, y0), (x1, y1) = key(run[i]), key(run[j])
                dx, dy = x1 - x0, y1 - y0
                norm = math.hypot(dx, dy) or 1e-300
                best, index = -1.0, -1
                for k in range(i + 1, j):
                    xk, yk = key(run[k])
                    d = abs(dy * (xk - x0) - dx * (yk - y0)) / norm
                    if d > best:
                        best, index = d, k
                if best > tol:
                    keep[index] = True
                    stack += [(i, index), (index, j)]
            out += [q for q, k in zip(run, keep) if k]
        if out and out[-1][1] == out[-1][1]:
            out.append((p[0] if p[0] == p[0] else out[-1][0], math.nan))
        run = []
    while out and out[-1][1] != out[-1][1]:
        out.pop()
    return out


def table(points: list[tuple[float, float]]) -> str:
    return "x y\n" + "".join(f"{num(x)} {num(y)}\n" for x, y in points)


def threshold_tex(a: int, j: int) -> str:
    return "1" if j == 0 else rf"\frac{{1}}{{{a ** j}}}" if a ** j < 1000 else rf"{a}^{{-{j}}}"


def scheme_name(scheme: str) -> str:
    """A scheme in a caption: in words where it has them ("the four-point scheme"), else its
    identifier in typewriter type."""
    words = T.scheme_words(scheme)
    return T.text(words) if words != scheme else T.code(scheme)


def cert_names(paths: list[str | None], most: int = 3) -> str:
    """The certificates a figure is drawn from: up to ``most`` by name, else their number and
    folder (each file is named by its claim's place)."""
    names = sorted({(p or "").removeprefix("proofs/") for p in paths if p})
    if len(names) <= most:
        return ", ".join(T.code(n) for n in names)
    folders = sorted({n.rpartition("/")[0] for n in names})
    return (f"{len(names)} certificate files in "
            + " and ".join(T.code(f"proofs/{f}/") for f in folders)
            + " (each named by its claim's place)")


def plot_range(marks: list[float], margin: float = 0.18) -> tuple[float, float]:
    lo, hi = (min(marks), max(marks)) if marks else (-1.0, 1.0)
    span = max(hi - lo, 0.1 * max(abs(lo), abs(hi)), 1e-3)
    return lo - margin * span, hi + margin * span


def samples(xmin: float, xmax: float, n: int, extra: list[float]) -> list[Fraction]:
    """About n dyadic rationals k/2^p covering [xmin, xmax] (small denominators keep the exact
    evaluation cheap), and the given points in it rounded to 2^-24."""
    p = max(0, math.ceil(math.log2(n / max(xmax - xmin, 1e-9))))
    lo, hi = math.floor(xmin * 2**p), math.ceil(xmax * 2**p)
    grid = {Fraction(k, 2**p) for k in range(lo, hi + 1)}
    return sorted(grid | {Fraction(round(m * 2**24), 2**24) for m in extra if xmin < m < xmax})


def vline(style: str, x: float, y0: str, y1: str) -> str:
    return rf"\draw[{style}] (axis cs:{num(x)},{y0}) -- (axis cs:{num(x)},{y1});"


def clipped(x0: float, x1: float, lo: float, hi: float) -> tuple[float, float] | None:
    """[x0, x1] cut to a little more than the axis range [lo, hi] (TeX cannot draw far outside
    it), or None if nothing of it is visible."""
    pad = 0.02 * (hi - lo)
    x0, x1 = max(x0, lo - pad), min(x1, hi + pad)
    return (x0, x1) if x0 <= x1 and x1 >= lo and x0 <= hi else None


def bar(style: str, x0: float, x1: float, rel: float, lo: float, hi: float) -> str:
    """A horizontal bar at a relative height of the axis (nothing if outside [lo, hi])."""
    cut = clipped(x0, x1, lo, hi)
    if cut is None:
        return ""
    return (rf"\draw[{style}] ({{axis cs:{num(cut[0])},0}} |- {{rel axis cs:0,{rel}}}) -- "
            rf"({{axis cs:{num(cut[1])},0}} |- {{rel axis cs:0,{rel}}});")


def segment(style: str, x0: float, x1: float, y: str, lo: float, hi: float) -> str:
    cut = clipped(x0, x1, lo, hi)
    if cut is None:
        return ""
    return rf"\draw[{style}] (axis cs:{num(cut[0])},{y}) -- (axis cs:{num(cut[1])},{y});"


# ------------------------------------------------------------------ eigenvalue moduli

def eigen_curves(matrices: list[tuple[int, C.Bivariate]], xmin: float, xmax: float,
                 marks: list[float], ymin: float, ymax: float, stem: str
                 ) -> tuple[dict[str, str], list[str], int]:
    """Data tables and plot commands of the sorted moduli over [xmin, xmax]."""
    ts = samples(xmin, xmax, SAMPLES, marks)
    tables, plots = {}, []
    for index, (order, chi) in enumerate(matrices):
        rows = [(float(t), C.moduli(chi, t)) for t in ts]
        style = "curve" if index == 0 else "curvetwo"
        joined: list[tuple[float, float]] = []  # all curves of the matrix, gaps between
        for i in range(order):
            pts = [(t, min(ms[i], ymax * 2) if ms[i] >= ymin / 2 else math.nan)
                   for t, ms in rows if len(ms) > i]
            joined += simplify(pts, xmax - xmin, math.log(ymax / ymin), True) + [(math.nan,) * 2]
        fname = f"{stem}{index}.dat"
        tables[fname] = table(joined[:-1])
        plots.append(rf"\addplot[{style}] table {{{fname}}};")
    return tables, plots, len(ts)


def eigen_figure(paper: str, scheme: str, levels: list[C.Level], cert: dict[str, Any],
                 specials: list[Fraction]) -> Figure:
    a, name = int(cert["arity"]), str(cert["parameter"])
    matrices = [(int(m["order"]), C.bivariate(m["charpoly"])) for m in cert["matrices"]]
    top = max(lv.level for lv in levels)
    published = {lv.claim: C.published_bounds(lv.published) or [] for lv in levels}

    def ends(lv: C.Level) -> list[float]:
        out = [C.value(e) for piece in lv.pieces for e in piece if e is not None]
        return out + [e for lo, hi in published[lv.claim] for e in (lo, hi) if e is not None]
    marks = [x for lv in levels for x in ends(lv)] + [float(v) for v in specials]
    xmin, xmax = plot_range(marks or [C.value(c) for c in cert.get("candidates") or []])
    ymin = a ** -(top + 2.0)
    ymax = 1.0
    for order, chi in matrices:  # the largest modulus at the ends and the middle
        for t in (xmin, (xmin + xmax) / 2, xmax):
            ymax = max([ymax] + chi.moduli(Fraction(t).limit_denominator(2**20))[:1])
    ymax = min(ymax * 1.25, 4.0)
    # levels whose sets are narrow get a second panel, zoomed on them
    narrow = [lv for lv in levels if ends(lv) and max(ends(lv)) - min(ends(lv))
              < 0.06 * (xmax - xmin)]
    zoom = plot_range([x for lv in narrow for x in ends(lv)], 0.5) if narrow else None
    tables, plots, count = eigen_curves(matrices, xmin, xmax, marks, ymin, ymax,
                                        f"{paper}-{scheme}-eig")
    panels = [(xmin, xmax, plots, "main")]
    if zoom:
        extra, zplots, zcount = eigen_curves(matrices, *zoom, marks, ymin, ymax,
                                             f"{paper}-{scheme}-zoom")
        tables.update(extra)
        count += zcount
        panels.append((*zoom, zplots, "zoom"))

    def draw(x0: float, x1: float) -> list[str]:
        out = [rf"\draw[threshold] (axis cs:{num(x0)},{num(a ** -j)}) -- "
               rf"(axis cs:{num(x1)},{num(a ** -j)});" for j in range(top + 1)]
        for lv in levels:
            y, color = a ** -lv.level, LEVEL_COLORS[lv.level % len(LEVEL_COLORS)]
            for lo_e, hi_e in lv.pieces:
                p0 = x0 if lo_e is None else C.value(lo_e)
                p1 = x1 if hi_e is None else C.value(hi_e)
                if lo_e is not None and lo_e is hi_e:
                    if x0 <= p0 <= x1:
                        out.append(rf"\fill[{color}] (axis cs:{num(p0)},{num(y)}) "
                                   r"circle[radius=2pt];")
                    continue
                out.append(segment(f"derived, {color}", p0, p1, num(y), x0, x1))
                out += [vline(f"endpoint, {color}", x, num(ymin), num(y))
                        for x, end in ((p0, lo_e), (p1, hi_e)) if end is not None and x0 <= x <= x1]
            for q0, q1 in published[lv.claim]:
                out.append(segment("published", x0 if q0 is None else q0, x1 if q1 is None else q1,
                                   num(y * a ** 0.18), x0, x1))
        for v in specials:
            if x0 < v < x1:
                out.append(vline("special", float(v), num(ymin), num(ymax)))
                out.append(rf"\node[special label] at (axis cs:{num(float(v))},{num(ymax)}) "
                           rf"{{${C.param_tex(name)} = {slash(v)}$}};")
        return out
    ticks = ",".join(num(a ** -j) for j in range(top + 2))
    labels = ",".join("$%s$" % threshold_tex(a, j) for j in range(top + 2))
    legend = [rf"\addlegendimage{{curve}}\addlegendentry{{$|\lambda_i|$ of $\bar M$ "
              rf"(order {matrices[0][0]})}}"]
    if len(matrices) > 1:
        legend.append(rf"\addlegendimage{{curvetwo}}\addlegendentry{{$|\bar\lambda_i|$ of "
                      rf"$\bar{{\bar M}}$ (order {matrices[1][0]})}}")
    legend += [rf"\addlegendimage{{derived, {LEVEL_COLORS[j % len(LEVEL_COLORS)]}}}"
               rf"\addlegendentry{{Step 4 holds, level {j}}}"
               for j in sorted({lv.level for lv in levels})]
    if any(published.values()):
        legend.append(r"\addlegendimage{published}\addlegendentry{published range}")
    body = [r"\begin{tikzpicture}"]
    for x0, x1, plotted, role in panels:
        where = ("" if role == "main" else
                 r"at={(main.south west)}, anchor=north west, yshift=-1.7cm, height=5.2cm, "
                 r"title={zoomed on the narrow sets}, ")
        body += [rf"\begin{{semilogyaxis}}[eigaxis, name={role}, {where}xmin={num(x0)}, "
                 rf"xmax={num(x1)}, ymin={num(ymin)}, ymax={num(ymax)}, ytick={{{ticks}}}, "
                 rf"yticklabels={{{labels}}}, xlabel={{${C.param_tex(name)}$}}, "
                 rf"ylabel={{modulus}}]",
                 *(legend if role == "main" else []), *plotted,
                 *(line for line in draw(x0, x1) if line),
                 r"\end{semilogyaxis}"]
    picture = "\n".join(body + [r"\end{tikzpicture}"])
    plural = len(matrices) > 1
    sets = "; ".join(rf"level {lv.level}: ${C.set_tex(lv.pieces)}$ (\claimplace{{{lv.claim}}})"
                     for lv in sorted(levels, key=lambda lv: lv.level))
    caption = (
        rf"Moduli of the eigenvalues of the local subdivision matri{'ces' if plural else 'x'} "
        rf"of {scheme_name(scheme)} against ${C.param_tex(name)}$, largest first, from the exact "
        rf"characteristic polynomial{'s' if plural else ''} in "
        rf"{cert_names([lv.certificate for lv in levels])} ({count} parameter values"
        + (", the lower panel zoomed" if zoom else "") + "). "
        rf"Grey lines: the thresholds $1/a^j$ ($a = {a}$). Thick segment on the line $1/a^j$: "
        rf"the exact set where Huang's Step~4 holds at level $j$ (the first $j+1$ moduli are "
        rf"$1, \dots, 1/a^j$ and all others lie below the line), its endpoints dotted; thin bar "
        rf"above it: the range the paper states. Exact sets: {sets}.")
    return Figure(f"fig:eig:{paper}:{scheme}", [lv.claim for lv in levels], picture, caption,
                  f"Eigenvalue moduli of the local matrices of {scheme_name(scheme)}", tables)


# ------------------------------------------------------------------ JSR bounds

@dataclass
class Bounds:
    """What one ``continuity`` certificate says about the level-k difference scheme."""
    claim: str
    certificate: str | None
    level: int
    pieces: list[tuple[float, float, float]]  # closed parameter interval, JSR <= gamma
    words: list[tuple[list[int], C.Bivariate]]  # product, its characteristic polynomial
    refuted: list[tuple[float | None, float | None]]  # open cells where rho(T_w) >= 1
    published: str | None
    place: str  # the claim's place in its paper, as LaTeX text ("Theorem 3, item 2")


def bounds(claim: dict[str, Any], cert: dict[str, Any]) -> Bounds:
    pieces = [(float(C.fraction(p["interval"][0])), float(C.fraction(p["interval"][1])),
               float(C.fraction(p["gamma"]))) for p in cert.get("pieces") or []]
    words, refuted = [], []
    for r in cert.get("refutations") or []:
        words.append(([int(e) for e in r["word"]], C.bivariate(r["charpoly"])))
        refuted += C.refuted_cells(r, C.value)
    if not pieces and not words:
        raise ValueError("no pieces and no refutations")
    return Bounds(claim["id"], claim.get("certificate"), int(cert["level"]), sorted(pieces),
                  words, refuted, claim.get("published"), short_place(claim))


def merged(intervals: list[tuple[float, float]]) -> list[tuple[float, float]]:
    out: list[list[float]] = []
    for lo, hi in sorted(intervals):
        if out and lo <= out[-1][1] + 1e-12:
            out[-1][1] = max(out[-1][1], hi)
        else:
            out.append([lo, hi])
    return [(lo, hi) for lo, hi in out]


def jsr_figure(paper: str, scheme: str, items: list[Bounds], name: str,
               specials: list[Fraction]) -> Figure:
    """One panel per level k, each on its own parameter range: the bounds of the certificate
    with the most pieces (steps: upper bounds; curve: lower bounds), the proved and refuted
    ranges of all the level's certificates, and one bar per claim for the published range."""
    by_level: dict[int, list[Bounds]] = {}
    for b in items:
        by_level.setdefault(b.level, []).append(b)
    tables, panels = {}, []
    for level, group in sorted(by_level.items()):
        color = LEVEL_COLORS[level % len(LEVEL_COLORS)]
        main = max(group, key=lambda b: (len(b.pieces), len(b.words)))
        published = [(b, C.published_bounds(b.published) or []) for b in group]
        marks = [x for b in group for p in b.pieces for x in p[:2]]
        marks += [e for _, bounds_ in published for lo, hi in bounds_ for e in (lo, hi)
                  if e is not None]
        xmin, xmax = plot_range(marks, 0.15)
        steps: list[tuple[float, float]] = []
        for lo, hi, gamma in main.pieces:
            cut = clipped(lo, hi, xmin, xmax)
            if cut is None:
                continue
            if steps and abs(steps[-1][0] - cut[0]) > 1e-12:
                steps.append((steps[-1][0], math.nan))
            steps += [(cut[0], gamma), (cut[1], gamma)]
        lower = []
        for t in samples(xmin, xmax, JSR_SAMPLES, []):
            best = max((C.moduli(chi, t)[:1] or [0.0])[0] ** (1 / max(len(w), 1))
                       for w, chi in main.words[:MAX_WORDS]) if main.words else math.nan
            lower.append((float(t), best))
        finite = [y for _, y in steps + lower if y == y]
        ymin = max(0.0, min(finite + [1.0]) - 0.05)
        ymax = min(max(finite + [1.0]), 1.6) + 0.12 + 0.07 * len(group)
        up = f"{paper}-{scheme}-jsr{level}-upper.dat"
        low = f"{paper}-{scheme}-jsr{level}-lower.dat"
        tables[up] = table(simplify(steps, xmax - xmin, ymax - ymin))
        tables[low] = table(simplify([(x, y if y <= ymax + 0.5 else math.nan) for x, y in lower],
                                     xmax - xmin, ymax - ymin))
        body = [rf"\nextgroupplot[xmin={num(xmin)}, xmax={num(xmax)}, ymin={num(ymin)}, "
                rf"ymax={num(ymax)}, ylabel={{JSR, $C^{{{level}}}$}}]",
                rf"\draw[threshold] (axis cs:{num(xmin)},1) -- (axis cs:{num(xmax)},1);"]
        if main.words:
            body.append(rf"\addplot[lowerbound] table {{{low}}};")
        if main.pieces:
            body.append(rf"\addplot[upperbound, {color}] table {{{up}}};")
        for lo, hi in merged([(p[0], p[1]) for b in group for p in b.pieces]):
            body.append(bar(f"proved, {color}", lo, hi, 0.94, xmin, xmax))
        for lo, hi in merged([(xmin - 1 if lo is None else lo, xmax + 1 if hi is None else hi)
                              for b in group for lo, hi in b.refuted]):
            body.append(bar("refuted", lo, hi, 0.875, xmin, xmax))
        for row, (b, bounds_) in enumerate(published):
            rel = 0.80 - 0.1 * row
            for p0, p1 in bounds_:
                cut = clipped(xmin if p0 is None else p0, xmax if p1 is None else p1, xmin, xmax)
                if cut is None:
                    continue
                body.append(bar("published", *cut, rel, xmin, xmax))
                body.append(rf"\node[bar label] at ({{axis cs:{num(min(cut[1], xmax))},0}}"
                            rf" |- {{rel axis cs:0,{rel}}}) {{{b.place}}};")
        for v in specials:
            if xmin < v < xmax:
                body.append(vline("special", float(v), num(ymin), num(ymax)))
                body.append(rf"\node[special label, anchor=south west] at "
                            rf"(axis cs:{num(float(v))},{num(ymin)}) "
                            rf"{{${C.param_tex(name)} = {slash(v)}$}};")
        panels += body
    legend = [r"\addlegendimage{upperbound, lvl0}\addlegendentry{upper bound $\gamma$ on a "
              r"piece}", r"\addlegendimage{lowerbound}\addlegendentry{lower bound "
              r"$\max_w \rho(T_w)^{1/|w|}$}", r"\addlegendimage{proved, lvl0}\addlegendentry{"
              r"proved: JSR $< 1$}", r"\addlegendimage{refuted}\addlegendentry{refuted: "
              r"JSR $\ge 1$}", r"\addlegendimage{published}\addlegendentry{published range}"]
    first = next(i for i, line in enumerate(panels) if line.startswith(r"\nextgroupplot"))
    panels[first + 1:first + 1] = legend
    panels = [line for line in panels if line]
    picture = "\n".join([
        r"\begin{tikzpicture}",
        rf"\begin{{groupplot}}[jsraxis, group style={{group size=1 by {len(by_level)}, "
        rf"vertical sep=1.0cm}}, xlabel={{${C.param_tex(name)}$}}]",
        *panels, r"\end{groupplot}", r"\end{tikzpicture}"])
    what = "; ".join(rf"level {b.level}: \claimplace{{{b.claim}}}"
                     for b in sorted(items, key=lambda b: (b.level, b.claim)))
    caption = (
        rf"Certified bounds of the joint spectral radius of the transition matrices of the "
        rf"level-$k$ difference scheme $q_k = a^k m/\sigma_a^{{k+1}}$ of {scheme_name(scheme)} "
        rf"against ${C.param_tex(name)}$, one panel per level, each on its own range: the "
        rf"scheme is $C^k$ exactly where the JSR is below~$1$. Steps: upper bounds, each "
        rf"certified on a closed parameter interval by a polytope norm in which every "
        rf"transition matrix contracts by $\gamma$; dashed: the lower bound "
        rf"$\rho(T_w)^{{1/|w|}}$ of the products $w$ in the certificate, drawn from their exact "
        rf"characteristic polynomials. Bars: where the certificates prove $\mathrm{{JSR}} < 1$ "
        rf"(coloured), where they refute it ($\rho(T_w) \ge 1$, grey), and the range each claim "
        rf"states (black, labelled with its place); dash-dotted: a special parameter value. Certificates: {cert_names([b.certificate for b in items])} "
        rf"({what}).")
    return Figure(f"fig:jsr:{paper}:{scheme}", [b.claim for b in items], picture, caption,
                  f"JSR bounds of {scheme_name(scheme)}", tables)


# ------------------------------------------------------------------ basic limit functions

def limit_values(low: int, mask: list[Fraction], a: int) -> tuple[int, int, list[float]]:
    """Iterate the rule on a delta: (level L, first index n0, values at (n0 + i)/a^L)."""
    m = [float(c) for c in mask]
    values, first, level = [1.0], 0, 0
    while len(values) < LIMIT_POINTS and level < 30:
        new = [0.0] * (a * (len(values) - 1) + len(m))
        for i, p in enumerate(values):
            if p:
                base = a * i
                for k, c in enumerate(m):
                    new[base + k] += c * p
        values, first, level = new, a * first + low, level + 1
    return level, first, values


def derivative_points(level: int, first: int, values: list[float], a: int, order: int
                      ) -> list[tuple[float, float]]:
    """The divided differences of order ``order`` of the limit values at ``(first + i)/a^level``,
    with a step ``h`` of about 2^(order-1)/(2 DRAWN_POINTS) of the support: ``Delta_h^order phi /
    h^order`` at the middle of each stencil. A step coarser than the last level's, the coarser the
    higher the order, keeps the curve readable (at the finest step the differences of a
    Hoelder-continuous derivative are mostly noise)."""
    lag = max(1, len(values) // (2 * DRAWN_POINTS)) * 2 ** max(0, order - 1)
    diffs = values
    for _ in range(order):
        diffs = [y - x for x, y in zip(diffs, diffs[lag:])]
    scale = (float(a) ** level / lag) ** order
    return [((first + i + order * lag / 2) / a ** level, d * scale)
            for i, d in enumerate(diffs)][::lag]


def limit_figure(paper: str, row: dict[str, Any], index: int) -> Figure:
    """One row of panels for a scheme at one parameter value: phi and its derivatives."""
    tables, panels = {}, []
    a, level_first_values = row["arity"], limit_values(row["low"], row["coeffs"], row["arity"])
    level, first, values = level_first_values
    for order in range(row["order"] + 1):
        fname = f"{paper}-limit{index}-{order}.dat"
        pts = derivative_points(level, first, values, a, order)
        span = (max(y for _, y in pts) - min(y for _, y in pts)) or 1.0
        tables[fname] = table(simplify(pts, pts[-1][0] - pts[0][0], span, tol=0.002))
        title = r"\varphi" + "'" * order if order < 4 else rf"\varphi^{{({order})}}"
        panels += [rf"\nextgroupplot[title={{${title}$}}]",
                   rf"\addplot[limitcurve] table {{{fname}}};"]
    columns = row["order"] + 1
    width = {1: 0.55, 2: 0.42, 3: 0.29, 4: 0.21}[columns]
    picture = "\n".join([
        r"\begin{tikzpicture}",
        rf"\begin{{groupplot}}[limitaxis, width={width}\textwidth, group style={{group size="
        rf"{columns} by 1, horizontal sep=1.1cm}}]", *panels, r"\end{groupplot}",
        r"\end{tikzpicture}"])
    caption = (rf"Basic limit function $\varphi$ of {row['label']} (the limit of the delta "
               rf"sequence) and its derivatives up to order {row['order']}: {row['why']}. "
               rf"Computed from the mask in {cert_names(row['certificates'])} by iterating the "
               rf"refinement rule {level} times and taking divided differences (floating point, "
               rf"for drawing only).")
    return Figure(f"fig:limit:{paper}:{index}", row["claims"], picture, caption,
                  f"Basic limit function of {row['label']}", tables)


def limit_rows(scheme: str, ids: list[str], certs: dict[str, dict[str, Any]],
               claims: dict[str, dict[str, Any]]) -> list[dict[str, Any]]:
    """The (scheme, value) rows: the mask there, the order of derivatives to draw and why."""
    cert = certs[ids[0]]
    a, name = int(cert["arity"]), str(cert.get("parameter") or "")
    rows: dict[Fraction | None, dict[str, Any]] = {}  # parameter-free schemes: none
    for cid in ids:
        for entry in certs[cid].get("special") or []:
            if "value" in entry:
                row = rows.setdefault(C.fraction(entry["value"]), {"claims": [], "order": None,
                                                                 "why": None})
                if str(certs[cid].get("kind", "")).startswith("special_"):
                    row["claims"].append(cid)  # a claim about this value: the figure is its
    for v, row in rows.items():
        proved = [(int(certs[cid]["level"]), cid) for cid in ids
                  if certs[cid].get("kind") == "continuity"
                  for p in certs[cid].get("pieces") or []
                  if v is not None
                  and C.fraction(p["interval"][0]) <= v <= C.fraction(p["interval"][1])]
        if proved:
            k, cid = max(proved)
            row["order"], row["claims"] = k, row["claims"] + [cid]
            row["why"] = (rf"$C^{{{k}}}$ there is certified by a JSR upper bound "
                          rf"(\claimplace{{{cid}}})")
            continue
        for cid in ids:
            if certs[cid].get("kind") != "special_criterion":
                continue
            for entry in certs[cid].get("special") or []:
                if v is not None and "value" in entry and entry.get("levels") \
                        and C.fraction(entry["value"]) == v:
                    held = {lv["level"] for lv in entry["levels"] if lv.get("holds")}
                    k = 0
                    while k + 1 in held:
                        k += 1
                    row["order"] = k
                    row["why"] = (rf"the highest level at which Step~4 holds there, a necessary "
                                  rf"condition only (\claimplace{{{cid}}})")
        if row["order"] is None:
            row["order"], row["why"] = 0, "no smoothness is certified at this value"
        if not row["claims"]:
            row["claims"] = [c for c in ids if certs[c].get("kind") != "continuity"][:1]
    out = []
    low, coeffs = C.laurent(cert["mask"]) if rows else (0, [])
    for v, row in rows.items():
        mask = [r[0] if v is None else C.evaluate(r, v) for r in coeffs]
        label = scheme_name(scheme) + ("" if v is None else rf" at ${C.param_tex(name)} = {T.frac(v)}$")
        out.append({"arity": a, "low": low, "coeffs": mask, "order": min(row["order"], 3),
                    "label": label, "why": row["why"], "claims": sorted(set(row["claims"])),
                    "certificates": [claims[next((c for c in row["claims"] if "mask" in certs[c]),
                                                 ids[0])].get("certificate")]})
    return out


# ------------------------------------------------------------------ a failure made visible

def round_inside(lo: float, hi: float) -> Fraction:
    """The decimal with the fewest digits strictly inside (lo, hi), nearest its middle."""
    mid = (lo + hi) / 2
    first = 1 - math.floor(math.log10(abs(mid))) if mid else 1  # two significant digits
    for digits in range(first, first + 12):
        v = Fraction(round(mid * 10**digits), 10**digits)
        if lo < v < hi:
            return v
    return Fraction(mid).limit_denominator(10**12)


def failure_values(claim: dict[str, Any], cert: dict[str, Any], specials: list[Fraction]
                   ) -> tuple[Fraction, Fraction] | None:
    """For a refuted continuity claim: a parameter inside the printed range where ``C^k`` is
    certified to fail (in the widest such cell, a short decimal), and one where ``C^k`` is
    certified: the first special value (the paper's remarks) certified, where the scheme is
    smoothest, else the middle of the widest certified piece."""
    b = bounds(claim, cert)
    printed = C.published_bounds(claim.get("published")) or []
    overlaps = []  # the refuted cells' parts inside the printed range; the widest is drawn
    for p0, p1 in printed:
        for r0, r1 in b.refuted:
            lo = max(x for x in (p0, r0, -math.inf) if x is not None)
            hi = min(x for x in (p1, r1, math.inf) if x is not None)
            if lo < hi and math.isfinite(lo) and math.isfinite(hi):
                overlaps.append((hi - lo, lo, hi))
    pieces = merged([(p[0], p[1]) for p in b.pieces])
    if not overlaps or not pieces:
        return None
    bad = round_inside(*max(overlaps)[1:])
    special = next((v for v in specials if any(lo <= v <= hi for lo, hi in pieces)), None)
    lo, hi = max(pieces, key=lambda p: p[1] - p[0])
    return bad, special if special is not None else round_inside(lo, hi)


def failure_figure(paper: str, claim: dict[str, Any], cert: dict[str, Any],
                   values: tuple[Fraction, Fraction]) -> Figure:
    """The k-th derivative of the basic limit function inside the certified range beside the
    same inside the refuted part of the printed range, where it does not exist."""
    k, a, name = int(cert["level"]), int(cert["arity"]), str(cert.get("parameter") or "t")
    low, coeffs = C.laurent(cert["mask"])
    bad, good = values
    tables, panels = {}, []
    for tag, v, verdict in (("good", good, "certified"), ("bad", bad, "refuted")):
        mask = [C.evaluate(r, v) for r in coeffs]
        pts = derivative_points(*limit_values(low, mask, a), a, k)
        span = (max(y for _, y in pts) - min(y for _, y in pts)) or 1.0
        fname = f"{paper}-fail-{place_name(claim['id'])}-{tag}.dat"
        tables[fname] = table(simplify(pts, pts[-1][0] - pts[0][0], span, tol=0.0005))
        title = r"\varphi" + ("'" * k if k < 4 else f"^{{({k})}}")
        panels += [rf"\nextgroupplot[title={{${title}$ at ${C.param_tex(name)} = {decimal_tex(v)}$ "
                   rf"({verdict})}}]", rf"\addplot[limitcurve] table {{{fname}}};"]
    picture = "\n".join([
        r"\begin{tikzpicture}",
        r"\begin{groupplot}[limitaxis, width=0.47\textwidth, height=4.6cm, "
        r"group style={group size=2 by 1, horizontal sep=1.4cm}]", *panels,
        r"\end{groupplot}", r"\end{tikzpicture}"])
    caption = (rf"The derivative of order {k} of the basic limit function of "
               rf"{scheme_name(str(cert.get('scheme')))}, the statement being \claimplace{{{claim['id']}}}: "
               rf"left, at ${C.param_tex(name)} = {decimal_tex(good)}$, where $C^{{{k}}}$ is "
               rf"certified; right, at ${C.param_tex(name)} = {decimal_tex(bad)}$, inside the printed "
               rf"range but where $C^{{{k}}}$ is certified to fail: the divided differences "
               rf"do not converge. Drawn from the mask in {cert_names([claim.get('certificate')])} "
               rf"by iterating the refinement rule (floating point, for drawing only).")
    return Figure(f"fig:fail:{paper}:{place_name(claim['id'])}", [claim["id"]], picture,
                  caption, f"A derivative inside and outside the true range of "
                  rf"\claimplace{{{claim['id']}}}", tables)


def slash(v: Fraction) -> str:
    """A rational for a small label: 3/256 (a stacked fraction would be set below 6 pt)."""
    return str(v.numerator) if v.denominator == 1 else f"{v.numerator}/{v.denominator}"


def decimal_tex(v: Fraction) -> str:
    """A short decimal (at most 4 digits) as such (0.22), any other rational as a fraction."""
    d = v.denominator
    while d % 2 == 0 or d % 5 == 0:
        d //= 2 if d % 2 == 0 else 5
    if d != 1 or v.denominator == 1 or 10 ** 4 % v.denominator:
        return slash(v)
    places = next(p for p in range(1, 40) if 10 ** p % v.denominator == 0)
    return f"{float(v):.{places}f}"


def short_place(claim: dict[str, Any]) -> str:
    """The claim's place as a short in-plot label: "Theorem 3, item 2"; a cited statement as
    its section and reference, "Section 2.2 [8]" (the caption links the full place)."""
    return T.text(re.sub(r", citing [^\[]*(\[\d+\])", r" \1", T.location_head(claim)))


def place_name(claim_id: str) -> str:
    return claim_id.split(":", 1)[-1]


# ------------------------------------------------------------------ overview of a family

@dataclass
class Lane:
    """One lane of an overview row: a style, a label, and intervals (None: unbounded end)."""
    style: str
    label: str
    spans: list[tuple[float | None, float | None]]
    claim: str = ""  # the continuity claim whose printed range this lane is


def family_rows(ids: list[str], certs: dict[str, dict[str, Any]],
                claims: dict[str, dict[str, Any]]) -> dict[int, list[Lane]]:
    """Per level k of one scheme: the printed range of each continuity claim, the set where
    Huang's criterion (Step 4) holds, the certified and the refuted set."""
    rows: dict[int, list[Lane]] = {}
    for cid in ids:
        cert = certs[cid]
        if cert.get("kind") != "continuity":
            continue
        k = int(cert["level"])
        lanes = rows.setdefault(k, [])
        lanes.insert(0, Lane("published", short_place(claims[cid]),
                             C.published_bounds(claims[cid].get("published")) or [], cid))
    for cid in ids:
        cert = certs[cid]
        k = int(cert.get("level", -1)) if cert.get("kind") in ("criterion", "continuity") else -1
        if k not in rows:
            continue
        if cert["kind"] == "criterion":
            spans = [(None if lo is None else C.value(lo), None if hi is None else C.value(hi))
                     for lo, hi in C.criterion_set(cert)]
            rows[k].append(Lane("criterion", "Huang's criterion", spans))
        else:
            b = bounds(claims[cid], cert)
            rows[k].append(Lane("proved, lvl1", "certified", [(lo, hi) for lo, hi in merged(
                [(p[0], p[1]) for p in b.pieces])]))
            rows[k].append(Lane("refuted", "refuted", merged(
                [(-math.inf if lo is None else lo, math.inf if hi is None else hi)
                 for lo, hi in b.refuted])))
    order = {"published": 0, "criterion": 1, "proved, lvl1": 2, "refuted": 3}
    for k, lanes in rows.items():  # one lane of each derived kind per level, in that order
        seen: set[str] = set()
        rows[k] = sorted((ln for ln in lanes if ln.style == "published" or not (
            ln.label in seen or seen.add(ln.label))), key=lambda ln: order[ln.style])
    return rows


def lane_ends(lanes: list[Lane]) -> list[float]:
    """The finite ends of the printed ranges of ``lanes``, else of the certified sets."""
    def ends(style: str) -> list[float]:
        return [e for ln in lanes if ln.style == style
                for span in ln.spans for e in span if e is not None and math.isfinite(e)]
    return ends("published") or ends("proved, lvl1")


def overview_axis(rows: dict[int, list[Lane]], name: str, specials: list[Fraction],
                  title: str, lane_cm: float = 0.42, lane_labels: bool = True,
                  options: str = "") -> tuple[str, float]:
    """One axis: x the parameter, one band per level (C^0 at the top), a lane per range
    (``lane_cm`` high, labelled at the right unless ``lane_labels`` is false); ``options`` go
    to the axis (its name, its place)."""
    marks = lane_ends([ln for lanes in rows.values() for ln in lanes]) + [float(v) for v in specials]
    xmin, xmax = plot_range(marks or [-1.0, 1.0], 0.12)
    body, y, ticks, labels = [], 0.0, [], []
    for k in sorted(rows):
        lanes = rows[k]
        top = y
        for ln in lanes:
            y += 1
            for lo, hi in ln.spans:
                x0 = xmin if lo is None else max(lo, xmin)
                x1 = xmax if hi is None else min(hi, xmax)
                if x0 <= x1:
                    body.append(rf"\draw[{ln.style}] (axis cs:{num(x0)},{num(y)}) -- "
                                rf"(axis cs:{num(x1)},{num(y)});")
            if lane_labels:
                body.append(rf"\node[lane label] at ({{rel axis cs:1,0}} |- {{axis cs:0,{num(y)}}}) "
                            rf"{{{ln.label}}};")
        ticks.append((top + y + 1) / 2)
        labels.append(f"$C^{{{k}}}$")
        y += 1
        body.append(rf"\draw[level sep] ({{rel axis cs:0,0}} |- {{axis cs:0,{num(y)}}}) -- "
                    rf"({{rel axis cs:1,0}} |- {{axis cs:0,{num(y)}}});")
    for v in specials:
        if xmin < v < xmax:
            body.append(vline("special", float(v), "0", num(y)))
            body.append(rf"\node[special label, anchor=south] at (axis cs:{num(float(v))},-0.6) "
                        rf"{{${C.param_tex(name)} = {slash(v)}$}};")
    height = lane_cm * y + 1.2
    head = (rf"\begin{{axis}}[overviewaxis, {options}height={height:.2f}cm, xmin={num(xmin)}, "
            rf"xmax={num(xmax)}, ymin=-0.6, ymax={num(y)}, y dir=reverse, "
            rf"ytick={{{','.join(num(t) for t in ticks)}}}, yticklabels={{{','.join(labels)}}}, "
            rf"xlabel={{${C.param_tex(name)}$}}, title={{{title}}}]")
    return "\n".join([head, *[b for b in body if b], r"\end{axis}"]), height


OVERVIEW_LEGEND = (r"\textcolor{black}{$\vdash\!\dashv$} printed range \quad "
                   r"\textcolor{lvl0}{\rule[0.5ex]{1.2em}{1.2pt}} Huang's criterion holds \quad "
                   r"\textcolor{lvl1!55}{\rule[0.3ex]{1.2em}{3pt}} certified $C^k$ \quad "
                   r"\textcolor{black!28}{\rule[0.3ex]{1.2em}{3pt}} certified not $C^k$ \quad "
                   r"\textcolor{black!50}{- $\cdot$ -} special value")


NARROW = 0.06  # a level whose printed range is narrower than this share of the axis is enlarged


def narrow_levels(rows: dict[int, list[Lane]], specials: list[Fraction]) -> list[int]:
    """The levels whose printed range (else certified set) spans less than ``NARROW`` of the
    shared axis: too narrow to read there."""
    marks = lane_ends([ln for lanes in rows.values() for ln in lanes]) + [float(v) for v in specials]
    xmin, xmax = plot_range(marks or [-1.0, 1.0], 0.12)
    return [k for k in sorted(rows) if (e := lane_ends(rows[k]))
            and max(e) - min(e) < NARROW * (xmax - xmin)]


def overview_figure(paper: str, scheme: str, rows: dict[int, list[Lane]], name: str,
                    specials: list[Fraction], certificates: list[str | None]) -> Figure:
    """The family's overview on one axis and, under it, the narrow levels enlarged (their
    own axis around their ends)."""
    words = T.scheme_words(scheme)  # "the six-point scheme"
    axis, _ = overview_axis(rows, name, specials, T.text(words[0].upper() + words[1:]),
                            options="name=shared, ")
    narrow = narrow_levels(rows, specials)
    parts = [r"\begin{tikzpicture}", axis]
    enlarged = ""
    if narrow:
        ends = lane_ends([ln for k in narrow for ln in rows[k]])
        lo, hi = plot_range(ends, 0.12)
        levels = ", ".join(f"$C^{{{k}}}$" for k in narrow)
        zoom, _ = overview_axis({k: rows[k] for k in narrow}, name, [v for v in specials if lo < v < hi],
                                f"{levels} enlarged", options="at={(shared.below south)}, "
                                "anchor=above north, yshift=-1.4cm, ")
        parts.append(zoom)
        enlarged = (rf" Below, {levels} enlarged to ${C.param_tex(name)} \in [{num(lo)}, {num(hi)}]$, "
                    rf"too narrow to read on the shared axis.")
    parts += [rf"\node[legend below] at (current axis.below south) {{{OVERVIEW_LEGEND}}};",
              r"\end{tikzpicture}"]
    picture = "\n".join(parts)
    certificates = [p for p in certificates if p and ("criterion" in p or p.count(".") <= 2)]
    caption = (rf"Overview of {T.text(words)}: for each level $k$ (one band), the range each "
               rf"continuity statement prints (labelled with its place), the exact set where "
               rf"Huang's criterion holds, where $C^k$ is certified (JSR below 1) and where "
               rf"it is certified not to hold ($\rho(T_w) \ge 1$), on one axis of "
               rf"${C.param_tex(name)}$.{enlarged} Certificates: {cert_names(certificates)}.")
    placed = sorted(ln.claim for lanes in rows.values() for ln in lanes if ln.claim)
    return Figure(f"fig:overview:{paper}:{scheme}", placed, picture, caption,
                  f"Overview of {T.text(words)}", {})


SUMMARY_LEGEND = (r"\textcolor{lvl1!75}{\rule[-0.2ex]{1.4em}{1.4ex}} certified $C^k$ \quad "
                  r"\textcolor{lvl3!80}{\rule[-0.2ex]{1.4em}{1.4ex}} certified not $C^k$ "
                  r"(the statement is false there) \quad "
                  r"\textcolor{black!15}{\rule[-0.2ex]{1.4em}{1.4ex}} undecided")


def summary_figure(paper: str, families: list[tuple[str, dict[int, list[Lane]], str,
                                                    list[Fraction]]],
                   where: dict[str, str], author: str, verdicts: dict[str, str]) -> Figure:
    """One bar per continuity statement of the paper of ``author`` (labelled by its location
    in ``where``, its verdict at the right): its printed range scaled to [0, 1], coloured where
    C^k is certified, where it is certified to fail, and undecided elsewhere."""
    rows = []
    for scheme, levels, _, _ in families:
        for k, lanes in sorted(levels.items()):
            derived = {ln.style: ln.spans for ln in lanes
                       if ln.style in ("proved, lvl1", "refuted")}
            for ln in lanes:
                ends = [e for span in ln.spans for e in span]
                if ln.style != "published" or not ends or None in ends:
                    continue
                rows.append((ln.claim, scheme, k, min(ends), max(ends), derived))
    body, y = [], 0
    for cid, scheme, k, p0, p1, derived in rows:
        y += 1
        width = p1 - p0
        body.append(rf"\fill[black!15] (axis cs:0,{num(y - 0.32)}) rectangle "
                    rf"(axis cs:1,{num(y + 0.32)});")
        for style, colour in (("proved, lvl1", "lvl1!75"), ("refuted", "lvl3!80")):
            for lo, hi in derived.get(style, []):
                u0 = max(0.0, ((p0 if lo is None else lo) - p0) / width)
                u1 = min(1.0, ((p1 if hi is None else hi) - p0) / width)
                if u0 < u1:
                    body.append(rf"\fill[{colour}] (axis cs:{num(u0)},{num(y - 0.32)}) rectangle "
                                rf"(axis cs:{num(u1)},{num(y + 0.32)});")
        verdict = verdicts.get(cid, "")
        body.append(rf"\node[anchor=west, font=\small\sffamily, text=verdict-{verdict}] at "
                    rf"(axis cs:1.02,{num(y)}) {{{verdict}}};")
    ticks = ",".join(str(i + 1) for i in range(len(rows)))
    labels = ",".join(rf"{{{T.text(where.get(cid, place_name(cid)))}: "
                      rf"{T.text(scheme.replace('_', '-'))}, $C^{{{k}}}$}}"
                      for cid, scheme, k, *_ in rows)
    picture = "\n".join([
        r"\begin{tikzpicture}",
        rf"\begin{{axis}}[overviewaxis, width=0.39\textwidth, height={0.55 * y + 1.4:.2f}cm, "
        rf"xmin=0, xmax=1, ymin=0.4, ymax={y + 0.6}, y dir=reverse, ytick={{{ticks}}}, "
        rf"yticklabels={{{labels}}}, ylabel={{}}, yticklabel style={{font=\small}}, "
        rf"xtick={{0,0.5,1}}, xtick pos=left, xticklabels={{lower end,middle,upper end}}, "
        rf"xlabel={{the printed range of the statement}}]",
        *body, r"\end{axis}",
        rf"\node[legend below, font=\small] at (current bounding box.south) {{{SUMMARY_LEGEND}}};",
        r"\end{tikzpicture}"])
    caption = (rf"Every continuity statement of {T.text(author)}'s paper (``$S$ is $C^k$ for the "
               "parameter in a printed range''), its printed range scaled to one bar: green "
               "where $C^k$ is certified (JSR below 1), red where it is certified to fail "
               r"($\rho(T_w) \ge 1$), so the statement is false there, and grey where neither "
               "is certified (slivers at the ends of the certified pieces, often too thin to see: "
               "they make a wholly green statement \\verdict{open}). Each family's "
               "overview figure shows the same on the parameter's own axis, with the set where "
               "Huang's criterion holds.")
    return Figure(f"fig:summary:{paper}:all", [], picture, caption,
                  "Summary of the continuity statements", {})


def slice_rows(cert: dict[str, Any]) -> dict[int, list[Lane]]:
    """The levels of one slice of a row's convergence certificate (the slice is a continuity
    certificate of level 0, its ``classes`` those of levels 1, 2, ...)."""
    rows: dict[int, list[Lane]] = {}
    for entry in [cert] + list(cert.get("classes") or []):
        k = int(entry["level"])
        pieces = [(float(C.fraction(lo)), float(C.fraction(hi))) for lo, hi in
                  entry.get("certified") or []]
        refuted = [(-math.inf if lo is None else lo, math.inf if hi is None else hi)
                   for r in entry.get("refutations") or [] for lo, hi in C.refuted_cells(r, C.value)]
        rows[k] = [Lane("proved, lvl1", "certified", pieces),
                   Lane("refuted", "refuted", merged(refuted))]
    return rows


def rows_figure(paper: str, items: list[tuple[dict[str, Any], dict[str, Any]]]) -> Figure | None:
    """Sun and Qi's rows with one free parameter: per row (and value of the family's index j),
    where the row's scheme is certified C^0..C^3 and where not, against the parameter."""
    cells, claims = [], []
    for claim, cert in items:
        for entry in cert.get("slices") or []:
            if entry.get("fixed"):  # a slice of a row with several free parameters
                continue
            j = entry.get("j")
            title = T.text(claim["location"].split(";")[0].split(" (")[0]) + (
                f", $j = {int(j)}$" if j is not None else "")
            cells.append(overview_axis(slice_rows(entry), str(entry.get("parameter") or "t"),
                                       [], title, lane_cm=0.25, lane_labels=False))
            claims.append(claim["id"])
    if not cells:
        return None
    parts, top = [r"\begin{tikzpicture}"], 0.0
    for i in range(0, len(cells), 2):
        pair = cells[i:i + 2]
        for col, (axis, _) in enumerate(pair):
            parts += [rf"\begin{{scope}}[xshift={col * 8.6:.1f}cm, yshift={-top:.2f}cm]",
                      axis.replace("overviewaxis,", r"overviewaxis, width=0.5\textwidth, "
                                   r"anchor=north west, at={(0,0)},", 1), r"\end{scope}"]
        top += max(h for _, h in pair) + 1.2
    legend = (r"\textcolor{lvl1!55}{\rule[0.3ex]{1.2em}{3pt}} certified $C^k$ \quad "
              r"\textcolor{black!28}{\rule[0.3ex]{1.2em}{3pt}} certified not $C^k$")
    parts += [rf"\node[legend below, anchor=north] at (current bounding box.south) "
              rf"{{{legend}}};", r"\end{tikzpicture}"]
    caption = ("The rows of Sun and Qi's tables with one free parameter, which the paper calls "
               "arbitrary: for each level $k$ (one band), where the row's scheme is certified "
               "$C^k$ (JSR below 1, the upper lane of a band) and where it is certified not to "
               "be ($\\rho(T_w) \\ge 1$, the lower lane); the paper prints the whole line as the "
               "parameter's range. Certificates: "
               + cert_names([c.get("certificate") for c, _ in items]) + ".")
    return Figure(f"fig:rows:{paper}:all", sorted(set(claims))[:1], "\n".join(parts), caption,
                  "Convergence and smoothness of the rows with one free parameter", {})


# ------------------------------------------------------------------ all figures

def make(data: dict[str, Any], certs: dict[str, dict[str, Any]]) -> tuple[list[Figure],
                                                                          list[str]]:
    """The figures for the verdicts, and a message for each figure that could not be drawn.

    ``certs`` maps claim ids to their parsed certificates (those that could be read)."""
    figures: list[Figure] = []
    messages: list[str] = []
    claims = {c["id"]: c for c in data["claims"]}
    by_scheme: dict[tuple[str, str], list[str]] = {}
    for cid, cert in certs.items():
        if isinstance(cert.get("scheme"), str) and isinstance(cert.get("mask"), dict):
            by_scheme.setdefault((claims[cid]["paper"], cert["scheme"]), []).append(cid)
    for cid, cert in certs.items():  # continuity certificates carry no mask
        if cert.get("kind") == "continuity" and isinstance(cert.get("scheme"), str):
            key = (claims[cid]["paper"], cert["scheme"])
            if key in by_scheme and cid not in by_scheme[key]:
                by_scheme[key].append(cid)
    unexpected = (KeyError, TypeError, ValueError, IndexError, ZeroDivisionError, AttributeError)
    limit_index: dict[str, int] = {}
    families: dict[str, list[tuple[str, dict[int, list[Lane]], str, list[Fraction]]]] = {}
    for (paper, scheme), ids in sorted(by_scheme.items()):
        ids.sort()
        specials = sorted({C.fraction(e["value"]) for cid in ids
                           for e in certs[cid].get("special") or [] if "value" in e})
        criteria = [cid for cid in ids if certs[cid].get("kind") == "criterion"]
        if criteria and len(certs[criteria[0]]["mask"]["vars"]) > 1:
            try:
                levels = [C.Level(cid, claims[cid]["certificate"], int(certs[cid]["level"]),
                                C.criterion_set(certs[cid]), claims[cid].get("published"))
                          for cid in criteria]
                figures.append(eigen_figure(paper, scheme, levels, certs[criteria[0]],
                                            specials))
            except unexpected as e:
                messages.append(f"{paper}/{scheme}: eigenvalue figure ({e!r})")
        continuity = [cid for cid in ids if certs[cid].get("kind") == "continuity"]
        if continuity:
            name = str(certs[continuity[0]].get("parameter") or "t")
            try:
                rows = family_rows(ids, certs, claims)
                figures.append(overview_figure(paper, scheme, rows, name, specials,
                                               [claims[c].get("certificate") for c in ids]))
                families.setdefault(paper, []).append((scheme, rows, name, specials))
            except unexpected as e:
                messages.append(f"{paper}/{scheme}: overview figure ({e!r})")
            try:
                figures.append(jsr_figure(paper, scheme, [bounds(claims[cid], certs[cid])
                                                          for cid in continuity], name, specials))
            except unexpected as e:
                messages.append(f"{paper}/{scheme}: JSR figure ({e!r})")
            for cid in continuity:
                if claims[cid]["verdict"] != "refuted":
                    continue
                try:
                    values = failure_values(claims[cid], certs[cid], specials)
                    if values:
                        figures.append(failure_figure(paper, claims[cid], certs[cid], values))
                except unexpected as e:
                    messages.append(f"{cid}: failure figure ({e!r})")
        try:
            for row in limit_rows(scheme, [c for c in ids if "mask" in certs[c]] + [
                    c for c in continuity], certs, claims):
                index = limit_index.get(paper, 0)
                limit_index[paper] = index + 1
                figures.append(limit_figure(paper, row, index))
        except unexpected as e:
            messages.append(f"{paper}/{scheme}: limit-function figure ({e!r})")
    for paper, items in families.items():
        figures.append(summary_figure(paper, items, {
            cid: c["location"].split(";")[0].split(" (")[0] for cid, c in claims.items()},
            next((p["authors"].split(",")[0].split()[0] for p in data["papers"]
                  if p["id"] == paper and p.get("authors")), paper),
            {cid: c["verdict"] for cid, c in claims.items()}))
    by_paper: dict[str, list[tuple[dict[str, Any], dict[str, Any]]]] = {}
    for cid, cert in sorted(certs.items()):
        if cert.get("kind") == "row_continuity":
            by_paper.setdefault(claims[cid]["paper"], []).append((claims[cid], cert))
    for paper, items in by_paper.items():
        try:
            fig = rows_figure(paper, items)
        except unexpected as e:
            messages.append(f"{paper}: row figure ({e!r})")
            continue
        if fig:
            figures.append(fig)
    for c in data["claims"]:  # Sun & Qi's two-parameter rows (issue 13's ``region`` field)
        if c.get("region"):
            try:
                figures += region_figures(c, certs.get(c["id"]))
            except unexpected as e:
                messages.append(f"{c['id']}: region figure ({e!r})")
    return figures, messages


def region_figures(claim: dict[str, Any], cert: dict[str, Any] | None) -> list[Figure]:
    """The figure of one claim's two-parameter ``region`` (``figures_region.region_figure``)."""
    if cert is None or "region" not in cert:
        return []
    region = claim["region"]
    p, q = region["parameters"]
    best = region.get("smoothest")
    tail = ("" if best is None else
            rf" The circle marks the smoothest member found, $({best['point'][0]}, {best['point'][1]})$, "
            rf"$C^{{{best['class']}}}$ with H\"older exponent in $[{best['holder_lower']}, {best['holder_upper']}]$.")
    picture = figures_region.region_figure(claim, cert)
    curves = (r"; lines: the algebraic curves $\det(I \mp T_w) = 0$ where $\pm 1$ is an eigenvalue of a "
              r"product $T_w$ that refutes cells (the boundary $\rho(T_w) = 1$ where it is the leading one; "
              r"a complex pair crossing the unit circle has no such curve)"
              if figures_region.boundary_words(cert["region"]) else "")
    caption = (rf"The plane of ${C.param_tex(p)}, {C.param_tex(q)}$ of \claimplace{{{claim['id']}}} "
               rf"(the ticks are the ends of the studied box, and 0): cells certified "
               rf"$C^0$ to $C^3$ (light to dark blue), where $C^0$ fails (red), undecided "
               rf"(white){curves}; dashed: the axis slices.{tail} "
               rf"Drawn from {cert_names([claim.get('certificate')])}.")
    return [Figure(f"fig:region:{claim['paper']}:{place_name(claim['id'])}", [claim["id"]], picture,
                   caption, rf"The certified regions of \claimplace{{{claim['id']}}}")]
