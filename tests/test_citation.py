"""CITATION.cff validates against the official CFF 1.2.0 schema (the one cffconvert ships)."""
import importlib.util
import json
import pathlib
import re
import subprocess

import pytest
import yaml

ROOT = pathlib.Path(__file__).resolve().parent.parent


def _schema():
    # find_spec locates the package without importing it (its imports need packages we do not install).
    package = pathlib.Path(importlib.util.find_spec("cffconvert").submodule_search_locations[0])
    return json.loads((package / "schemas" / "1.2.0" / "schema.json").read_text())


def _citation():
    return yaml.safe_load((ROOT / "CITATION.cff").read_text())


# jsonschema is imported where it is used (0.15 s: the environment leaves out rfc3987_syntax).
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


# --- one version, stated in pyproject.toml; one release date, stated in CITATION.cff -------------

def _version():
    import tomllib

    return tomllib.loads((ROOT / "pyproject.toml").read_text())["project"]["version"]


def test_the_package_reports_the_version_of_pyproject():
    import ddmr

    assert ddmr.__version__ == _version(), "reinstall ddmr (make .venv/.installed)"


def test_citation_carries_the_version_and_its_release_date():
    cff = _citation()
    errata = cff["preferred-citation"]
    assert cff["version"] == errata.get("version") == _version()
    assert re.fullmatch(r"\d{4}-\d{2}-\d{2}", str(cff.get("date-released"))), cff.get("date-released")
    assert errata.get("date-released") == cff["date-released"]
    # no other copy of a version number (cff-version is the format's own)
    text = (ROOT / "CITATION.cff").read_text().replace("cff-version: 1.2.0", "")
    assert set(re.findall(r"\b\d+\.\d+\.\d+\b", text)) == {_version()}


def test_the_changelog_heads_with_this_release():
    # Keep a Changelog's form: "## [VERSION] - YYYY-MM-DD", newest first, each version linked
    # to nothing outside the repository (no compare URLs: the project has no public address).
    text = (ROOT / "CHANGELOG.md").read_text()
    releases = re.findall(r"^## \[(\d+\.\d+\.\d+)\] - (\d{4}-\d{2}-\d{2})$", text, re.MULTILINE)
    assert releases and releases[0] == (_version(), str(_citation()["date-released"])), releases
    assert [v for v, _ in releases] == sorted((v for v, _ in releases),
                                             key=lambda v: tuple(map(int, v.split("."))), reverse=True)
    assert "0.1.0" in [v for v, _ in releases]


#: The commit that is release 0.1.0 (the CHANGELOG's date of it is that commit's date).
RELEASE_0_1_0 = "2e85724"


def _errata_tool():
    spec = importlib.util.spec_from_file_location("errata", ROOT / "tools" / "errata.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def _substance(entry):
    """What an erratum says, without its layout: links shown by their text, no citation line."""
    link = re.compile(r"\[([^\]]*)\]\([^)]*\)")
    return {name: " ".join(link.sub(r"\1", str(value)).split())
            for name, value in entry.items() if name not in ("line", "Cite as")}


def _linked(text):
    """0.1.0's errata named their evidence in code font, with no link: each item made a link to
    its own file, as the parser now demands (the substance compares the items' text)."""
    lines, evidence = [], False
    for line in text.split("\n"):
        if line.startswith("- **"):
            evidence = line.startswith("- **Evidence**:")
        if evidence:
            line = re.sub(r"(?<!\[)`([^`]+)`(?!\])",
                          lambda m: f"[`{m[1]}`]({m[1].split('::')[0]}#cell)", line)
        lines.append(line)
    return "\n".join(lines)


def _changelog_ids(text, what):
    # the newest release's section: the first with a version (an "Unreleased" one may lead)
    section = next(s for s in text.split("\n## [")[1:] if s[:1].isdigit())
    line = re.search(rf"^- Errata {what} since 0\.1\.0: (.*)$", section, re.MULTILINE)
    assert line, f"the newest release has no line '- Errata {what} since 0.1.0: ...'"
    return re.findall(r"\bE\d+\b", line.group(1))


def test_the_changelog_names_every_erratum_added_or_changed_since_0_1_0():
    shown = subprocess.run(["git", "show", f"{RELEASE_0_1_0}:paper_errata.md"], cwd=ROOT,
                           capture_output=True, text=True)
    if shown.returncode != 0:
        pytest.skip(f"needs the history back to 0.1.0's commit {RELEASE_0_1_0} (a full clone)")
    errata = _errata_tool()
    before = {e["id"]: _substance(e) for e in errata.parse(_linked(shown.stdout))}
    now = {e["id"]: _substance(e) for e in errata.parse()}
    changelog = (ROOT / "CHANGELOG.md").read_text()
    added = [i for i in now if i not in before]
    changed = [i for i in now if i in before and now[i] != before[i]]
    assert _changelog_ids(changelog, "added") == added
    assert _changelog_ids(changelog, "changed in substance") == changed
    dated = subprocess.run(["git", "log", "-1", "--format=%ad", "--date=short", RELEASE_0_1_0],
                           cwd=ROOT, capture_output=True, text=True).stdout.strip()
    assert f"## [0.1.0] - {dated}\n" in changelog
