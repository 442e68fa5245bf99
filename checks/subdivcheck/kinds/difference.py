"""Theorems 1 and 2 as Huang uses them, Remark 1 (Romani's ``d_k``), the mark-point windows and the
printed rule sets (Huang, Sections 1.2, 2.1 and 2.3).

Everything is rebuilt from the mask: ``d_k = a^k z^{(a-1)(k+1)} m / sigma^{k+1}`` (Huang) and
``z^{-(a-1)(k+1)} d_k`` (Romani, without ``z^{a-1}``); the local matrix ``Dbar_k`` of ``d_k`` on the first
``n - k - 1`` offsets of ``Mbar``'s window (forward differences), Romani's on the last ``n - k - 1``
(backward differences); the ``(k+1)``-th difference matrix ``Delta`` and the identities
``Delta Mbar = a^-k Dbar_k Delta`` and ``chi_Mbar(x) = prod_{i<=k} (x - a^-i) a^{-k m} chi_Dbar(a^k x)``,
checked exactly over ``QQ[t]``.
"""
from __future__ import annotations

import json
from functools import lru_cache

import flint
import sympy

from .. import exact
from ..algebra import analyse, refinement_degree, symbol
from ..difference import divide, mask_polys, transition_matrices
from ..exact import CertificateError
from ..local import at, entries, huang_orders, is_invariant, polys, verify_charpoly, window
from ..outcome import Note, Outcome, decide, require, show
from ..scheme import verify_mask, width
from ..transcription import Claim, SchemeEntry, TranscriptionError, expression, formula
from ..values import structured
from . import kind, verified_once

X, Z = sympy.Symbol("x"), sympy.Symbol("z")


# ----------------------------------------------------------------------------- shared constructions

_D_MASKS: dict[str, dict[int, sympy.Expr]] = {}


def d_mask(scheme: SchemeEntry, k: int, value: sympy.Rational | None = None) -> dict[int, sympy.Expr]:
    """Huang's ``d_k`` as ``{n: d_n}`` (internal labels), at ``value`` of the parameter if given."""
    key = repr((scheme.arity, scheme.parameter, sorted((n, str(c.as_expr())) for n, c in scheme.mask.items()), k, value))
    if key not in _D_MASKS:
        _D_MASKS[key] = _d_mask(scheme, k, value)
    return dict(_D_MASKS[key])


def _d_mask(scheme: SchemeEntry, k: int, value: sympy.Rational | None) -> dict[int, sympy.Expr]:
    t = sympy.Symbol(scheme.parameter)
    quotient, exact_division = divide(mask_polys(scheme, value), scheme.arity, k + 1)
    require(exact_division, f"sigma^{k + 1} does not divide the symbol")
    shift = (scheme.arity - 1) * (k + 1)
    return {shift + n: sympy.expand(scheme.arity**k * exact.sympy_poly_expr(c, t))
            for n, c in quotient.items()}


def laurent_of(mask: dict[int, sympy.Expr]) -> sympy.Expr:
    return sympy.expand(sum(c * Z**n for n, c in mask.items()))


def same_entries(rows: list[list[sympy.Expr]], encoded: dict, t: sympy.Symbol) -> bool:
    claimed = encoded["entries"]
    return len(claimed) == len(rows) and all(
        len(cr) == len(r) and all(_same_entry(e, json.dumps(c), t) for e, c in zip(r, cr))
        for r, cr in zip(rows, claimed))


@lru_cache(maxsize=None)
def _same_entry(e: sympy.Expr, coefficients: str, t: sympy.Symbol) -> bool:
    """A matrix entry equals the certificate's (coefficients in ``t``, as JSON text): once per
    entry and process (the entries of all the matrices are a few mask coefficients and zeros)."""
    return sympy.expand(e - exact.poly({"vars": [str(t)], "coeffs": json.loads(coefficients)}).as_expr()) == 0


def difference_operator(n: int, order: int) -> sympy.Matrix:
    rows = sympy.zeros(n - order, n)
    for r in range(n - order):
        for l in range(order + 1):
            rows[r, r + l] = sympy.binomial(order, l) * (-1) ** (order - l)
    return rows


