"""The report's front (key findings, corrections, exact sets, origins) on a small synthetic
verdicts file carrying the fields of issues 11 and 12 (origin, source, severity, truth), and its
fallbacks when they are absent (today's verdicts)."""
from __future__ import annotations

from typing import Any

from subdivcheck import report_exact as E
from subdivcheck import report_findings as K


def claim(cid: str, verdict: str, **extra: Any) -> dict[str, Any]:
    base = {"id": cid, "paper": cid.split(":")[0], "location": "Theorem 3, item 2",
            "statement": "For 0 < theta < 1/4 the scheme is C^1.", "kind": "continuity",
            "verdict": verdict, "printed": None, "published": "(0, 1/4)", "derived": None,
            "published_tex": None, "derived_tex": None, "certificate": None, "note": "A note."}
    return {**base, **extra}


def end(exact: str, decimal: str, closed: bool = False, poly: list[int] | None = None,
        interval: list[str] | None = None) -> dict[str, Any]:
    """An end as the checker writes it; a rational's ``poly`` and ``interval`` follow from it."""
    if poly is None and decimal not in ("inf", "-inf"):
        num, _, den = exact.partition("/")
        poly, interval = [-int(num), int(den or 1)], [exact, exact]
    return {"exact": exact, "decimal": decimal, "closed": closed,
            **({"poly": poly, "interval": interval} if poly else {})}


THETA_STAR = ("the root of 32*theta^3 + 4*theta - 1 in [0, 1/2]", "0.1927292500", [-1, 4, 0, 32],
              ["0", "1/2"])
TRUTH = {"level": 1, "parameter": "theta",
         "holds": [{"lo": end("0", "0"), "hi": end("1/8", "0.125", True)}],
         "fails": [{"lo": end(*THETA_STAR[:2], False, *THETA_STAR[2:]), "hi": end("oo", "inf")}],
         "undecided": [{"lo": end("1/8", "0.125"),
                        "hi": end(*THETA_STAR[:2], True, *THETA_STAR[2:])}]}


def data(*claims: dict[str, Any]) -> dict[str, Any]:
    return {"papers": [{"id": "p", "title_en": "A paper", "title_zh": "", "authors": "A",
                        "venue": "V"}], "claims": list(claims)}


def test_truth_ends_are_typeset_in_words_with_their_decimal() -> None:
    sets = E.from_truth(TRUTH)
    fails = E.union_tex(sets.fails)
    assert r"the real root}\approx 0.1927292" in fails  # as in the issue: 7 digits
    assert r"32\theta^{3} + 4\theta - 1" in fails and r"\infty)" in fails
    assert E.union_tex(sets.holds) == r"(0, \frac{1}{8}]"
    assert E.union_tex(sets.undecided).startswith(r"(\frac{1}{8}, ") and fails.startswith("(")


def test_a_truth_end_outside_the_grammar_is_an_error_naming_it() -> None:
    bad = {**TRUTH, "holds": [{"lo": {"exact": "sqrt(2)/7", "decimal": "0.2", "closed": False},
                               "hi": end("1", "1")}]}
    try:
        E.from_truth(bad)
    except ValueError as e:
        assert "sqrt(2)/7" in str(e)
    else:
        raise AssertionError("accepted an end that is neither rational nor a root")


def test_corrections_are_ordered_by_severity_with_their_source() -> None:
    d = data(claim("p:a", "erratum", kind="table_row", severity="artefact", source="text",
                   published="2", derived="3"),
             claim("p:b", "erratum", kind="table_row", published="2", derived="3"),
             claim("p:c", "erratum", kind="table_row", severity="misprint", source="author",
                   published="2", derived="3"),
             claim("p:d", "refuted", truth=TRUTH))
    order = [g[0]["id"] for g in K.correction_groups(d)]
    assert order == ["p:d", "p:c", "p:a", "p:b"]  # refuted (a result), misprint, artefact, none
    tex = K.corrections_tex(d, {})
    assert "source text (check against the printed paper)" in tex and "unclassified" in tex
    assert "see the row" not in tex and r"\approx" in tex


