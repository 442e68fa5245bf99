"""Typesetting for the report: plain text, identifiers, the papers' printed LaTeX, exact values.

Nothing here trusts its input as LaTeX except the checker's ``*_tex`` fields (math strings it
generates itself). Text from the transcriptions (statements, notes, the paper's text as printed)
is escaped, or, for the printed text, typeset only after a structural check of a small whitelist
of math macros; what fails the check is shown literally.
"""
from __future__ import annotations

import re
from math import floor, isfinite, log10
from fractions import Fraction
from typing import Any, Iterable

from . import expr as X

TEXT_ESCAPES = {"\\": r"\textbackslash{}", "{": r"\{", "}": r"\}", "_": r"\_", "&": r"\&",
                "%": r"\%", "#": r"\#", "$": r"\$", "^": r"\textasciicircum{}",
                "~": r"\textasciitilde{}", "<": r"\textless{}", ">": r"\textgreater{}",
                "|": r"\textbar{}"}
GREEK = ("alpha beta gamma delta epsilon zeta eta theta iota kappa lambda mu nu xi pi rho sigma "
         "tau upsilon phi chi psi omega").split()
UNICODE_MATH = {**dict(zip("αβγδεζηθικλμνξπρστυφχψω", ("\\" + g for g in GREEK))),
                **{c: "\\" + g for c, g in zip("ΓΔΘΛΞΠΣΦΨΩ", "Gamma Delta Theta Lambda Xi Pi "
                                                  "Sigma Phi Psi Omega".split())},
                "ϑ": r"\vartheta", "ϕ": r"\varphi", "≤": r"\le", "≥": r"\ge", "≠": r"\ne",
                "−": "-", "±": r"\pm", "×": r"\times", "·": r"\cdot", "∞": r"\infty",
                "∈": r"\in", "→": r"\to", "≈": r"\approx", "√": r"\surd", "∑": r"\sum",
                "′": "'", "⊂": r"\subset", "∪": r"\cup", "∩": r"\cap"}
# Unicode blocks (code point >> 8) for which the gbsn font has a subfont; pdfTeX stops with a
# fatal error on a character outside them, so such a character is shown as its code point.
GBSN_BLOCKS = {*range(0x00, 0x05), *range(0x20, 0x27), *range(0x30, 0x33), *range(0x4E, 0x9D),
               0x9E, 0x9F, 0xFE, 0xFF}
# In plain text: a Greek name or a letter as a word, with an optional one-token super- or
# subscript (theta, C^0, T_e, sigma_a), else any one character.
# A Greek name with trailing digits is indexed (alpha2 -> alpha_2).
CAPITAL_GREEK = "Gamma Delta Theta Lambda Xi Pi Sigma Phi Psi Omega".split()
NAMES = GREEK + CAPITAL_GREEK  # spelled-out Greek letters of the prose, set as symbols
TEXT_TOKEN = re.compile(r"\b(%s|[A-Za-z])(?:([\^_])(-?[0-9]+|-?[A-Za-z])|(?<=[a-z]{2})([0-9]+)"
                        r"|(?<=\b[A-Z])([0-9]))?\b|(.)"
                        % "|".join(NAMES), re.S)


# A script group: ``x^{j/2}``, ``z^(a-1)``, ``m_(ai+l)``, ``P_{3i+1}`` (short, no nested
# brackets). A parenthesised superscript before an argument, or on m or S, is an order or a
# derivative and keeps its parentheses: ``a^(5)(1)``, ``m^(1)``, ``S^(k)(1)``.
# one script: braced, bracketed, or a single token (m_i^(k), P^j_k, a^-k)
BRACED, BRACKETED, TOKEN = (r"\{([A-Za-z0-9+\-/*,.\(\)=<'\s]{1,24})\}", r"\(([A-Za-z0-9_+\-/*,=<\s]{1,16})\)",
                            r"(-?[A-Za-z0-9])(?![A-Za-z0-9])")
SCRIPT = rf"([\^_])(?:{BRACED}|{BRACKETED}|{TOKEN})"
SCRIPT_GROUP = re.compile(r"(\b(?:%s)|(?<![A-Za-z])[A-Za-z]|[0-9)|])((?:%s){1,2})(?=(\()?)" % (
    "|".join(GREEK), re.sub(r"(?<!\\)\((?![?\]])", "(?:", SCRIPT)))  # its groups not captured
SPELLING = {"Hoelder": "H\u00f6lder"}
# Names of the checker's prose that stand for formulas: Huang's local matrices.
MATH_WORDS = {"Dbarbar_k": r"\overline{\bar D}_k", "Dbar_k": r"\bar D_k", "Mbar": r"\bar M",
              "QQ": r"\mathbb{Q}",
              "chi_Dbar": r"\chi_{\bar D}", "chi_Mbar": r"\chi_{\bar M}"}
SUM = re.compile(r"\b(sum|prod)_(?:\{([a-z0-9=+\-<\u2264]{1,12})\}|\(([a-z0-9=+\-<\u2264]{1,12})\)|([a-z]))"
                 r"(?:\^(?:\{([a-z0-9+\-]{1,8})\}|([a-z0-9]+)))?")
MATH_WORD = re.compile(r"\b(%s)\b" % "|".join(MATH_WORDS))
# Functions of the checker's prose set as formulas: ceil(w/(a-1)), sqrt(21), log_2, binom(m+1, k).
CALL = re.compile(r"\b(ceil|floor|sqrt|binom)\(|\blog_(\d+)\b|\b([A-Za-z])\^\((?=[^()]*\()|\bsqrt (\d+)\b"
                  r"|\b(cos|sin|exp)(?:\^(\d+))?(?=\()|\bsum(?= [A-Za-z]_)")
TEXT_SPECIAL = re.compile(SCRIPT_GROUP.pattern + r"|\\([A-Za-z]+)(?![A-Za-z])")


def _closing(s: str, i: int) -> int:
    """The index of the parenthesis closing the one opened just before s[i], or -1."""
    depth = 1
    for j in range(i, len(s)):
        depth += (s[j] == "(") - (s[j] == ")")
        if depth == 0:
            return j
    return -1


