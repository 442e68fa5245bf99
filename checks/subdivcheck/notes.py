"""The checker's notes: the sentences a verdict entry's ``note`` says, written from the facts a
kind's check established (an ``outcome.Note``: a writer's name and its facts).

A layer above the trusted core: the core decides the verdict and hands over the facts, the front end
(``run.py``) calls :func:`written` on each entry; nothing here decides anything. A writer is
registered under the name the kind gives (``@writes("name")``); the display normalisations a note
shows (``sympy.factor`` of a residual, a printed value at ``z = 1``) are done here, for the reader.
"""
from __future__ import annotations

from typing import Any, Callable

import sympy

from .outcome import Note, prose, show

Writer = Callable[[dict[str, Any]], str]
WRITERS: dict[str, Writer] = {}
Z = sympy.Symbol("z")


def writes(name: str) -> Callable[[Writer], Writer]:
    """Register ``function`` as the writer of the notes named ``name``."""
    def register(function: Writer) -> Writer:
        if name in WRITERS:
            raise RuntimeError(f"note writer {name!r} is registered twice")
        WRITERS[name] = function
        return function
    return register


def text(note: str | Note) -> str:
    """A note as text: written by its writer from its facts, or already a sentence."""
    return WRITERS[note.writer](note.facts) if isinstance(note, Note) else note


def written(entry: dict) -> dict:
    """The verdict entry with its note as text."""
    return {**entry, "note": text(entry["note"])}


# ------------------------------------------------------------------ Sun & Qi symbols (kinds/symbol.py)

@writes("table_row.solvable")
def _row_solvable(f: dict) -> str:
    how = ("the equations left after solving are " + show([sympy.factor(e) for e in f["obstruction"]])
           if not f["solvable"] else "solvable")
    if f["equal"]:
        return f"S(1) = 2, S^(k)(1) = 0 (k <= {f['target']}) for alpha_1..: {how}."
    return f"The system is {'solvable' if f['solvable'] else 'not solvable'}: {how}."


@writes("table_row.unreadable")
def _row_unreadable(f: dict) -> str:
    return ("The cell cannot be read in the source text; derived value (from S(1) = 2, S^(k)(1) = 0, "
            f"k = 1..{f['target']}): {prose(f['derived'])}.")


@writes("table_row.reproduction")
def _row_reproduction(f: dict) -> str:
    extra = ""
    if f["family"]:
        off = int(f["generation_offset"])
        j_plus = "j" + (f" {'+' if off > 0 else '-'} {abs(off)}" if off else "")
        extra = f" (valid for every j with {j_plus} >= {f['degree']}, the generation degree being {j_plus})"
    elif f["rises"]:
        extra = "; it rises at " + ", ".join(f"{f['free'][0]} = {v} (degree {d})" for v, d in sorted(f["rises"].items()))
    elif f["free"]:
        extra = "; for no rational value of the free parameter does it rise"
    free = ", ".join(map(str, f["free"] or []))
    return (f"Reproduction degree {f['degree']} " + (f"identically in the free parameters ({free})" if free
                                                      else "(no free parameter)") + ": the order of S - 2 at z = 1 is "
            f"{f['order_at_1'] + 1}" + (f", the generation degree {f['generation']}, direct refinement "
                                         f"of x^e gives {f['refinement']}" if not f["family"] else "")
            + extra + (". Convergence, which the reproduction presupposes, is decided by the row's continuity claim."
                       if f["free"] else ". Convergence is not decided here."))


@writes("table_row.family_symbol")
def _row_family_symbol(f: dict) -> str:
    d, j, ratio = f["derivatives"], f["index"], f["ratio"]
    info = (f"S = a_j(z) b(z) with b = {show(f['cofactor'])}; S(1) = {show(d[0])}, "
            f"S'(1) = {show(d[1])} (centred, tau = 0), support [-j/2 - {f['order']}, "
            f"j/2 + {f['order']}]")
    if f["equal"]:
        return f"{info}."
    note = f"The printed generating function differs from {f['derived']}: {info}."
    if ratio.has(j) and any(t.has(Z**j) or t.has(Z**(j / 2)) for t in sympy.Add.make_args(ratio)):
        note += " The printed prefactor is not z^(-j/2) (a power of z with exponent in j remains)."
    return note


@writes("table_row.symbol")
def _row_symbol(f: dict) -> str:
    d, support = f["derivatives"], f["support"]
    info = (f"S(1) = {show(d[0])}, S'(1) = {show(d[1])}, support "
            f"[{support[0]}, {support[1]}], {'symmetric' if f['symmetric'] else 'not symmetric'}")
    if f["equal"]:
        return f"Exactly a(z) b(z) with the solved parameters; {info}."
    try:
        pub_one = sympy.expand(sympy.together(f["printed"]).subs(Z, 1))
    except (TypeError, ValueError):
        pub_one = None
    return f"The printed generating function differs from the exact S ({info}); the printed one has S(1) = {show(pub_one)}."