def intertwines(m_rows: list[list[sympy.Poly]], d_rows: list[list[sympy.Poly]], arity: int, k: int) -> bool:
    """``Delta Mbar == a^-k Dbar Delta`` exactly: both sides have entries of degree ``<= D`` in the
    parameter, so equality at ``D + 1`` values is equality."""
    n = len(m_rows)
    delta = flint.fmpq_mat([[int(e) for e in row] for row in difference_operator(n, k + 1).tolist()])
    bound = max((e.degree() for rows in (m_rows, d_rows) for row in rows for e in row if not e.is_zero), default=0)
    for value in range(bound + 1):
        if delta * at(m_rows, value) != flint.fmpq(1, arity**k) * at(d_rows, value) * delta:
            return False
    return True


def spectral_identity(chi_m: sympy.Poly, chi_d: sympy.Poly, order_d: int, arity: int, k: int) -> bool:
    """``chi_M(x) == prod_{i<=k} (x - a^-i) a^{-k m} chi_D(a^k x)`` in ``QQ[x, t]``."""
    gens = chi_m.gens
    leading = sympy.Poly(sympy.prod([X - sympy.Rational(1, arity**i) for i in range(k + 1)]), *gens, domain=sympy.QQ)
    position = chi_d.gens.index(X)
    scaled = sympy.Poly.from_dict(
        {monomial: c * sympy.Rational(arity**(k * monomial[position]), arity**(k * order_d))
         for monomial, c in chi_d.terms()}, *chi_d.gens, domain=sympy.QQ)
    return chi_m == leading * sympy.Poly(scaled.as_expr(), *gens, domain=sympy.QQ)


def charpoly_expr(entry: dict) -> sympy.Expr:
    return exact.poly(entry).as_expr()


# ------------------------------------------------------------------- Theorems 1 and 2 (Section 2.1)

def _check_levels(scheme: SchemeEntry, listed: list[dict], k_max: int, value: sympy.Rational | None) -> list[dict]:
    """Re-verify one block of matrices (generic, or at a special ``value``); returns per matrix and
    ``k``: the order of ``Dbar_k`` and whether invariance, intertwining and the identity hold."""
    a, t = scheme.arity, sympy.Symbol(scheme.parameter)
    orders = huang_orders(width(scheme), a)
    require([e["order"] for e in listed] == orders, "the matrices are not of orders N (, N-1)")
    mask = {n: (c.as_expr() if value is None else c.as_expr().subs(t, value)) for n, c in scheme.mask.items()}
    mask = {n: c for n, c in mask.items() if c != 0}
    results = []
    for entry in listed:
        n = entry["order"]
        offsets2 = window(n)
        require(entry["offsets2"] == offsets2 and entry["mark"] == ("vertex" if n % 2 else "midpoint"),
                "window or mark point of a local matrix")
        require(is_invariant(mask, a, offsets2), f"the window of order {n} is not invariant")
        m_rows = entries(mask, a, offsets2, sympy.Integer(0))
        chi_m = sympy.Poly(exact.poly(entry["charpoly"]).as_expr(), X, t, domain=sympy.QQ)
        verify_charpoly(polys(m_rows, t), chi_m)
        relations = entry["relations"]
        require([r["k"] for r in relations] == list(range(k_max + 1)), "one relation for each k")
        for r in relations:
            k = r["k"]
            d = d_mask(scheme, k, value)
            require(sympy.expand(exact.laurent_expr(r["d"]) - laurent_of(d)) == 0, f"d_{k} differs")
            d_offsets2 = offsets2[: n - k - 1]
            require(r["d_offsets2"] == d_offsets2, f"the window of D_{k} is not the first N-k-1 offsets")
            invariant = is_invariant(d, a, d_offsets2)
            require(invariant == r["d_invariant"], f"invariance of the window of D_{k}")
            d_rows = entries(d, a, d_offsets2, sympy.Integer(0))
            require(same_entries(d_rows, r["d_matrix"], t), f"an entry of D_{k} differs from d_(j - a j')")
            chi_d = sympy.Poly(exact.poly(r["d_charpoly"]).as_expr(), X, t, domain=sympy.QQ)
            verify_charpoly(polys(d_rows, t), chi_d)
            links = intertwines(polys(m_rows, t), polys(d_rows, t), a, k)
            require(links == r["intertwines"], f"Delta M = a^-k D_{k} Delta: decision differs")
            identity = spectral_identity(chi_m, chi_d, len(d_offsets2), a, k)
            require(identity == r["identity"], f"the spectral identity for k = {k}: decision differs")
            results.append({"order": n, "k": k, "d_order": len(d_offsets2), "mark": entry["mark"],
                            "holds": invariant and links and identity, "value": value})
    return results