def test_refutations_without_sets_form_one_row_and_one_finding() -> None:
    d = data(*(claim(f"p:table1.row{i}.c", "refuted", kind="table_row",
                     location="Section 4, Table 1, row 2",
                     note="Refuted as an error: a relabelling; more.") for i in range(3)))
    groups = K.correction_groups(d)
    assert [len(g) for g in groups] == [3]
    assert "(3 claims)" in K.corrections_tex(d, {})
    lines = dict(K.findings(d, {}))["p"]
    assert sum("a relabelling" in ln for ln in lines) == 1  # the note's conclusion, once


def test_open_claims_are_key_findings_with_what_is_known() -> None:
    """An open continuity claim says what is certified and where it is undecided; open claims of
    one place without sets form one line that links the place once."""
    d = data(claim("p:thm3.1", "open", truth=TRUTH),
             *(claim(f"p:table5.row3.{w}", "open", kind="table_row", location="Section 4, Table 5, row 3",
                     note="The cell cannot be read in the source text; more.") for w in ("alphas", "form")))
    lines = dict(K.findings(d, {}))["p"]
    known = [ln for ln in lines if "Theorem 3, item 2" in ln]
    assert len(known) == 1 and "Known:" in known[0] and "undecided on" in known[0]
    row = [ln for ln in lines if "cannot be read" in ln]
    assert len(row) == 1 and row[0].count("Table 5, row 3") == 1 and "(2 claims)" in row[0]


def test_central_refutations_stand_alone_with_their_counterexample() -> None:
    witness = "four_point at theta = 1/5: Step 4 holds at level 1"
    d = data(*(claim(f"p:thm1.{d}", "refuted", kind="sufficiency", location=f"Theorem {d}",
                     statement="If Step 4 holds, the scheme is C^k.", counterexample=witness,
                     note="Counterexample: four_point at theta = 1/5.") for d in ("a", "b")),
             claim("p:thm2.if", "open", kind="sufficiency", location="Theorem 2",
                   note="No counterexample found (a finite search, not a proof). Searched: x."))
    assert [len(g) for g in K.correction_groups(d)] == [1, 1]
    lines = dict(K.findings(d, {}))["p"]
    assert sum("the four-point scheme at" in ln for ln in lines) == 2
    assert any("open" in ln and "No counterexample found" in ln for ln in lines)
    assert r"\verdict{refuted}: Counterexample: the four-point scheme" in K.corrections_tex(d, {})


def test_claims_not_printed_are_counted_apart_in_the_findings() -> None:
    d = data(claim("p:a", "confirmed", origin="printed"),
             claim("p:b", "refuted", origin="implied", kind="table_row",
                   location="Section 4, Table 2, row 2", note="Counterexample: at 3."))
    lines = dict(K.findings(d, {}))["p"]
    assert any("counted apart" in ln and "1 implied" in ln for ln in lines)
    assert [ln.startswith(r"\emph{(not printed)}") for ln in lines if "Table 2" in ln] == [True]


def test_origins_are_counted_apart_or_said_to_be_missing() -> None:
    d = data(claim("p:a", "confirmed", origin="printed"), claim("p:b", "confirmed",
                                                               origin="implied"),
             claim("p:c", "refuted", origin="implied", truth=TRUTH))
    tex = K.origins_tex(d)
    rows = {ln.split(" & ")[0]: ln for ln in tex.splitlines() if " & " in ln}
    assert rows["printed"].endswith(r"& 1 \\") and rows["implied"].endswith(r"& 2 \\")
    assert "does not record" in K.origins_tex(data(claim("p:a", "confirmed")))