def _formula(s: str) -> str:
    """A short formula of the prose (the argument of ceil or sqrt) as math, no $."""
    out = re.sub(r"\b(%s)\b" % "|".join(GREEK), r"\\\1 ", s.replace("*", " "))
    return out.replace("\u2264", r"\le ").replace("\u2265", r"\ge ")


def _first_formula(s: str) -> tuple[int, int, str] | None:
    """The first formula-like piece of prose: (start, end, math without $), or None."""
    hits = [m for m in (SUM.search(s), MATH_WORD.search(s), CALL.search(s)) if m]
    if not hits:
        return None
    m = min(hits, key=lambda h: h.start())
    if m.re is SUM:  # sum_{k=2}^i, sum_(k=1)^3, prod_(i<=k): the sign with its limits
        low, high = next(g for g in m.groups()[1:4] if g), m.group(5) or m.group(6)
        return m.start(), m.end(), (rf"\{m.group(1)}_{{{_formula(low)}}}"
                                    + (rf"^{{{high}}}" if high else ""))
    if m.re is MATH_WORD:
        return m.start(), m.end(), MATH_WORDS[m.group(1)]
    if m.group(2):
        return m.start(), m.end(), rf"\log_{{{m.group(2)}}}"
    if m.group(5):  # cos^2(...): the function's name, its power
        return m.start(), m.end(), rf"\{m.group(5)}" + (rf"^{{{m.group(6)}}}" if m.group(6) else "")
    if m.group(0) == "sum":  # sum a_n z^n
        return m.start(), m.end(), r"\sum"
    if m.group(4):
        return m.start(), m.end(), rf"\sqrt{{{m.group(4)}}}"
    close = _closing(s, m.end())
    if close < 0:
        return None
    inner, name = _formula(s[m.end():close]), m.group(1)
    if m.group(3):  # a superscript with brackets inside: a^(-k(N-k-1))
        return m.start(), close + 1, rf"{m.group(3)}^{{{inner}}}"
    if name == "binom" and inner.count(",") == 1:
        top, bottom = (part.strip() for part in inner.split(","))
        return m.start(), close + 1, rf"\binom{{{top}}}{{{bottom}}}"
    math_ = rf"\sqrt{{{inner}}}" if name == "sqrt" else rf"\l{name} {inner}\r{name}"
    return m.start(), close + 1, math_


ROOT_PROSE = re.compile(r"(-?\d+\.\d+) \(root of ([^()]+)\)|\(root of ([^()]+?) near (-?\d+\.\d+)\.*\)"
                        r"|\(minimal polynomial ([^,()]+), in \[(-?\d+(?:/\d+)?), (-?\d+(?:/\d+)?)\]\)")


def _root_prose(s: str) -> tuple[int, int, str] | None:
    """The first algebraic number of the checker's prose ("0.19272925 (root of 32*theta**3 +
    4*theta - 1)", "(root of x**3 - 2 near 1.2599)", "(minimal polynomial p, in [l, u])"):
    (start, end, math "the real root
    approx 0.1927293 of 32 theta^3 + 4 theta - 1"), or None."""
    for m in ROOT_PROSE.finditer(s):
        decimal, poly = (m[1], m[2]) if m[1] else (m[4], m[3]) if m[3] else (None, m[5])
        node = parse_display(poly)
        coeffs = coefficients(node) if node is not None else None
        if not coeffs or len(coeffs) < 2:
            continue
        if decimal is None:  # "(minimal polynomial p, in [lo, hi])": the value of that root
            lo, hi = Fraction(m[6]), Fraction(m[7])
            return m.start(), m.end(), "(" + algebraic(coeffs, lo, hi, var=name_tex(
                next(iter(symbols(node)), "x")) or "x") + ")"
        if len(coeffs) == 3 and _quadratic_side_is_clear(coeffs, decimal):  # one square root
            return m.start(), m.end(), algebraic(coeffs, Fraction(decimal), Fraction(decimal))
        var = next(iter(symbols(node)), "x")
        return m.start(), m.end(), (rf"\text{{the real root }}\approx {decimal}"
                                    rf"\text{{ of }}\allowbreak {poly_tex(coeffs, name_tex(var) or var)}")
    return None


def _quadratic_side_is_clear(coeffs: list[Fraction], decimal: str) -> bool:
    """Whether the decimal of a root of ``c0 + c1 x + c2 x^2`` tells which root it is: the two
    roots are ``-b/2 +- sqrt(D)/2`` (``b = c1/c2``, ``D = b^2 - 4 c0/c2 > 0``) and the decimal,
    within a unit of its last place of the root, lies on that root's side of ``-b/2`` when
    ``D/4`` exceeds the square of a hundred such units."""
    b, c = coeffs[1] / coeffs[2], coeffs[0] / coeffs[2]
    disc = b * b - 4 * c
    places = len(decimal.split(".")[1]) if "." in decimal else 0
    return disc > 0 and disc / 4 > Fraction(100, 10 ** places) ** 2


# The prover's norms and signs in prose: "max_e ||T_e(b)||_1 = 3/2", "||T_e(b)||_Q <= 1", "+-1", "R^n".
NORM_PROSE = re.compile(r"(?P<max>max_(?P<sub>\w) )?\|\|(?P<arg>T_\w+\(\w\))\|\|_(?P<norm>\w)"
                        r"(?: (?P<rel>=|<=) (?P<val>-?\d+(?:/\d+)?))?"
                        r"|\+-(?P<pm>\d+)|\bR\^(?P<dim>[a-z])\b")


def _norm_prose(s: str) -> tuple[int, int, str] | None:
    """The first norm, ``+-`` sign or ``R^n`` of the prose: (start, end, math: ``\\max_e
    \\|T_e(b)\\|_1 = \\frac{3}{2}``, ``\\pm 1``, ``\\mathbf{R}^n``), or None."""
    m = NORM_PROSE.search(s)
    if m is None:
        return None
    if m["pm"]:
        tex_ = rf"\pm {m['pm']}"
    elif m["dim"]:
        tex_ = rf"\mathbf{{R}}^{{{m['dim']}}}"
    else:
        tex_ = (rf"\max_{{{m['sub']}}} " if m["max"] else "") + rf"\|{m['arg']}\|_{{{m['norm']}}}"
        if m["rel"]:
            tex_ += (" = " if m["rel"] == "=" else r" \le ") + frac(Fraction(m["val"]))
    return m.start(), m.end(), tex_


