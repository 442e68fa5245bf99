"""Bad input gets a message naming the file and the entry, exit 1, and no change to build/."""
from __future__ import annotations

import pytest

from conftest import ROOT

BAD = {
    "toml syntax": ('[paper]', '[paper', "TOML syntax error"),
    "expression syntax": ('"2*theta", "-theta"', '"2*theta +* 1", "-theta"', "huang2006:sec2.2.four_point.eigenvalues"),
    "eval attempt": ('"2*theta", "-theta"', '"__import__(1)", "-theta"', "unknown symbol"),
    "unknown scheme": ('scheme = "four_point"\nlocation = "Section 2.2, the mask', 'scheme = "five_point"\nlocation = "Section 2.2, the mask', "unknown scheme"),
    "unknown kind": ('kind = "precision"', 'kind = "precisions"', "unknown kind"),
    "malformed mask rule": ('{ residue = 0, offsets = { "0" = "1" } }', '{ residue = 0, offsets = { "0" = "1/" } }', "schemes.four_point.rules[0]"),
    "missing residue class": ('{ residue = 0, offsets = { "0" = "1" } },', '', "residue class"),
    "bad set": ('published = { set = "(0, 1/4)" }\n\n[[claims]]\nid = "huang2006:thm3.2"\n', 'published = { set = "(0; 1/4)" }\n\n[[claims]]\nid = "huang2006:thm3.2"\n', "huang2006:thm3.2.criterion"),
}


#: The claim whose published value is broken (published values are parsed when compared); entries
#: not listed break the transcription as a whole.
CLAIM = {"expression syntax": "huang2006:sec2.2.four_point.eigenvalues",
         "eval attempt": "huang2006:sec2.2.four_point.eigenvalues", "bad set": "huang2006:thm3.2.criterion"}


@pytest.mark.parametrize("name", sorted(BAD))
def test_bad_transcription(workspace, capsys, name):
    old, new, expected = BAD[name]
    claim_id = CLAIM.get(name, "huang2006:sec2.2.four_point.mask")
    assert workspace.check(claim_id) == 0
    before = workspace.out.read_bytes()
    workspace.edit_transcription(old, new)
    assert workspace.check(claim_id) == 1
    message = capsys.readouterr().err
    assert "huang2006.toml" in message or "huang2006:" in message, message
    assert expected in message, message
    assert workspace.out.read_bytes() == before


def test_a_workspace_edit_never_reaches_the_repository(workspace):
    """The workspace links proofs/ (conftest.Workspace); changing a certificate there copies it first."""
    original = (ROOT / "proofs" / "huang2006" / "thm3.2.json").read_bytes()
    workspace.edit_certificate("huang2006:thm3.2", lambda d: d.update(level=7))
    assert workspace.certificate("huang2006:thm3.2").read_bytes() != original
    assert (ROOT / "proofs" / "huang2006" / "thm3.2.json").read_bytes() == original
