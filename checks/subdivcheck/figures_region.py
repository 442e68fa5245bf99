"""The figure of one two-parameter family (issue 13): the studied box, coloured on a raster (so the
picture stays small whatever the number of cells) by the highest level a certified cell gives each
pixel (C^0 .. C^3), red where C^0 fails, white where undecided; the boundary curves
``det(I - s T_w) = 0`` of the products that refute cells at level 0 (the exact polynomials of the
certificate's words of threshold 1, drawn from their values on a grid), labelled; the axis slices
(dashed); the smoothest member; a legend of the colours and curves. Drawn with TikZ from the certificate's ``region``;
:func:`region_figure` gives the ``tikzpicture``, :func:`write_region_pdf` a PDF file.
"""
from __future__ import annotations

import subprocess
import tempfile
from fractions import Fraction
from pathlib import Path

COLOURS = ("blue!15", "blue!35", "blue!60", "blue!85")  # C^0 .. C^3 certified
FAILS, UNDECIDED = "red!25", "white"
CURVES = ("black", "green!50!black", "orange!90!black", "violet", "brown", "cyan!60!black")  # the boundary curves
WIDTH, HEIGHT = 11.0, 7.0  # cm
COLUMNS, ROWS = 176, 112  # the raster of the cells' colours (16 per cm)


def _box(certificate_region: dict) -> list[list[Fraction]]:
    return [[Fraction(v) for v in side] for side in certificate_region["box"]]


def _cells(level: dict) -> list[tuple[int, int, int, str]]:
    return [(int(d), int(i), int(j), t) for d, i, j, t, _ in (c.split() for c in level["cells"])]


def _polynomial(terms: list) -> list[tuple[int, int, float]]:
    return [(int(i), int(j), float(Fraction(c))) for (i, j), c in terms]


def _grid(terms: list, box: list[list[Fraction]], steps: int) -> tuple[list[float], list[float], list[list[float]]]:
    """``g`` on a ``steps x steps`` grid of the box (floats: for drawing only), Horner in ``y``."""
    g = _polynomial(terms)
    (x0, x1), (y0, y1) = [[float(v) for v in side] for side in box]
    xs = [x0 + (x1 - x0) * k / steps for k in range(steps + 1)]
    ys = [y0 + (y1 - y0) * k / steps for k in range(steps + 1)]
    degree = max(j for _, j, _ in g)
    grid = []
    for x in xs:  # g(x, y) = sum_j c_j(x) y^j
        c = [0.0] * (degree + 1)
        for i, j, v in g:
            c[j] += v * x**i
        row = []
        for y in ys:
            total = 0.0
            for v in reversed(c):
                total = total * y + v
            row.append(total)
        grid.append(row)
    return xs, ys, grid


def _curve_segments(terms: list, box: list[list[Fraction]], steps: int = 96) -> list[tuple[tuple[float, float], ...]]:
    """The real zero set of ``g`` as segments (marching squares: per grid square, the points where ``g``
    changes sign on its edges, linearly interpolated, joined in pairs)."""
    xs, ys, g = _grid(terms, box, steps)
    segments = []
    for a in range(steps):
        for b in range(steps):
            ring = [(a, b), (a + 1, b), (a + 1, b + 1), (a, b + 1)]
            points = []
            for (i, j), (k, m) in zip(ring, ring[1:] + ring[:1]):
                u, v = g[i][j], g[k][m]
                if (u < 0) != (v < 0):
                    t = u / (u - v)
                    points.append((xs[i] + t * (xs[k] - xs[i]), ys[j] + t * (ys[m] - ys[j])))
            segments += [tuple(points[n:n + 2]) for n in range(0, len(points) - 1, 2)]
    return segments


def boundary_words(cert: dict) -> list[dict]:
    """The level-0 failing words with threshold 1, one per product and sign: ``g = det(I - s T_w)``,
    whose zero set is where ``s`` is an eigenvalue of ``T_w`` (the boundary ``rho(T_w) = 1`` where ``s``
    is its leading eigenvalue); verified with the certificate's words."""
    seen: dict[tuple, dict] = {}
    for word in cert["levels"][0]["words"]:
        if Fraction(word["threshold"]) == 1:
            seen.setdefault((tuple(word["word"]), int(word["sign"])), word)
    return [seen[k] for k in sorted(seen, key=lambda k: (len(k[0]), k))]


def curve_label(word: dict) -> str:
    """The label ``det(I - T_0 T_1) = 0`` (sign 1) or ``det(I + T_0) = 0`` (sign -1), in TeX."""
    product = " ".join(f"T_{{{e}}}" for e in word["word"])
    return rf"$\det(I {'-' if int(word['sign']) == 1 else '+'} {product}) = 0$"


def _raster(cert: dict, box: list[list[Fraction]]) -> list[list[tuple[int, int, str]]]:
    """Per raster row, the runs ``(start, end, colour)`` of the colour at each pixel centre: the highest
    level whose certified cell contains it, else red where C^0 fails, else nothing (undecided)."""
    depth = int(cert["depth"])
    maps = [{(d, i, j): t for d, i, j, t in _cells(level)} for level in cert["levels"]]

    def colour(u: float, v: float) -> str | None:
        best = None
        for k, cells in enumerate(maps):
            for d in range(depth + 1):
                t = cells.get((d, min(int(u * 2**d), 2**d - 1), min(int(v * 2**d), 2**d - 1)))
                if t == "h":
                    best = COLOURS[k]
                elif t == "f" and k == 0:
                    return FAILS
        return best

    rows = []
    for r in range(ROWS):
        runs: list[tuple[int, int, str]] = []
        for c in range(COLUMNS):
            fill = colour((c + 0.5) / COLUMNS, (r + 0.5) / ROWS)
            if fill is not None and runs and runs[-1][1] == c and runs[-1][2] == fill:
                runs[-1] = (runs[-1][0], c + 1, fill)
            elif fill is not None:
                runs.append((c, c + 1, fill))
        rows.append(runs)
    return rows