# A formula of the prose: numbers, one-letter names (with digits: A0, alpha2), Greek names,
# the grammar's functions before "(", operators and brackets.
FORMULA_TOKEN = re.compile(r"\d+(?![\d.])|(?:%s)\d*(?![A-Za-z])|(?:sqrt|root|binom)(?=\()"
                           r"|[A-Za-z]\d*(?![A-Za-z])|\*\*|[-+*/^()=<>]|(?<= )\|(?= )" % "|".join(GREEK))
FORMULA_OPERATOR = re.compile(r"[-+*/^=<>|]")


def _prose_formula(s: str) -> tuple[int, int, str] | None:
    """The first formula of the prose that the grammar's parser reads (the longest from the
    leftmost start: ``(1-z)^4 | S - 2``, ``N-k-1``, ``A0 - 2 = 0``): (start, end, math), or None.
    A piece glued to a word, a script or a decimal point is not one, nor a date (2023-01-09)."""
    tokens: list[tuple[int, int] | None] = []
    pos = 0
    while pos < len(s):
        if s[pos].isspace():
            pos += 1
            continue
        t = FORMULA_TOKEN.match(s, pos)
        if t:
            tokens.append((t.start(), t.end()))
            pos = t.end()
        else:  # a word, or one other character, ends a formula
            tokens.append(None)
            pos = re.compile(r"\w+|.").match(s, pos).end()
    for i, first in enumerate(tokens):
        before = s[max(0, first[0] - 2):first[0]] if first else ""
        if first is None or not re.search(r"(?:^|\s)[(\[{]?$", before) \
                or re.match(r"[+*/^=<>|]", s[first[0]]) \
                or (s[first[0]] == "-" and re.search(r"(?:^|[^A-Za-z])[A-Za-z0-9)]\s*$", s[:first[0]])) \
                or re.match(r"\d{4}-\d\d-\d\d\b", s[first[0]:]):
            continue  # glued to a word, a script, a decimal point, an operand, an argument; a date
        run = next((j for j in range(i, len(tokens)) if tokens[j] is None), len(tokens))
        for j in range(run, i, -1):
            start, end = first[0], tokens[j - 1][1]
            piece, after = s[start:end], s[end:end + 2]
            if re.match(r"[\w^_(\u2032]|\.\d", after) or not FORMULA_OPERATOR.search(piece) \
                    or piece.count("(") != piece.count(")") or not re.search(r"\w", piece) \
                    or re.search(r"(?<![A-Za-z])[mS]\^\(|\^\([^()]*\)\(", piece):
                continue  # (an order or a derivative, m^(k), a^(5)(1): a script of the prose)
            implicit = re.sub(r"(?<![\w.])(\d+)(?=[A-Za-z(])", r"\1*", piece)  # 2N, 2((1+z)/2)
            typeset = expression_tex(implicit.replace(" | ", " \u2223 "))
            if typeset is not None:  # plain brackets: a long formula breaks at its operators
                typeset = re.sub(r"\\(?:left|right)(?=[()])", "", typeset)
                wrapped = piece.startswith("(") and _closing(piece, 1) == len(piece) - 1
                return start, end, f"({typeset})" if wrapped else typeset
    return None


def text(s: str) -> str:
    """Plain text as LaTeX: specials escaped, Greek names, formulas the grammar reads
    (``(1-z)^4 | S - 2``, ``32*theta**3 + 4*theta - 1``) and simple scripts (``x^2``,
    ``z^{j/2}``, ``m_(ai+l)``, ``A0`` as A_0), sums and ``ceil``, ``sqrt``, ``log_2`` set in
    math; the checker's algebraic numbers as "the real root approx x of p", the prover's norms
    (``max_e ||T_e(b)||_1 = 3/2``), ``+-1`` and ``R^n`` in math too."""
    s = re.sub(r"(?<=\b[A-Za-z])'{1,3}(?=\()", lambda m: "\u2032" * len(m[0]), s)  # a''(1): primes
    s = s.replace(" -> ", " \u2192 ")
    s = re.sub(r"([)\]]) x ([(\[])|(?<=\d) x (?=\()", lambda m: f"{m[1] or ''} \u00d7 {m[2] or ''}",
               s)  # a box [a, b] x [c, d], a product 2 x (...)
    root = _root_prose(s) or _norm_prose(s) or _prose_formula(s)
    if root:
        start, end, tex_ = root
        return spaced(s[:start]) + rf"\({tex_}\)" + spaced(s[end:])
    s = re.sub(r"\s+", " ", re.sub(r"(?<=[\w)])\*\*(?=[\w(-])", "^", s)).strip()
    for ascii_form, spelled in SPELLING.items():
        s = s.replace(ascii_form, spelled)
    s = re.sub(r"(?<![A-Za-z])oo(?![A-Za-z])", "\u221e", s)  # sympy's infinity
    s = re.sub(r"(?:(?<=^)|(?<=[\s(\[,=]))-(?=[\d\u221e]|log_)", "\u2212", s)  # -9, -oo, -log_3: a minus sign
    s = s.replace("<=", "\u2264").replace(">=", "\u2265").replace(" -> ", " \u2192 ")
    s = re.sub(r"(?<=[\w)])\*(?=[A-Za-z(])", " ", s)  # 32*theta^3, j*z: implicit product
    s = re.sub(r"\b(\d+) ([a-z]+)\(s\)", lambda m: m[1] + " " + m[2] + ("" if m[1] == "1" else "s"),
               s)  # "1 instance(s)" -> "1 instance"
    s = re.sub(r"([)\]]) U ([(\[])", "\\1 \u222a \\2", s)  # a union of intervals
    found = _first_formula(s)
    if found:
        start, end, tex_ = found
        return spaced(s[:start]) + rf"\({tex_}\)" + spaced(s[end:])
    parts, last = [], 0
    for m in TEXT_SPECIAL.finditer(s):
        if m.group(4) is not None:  # a TeX symbol in prose (\lceil, \alpha): set as math
            if MACROS.get(m.group(4)) != 0 or m.group(4) in ("left", "right", "displaystyle"):
                continue
            parts += [_text(s[last:m.start()]), rf"\(\{m.group(4)}\)"]
        else:
            base, scripts = m.group(1), ""
            for op, braced, bracketed, single in re.findall(SCRIPT, m.group(2)):
                script = _formula((braced or bracketed or single).strip())
                if op == "^" and bracketed and (m.group(3) or base in ("m", "S")):
                    script = f"({script})"  # an order or a derivative: m^(1), a^(5)(1)
                scripts += f"{op}{{{script}}}"
            base = "\\" + base if base in GREEK else base
            parts += [_text(s[last:m.start()]), rf"\({base}{scripts}\)"]
        last = m.end()
    return "".join(parts) + _text(s[last:])