@writes("base_symbol")
def _base_symbol(f: dict) -> str:
    shown = ", ".join(f"a^({k})(1) = {show(v)}" for k, v in enumerate(f["derivatives"]))
    if f["equal"]:
        return f"Generation degree {show(f['generation'])}; {shown}: every printed condition holds identically."
    failed = [f"{text}: {show(sympy.factor(residual))} != 0" for text, residual in f["failed"]]
    return f"Generation degree {show(f['generation'])}; {shown}. " + ("Failing: " + "; ".join(failed) if failed else "")


@writes("lemma")
def _lemma(f: dict) -> str:
    extra = (f"; refinement w.r.t. tau = +1/2 gives degree {f['plus']}" if "plus" in f
             else f"; with tau = 0 instead refinement gives {f['primal']}" if "primal" in f else "")
    return (f"Example {f['example']} (arity {f['arity']}, symbol {show(f['symbol'])}): generation degree "
            f"{f['generation']}, the lemma's algebraic test gives degree {f['criterion']} (order {f['order']}), direct "
            f"one-step refinement of x^e w.r.t. the shift tau = {f['tau']} gives {f['refined']}{extra}."
            + (" A cited theorem: shown on examples, not proved." if f["cited"] else ""))


# ------------------------------------------------------------------ Sun & Qi Section 3 (kinds/proof.py)

CASE_TEXT = {"ge3": ">= 3"}  # the cases of Theorems 1 and 2 as the notes say them


@writes("proof.identity")
def _proof_identity(f: dict) -> str:
    names = ", ".join(["S(1) = 2"] + [f"S^({k})(1) = 0" for k in range(1, f["used"])])
    return (f"Not an identity: the exact Leibniz value is S^({f['degree']})(1) = {show(f['exact'])}; the "
            f"printed line differs by {show(sympy.factor(f['difference']))}, which vanishes given the "
            f"earlier lines ({names}) of the same system. The line silently uses them; as a line of "
            f"the system it is equivalent, so the proof stands.")


@writes("proof.equivalent")
def _proof_equivalent(f: dict) -> str:
    if f["equal"]:
        how = ("the same ideal (equal reduced lex Groebner bases)" if f["same_ideal"]
               else "the same solution set (radicals)")
        case = CASE_TEXT.get(f["case"], f"= {f['case']}")
        return (f"Equivalent to S(1) = 2, S^(n)(1) = 0 (n = 1..{f['degree']}) for case i {case}: {how}. "
                f"Conditions on a alone: {prose([sympy.Eq(c, 0) for c in f['conditions']])}.")
    missing, extra = [show(e) for e in f["missing"]], [show(p) for p in f["extra"]]
    return ("Not equivalent to the system: " + (f"not implied by the printed conditions: {missing}; " if missing else "")
            + (f"printed but not implied by the system: {extra}" if extra else ""))


# ------------------------------------------------------------------ background statements (kinds/background.py)

@writes("bspline")
def _bspline(f: dict) -> str:
    facts = [f"N_{n}(x) = sum_k c_k N_{n}(2x - k) with c = {show(c)}" for n, c in zip(f["degrees"], f["coefficients"])]
    note = "; ".join(facts) + " (exactly, and for no other c: the N_n(2x - k) are independent)"
    if f["scheme"] is not None:
        note += f"; the mask of the rules of {f['scheme']} is c (up to a shift), so its limit function is N_{f['degrees'][0]}"
    differ = [f"degree {n}: the published symbol gives {show(printed)}" for n, printed in f["differ"]]
    return note + "." + (" " + "; ".join(differ) + "." if differ else "")


@writes("tradeoff")
def _tradeoff(f: dict) -> str:
    return (f"Reproduction by refining samples (certificate of {f['precision']}); the family's class "
            f"({f['max_continuity']}): {text(f['family'])} At {show(f['at'])} ({f['special_continuity']}): "
            f"{text(f['point'])}")