def test_a_refuted_statement_is_a_key_finding_with_its_true_range() -> None:
    d = data(claim("p:thm3.2", "refuted", truth=TRUTH), claim("p:x", "erratum",
                                                              kind="criterion",
                                                              severity="result",
                                                              published="1", derived="2"))
    lines = dict(K.findings(d, {}))["p"]
    assert any(r"\verdict{refuted}" in ln and "0.1927292" in ln for ln in lines)
    assert any(r"\verdict{erratum}" in ln and "printed" in ln for ln in lines)


def test_a_printed_text_that_cannot_be_typeset_is_shown_as_transcribed() -> None:
    c = claim("p:t5", "erratum", kind="table_row", printed=r"S = \frac{2^{j}{3", published="2/3",
              derived="1/3")
    tex = K.corrections_tex(data(c), {})
    assert "textbackslash" not in tex and "as transcribed" in tex  # not the literal markup


def test_further_errata_are_counted_without_those_shown() -> None:
    d = data(claim("p:sec2.1.step4", "erratum", kind="step4", severity="misprint"),
             claim("p:sec2.1.step4.sufficiency", "refuted", kind="sufficiency",
                   counterexample="x = 1"),
             claim("p:thm4.4.criterion", "erratum", kind="criterion", severity="result"))
    lines = dict(K.findings(d, {}))["p"]
    assert any(ln.startswith("1 further printed value is corrected") for ln in lines)


def test_a_constant_multiple_of_the_printed_value_is_said_in_the_correction() -> None:
    c = claim("p:table3.row2", "erratum", kind="table_row", published="z/256",
              derived={"expr": "z/128", "tex": r"\frac{z}{128}"}, factor=2)
    assert K.correction(c, None) == r"$2$ times the printed value: $\frac{z}{128}$"
    assert "times" not in K.correction({**c, "factor": None}, None)


def test_a_printed_constant_gets_the_short_fix() -> None:
    """``2 z/128`` printed, exact twice that: the denominator 128 becomes 128/2; a factor 3 that
    does not divide 128 changes the numerator 2 to 6 instead; 3/7 fits neither (a constant)."""
    c = claim("p:table3.row2", "erratum", kind="table_row", published="z/64",
              derived={"expr": "z/32", "tex": r"\frac{z}{32}"}, factor=2, printed_constant=[2, 128])
    assert K.correction(c, None).startswith(r"denominator $128 \to 64$ (the exact value is $2$ times")
    assert K.correction({**c, "factor": 3}, None).startswith(r"factor $2 \to 6$")
    assert K.correction({**c, "factor": {"rational": "3/7"}}, None).startswith(r"constant $\frac{2}{128} \to \frac{3}{448}$")


def test_a_key_finding_on_a_printed_constant_gives_the_short_fix() -> None:
    c = claim("p:table3.row2", "erratum", kind="table_row", severity="result", published="z/64",
              printed=r"S = \frac{2z}{128}", derived={"expr": "z/32", "tex": r"\frac{z}{32}"},
              factor=2, printed_constant=[2, 128])
    [line] = K.claim_lines([c], {})
    assert r", denominator $128 \to 64$ (the exact value is $2$ times the printed one)." in line


def test_supported_statements_on_a_line_of_their_own_are_not_counted_again() -> None:
    """A supported general statement that is a key finding of its own is not counted once more
    in the closing line ("2 general statements are supported" after both were listed)."""
    shown = claim("p:thm1.only_if", "supported", kind="necessity", location="Theorem 1")
    lines = dict(K.findings(data(shown), {}))["p"]
    assert any("{" + K.anchor("p:thm1.only_if") + "}" in ln for ln in lines)
    assert not any("general statement" in ln for ln in lines), lines


def test_an_equivalence_keeps_its_full_stop_when_its_closing_remark_is_dropped() -> None:
    c = claim("p:thm1", "confirmed", kind="reproduction", location="Section 3, Theorem 1",
              statement="S reproduces cubics iff the conditions hold; checked for i >= 3 (alpha_2 explicit).")
    lines = dict(K.findings(data(c), {}))["p"]
    line = next(ln for ln in lines if "reproduces cubics" in ln)
    assert line.endswith("3.") and "explicit" not in line, line