@verified_once
def verify_spectrum(scheme: SchemeEntry, certificate: dict) -> list[dict]:
    generic, special = analyse(scheme)
    require(certificate["k_generic"] == generic.k, "k_generic differs")
    results = _check_levels(scheme, certificate["matrices"], generic.k, None)
    listed = {exact.q(e["value"]): e for e in certificate["special"]}
    require(set(listed) == set(special), "special values differ")
    for value, entry in sorted(listed.items()):
        require(entry["k"] == special[value].k, f"k at {value} differs")
        results += _check_levels(scheme, entry["matrices"], entry["k"], value)
    return results


@kind("difference_spectrum")
def compare_spectrum(claim: Claim, scheme: SchemeEntry, certificate: dict) -> Outcome:
    results = verify_spectrum(scheme, certificate)
    raw = claim.published["orders"]
    if not isinstance(raw, list):
        raise TranscriptionError(f"{claim.id}: published.orders must be a list (one per local matrix)")
    forms = [expression(v, {"N", "k"}, f"{claim.id}: published.orders[{i}]") for i, v in enumerate(raw)]
    orders = huang_orders(width(scheme), scheme.arity)
    big_n = orders[0]
    published_orders, derived_orders = [], []
    for r in results:
        index = orders.index(r["order"])
        form = forms[index] if index < len(forms) else None
        published_orders.append(None if form is None else
                                form.subs({sympy.Symbol("N"): big_n, sympy.Symbol("k"): r["k"]}))
        derived_orders.append(r["d_order"])
    orders_equal = len(forms) == len(orders) and published_orders == derived_orders
    equivalent = all(r["holds"] for r in results)
    published_equivalent = bool(claim.published["equivalent"])
    derived_forms = [sympy.Symbol("N") - sympy.Symbol("k") - 1 - i for i in range(len(orders))]
    if equivalent != published_equivalent:
        failing = [r for r in results if not r["holds"]]
        note = ("The spectral relation fails: " + ", ".join(
            f"{r['mark']} k = {r['k']}" + ("" if r["value"] is None else f" at {r['value']}") for r in failing) + ".")
        return Outcome("refuted", show([*forms, published_equivalent]), show([*derived_forms, equivalent]),
                       None, None, note, {"counterexample": note} if failing else {})
    return decide(claim, orders_equal, [*forms, sympy.true], [*derived_forms, sympy.true],
                  Note("spectral_relation", {"results": results, "parameter": scheme.parameter}),
                  f"The orders of D_k are {show(derived_forms)}, not the printed ones.")


# ------------------------------------------------------------------------------ Remark 1 (Romani)