def region_figure(entry: dict, certificate: dict) -> str:
    """The ``tikzpicture`` of one family (``entry``: the verdict entry, ``certificate``: the row's
    certificate; both carry ``region``)."""
    cert = certificate["region"]
    box = _box(cert)
    (x0, x1), (y0, y1) = [[float(v) for v in side] for side in box]
    sx, sy = WIDTH / (x1 - x0), HEIGHT / (y1 - y0)

    def pt(x: float, y: float) -> str:
        return f"({(x - x0) * sx:.2f},{(y - y0) * sy:.2f})"

    lines = [r"\begin{tikzpicture}", rf"\fill[{UNDECIDED}] {pt(x0, y0)} rectangle {pt(x1, y1)};"]
    colour = _raster(cert, box)
    for row, runs in enumerate(colour):  # runs of one colour per raster row: a bounded picture
        for start, end, fill in runs:
            a, c = x0 + (x1 - x0) * start / COLUMNS, x0 + (x1 - x0) * end / COLUMNS
            b, e = y0 + (y1 - y0) * row / ROWS, y0 + (y1 - y0) * (row + 1) / ROWS
            lines.append(rf"\fill[{fill}] {pt(a, b)} rectangle {pt(c, e)};")
    curves = boundary_words(cert)
    for n, word in enumerate(curves):  # the exact boundary polynomials, drawn on a grid
        segments = [rf"{pt(*a)} -- {pt(*b)}" for a, b in _curve_segments(word["g"], box)]
        for k in range(0, len(segments), 150):
            lines.append(rf"\draw[{CURVES[n % len(CURVES)]}, line width=0.5pt] " + " ".join(segments[k:k + 150]) + ";")
    if x0 < 0 < x1:
        lines.append(rf"\draw[dashed] {pt(0, y0)} -- {pt(0, y1)};")
    if y0 < 0 < y1:
        lines.append(rf"\draw[dashed] {pt(x0, 0)} -- {pt(x1, 0)};")
    best = cert.get("smoothest")
    if best is not None:
        x, y = (float(Fraction(v)) for v in best["point"])
        lines.append(rf"\draw[thick] {pt(x, y)} circle (2pt);")  # named in the legend, covering no cell
    p, q = cert["parameters"]
    lines.append(rf"\draw {pt(x0, y0)} rectangle {pt(x1, y1)};")
    for x in [x0, x1] + ([0.0] if x0 < 0 < x1 else []):  # ticks at the box's ends and at 0
        lines.append(rf"\draw {pt(x, y0)} -- ++(0,-3pt) node[below, font=\footnotesize] {{${x:g}$}};")
    for y in [y0, y1] + ([0.0] if y0 < 0 < y1 else []):
        lines.append(rf"\draw {pt(x0, y)} -- ++(-3pt,0) node[left, font=\footnotesize] {{${y:g}$}};")
    lines += [rf"\node[below=11pt] at {pt((x0 + x1) / 2, y0)} {{${_tex(p)}$}};",
              rf"\node[rotate=90, anchor=south] at ({-1.1:.2f},{(y1 - y0) * sy / 2:.2f}) {{${_tex(q)}$}};"]
    keys = [(c, f"$C^{k}$ holds") for k, c in enumerate(COLOURS)] + [(FAILS, "$C^0$ fails"), (UNDECIDED, "undecided")]
    for n, (fill, text) in enumerate(keys):  # the legend, one row under the axis label
        left = n * WIDTH / len(keys)
        lines.append(rf"\filldraw[fill={fill}, draw=black!50] ({left:.2f},-1.25) rectangle ++(0.3,0.25) "
                     rf"node[right, black, font=\footnotesize, yshift=-3.5pt] {{{text}}};")
    for n, word in enumerate(curves):  # the curves' keys, two per legend row below the colours
        left, down = (n % 2) * WIDTH / 2, -1.62 - 0.42 * (n // 2 + (best is not None))
        lines.append(rf"\draw[{CURVES[n % len(CURVES)]}, line width=0.8pt] ({left:.2f},{down:.2f}) -- ++(0.3,0) "
                     rf"node[right, black, font=\footnotesize] {{{curve_label(word)}}};")
    if best is not None:  # the circle's key, a second legend row
        lines.append(r"\draw[thick] (0.15,-1.62) circle (2pt) node[right=3pt, font=\footnotesize] "
                     r"{the smoothest member found};")
    lines.append(r"\end{tikzpicture}")
    return "\n".join(lines) + "\n"


def _tex(name: str) -> str:
    head = name.rstrip("0123456789")
    return rf"\{head}_{{{name[len(head):]}}}" if head == "alpha" and name != head else name


def write_region_pdf(entry: dict, certificate: dict, path: Path) -> None:
    """Typeset :func:`region_figure` alone into ``path`` (pdflatex, standalone class)."""
    source = ("\\documentclass[border=4pt]{standalone}\n\\usepackage{tikz}\n\\begin{document}\n"
              + region_figure(entry, certificate) + "\\end{document}\n")
    with tempfile.TemporaryDirectory() as tmp:
        (Path(tmp) / "region.tex").write_text(source, encoding="utf-8")
        subprocess.run(["pdflatex", "-interaction=nonstopmode", "-halt-on-error", "region.tex"], cwd=tmp,
                       check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        Path(path).write_bytes((Path(tmp) / "region.pdf").read_bytes())