@writes("column_indexing")
def _column_indexing(f: dict) -> str:
    """Why a row index that is not ``a*k + i`` plus a constant is wrong: the first two mask entries
    it puts in one row (a reader's explanation, not a check: the verdict rests on the constant)."""
    row, shift, mask = f["row"], f["shift"], f["mask"]
    if not shift.free_symbols:
        return f"Column k of M holds m_i in row a*k + i{'' if shift == 0 else f' + {shift}'}: the mask shifted by a rows."
    a, k, i = sympy.symbols("a k i")
    at = lambda p: row.subs({a: f["arity"], k: 0, i: p})  # noqa: E731  (the row of m_p in column 0)
    clash = next(((p, q) for p in range(len(mask)) for q in range(p + 1, len(mask))
                  if sympy.expand(at(p) - at(q)) == 0 and sympy.expand(mask[p] - mask[q]) != 0), None)
    why = (f"as printed, m_{clash[0]} = {show(mask[clash[0]])} and m_{clash[1]} = {show(mask[clash[1]])} of {f['scheme']} "
           f"would both be the entry M_({show(at(clash[0]))}, 0)" if clash else f"row {row} - (a*k + i) is not a constant")
    return f"Column k of M holds m_i in row a*k + i (P^(j+1)_n = sum_k m_(n-ak) P^j_k); {why}."


# ------------------------------------------------------------------ Huang's construction (kinds/construction.py)

@writes("construction.sequence")
def _construction_sequence(f: dict) -> str:
    k, derived, printed, factor, scale = f["index"], f["derived"], f["printed"], f["factor"], f["scale"]
    note = (f"m^({k}) derived by the recurrence from the template" + (f" after {', '.join(f['eliminated'])}"
            f" were substituted" if k else "") + f"; {len(derived)} entries, shown as {scale} x [...].")
    if f["equal"]:
        return note
    diff = []
    if factor != scale and len(printed) == len(derived) and all(
            sympy.expand(scale * p - d) == 0 for p, d in zip(printed, derived)):
        diff.append(f"the printed entries are m^({k})/{scale} but the prefactor is printed as {factor}")
    if len(printed) != len(derived):
        diff.append(f"{len(printed)} entries printed for {len(derived)}")
    else:
        wrong = [i for i, (p, d) in enumerate(zip(printed, derived)) if sympy.expand(factor * p - d) != 0]
        if wrong and not diff:
            diff.append("entries " + ", ".join(f"{i + 1} (printed {show(printed[i])}, derived "
                                               f"{show(sympy.expand(derived[i] / factor))})" for i in wrong))
    return note + " Differs: " + "; ".join(diff) + "."


@writes("construction.at")
def _construction_at(f: dict) -> str:
    free, solved = f["free"], f["solved"]
    if f["equal"]:
        return (f"The a_5 step gives {free} = {solved}; the family at {solved} equals the fully solved "
                f"coefficients ({'consistent' if f['consistent'] else 'INCONSISTENT'}).")
    wrong = [f"{f['unknowns'][i]}: printed {show(p)}, exact {show(d)}"
             for i, (p, d) in enumerate(zip(f["printed"], f["final"])) if p != d]
    return (f"At {free} = {solved}: " + "; ".join(wrong) + f". The family at {solved} and the fully "
            f"solved construction agree ({'consistent' if f['consistent'] else 'inconsistent'}) on the exact values.")


@writes("construction.last")
def _construction_last(f: dict) -> str:
    return (f"The class sums of m^({f['last']}) minus 1 are {show(f['sums'])}: no unknown is left and "
            f"(**) fails, so sigma does not divide it once more.")


@writes("construction.condition")
def _construction_condition(f: dict) -> str:
    return (f"At every step, once (**) holds the recurrence leaves a zero remainder (sigma divides "
            f"a m^(k)); before it is imposed the remainder is {'never' if f['necessary'] else 'not always'} "
            f"zero" + (", so (**) is also necessary." if f["necessary"] else "."))


@writes("construction.recurrence")
def _construction_recurrence(f: dict) -> str:
    return (f"a m^(k)(z) = sigma_a(z) m^(k+1)(z) for every step with both sequences written from index "
            f"0, so the printed recurrence holds with the same index i on both sides. Read with the "
            f"fixed labels of the line before it (a z^(a-1) m^(k)(z) = m^(k+1)(z) sigma_a(z)), the left "
            f"side would be a m_(i-a+1)^(k) (shift a - 1 = {f['arity'] - 1}): the step drops z^(a-1), exactly the "
            f"relabelling that Remark 1 calls Romani's error; it is harmless, since Definition 4 writes "
            f"every mask from index 0.")


@writes("construction.dk")
def _construction_dk(f: dict) -> str:
    return (f"For k = 0..{f['after'] - 1} (family) and k = {f['last']} at the final value, "
            f"Huang's d_k(z) written from index 0 equals m^(k+1)(z)/{f['arity']} entry for entry "
            f"(d_k = a^k z^((a-1)(k+1)) m / sigma^(k+1) differs from it only by the power of z).")


# ------------------------------------------------------------------ Huang's difference schemes (kinds/difference.py)