@verified_once
def verify_romani(scheme: SchemeEntry, certificate: dict) -> list[dict]:
    a, t = scheme.arity, sympy.Symbol(scheme.parameter)
    generic, _ = analyse(scheme)
    require(certificate["k_generic"] == generic.k, "k_generic differs")
    levels = certificate["levels"]
    require([level["k"] for level in levels] == list(range(generic.k + 1)), "one level for each k")
    orders = huang_orders(width(scheme), a)
    results = []
    for level in levels:
        k = level["k"]
        shift = (a - 1) * (k + 1)
        huang = d_mask(scheme, k)
        romani = {n - shift: c for n, c in huang.items()}
        claimed_h, claimed_r = exact.laurent_expr(level["huang"]), exact.laurent_expr(level["romani"])
        require(sympy.expand(claimed_h - laurent_of(huang)) == 0, f"Huang's d_{k} differs")
        require(sympy.expand(claimed_r - laurent_of(romani)) == 0, f"Romani's d_{k} differs")
        shifted = Z ** shift  # the expected ratio; any other is found by cancelling
        ratio = shifted if sympy.expand(claimed_h - shifted * claimed_r) == 0 else sympy.cancel(claimed_h / claimed_r)
        transitions = {}
        for name, mask in (("huang", huang), ("romani", romani)):
            span, matrices = transition_matrices(mask, a, sympy.Integer(0))
            span = list(span)
            entry = level[f"{name}_transition"]
            require(entry["range"] == span, f"index range of the transition matrices of {name}'s d_{k}")
            require(len(entry["matrices"]) == a and all(same_entries(m, c, t) for m, c in zip(matrices, entry["matrices"])),
                    f"a transition matrix of {name}'s d_{k} differs")
            transitions[name] = (span, matrices)
        same_transitions = (transitions["romani"][0] == [v - (k + 1) for v in transitions["huang"][0]]
                            and all(sympy.expand(x - y) == 0 for mh, mr in zip(transitions["huang"][1], transitions["romani"][1])
                                    for rh, rr in zip(mh, mr) for x, y in zip(rh, rr)))
        require([m["order"] for m in level["matrices"]] == orders, "matrices of orders N (, N-1)")
        for entry in level["matrices"]:
            n = entry["order"]
            offsets2 = window(n)
            w_h, w_r = offsets2[: n - k - 1], offsets2[k + 1:]
            require(entry["huang_offsets2"] == w_h and entry["romani_offsets2"] == w_r, "windows of D_k")
            inv_h, inv_r, inv_mixed = is_invariant(huang, a, w_h), is_invariant(romani, a, w_r), is_invariant(romani, a, w_h)
            require([inv_h, inv_r, inv_mixed] == [entry["huang_invariant"], entry["romani_invariant"],
                                                  entry["mixed_invariant"]], "window invariance decisions differ")
            zero = sympy.Integer(0)
            rows_h, rows_r, rows_mixed = (entries(huang, a, w_h, zero), entries(romani, a, w_r, zero),
                                          entries(romani, a, w_h, zero))
            require(same_entries(rows_h, entry["huang_matrix"], t) and same_entries(rows_r, entry["romani_matrix"], t),
                    "an entry of D_k differs")
            chi_r, chi_mixed = exact.poly(entry["romani_charpoly"]), exact.poly(entry["mixed_charpoly"])
            verify_charpoly(polys(rows_r, t), sympy.Poly(chi_r.as_expr(), X, t, domain=sympy.QQ))
            verify_charpoly(polys(rows_mixed, t), sympy.Poly(chi_mixed.as_expr(), X, t, domain=sympy.QQ))
            same_matrix = all(sympy.expand(x - y) == 0 for rh, rr in zip(rows_h, rows_r) for x, y in zip(rh, rr))
            mixed_same = inv_mixed and sympy.expand(chi_mixed.as_expr() - chi_r.as_expr()) == 0
            results.append({"k": k, "mark": entry["mark"], "order": n, "ratio": ratio, "windows": (w_h, w_r),
                            "invariant": inv_h and inv_r, "same_matrix": same_matrix,
                            "same_transitions": same_transitions, "mixed_invariant": inv_mixed,
                            "mixed_same": mixed_same})
    return results


@kind("romani")
def compare_romani(claim: Claim, schemes: dict[str, SchemeEntry], certificate: dict) -> Outcome:
    """Remark 1 on every listed scheme. Romani's ``d_k`` (without ``z^(a-1)``) is Huang's shifted by
    ``z^(-(a-1)(k+1))``: the same scheme up to an index translation. Whether that is an error depends on
    the window on which Romani takes his local matrix, which his text (not available) would fix: so
    ``open`` unless the certificates show a difference that no window convention removes (``confirmed``
    then) or another factor than the printed one (``erratum``)."""
    entries = certificate["schemes"]
    require([e["scheme"] for e in entries] == list(schemes), "one entry per listed scheme, in order")
    printed = formula(claim.published["missing"], {"z", "a"}, f"{claim.id}: published.missing")
    published_error = bool(claim.published["in_error"])
    per_scheme, all_ratios, consequential, ratios = [], True, False, []
    for entry in entries:
        scheme = schemes[entry["scheme"]]
        try:
            verify_mask(entry, scheme)
            results = verify_romani(scheme, entry)
        except CertificateError as error:
            raise CertificateError(f"scheme {scheme.key}: {error}") from None
        missing = sympy.expand(printed.subs(sympy.Symbol("a"), scheme.arity))
        all_ratios = all_ratios and all(sympy.expand(r["ratio"] - missing ** (r["k"] + 1)) == 0 for r in results)
        ratios += [(r["ratio"], r["k"]) for r in results]
        consequential = consequential or not all(r["invariant"] and r["same_matrix"] and r["same_transitions"]
                                                 for r in results)
        misaligned = sorted({(r["k"], r["mark"]) for r in results if not r["mixed_invariant"]})
        per_scheme.append(f"{scheme.key} (a = {scheme.arity}, k = 0..{max(r['k'] for r in results)}"
                          + (f"; Romani's d_k on Huang's window not invariant at "
                             + ", ".join(f"k = {k} {mark}" for k, mark in misaligned) if misaligned else "") + ")")
    facts = ("Certified on " + "; ".join(per_scheme) + ": Huang's d_k / Romani's d_k = (z^(a-1))^(k+1); a shift of "
             "a symbol by z^((a-1)t) conjugates its scheme by the index translation i -> i + t (Romani's d_k: "
             "backward divided differences, labelled by the right end; Huang's: forward, left end). Both are "
             "Laurent polynomials under the same condition; on their own invariant windows, translated by "
             "k + 1, the local matrices D_k are equal entry for entry, so are their spectra, and the transition "
             "matrices T_0..T_(a-1) are equal with index ranges translated by k + 1. Only Huang's alignment "
             "(Romani's d_k on Huang's window) can fail to be invariant.")
    published_value, derived_value = show([printed, published_error]), structured([printed, consequential])
    if not all_ratios:
        factors = {sympy.expand(sympy.simplify(ratio ** sympy.Rational(1, k + 1))) for ratio, k in ratios}
        return Outcome("erratum", published_value, structured([sorted(factors, key=str), consequential]), None, None,
                       "Romani's and Huang's d_k do not differ by the printed factor. " + facts)
    if consequential == published_error:
        return decide(claim, True, [printed, published_error], [printed, consequential], facts, facts)
    return Outcome("open", published_value, derived_value, None, None,
                   "Whether Romani's formula is in error depends on the window on which he takes the local "
                   "matrix of order N-k-1 (his text is not available): with the invariant window of the scheme "
                   "his d_k defines, Theorems 1 and 2 hold with either formula; on Huang's window his d_k need not give "
                   "an invariant neighbourhood (where it does not is listed below). "
                   + facts)