def spaced(s: str) -> str:
    """:func:`text` of a piece of a sentence, keeping a space at either end (one: the piece's own
    are stripped before it is set, so that a formula inside it does not double them)."""
    if not s.strip():
        return " " if s else ""
    return (" " if s[0].isspace() else "") + text(s.strip()) + (" " if s[-1].isspace() else "")


def _text(s: str) -> str:
    def token(m: re.Match[str]) -> str:
        base, op, script, index, capital_index, ch = m.groups()
        if ch is not None:
            return char(ch)
        if capital_index is not None:  # A0, M2, T4: Sun and Qi's indexed names
            return rf"\({base}_{{{capital_index}}}\)"
        if index is not None:
            if base not in GREEK:
                return base + index
            op, script = "_", index
        if base not in NAMES and not op:
            before, after = m.string[max(0, m.start() - 1):m.start()], m.string[m.end():m.end() + 2]
            variable = len(base) == 1 and base not in "aAI" and not re.match(r"[\w'\-.]", before) \
                and not re.match(r"\.\w|['\-]", after)  # "every k", not "e.g.", "B-spline"
            return rf"\({base}\)" if variable else base
        name = "\\" + base if base in NAMES else base
        return rf"\({name}{op}{{{script}}}\)" if op else rf"\({name}\)"
    return TEXT_TOKEN.sub(token, s)


def location_head(claim: dict[str, Any]) -> str:
    """The location up to its first comma-free qualifier: "Theorem 3, item 2"."""
    return claim["location"].split(";")[0].split(" (")[0]


def scheme_words(s: str) -> str:
    """A scheme's identifier in prose as words: "four_point" -> "the four-point scheme" (not
    inside a claim id such as huang2006:sec4.six_point)."""
    return re.sub(r"(?<![.:])\b([a-z]+)_point((?:_[a-z0-9]+)*)\b",
                  lambda m: f"the {m[1]}-point{m[2].replace('_', ' ')} scheme", s)


def char(ch: str) -> str:
    """One character of plain text as LaTeX."""
    if ch in UNICODE_MATH:
        return rf"\({UNICODE_MATH[ch]}\)"
    if ord(ch) >> 8 not in GBSN_BLOCKS:
        return rf"\texttt{{<U+{ord(ch):04X}>}}"
    return TEXT_ESCAPES.get(ch, ch)


def code(s: str) -> str:
    """An identifier or path in typewriter type, breakable after . : / _ and -."""
    return r"\texttt{%s}" % "".join(char(c) + (r"\allowbreak{}" if c in ".:/_-" else "")
                                     for c in s)


def literal(s: str) -> str:
    """Text shown literally in typewriter type (never trusted as LaTeX), breakable."""
    def line(ln: str) -> str:
        return "".join(char(c) + (r"\allowbreak{}" if c in ",;)}=" else "") for c in ln)
    lines = [ln.strip() for ln in s.splitlines() if ln.strip()]
    return r"\texttt{%s}" % r"\newline ".join(line(ln) for ln in lines)


def math(s: str) -> str:
    r"""A LaTeX math string in math mode, breakable after top-level commas and semicolons.

    \left, \right and \middle are dropped (their delimiters kept): a \left...\right group
    cannot break across lines, and in a table cell a long interval must. A formula with an
    environment (a matrix) cannot break at all: it keeps its delimiters and is shrunk to the
    width of its cell if need be.
    """
    if r"\begin{" in s:
        return r"\adjustbox{max width=\linewidth}{$%s$}" % s
    s = unfrac(re.sub(r"\\(?:left|right|middle)(?![A-Za-z])\s*\.?", "", s))
    s = re.sub(r"(?<![\\A-Za-z])(True|False)(?![A-Za-z])",
               lambda m: r"\text{%s}" % m.group(1).lower(), s)
    s = re.sub(r"([,;])\s*\\allowbreak\s*", r"\1", s)  # re-added below, once
    out, depth = [], 0
    for tok in re.findall(r"\\[A-Za-z]+\s*|\\.|.", s, re.S):
        depth += (tok == "{") - (tok == "}")
        out.append(tok + (r"\allowbreak " if depth == 0 and tok in (",", ";") else ""))
    return "$" + "".join(out) + "$"


def group(s: str, i: int) -> int:
    """The index after the brace group that starts at s[i] == "{"."""
    depth = 0
    for j in range(i, len(s)):
        if s[j] == "\\":
            continue
        if s[j] == "{" and (j == 0 or s[j - 1] != "\\"):
            depth += 1
        elif s[j] == "}" and s[j - 1] != "\\":
            depth -= 1
            if depth == 0:
                return j + 1
    return -1


