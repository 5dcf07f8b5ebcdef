"""CITATION.cff validates against the official CFF 1.2.0 schema (the one cffconvert ships)."""
import importlib.util
import json
import pathlib

import pytest
import yaml

ROOT = pathlib.Path(__file__).resolve().parent.parent


def _schema():
    # find_spec locates the package without importing it (its imports need packages we do not install).
    package = pathlib.Path(importlib.util.find_spec("cffconvert").submodule_search_locations[0])
    return json.loads((package / "schemas" / "1.2.0" / "schema.json").read_text())


def _citation():
    return yaml.safe_load((ROOT / "CITATION.cff").read_text())


# jsonschema is imported where it is used (0.15 s since conftest.py keeps its rfc3987_syntax out).
def test_citation_validates_against_cff_1_2_0_schema():
    import jsonschema

    jsonschema.validate(_citation(), _schema(), cls=jsonschema.Draft7Validator)


def test_schema_rejects_a_broken_citation():
    import jsonschema

    broken = dict(_citation())
    del broken["authors"]
    errors = list(jsonschema.Draft7Validator(_schema()).iter_errors(broken))
    assert any("authors" in e.message for e in errors)


def test_preferred_citation_is_the_errata_and_the_paper_is_referenced():
    cff = _citation()
    assert "Errata" in cff["preferred-citation"]["title"]
    titles = [ref["title"] for ref in cff["references"]]
    assert "Dynamic modelling and control of differential-drive mobile robot" in titles