# ---------------------------------------------------------------------- mark points and rule sets

@kind("windows")
def compare_windows(claim: Claim, scheme: SchemeEntry, certificate: dict) -> Outcome:
    a = scheme.arity
    orders = huang_orders(width(scheme), a)
    require(certificate.get("width") == width(scheme), "width differs")
    listed = certificate["orders"]
    require([e["order"] for e in listed] == orders, "orders are not N (, N-1)")
    mask = {n: c.as_expr() for n, c in scheme.mask.items()}
    derived = []
    for entry in listed:
        n = entry["order"]
        mark = "vertex" if n % 2 else "midpoint"
        require(entry["mark"] == mark, f"order {n} is a {mark} window")
        require(not (mark == "midpoint" and a % 2 == 0), "even arity has no edge-midpoint mark point")
        invariant = is_invariant(mask, a, window(n))
        require(invariant == entry["invariant"], f"invariance of the window of order {n}")
        derived.append((n, mark, invariant))
    published_orders = [int(v) for v in claim.published["orders"]]
    all_invariant = all(i for _, _, i in derived)
    text = ", ".join(f"order {n} at the {mark}: {'invariant' if i else 'NOT invariant'}" for n, mark, i in derived)
    if bool(claim.published["invariant"]) and not all_invariant:
        return Outcome("refuted", show([published_orders, True]), show([orders, False]), None, None,
                       f"{text}: a window of Huang's order is not an invariant neighbourhood.",
                       {"counterexample": text})
    return decide(claim, published_orders == orders and bool(claim.published["invariant"]) == all_invariant,
                  [published_orders, bool(claim.published["invariant"])], [orders, all_invariant],
                  f"N = ceil(w/(a-1)) with w = {width(scheme)}; {text} (every fine point of the window "
                  f"uses only coarse points of the window).",
                  f"The orders are {orders}; {text}.")


@kind("rules")
def compare_rules(claim: Claim, scheme: SchemeEntry, certificate: dict) -> Outcome:
    """The printed left-hand sides (residues) against a rule set defining every fine point once."""
    a = scheme.arity
    mask = {n: c.as_expr() for n, c in scheme.mask.items()}
    residues = sorted({n % a for n in mask})
    symmetric = all(sympy.expand(mask.get(-n, sympy.Integer(0)) - c) == 0 for n, c in mask.items())
    generic = refinement_degree(mask, a)[0]
    require(certificate["residues"] == residues, "residues of the rule set differ")
    require(certificate["symmetric"] == symmetric, "symmetry decision differs")
    require(certificate["reproduction_degree"] == generic, "degree of reproduction differs")
    raw = claim.published["residues"]
    if not isinstance(raw, list):
        raise TranscriptionError(f"{claim.id}: published.residues must be a list")
    printed = sorted(int(r) % a for r in raw)
    valid = residues == list(range(a)) and symmetric and generic >= 1
    equal = printed == residues
    return decide(claim, equal and valid, printed, residues, "Every residue class mod a has exactly one rule.",
                  Note("rules", {"printed": printed, "residues": residues, "arity": a, "symmetric": symmetric,
                                 "degree": generic}))