def unfrac(s: str, limit: int = 60) -> str:
    r"""Long fractions written inline, ``(a)/(b)``, so that a formula can break across lines:
    a \frac cannot, and in a table cell a long one overflows."""
    out, i = [], 0
    while i < len(s):
        j = s.find(r"\frac{", i)
        if j < 0:
            out.append(s[i:])
            break
        a_end = group(s, j + 5)
        b_end = group(s, a_end) if a_end > 0 and s[a_end:a_end + 1] == "{" else -1
        if b_end < 0:
            out.append(s[i:j + 5])
            i = j + 5
            continue
        num, den = unfrac(s[j + 6:a_end - 1], limit), unfrac(s[a_end + 1:b_end - 1], limit)
        out.append(s[i:j])
        if len(num) + len(den) > limit:
            simple = re.fullmatch(r"[A-Za-z0-9]+", den.replace(" ", ""))
            out.append(f"({num})/" + (den if simple else f"({den})"))
        else:
            out.append(r"\frac{%s}{%s}" % (num, den))
        i = b_end
    return "".join(out)


# ------------------------------------------------------------------ the paper's printed LaTeX

# Macros allowed in printed math, with their number of mandatory arguments.
MACROS = {**dict.fromkeys(GREEK + ["var" + g for g in ("epsilon", "theta", "phi", "rho", "pi",
                                                          "sigma")]
                          + "Gamma Delta Theta Lambda Xi Pi Sigma Phi Psi Omega".split(), 0),
          **dict.fromkeys("frac dfrac tfrac binom".split(), 2),
          **dict.fromkeys("sqrt bar overline underline hat tilde widetilde widehat vec dot "
                          "mathbb mathrm mathbf mathcal boldsymbol operatorname text".split(), 1),
          **dict.fromkeys("left right".split(), 0),
          **dict.fromkeys("ldots cdots dots cdot times pm mp le leq ge geq ne neq infty in notin "
                          "subset subseteq cup cap sum prod int lim to rightarrow Rightarrow "
                          "quad qquad langle rangle lfloor rfloor lceil rceil mid approx equiv "
                          "sim partial max min sup inf log ln exp sin cos det deg gcd forall "
                          "exists circ prime ast star vert Vert lbrace rbrace colon displaystyle "
                          "ell emptyset varnothing wedge vee neg setminus triangle Leftrightarrow "
                          "iff implies lvert rvert lVert rVert overbrace underbrace".split(), 0)}
DELIMITERS = set("()[]|./") | {r"\{", r"\}", r"\langle", r"\rangle", r"\|", r"\lfloor",
                               r"\rfloor", r"\lceil", r"\rceil", r"\vert", r"\Vert", r"\lbrace",
                               r"\rbrace", r"\lvert", r"\rvert"}
MATH_TOKEN = re.compile(r"\\[A-Za-z]+|\\[{}|,;:! ]|\\.|[{}^_]|\s+|.", re.S)
CJK = re.compile(r"[\u2E80-\u9FFF\uF900-\uFAFF\uFE30-\uFE4F\uFF00-\uFFEF]+")
PROSE = re.compile(r"(?<![\\A-Za-z])[A-Za-z]{2,}\s+[a-z]{2,}(?![A-Za-z])")
WORD = re.compile(r"(?<![\\A-Za-z])[A-Za-z]{3,}(?![A-Za-z])")
GREEK_WORD = re.compile(r"(?<![\\A-Za-z])(%s)(\d*)(?![A-Za-z\d])" % "|".join(GREEK))


def checked_math(s: str) -> str | None:
    """``s`` as printed math if it passes a structural check, else None.

    Checks: only whitelisted macros, each with its arguments; balanced braces; \\left/\\right
    paired within a group and followed by a delimiter; no double or dangling scripts; no
    alignment, parameter, comment or math-shift characters; ASCII only (known Unicode symbols
    are mapped). Runs of spaces between two ordinary atoms become a visible space (a matrix
    printed as ``a_0 a_1 0`` keeps its gaps); words of three letters or more are set upright.
    """
    tokens = MATH_TOKEN.findall(s)
    out: list[str] = []
    # per group: open \left count, superscript used, subscript used, group is a script argument
    stack: list[list[Any]] = [[0, False, False, False]]
    keep = False  # the next atom is the argument of a script: the script flags stay
    i = 0

    def argument(j: int) -> int:
        """Index after one argument starting at tokens[j] (spaces skipped), or -1."""
        while j < len(tokens) and tokens[j].isspace():
            j += 1
        if j >= len(tokens) or tokens[j] in ("}", "^", "_"):
            return -1
        if tokens[j] != "{":
            return j + 1
        depth = 0
        for k in range(j, len(tokens)):
            depth += (tokens[k] == "{") - (tokens[k] == "}")
            if depth == 0:
                return k + 1
        return -1

    while i < len(tokens):
        tok = tokens[i]
        frame = stack[-1]
        if tok.isspace():
            before = out[-1][-1:] if out else ""
            after = tokens[i + 1][:1] if i + 1 < len(tokens) else ""
            if re.match(r"[A-Za-z0-9)}\]]", before) and re.match(r"[A-Za-z0-9\\(]", after) \
                    and not re.match(r"\\(?:cdot|times|le|ge|leq|geq|ne|neq|to|in|pm|mp|cup|"
                                     r"cap|approx|quad|qquad|right)\b", tokens[i + 1]):
                out.append(r"\ \allowbreak ")  # a visible gap, where a line may end
            i += 1
            continue
        if tok in "^_":
            slot = 1 if tok == "^" else 2
            if frame[slot] or argument(i + 1) < 0 or tokens[i + 1:i + 2] == [tok]:
                return None
            frame[slot], keep = True, True
            out.append(tok)
            i += 1
            continue
        script_argument, keep = keep, False
        if not script_argument:
            frame[1] = frame[2] = False
        if tok == "{":
            stack.append([0, False, False, script_argument])
            out.append(tok)
        elif tok == "}":
            if len(stack) == 1 or stack[-1][0] != 0:
                return None
            if not stack.pop()[3]:
                stack[-1][1] = stack[-1][2] = False
            out.append(tok)
        elif tok in "&#%$~" or tok == "\\\\":
            return None
        elif tok.startswith("\\") and tok[1:].isalpha():
            name = tok[1:]
            if name not in MACROS:
                return None
            if name in ("left", "right"):
                j = i + 1
                while j < len(tokens) and tokens[j].isspace():
                    j += 1
                if j >= len(tokens) or tokens[j] not in DELIMITERS:
                    return None
                frame[0] += 1 if name == "left" else -1
                if frame[0] < 0:
                    return None
                out.append(tok + " " + tokens[j])
                i = j + 1
                continue
            if name == "sqrt" and i + 1 < len(tokens) and tokens[i + 1] == "[":
                close = next((k for k in range(i + 2, len(tokens)) if tokens[k] == "]"), -1)
                if close < 0 or any(t in "{}[" for t in tokens[i + 2:close]):
                    return None
            j = i + 1
            for _ in range(MACROS[name]):
                while j < len(tokens) and tokens[j].isspace():
                    j += 1
                if name == "sqrt" and j < len(tokens) and tokens[j] == "[":
                    j = next(k for k in range(j, len(tokens)) if tokens[k] == "]") + 1
                j = argument(j)
                if j < 0:
                    return None
            out.append(tok + (" " if MACROS[name] == 0 else ""))
        elif tok.startswith("\\"):
            if tok not in (r"\{", r"\}", r"\|", r"\,", r"\;", r"\:", r"\!", r"\ "):
                return None
            out.append(tok)
        elif ord(tok) > 127:
            if tok not in UNICODE_MATH:
                return None
            out.append(UNICODE_MATH[tok] + " ")
        else:
            out.append(tok)
        i += 1
    if len(stack) != 1 or stack[0][0] != 0:
        return None
    joined = GREEK_WORD.sub(lambda m: "\\" + m[1] + (f"_{{{m[2]}}}" if m[2] else "") + " ",
                            "".join(out).strip())  # a transcribed alpha2 is the paper's alpha_2
    return WORD.sub(lambda m: r"\mathrm{%s}" % m.group(0), joined)


