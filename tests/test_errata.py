"""paper_errata.md is complete and every piece of evidence it names exists and checks something."""
import importlib.util
import pathlib
import re

import pytest

ROOT = pathlib.Path(__file__).resolve().parent.parent
_spec = importlib.util.spec_from_file_location("errata", ROOT / "tools" / "errata.py")
errata = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(errata)

ENTRIES = errata.parse()
IDS = [e["id"] for e in ENTRIES]


def test_file_has_entries_numbered_in_order():
    assert ENTRIES, "no entries parsed"
    assert IDS == [f"E{i}" for i in range(1, len(IDS) + 1)]
    for e in ENTRIES:
        assert e["anchor"] == e["id"].lower()


def test_summary_block_is_current():
    text = errata.ERRATA.read_text()
    block = errata.SUMMARY.search(text).group(2)
    assert block == errata.summary(ENTRIES), "run: python tools/errata.py --write"


@pytest.mark.parametrize("entry", ENTRIES, ids=IDS)
def test_entry_fields(entry):
    for field in errata.FIELDS:
        assert entry.get(field), f"{entry['id']} lacks the field {field!r}"
    assert entry["Kind"] in errata.KINDS, f"{entry['id']}: unknown kind {entry['Kind']!r}"
    assert errata.impact_class(entry), f"{entry['id']}: Impact must begin with one of {errata.IMPACTS}"


@pytest.mark.parametrize("entry", ENTRIES, ids=IDS)
def test_entry_evidence_exists(entry):
    items = errata.evidence_items(entry)
    if not items:
        assert entry["Evidence"] == "typographical", f"{entry['id']}: evidence names no check"
        assert entry["Kind"] not in errata.NEEDS_CHECK, f"{entry['id']} ({entry['Kind']}) needs a check"
        return
    for item in items:
        if "::" in item:
            path, name = item.split("::")
            source = (ROOT / path).read_text()
            assert re.search(rf"^def {re.escape(name)}\(", source, re.MULTILINE), f"{entry['id']}: no test {item}"
        else:
            assert item.endswith(".ipynb"), f"{entry['id']}: evidence {item!r} is neither a notebook nor a test"
            path = ROOT / item
            assert path.exists(), f"{entry['id']}: {item} does not exist"
            cells = [src for ident, src in errata.notebook_markers(path) if ident == entry["id"]]
            assert cells, f"{entry['id']}: {item} has no cell marked '# erratum {entry['id']}'"
            assert all("assert" in src for src in cells), f"{entry['id']}: a marked cell in {item} asserts nothing"


@pytest.mark.parametrize("entry", ENTRIES, ids=IDS)
def test_paths_mentioned_exist(entry):
    for field in ("Impact", "Corrected"):
        for token in re.findall(r"`([\w/.-]+\.(?:ipynb|py|json))`", entry[field]):
            assert (ROOT / token).exists(), f"{entry['id']}: {field} names {token}, which does not exist"


def test_every_marker_in_a_notebook_has_an_entry_naming_it():
    named = {(e["id"], item) for e in ENTRIES for item in errata.evidence_items(e)}
    for path in errata.all_notebooks():
        rel = path.relative_to(ROOT).as_posix()
        for ident, _ in errata.notebook_markers(path):
            assert not ident.startswith("NEW-"), f"{rel}: marker {ident} has not been given an ID"
            assert (ident, rel) in named, f"{rel}: marker {ident} is not named by that entry's evidence"