@writes("spectral_relation")
def _spectral_relation(f: dict) -> str:
    blocks: dict = {}
    for r in f["results"]:
        blocks.setdefault(r["value"], {}).setdefault((r["order"], r["mark"]), []).append(r["k"])
    where = "; ".join(
        ("generic" if value is None else f"at {f['parameter']} = {value}") + ": " + ", ".join(
            f"{mark} (order {order}) k = 0..{max(ks)}" for (order, mark), ks in block.items())
        for value, block in blocks.items())
    return (f"For every local matrix and every k with sigma^(k+1) | m ({where}): D_k, the local matrix "
            f"of Huang's d_k on the first N-k-1 offsets of the window (forward differences), is an "
            f"invariant window of d_k; Delta M = a^-k D_k Delta and chi_M(x) = prod_(i<=k)(x - a^-i) "
            f"a^(-k(N-k-1)) chi_D(a^k x) hold exactly over QQ[{f['parameter']}]; so spectrum(M) = "
            f"{{1, ..., 1/a^k}} + a^-k spectrum(D_k), and rho(D_k) < 1 iff the eigenvalue structure "
            f"of Section 2.1 holds.")


@writes("rules")
def _rules(f: dict) -> str:
    a, printed, residues = f["arity"], f["printed"], f["residues"]
    missing = sorted(set(range(a)) - set(printed))
    repeated = sorted({r for r in printed if printed.count(r) > 1})
    return (f"The printed rules give the residues {printed} mod {a}: "
            + (f"{', '.join(f'{a}i+{r}' for r in repeated)} twice, " if repeated else "")
            + (f"{', '.join(f'{a}i+{r}' for r in missing)} never; " if missing else "")
            + f"with the corrected left-hand sides ({residues}) the rule set is "
            + ("symmetric (m_n = m_-n: the third rule is the mirror image of the second), " if f["symmetric"] else "")
            + f"and reproduces polynomials of degree {f['degree']}, so the third rule is P_(3i+2) (typo in the "
            f"left-hand side).")


# ------------------------------------------------------------------ Huang's criterion and continuity at a point

@writes("criterion")
def _criterion(f: dict) -> str:
    how = (f"{f['candidates']} candidate endpoints (circle crossings), {f['cells']} cells, each "
           f"decided by Schur-Cohn at a rational sample" if f["candidates"] is not None
           else f"{f['points']} isolated parameter values decided exactly")
    if f["equal"]:
        return f"Step 4 at level {f['level']}: {how}; endpoints compared exactly."
    return f"Step 4 at level {f['level']} holds exactly on {prose(f['set'])}, not on the printed set ({how})."


@writes("step4")
def _step4(f: dict) -> str:
    note = (f"At j = {f['level']} (k = {f['k']}, a = {f['arity']}) Step 4 with the bound 1/a^k = {f['bound_k']} holds "
            f"exactly on {prose(f['with_k'])}, with 1/a^j = {f['bound_j']} on {prose(f['with_j'])}; "
            f"the paper's own result at this level is {f['printed']}.")
    if f["equal"]:
        return note
    return note + (" The paper's applications use 1/a^j: the printed k is a typo for the loop "
                   "variable j (the same slip is in both displays of Step 4)." if f["reproduces_j"] else
                   " Neither bound reproduces the paper's result.")


@writes("special_continuity")
def _special_continuity(f: dict) -> str:
    proved = f["proved"]
    levels = f"levels 0..{proved - 1}" if proved > 1 else "level 0" if proved else "no level"
    note = (f"At {f['parameter']} = {show(f['at'])}: JSR < 1 certified by a polytope norm for the difference schemes "
            f"of {levels}; {f['why']}")
    return note + (f" (necessity: {f['stability'] or 'C^0 needs none'})." if f["necessary"] else ".")


# ------------------------------------------------------------------ pseudo-splines (kinds/pseudo_spline.py)

@writes("pseudo_spline.identification")
def _pseudo_spline_identification(f: dict) -> str:
    l, cofactor = f["l"], f["cofactor"]
    if f["equal"]:
        return (f"With j = 2m, a_j = 2 C^m and the solved b(z) = {show(cofactor)} equals "
                f"sum_(k=0)^{l} binom(m+{l}, k) S^k C^({l}-k) exactly in m: S = 2 x (the type-II [m,{l}] mask) "
                "against the corrected Definition 2 (Dong and Shen's type II, a(xi) itself, not the printed "
                "a(xi)^2: claim def2.type2). It is not a type-I mask (that would need |S/2|^2 = the sum).")
    return f"The row's S is not 2 x the type-II [m,{l}] mask: b = {show(cofactor)}, expected {show(f['pseudo'])}."