def depth_ok(s: str) -> bool:
    """Whether every ", " and "; " of ``s`` lies outside brackets (so splitting there keeps
    each formula whole)."""
    depth = 0
    for i, ch in enumerate(s):
        depth += (ch in "({[") - (ch in ")}]")
        if depth and ch in ",;" and s[i + 1:i + 2] == " ":
            return False
    return True


def printed(s: str) -> str:
    """The paper's text as printed: Chinese as text, the rest typeset as math where it passes
    :func:`checked_math`, else the whole text literally."""
    parts, flat = [], " ".join(s.split())
    cjk = CJK.findall(flat)
    for k, piece in enumerate(CJK.split(flat)):
        lead = re.match(r"[\s,.;:]*", piece).group(0)
        trail = re.search(r"[\s,.;:]*$", piece[len(lead):]).group(0)
        core = piece[len(lead):len(piece) - len(trail)] if trail else piece[len(lead):]
        parts.append("".join(char(c) for c in lead))
        if core and PROSE.search(core):  # words with formulas: each top-level clause alone
            for clause in re.split(r"([,;]\s)", core) if depth_ok(core) else [core]:
                if clause in (", ", "; "):
                    parts.append(clause)
                elif PROSE.search(clause):
                    parts.append(text(clause))
                else:
                    typeset = checked_math(clause)
                    parts.append(text(clause) if typeset is None else math(typeset))
        elif core:
            typeset = checked_math(core)
            if typeset is None:
                return literal(s)
            parts.append(math(typeset))
        parts.append("".join(char(c) for c in trail))
        if k < len(cjk):
            parts.append(cjk[k])
    return "".join(parts)


# ------------------------------------------------------------------ exact numbers and values

def frac(v: Fraction) -> str:
    """A rational as math (no $): ``-\\frac{1}{2}``, ``3``."""
    sign = "-" if v < 0 else ""
    v = abs(v)
    return f"{sign}{v.numerator}" if v.denominator == 1 else \
        rf"{sign}\frac{{{v.numerator}}}{{{v.denominator}}}"


def poly_tex(coeffs: list[Fraction], var: str = "x") -> str:
    """A polynomial (ascending coefficients) with integer coefficients, highest power first."""
    den = 1
    for c in coeffs:
        den = den * c.denominator // _gcd(den, c.denominator)
    ints = [int(c * den) for c in coeffs]
    g = 0
    for c in ints:
        g = _gcd(g, abs(c))
    ints = [c // (g or 1) for c in ints]
    if ints and ints[-1] < 0:
        ints = [-c for c in ints]
    terms = []
    for power in range(len(ints) - 1, -1, -1):
        c = ints[power]
        if c == 0:
            continue
        mag = abs(c)
        body = ("" if mag == 1 and power else str(mag)) + (
            "" if power == 0 else var if power == 1 else f"{var}^{{{power}}}")
        terms.append(("-" if c < 0 else "+") + " " + body)
    if not terms:
        return "0"
    first = terms[0]
    return (first[2:] if first.startswith("+") else "-" + first[2:]) + "".join(
        " " + t for t in terms[1:])


def polynomial_tex(coeffs: list[Fraction], var: str) -> str:
    """A polynomial with rational coefficients (ascending) as math, highest power first."""
    terms = []
    for power in range(len(coeffs) - 1, -1, -1):
        c = coeffs[power]
        if c == 0:
            continue
        mono = "" if power == 0 else var if power == 1 else f"{var}^{{{power}}}"
        mag = frac(abs(c)) if abs(c) != 1 or not power else ""
        terms.append(("-" if c < 0 else "+", mag + (" " if mag and mono else "") + mono))
    if not terms:
        return "0"
    return ("-" if terms[0][0] == "-" else "") + terms[0][1] + "".join(
        f" {sign} {body}" for sign, body in terms[1:])


def _gcd(a: int, b: int) -> int:
    while b:
        a, b = b, a % b
    return abs(a)


def _squarefree(n: int) -> tuple[int, int]:
    """``n = s^2 f`` with ``f`` squarefree (trial division; the numbers here are small)."""
    s, f, d = 1, 1, 2
    while d * d <= n:
        while n % (d * d) == 0:
            n //= d * d
            s *= d
        if n % d == 0:
            n //= d
            f *= d
        d += 1
    return s, f * n


def algebraic(poly: list[Fraction], lo: Fraction, hi: Fraction, approx: str | None = None,
              var: str = "x") -> str:
    """A real algebraic number (monic minimal polynomial, isolating interval) as math (no $):
    a fraction, a closed form with one square root, or "the root of p in [lo, hi]"."""
    if len(poly) == 2:
        return frac(-poly[0] / poly[1])
    if len(poly) == 3:
        b, c = poly[1] / poly[2], poly[0] / poly[2]
        disc = b * b - 4 * c
        if disc > 0:
            s, f = _squarefree(disc.numerator * disc.denominator)
            a_part, b_part = -b / 2, Fraction(s, 2 * disc.denominator)
            mid = (lo + hi) / 2
            sign = 1 if mid > a_part else -1
            den = a_part.denominator * b_part.denominator // _gcd(a_part.denominator,
                                                                 b_part.denominator)
            p, q = int(a_part * den), int(b_part * den)
            num = ("" if p == 0 else f"{p} ") + ("-" if sign < 0 else ("+" if p else "")) + \
                (f" {q}" if q != 1 else " ") + rf"\sqrt{{{f}}}"
            num = num.replace("  ", " ").strip()
            return num if den == 1 else rf"\frac{{{num}}}{{{den}}}"
    return rf"\text{{the real root}}\approx {sig(algebraic_value(poly, lo, hi))}\text{{ of }}\allowbreak " \
        + poly_tex(poly, var)


