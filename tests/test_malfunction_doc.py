"""The malfunction definition document (docs/MALFUNCTIONS.md) in step with the catalogue: it was
generated from the catalogue and magnitudes as they are now (their hash), every entry has its
row in the signature table and its section with the catalogue's own text, and the generator has
a measured case for every entry."""

from __future__ import annotations

import importlib.util

from conftest import ROOT
from plugin.malfunctions import load_catalogue

DOC = ROOT / "docs" / "MALFUNCTIONS.md"


def generator():
    spec = importlib.util.spec_from_file_location("malfunction_doc",
                                                  ROOT / "scripts" / "malfunction_doc.py")
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


def test_the_document_was_generated_from_the_catalogue_as_it_is():
    text = DOC.read_text()
    want = f"catalogue: {generator().catalogue_hash()}"
    assert want in text, ("docs/MALFUNCTIONS.md is out of date with engines/malfunctions.toml or "
                          "an engine's malfunctions.toml: run python scripts/malfunction_doc.py")


def test_every_entry_has_its_row_and_its_section_with_the_catalogue_text():
    text = DOC.read_text()
    for e in load_catalogue().entries:
        assert f"| `{e.id}` |" in text, e.id
        assert f"### {e.index}. `{e.id}` ({e.system})" in text, e.id
        assert f"- acts on: {e.acts_on}" in text, e.id
        assert f"- indications: {e.indications}" in text, e.id
        assert f"- listed by: {', '.join(e.listed_by)}" in text, e.id


def test_the_generator_has_a_case_for_every_entry():
    cases = generator().CASES
    assert {e.id for e in load_catalogue().entries} == set(cases)