def sig(v: float, digits: int = 7) -> str:
    """``v`` to ``digits`` significant digits, as a plain decimal (never an exponent)."""
    if v == 0 or not isfinite(v):
        return "0" if v == 0 else ("-" if v < 0 else "") + r"\infty"
    places = max(0, digits - 1 - floor(log10(abs(v))))
    return f"{v:.{places}f}"


def decode_algebraic(data: dict[str, Any]) -> tuple[list[Fraction], Fraction, Fraction, str]:
    """``{"poly", "interval", "approx"}`` of a certificate as Fractions."""
    poly = [Fraction(c) for c in data["poly"]]
    lo, hi = (Fraction(v) for v in data["interval"])
    return poly, lo, hi, str(data.get("approx", ""))


def algebraic_value(poly: list[Fraction], lo: Fraction, hi: Fraction) -> float:
    """A float inside the isolating interval (bisection; for drawing only)."""
    if lo == hi:
        return float(lo)

    def f(x: Fraction) -> Fraction:
        return sum((c * x**i for i, c in enumerate(poly)), Fraction(0))
    a, b, fa = lo, hi, f(lo)
    for _ in range(50):
        m = (a + b) / 2
        fm = f(m)
        if fm == 0:
            return float(m)
        a, b, fa = (m, b, fm) if (fm > 0) == (fa > 0) else (a, m, fa)
    return float((a + b) / 2)


def interval_set(components: Iterable[tuple[str, str | None, str | None, str]]) -> str:
    """Components ``(open-bracket, lo, hi, close-bracket)`` (math strings, None for infinite)
    as a union, math (no $)."""
    parts = []
    for o, lo, hi, c in components:
        parts.append(o + (r"-\infty" if lo is None else lo) + ", "
                     + (r"\infty" if hi is None else hi) + c)
    return r" \cup ".join(parts) if parts else r"\emptyset"


# ------------------------------------------------------------------ expressions as text

# Expressions are read by the checker's one grammar parser (subdivcheck.expr; sympy's printed
# ``**`` is its ``^``) and typeset from the tree. Nothing is evaluated.
PRECEDENCE = {"add": 1, "sub": 1, "neg": 2, "mul": 3, "div": 4, "pow": 5, "num": 6, "sym": 6,
              "call": 6}
RELATIONS = {"<=": r"\le", ">=": r"\ge", "=": "=", "<": "<", ">": ">", "\u2223": r"\mid"}


def parse_display(s: str) -> X.Node | None:
    """The tree of an expression of the grammar (any names, free exponents), or None."""
    s = s.replace("**", "^")
    names = {v for kind, v in X.tokenize(s) if kind == "name"} - set(X.FUNCTIONS)
    try:
        return hoist(X.parse(s, names, free_exponents=True))
    except (X.ParseError, RecursionError):
        return None


def hoist(node: X.Node) -> X.Node:
    """Signs moved out of products and quotients: (-j) z / 8 -> -(j z / 8)."""
    args = tuple(hoist(a) for a in node.args)
    if node.op in ("mul", "div") and args[0].op == "neg":
        return X.Node("neg", (hoist(X.Node(node.op, (args[0].args[0], args[1]))),))
    if node.op == "neg" and args[0].op == "neg":
        return args[0].args[0]
    if node.op == "num" and node.value < 0:  # a negative exponent, folded by the parser
        return X.Node("neg", (X.Node("num", value=-node.value),))
    return X.Node(node.op, args, node.value)


def name_tex(name: str) -> str | None:
    """alpha2 -> \alpha_{2}, A3 -> A_{3}, theta -> \theta, x -> x; None for other words."""
    if name in ("True", "False"):
        return r"\text{%s}" % name.lower()
    greek = max((g for g in GREEK if name.startswith(g)), key=len, default=None)
    if greek is not None:
        rest = name[len(greek):]
        if not rest:
            return "\\" + greek
        if rest.isdigit() or (len(rest) == 1 and rest.isalpha()):
            return "\\%s_{%s}" % (greek, rest)
    m = re.fullmatch(r"([A-Za-z])(\d+|[a-z])?", name)
    if m:
        return m.group(1) + (f"_{{{m.group(2)}}}" if m.group(2) else "")
    return None


def node_tex(node: X.Node, parent: int = 0) -> str:
    """A tree of :func:`parse_display` as math (no $); ValueError for a name it cannot show."""
    op, args = node.op, node.args
    if op == "num":
        return frac(node.value)
    if op == "sym":
        out = name_tex(node.value)
        if out is None:
            raise ValueError(node.value)
        return out
    if op == "call":
        return call_tex(node)
    if op == "div":
        out = r"\frac{%s}{%s}" % (node_tex(args[0]), node_tex(args[1]))
    elif op == "pow":
        out = "%s^{%s}" % (node_tex(args[0], 6), node_tex(args[1]))
    elif op == "neg":
        out = "-" + node_tex(args[0], 2)
    elif op == "mul":
        left, right = node_tex(args[0], 3), node_tex(args[1], 3)
        numeric = right[:1].isdigit() or right.startswith("-") or right.startswith(r"\frac")
        out = left + (r" \cdot " if numeric else " ") + right
    else:
        left, right = node_tex(args[0], 1), node_tex(args[1], 2)
        out = left + (" + " if op == "add" else " - ") + right
    return rf"\left({out}\right)" if PRECEDENCE[op] < parent or (
        op == "neg" and parent >= 2) else out


def symbols(node: X.Node) -> set[str]:
    return ({node.value} if node.op == "sym" else set()).union(*(symbols(a) for a in node.args))


def coefficients(node: X.Node) -> list[Fraction] | None:
    """Ascending coefficients of a tree that is a polynomial in (at most) one name with rational
    coefficients; None otherwise."""
    if len(symbols(node)) > 1:
        return None

    def mul(p: list[Fraction], q: list[Fraction]) -> list[Fraction]:
        out = [Fraction(0)] * (len(p) + len(q) - 1)
        for i, a in enumerate(p):
            for j, b in enumerate(q):
                out[i + j] += a * b
        return out

    def walk(n: X.Node) -> list[Fraction] | None:
        args = [walk(a) for a in n.args] if n.op in ("add", "sub", "mul", "neg", "pow", "div") \
            else []
        if any(a is None for a in args):
            return None
        if n.op == "num":
            return [Fraction(n.value)]
        if n.op == "sym":
            return [Fraction(0), Fraction(1)]
        if n.op in ("add", "sub"):
            p, q = args
            q = q if n.op == "add" else [-c for c in q]
            size = max(len(p), len(q))
            return [(p[i] if i < len(p) else 0) + (q[i] if i < len(q) else 0) for i in range(size)]
        if n.op == "neg":
            return [-c for c in args[0]]
        if n.op == "mul":
            return mul(*args)
        if n.op == "div" and len(args[1]) == 1 and args[1][0] != 0:
            return [c / args[1][0] for c in args[0]]
        if n.op == "pow" and len(args[1]) == 1 and args[1][0].denominator == 1 \
                and 0 <= args[1][0] <= 64:
            out = [Fraction(1)]
            for _ in range(int(args[1][0])):
                out = mul(out, args[0])
            return out
        return None
    out = walk(node)
    while out and len(out) > 1 and out[-1] == 0:
        out.pop()
    return out


def call_tex(node: X.Node) -> str:
    """The grammar's functions: sqrt(e), root(p, lo, hi), binom(n, k), sum(j, lo, hi, f)."""
    name, args = node.value, node.args
    if name == "sqrt":
        return r"\sqrt{%s}" % node_tex(args[0])
    if name == "binom":
        return r"\binom{%s}{%s}" % (node_tex(args[0]), node_tex(args[1]))
    if name == "sum":
        j, lo, hi, f = (node_tex(a) for a in args)
        return r"\sum_{%s=%s}^{%s} %s" % (j, lo, hi, f)
    poly, lo, hi = coefficients(args[0]), coefficients(args[1]), coefficients(args[2])

    def at(x: Fraction) -> Fraction:
        return sum((c * x**i for i, c in enumerate(poly or [])), Fraction(0))
    if poly and lo is not None and hi is not None and len(lo) == len(hi) == 1 \
            and at(lo[0]) * at(hi[0]) < 0:  # a sign change: the decimal is that root's
        var = next(iter(symbols(args[0])), "x")
        return algebraic(poly, lo[0], hi[0], var=name_tex(var) or var)
    return r"\text{the root of }%s\text{ in }[%s, %s]" % tuple(node_tex(a) for a in args)


def expression_tex(value: str) -> str | None:
    """An expression, or a relation ``lhs = rhs`` (``<``, ``<=``, ...) of two, as math, or None."""
    sides = re.split(r"\s*(<=|>=|=|<|>|\u2223)\s*", value)
    nodes = [parse_display(side) for side in sides[::2]]
    if None in nodes:
        return None
    try:
        texts = [node_tex(n) for n in nodes]
    except ValueError:
        return None
    return texts[0] + "".join(f" {RELATIONS[rel]} {t}" for rel, t in zip(sides[1::2], texts[1:]))


def grammar_tex(value: str, sets: bool = True) -> str | None:
    """A value as printed by the checker or in the transcription grammar (an expression, an
    equation, a list ``[a, b, ...]``, or with ``sets`` a set of intervals joined by `` U ``) as
    math (no $), or None."""
    value = value.strip()
    try:
        if value == "{}":
            return r"\emptyset"
        if value.startswith("[") and value.endswith("]") and " U " not in value and (
                not sets or len(_split_top(value[1:-1])) != 2):
            items = [grammar_tex(v, sets) for v in _split_top(value[1:-1])] if value[1:-1] \
                else []
            return None if None in items else "[" + ",\\ ".join(items) + "]"
        if sets and value[:1] in "([" and value[-1:] in ")]" and "," in value:
            parts = []
            for piece in value.split(" U "):
                piece = piece.strip()
                inner = _split_top(piece[1:-1])
                if piece[:1] not in "([" or piece[-1:] not in ")]" or len(inner) != 2:
                    raise ValueError(piece)
                ends = []
                for end in inner:
                    end = end.strip()
                    node = None if end in ("-oo", "oo") else parse_display(end)
                    if end not in ("-oo", "oo") and node is None:
                        raise ValueError(end)
                    ends.append(None if node is None else node_tex(node))
                parts.append((piece[0], ends[0], ends[1], piece[-1]))
            return interval_set(parts)
        if value in ("True", "False"):
            return r"\text{%s}" % value.lower()
        return expression_tex(value)
    except (ValueError, RecursionError):
        return None


def _split_top(s: str) -> list[str]:
    """Split at the commas outside parentheses and brackets."""
    parts, depth, start = [], 0, 0
    for i, ch in enumerate(s):
        depth += (ch in "([") - (ch in ")]")
        if ch == "," and depth == 0:
            parts.append(s[start:i])
            start = i + 1
    return parts + [s[start:]]
