"""paper_errata.md is complete, its generated blocks are current, every piece of evidence it names
exists and checks something, and tools/errata.py refuses a file that breaks the format."""
import importlib.util
import pathlib
import re
import subprocess
import sys

import pytest

ROOT = pathlib.Path(__file__).resolve().parent.parent
TOOL = ROOT / "tools" / "errata.py"
_spec = importlib.util.spec_from_file_location("errata", TOOL)
errata = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(errata)

ENTRIES = errata.parse()
IDS = [e["id"] for e in ENTRIES]


# --- the real file ------------------------------------------------------------------------------

def test_file_has_entries_numbered_in_order():
    assert ENTRIES, "no entries parsed"
    assert IDS == [f"E{i}" for i in range(1, len(IDS) + 1)]
    for e in ENTRIES:
        assert e["anchor"] == e["id"].lower()


def test_every_heading_in_the_entries_section_is_an_entry():
    # A heading the parser skipped would be an entry missing from the index and the summary.
    entries_section = errata.ERRATA.read_text().split("\n## Entries\n")[1]
    assert len(re.findall(r"^### ", entries_section, re.MULTILINE)) == len(ENTRIES)


def test_summary_and_index_blocks_are_current():
    assert errata.stale_blocks(errata.ERRATA.read_text()) == [], "run: python tools/errata.py --write"


def test_the_command_passes_on_the_real_file():
    result = subprocess.run([sys.executable, str(TOOL)], capture_output=True, text=True)
    assert result.returncode == 0, result.stderr


def test_index_has_one_row_per_entry_its_key_mark_first():
    rows = errata.index(ENTRIES).splitlines()
    assert rows[0].startswith("| key | entry |")
    assert len(rows[2:]) == len(ENTRIES)
    for entry, row in zip(ENTRIES, rows[2:]):
        key = errata.impact_class(entry) in errata.KEY_IMPACTS
        assert row.startswith(f"| {'**key**' if key else ''} | [{entry['id']}](#{entry['anchor']}) |")


def _format_section():
    text = (ROOT / "CONTRIBUTING.md").read_text()
    return text.split("\n## The errata's format\n")[1].split("\n## ")[0]


def test_the_format_section_documents_every_kind_impact_class_and_field():
    fmt = _format_section()
    for name in list(errata.KINDS) + list(errata.IMPACTS):
        assert f"`{name}`" in fmt, f"CONTRIBUTING's errata format does not define {name!r}"
    for field in (*errata.FIELDS, errata.CITE_FIELD):
        assert f"- **{field}**:" in fmt, f"CONTRIBUTING's errata format does not define {field!r}"


def test_the_errata_read_first_for_a_reader():
    # the format is for those who write entries: the reader meets the citation, then the summary
    headings = re.findall(r"^## (.+)$", errata.ERRATA.read_text(), re.MULTILINE)
    assert headings == ["How to cite", "Summary", "Index", "Entries"], headings


def test_e34_and_the_front_page_quote_the_published_floquet_numbers():
    # typed into prose once each: they must be what reproduce/01 wrote to key_numbers.json
    import json

    published = json.loads((ROOT / "figures" / "key_numbers.json").read_text())
    radius = published["floquet_spectral_radius"]["value"]
    exponent = published["floquet_slowest_exponent"]["value"]
    mantissa, power = f"{radius:.3e}".split("e")
    e34 = " ".join(next(e for e in ENTRIES if e["id"] == "E34")["Corrected"].split())
    assert f"${mantissa}\\times 10^{{{int(power)}}}$" in e34, (mantissa, power)
    assert f"= {exponent:.3f}$" in e34, exponent
    findings = " ".join((ROOT / "book" / "index.md").read_text().split())
    short, _ = f"{radius:.1e}".split("e")
    assert f"spectral radius ${short}\\times 10^{{{int(power)}}}$" in findings, short


def test_each_entry_ends_with_its_citation_line():
    cited = errata.release()
    for entry in ENTRIES:
        line = entry.get(errata.CITE_FIELD, "")
        for part in (cited["title"], f"version {cited['version']}", cited["date"],
                     f"entry {entry['id']}", f"`paper_errata.md#{entry['anchor']}`"):
            assert part in line, f"{entry['id']}: its citation line lacks {part!r}"


def test_a_new_version_makes_the_citation_lines_stale():
    text = errata.ERRATA.read_text()
    newer = {**errata.release(), "version": "9.9.9"}
    assert errata.stale_blocks(text, newer) == ["citation", "citation lines or Evidence links"]
    rewritten = errata.rewrite(text, newer)
    assert errata.stale_blocks(rewritten, newer) == []
    assert rewritten.count("version 9.9.9") == len(ENTRIES) + 1


def test_write_points_an_evidence_link_at_its_cell():
    text = errata.ERRATA.read_text()
    moved = text.replace("(derivations/05_error_dynamics.ipynb#e24)", "(derivations/05_error_dynamics.ipynb#e2)")
    assert moved != text and errata.stale_blocks(moved) == ["citation lines or Evidence links"]
    assert errata.rewrite(moved) == text


def _anchored_cells(path):
    cells = __import__("json").loads((ROOT / path).read_text())["cells"]
    return {anchor: cells[index] for index, anchors in errata.cell_anchors(cells).items()
            for anchor in anchors}


@pytest.mark.parametrize("entry", ENTRIES, ids=IDS)
def test_every_evidence_item_links_the_cell_that_checks_it(entry):
    for item, target in errata.evidence_links(entry):
        assert target == errata.evidence_target(entry, item), \
            f"{entry['id']}: {item} links {target}: run python tools/errata.py --write"
        path, _, anchor = target.partition("#")
        if not path.endswith(".ipynb"):
            continue
        cells = _anchored_cells(path)
        assert anchor in cells, f"{entry['id']}: the book gives no cell of {path} the anchor {anchor!r}"
        source = errata._source(cells[anchor])
        step = item.partition("::")[2]
        if step:
            assert re.match(rf"# (step|checks): {step}\b", source), (entry["id"], anchor)
        else:
            assert entry["id"] in errata.MARKER.findall(source), (entry["id"], anchor)


def test_cell_anchors_name_steps_checks_and_each_marked_cell():
    cells = [{"cell_type": "code", "source": "# step: alpha | needs: beta\na = 1"},
             {"cell_type": "code", "source": "# checks: alpha\n# erratum E2\nassert a == 1"},
             {"cell_type": "markdown", "source": "# erratum E2"},
             {"cell_type": "code", "source": ["# erratum E2\n", "# erratum E3\n", "assert 1\n"]},
             {"cell_type": "code", "source": "# step: gamma\nassert 2"}]
    assert errata.cell_anchors(cells) == {0: ["step-alpha"], 1: ["alpha-checks", "e2"],
                                          3: ["e2-2", "e3"], 4: ["step-gamma"]}


def test_e33_shows_the_change_from_v_r_to_its_derivative_at_a_glance():
    e33 = next(e for e in ENTRIES if e["id"] == "E33")
    assert r"\boxed{v_r}" in e33["As printed"] and r"\boxed{\dot v_r}" in e33["Corrected"]


@pytest.mark.parametrize("entry", ENTRIES, ids=IDS)
def test_entry_evidence_exists(entry):
    items = errata.evidence_items(entry)
    if not items:
        assert entry["Evidence"].startswith("typographical"), f"{entry['id']}: evidence names no check"
        assert entry["Kind"] not in errata.NEEDS_CHECK, f"{entry['id']} ({entry['Kind']}) needs a check"
        return
    for item in items:
        if "::" in item and item.split("::")[0].endswith(".ipynb"):
            path, step = item.split("::")
            assert (ROOT / path).exists(), f"{entry['id']}: {path} does not exist"
            steps = errata.notebook_steps(ROOT / path)
            assert step in steps, f"{entry['id']}: {path} has no step {step!r} (a cell '# step: {step}')"
            cells = [src for ident, src in _markers(steps[step]) if ident == entry["id"]]
            assert cells, f"{entry['id']}: step {step} of {path} carries no '# erratum {entry['id']}'"
            assert "assert" in steps[step], f"{entry['id']}: step {step} of {path} asserts nothing"
        elif "::" in item:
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
    for field in ("Impact", "Corrected", "Evidence"):
        for token in re.findall(r"`([\w/.-]+\.(?:ipynb|py|json))(?:::[\w-]+)?`", entry[field]):
            assert (ROOT / token).exists(), f"{entry['id']}: {field} names {token}, which does not exist"


def _markers(source):
    return [(ident, source) for ident in errata.MARKER.findall(source)]


@pytest.mark.parametrize("entry", [e for e in ENTRIES if any(".ipynb::" in i for i in errata.evidence_items(e))],
                         ids=lambda e: e["id"])
def test_an_entry_that_names_steps_names_every_step_it_marks(entry):
    # Cited by step, the entry must list all of them, so that a reader who follows it sees every check.
    cited = {}
    for item in errata.evidence_items(entry):
        if ".ipynb::" in item:
            path, step = item.split("::")
            cited.setdefault(path, set()).add(step)
    for path, steps in cited.items():
        if not (ROOT / path).exists():
            continue   # reported by test_entry_evidence_exists
        marked = {name for name, source in errata.notebook_steps(ROOT / path).items()
                  if entry["id"] in errata.MARKER.findall(source)}
        assert marked <= steps, f"{entry['id']}: {path} marks steps {sorted(marked - steps)} the entry does not name"


def test_every_marker_in_a_notebook_has_an_entry_naming_it():
    named = {(e["id"], item.split("::")[0]) for e in ENTRIES for item in errata.evidence_items(e)}
    for path in errata.all_notebooks():
        rel = path.relative_to(ROOT).as_posix()
        for ident, _ in errata.notebook_markers(path):
            assert not ident.startswith("NEW-"), f"{rel}: marker {ident} has not been given an ID"
            assert (ident, rel) in named, f"{rel}: marker {ident} is not named by that entry's evidence"


# --- the checker refuses a broken file, naming the entry ----------------------------------------

def _entry(n, kind="typo", impact="none.", evidence="typographical", heading=None):
    heading = heading or f"### E{n}. Sec. {n}: a thing printed wrong"
    return (f'<a id="e{n}"></a>\n{heading}\n\n- **Where**: Sec. {n}.\n- **As printed**: x.\n'
            f"- **Corrected**: y, on a line\n  that continues.\n- **Kind**: {kind}\n"
            f"- **Evidence**: {evidence}\n- **Impact**: {impact}\n")


def _file(*entries):
    entries = entries or (_entry(1, "substantive error", "changes results: it does.",
                                 "[`derivations/00_parameters.ipynb`](derivations/00_parameters.ipynb#e1)"),
                          _entry(2))
    return ("# Errata\n\n## How to cite\n\n<!-- citation:start -->\n<!-- citation:end -->\n\n"
            "## Summary\n\n<!-- summary:start -->\n<!-- summary:end -->\n\n"
            "## Index\n\n<!-- index:start -->\n<!-- index:end -->\n\n## Entries\n\n" + "\n".join(entries))


def _fails(text, *words):
    with pytest.raises(errata.ErrataError) as caught:
        errata.parse(text)
    for word in words:
        assert word in str(caught.value), str(caught.value)
    return str(caught.value)


def test_the_minimal_file_passes():
    # Otherwise the failures below could come from the fixture, not from what each one breaks.
    entries = errata.parse(_file())
    assert [e["id"] for e in entries] == ["E1", "E2"]
    assert entries[1]["Corrected"] == "y, on a line that continues."
    assert entries[1]["where_short"] == "Sec. 2" and entries[1]["summary"] == "a thing printed wrong"
    assert errata.is_key(entries[0]) and not errata.is_key(entries[1])
    assert errata.stale_blocks(errata.rewrite(_file())) == []


@pytest.mark.parametrize("heading", ["### E2 Sec. 2: no full stop after the ID",
                                     "### E2. no colon between where and summary",
                                     "#### E2. Sec. 2: too deep", "### e2. Sec. 2: lower-case ID"])
def test_a_malformed_heading_fails(heading):
    _fails(_file(_entry(1), _entry(2, heading=heading)), "malformed heading", heading)


def test_a_heading_without_its_anchor_fails():
    text = _file(_entry(1), _entry(2)).replace('<a id="e2"></a>\n', "")
    _fails(text, "E1: a heading with no anchor of its own inside this entry", "### E2.")


def test_an_anchor_that_does_not_match_its_heading_fails():
    _fails(_file(_entry(1), _entry(2)).replace('<a id="e2">', '<a id="e3">'), "E2", "anchor")


def test_a_duplicate_id_fails():
    _fails(_file(_entry(1), _entry(2), _entry(2)), "E2: the ID is used by 2 entries")


def test_ids_out_of_order_fail():
    _fails(_file(_entry(1), _entry(3)), "E3: out of order")


def test_an_unknown_kind_fails():
    _fails(_file(_entry(1), _entry(2, kind="tpyo")), "E2: unknown kind 'tpyo'")


def test_a_missing_field_fails():
    _fails(_file(_entry(1), _entry(2).replace("- **Where**: Sec. 2.\n", "")), "E2", "'Where'")


def test_an_unknown_or_repeated_field_fails():
    _fails(_file(_entry(1), _entry(2).replace("- **Where**", "- **Were**")), "E2: unknown field 'Were'")
    _fails(_file(_entry(1), _entry(2).replace("- **Kind**: typo\n", "- **Kind**: typo\n- **Kind**: typo\n")),
           "E2: the field 'Kind' appears twice")


def test_a_line_outside_the_fields_fails():
    _fails(_file(_entry(1), _entry(2) + "A stray paragraph.\n"), "E2: a line that belongs to no field")


def test_a_continuation_line_that_would_render_as_a_list_item_fails():
    text = _file(_entry(1), _entry(2).replace("  that continues.", "  + that continues."))
    _fails(text, "E2: a continuation line that Markdown reads as a new list item")


def test_an_impact_without_its_class_fails():
    _fails(_file(_entry(1), _entry(2, impact="nothing much.")), "E2: the Impact must begin with")
    assert errata.impact_class({"Impact": "changes results if followed: x"}) == "changes results if followed"
    assert errata.impact_class({"Impact": "nonesuch"}) == ""


@pytest.mark.parametrize("evidence, what", [
    ("`derivations/00_parameters.ipynb`", "must be a link to its file"),
    ("[`derivations/00_parameters.ipynb`](derivations/01_kinematics_and_constraints.ipynb#e2)",
     "not to its own file"),
    ("[`derivations/00_parameters.ipynb`](derivations/00_parameters.ipynb)", "to no cell"),
])
def test_an_evidence_item_that_is_not_a_link_to_its_cell_fails(evidence, what):
    _fails(_file(_entry(1), _entry(2, kind="missing step", evidence=evidence)), "E2: Evidence:", what)


def test_an_entry_of_a_kind_that_needs_a_check_without_one_fails():
    _fails(_file(_entry(1), _entry(2, kind="unsupported claim")), "E2: a unsupported claim needs")


def test_a_conversion_artefact_without_its_reason_fails():
    _fails(_file(_entry(1), _entry(2, kind="likely conversion artefact")), "E2: a likely conversion artefact")
    reason = "typographical; the same fragment is repeated on the next line"
    errata.parse(_file(_entry(1), _entry(2, kind="likely conversion artefact", evidence=reason)))


@pytest.mark.parametrize("marker", ["<!-- citation:start -->\n", "<!-- summary:start -->\n",
                                    "<!-- summary:end -->",
                                    "<!-- index:start -->\n", "<!-- index:end -->"])
def test_a_missing_block_marker_fails_the_command_and_writes_nothing(tmp_path, marker, capsys):
    path = tmp_path / "errata.md"
    text = _file().replace(marker, "")
    path.write_text(text)
    for argv in (["--file", str(path), "--write"], ["--file", str(path)]):
        assert errata.main(argv) == 1
        assert path.read_text() == text
        assert marker.split(":")[0].removeprefix("<!-- ") in capsys.readouterr().err


def test_a_repeated_block_marker_fails():
    text = _file().replace("<!-- index:end -->", "<!-- index:end -->\n<!-- index:start -->\n<!-- index:end -->")
    with pytest.raises(errata.ErrataError, match="index block"):
        errata.rewrite(text)


def test_a_stale_block_fails_the_check_and_write_makes_it_current(tmp_path):
    path = tmp_path / "errata.md"
    path.write_text(_file())
    assert errata.main(["--file", str(path)]) == 1
    assert errata.main(["--file", str(path), "--write"]) == 0
    assert errata.main(["--file", str(path)]) == 0
    written = path.read_text()
    assert "| **key** | [E1](#e1) | Sec. 1: a thing printed wrong | substantive error | changes results |" \
        in written
    assert "- **Cite as**: The ddmr project contributors, Errata to " in written
    assert f"version {errata.release()['version']}, {errata.release()['date']}, entry E2, " \
        "\"Sec. 2: a thing printed wrong\", `paper_errata.md#e2`." in written


def test_the_command_fails_on_its_own_naming_the_entry(tmp_path):
    path = tmp_path / "errata.md"
    path.write_text(errata.rewrite(_file()).replace("- **Kind**: typo", "- **Kind**: tpyo"))
    result = subprocess.run([sys.executable, str(TOOL), "--file", str(path)], capture_output=True, text=True)
    assert result.returncode == 1
    assert "E2: unknown kind 'tpyo'" in result.stderr


# --- the mathematics: typeset, renderable on GitHub and in the book, the change boxed --------------

def _math_entry(printed="x.", corrected="y, on a line\n  that continues.", impact="none.", heading=None):
    return (_entry(2, heading=heading).replace("- **As printed**: x.", f"- **As printed**: {printed}")
            .replace("- **Corrected**: y, on a line\n  that continues.", f"- **Corrected**: {corrected}")
            .replace("- **Impact**: none.", f"- **Impact**: {impact}"))


def test_typeset_mathematics_passes():
    entries = errata.parse(_file(_entry(1), _math_entry(
        printed="the sign,\n  $$\\dot x = \\boxed{-d}\\sin\\varphi, \\quad M = \\begin{bmatrix} 1 \\cr 0 \\end{bmatrix}$$",
        corrected="$$\\dot x = \\boxed{+d}\\sin\\varphi$$ with $v_r$ and $\\dot v_r$; see `ddmr/control.py`.",
        impact="none: the robot's $x$ and the wheels' $\\theta$.",
        heading="### E2. Sec. 2: $v_r$ where $\\dot v_r$ belongs")))
    assert entries[1]["summary"] == r"$v_r$ where $\dot v_r$ belongs"


@pytest.mark.parametrize("text, what", [
    ("v_r is 2", "a subscript outside math: 'v_r'"),
    ("in kg m^2", "a superscript outside math: 'm^2'"),
    ("the heading phi", "a Greek letter spelled out outside math: 'phi'"),
    ("the rate x' of x", "a prime for a derivative outside math: \"x'\""),
    ("the gain k1", "an indexed symbol outside math: 'k1'"),
    ("sin of the heading", "a function outside math: 'sin'"),
    ("where m = 11 kg", "a relation outside math: '='"),
    ("an open $x", "an unmatched $"),
])
def test_mathematics_left_as_plain_text_fails(text, what):
    _fails(_file(_entry(1), _math_entry(impact=f"none: {text}.")), "E2: Impact:", what)


def test_plain_mathematics_in_a_heading_fails():
    _fails(_file(_entry(1), _math_entry(heading="### E2. Sec. 2: v_r where its rate belongs")),
           "E2: heading: a subscript outside math: 'v_r'")


def test_an_equation_in_code_font_fails():
    _fails(_file(_entry(1), _math_entry(printed="`u_1 = x_e + k1 v_r`")),
           "E2: As printed: `u_1 = x_e + k1 v_r` is code font")


@pytest.mark.parametrize("math, what", [
    (r"$$M = \\begin{bmatrix} 1 \\\\ 0 \\end{bmatrix}$$", "a backslash before punctuation"),
    (r"$a\\,b$", "a backslash before punctuation"),
    (r"$\\{x\\}$", "a backslash before punctuation"),
    (r"$a<b$", "'<' before a letter"),
    (r"$\\frac{1}{2$", "unbalanced braces"),
])
def test_mathematics_that_github_or_mathjax_would_break_fails(math, what):
    _fails(_file(_entry(1), _math_entry(corrected=f"the form {math}.")), "E2: Corrected:", what)


def test_a_printed_display_needs_a_corrected_display():
    _fails(_file(_entry(1), _math_entry(printed=r"$$x = \\boxed{-1}$$", corrected=r"the sign, $x = 1$.")),
           "E2: As printed shows an equation as display math")


@pytest.mark.parametrize("printed, corrected, field", [
    (r"$$x = -1$$", r"$$x = \\boxed{1}$$", "As printed"),
    (r"$$x = \\boxed{-1}$$", r"$$x = 1$$", "Corrected"),
])
def test_displays_that_do_not_box_the_change_fail(printed, corrected, field):
    _fails(_file(_entry(1), _math_entry(printed=printed, corrected=corrected)),
           f"E2: {field}: no display marks the term that changes")


def test_a_field_may_start_on_the_line_after_its_name():
    entries = errata.parse(_file(_entry(1), _math_entry(printed="\n  $$x = \\boxed{-1}$$",
                                                          corrected="\n  $$x = \\boxed{1}$$")))
    assert entries[1]["As printed"] == r"$$x = \boxed{-1}$$"


def test_notebook_steps_groups_a_step_with_its_checks(tmp_path):
    cells = [{"cell_type": "code", "source": ["# step: alpha | needs: beta\n", "a = 1\n"]},
             {"cell_type": "code", "source": ["# checks: alpha\n", "# erratum E2\n", "assert a == 1\n"]},
             {"cell_type": "markdown", "source": ["# step: not_code\n"]},
             {"cell_type": "code", "source": ["# step: beta\n"]},
             {"cell_type": "code", "source": ["# steps: gamma\n"]}]
    path = tmp_path / "nb.ipynb"
    path.write_text(__import__("json").dumps({"cells": cells}))
    steps = errata.notebook_steps(path)
    assert sorted(steps) == ["alpha", "beta"]
    assert "# erratum E2" in steps["alpha"] and "a = 1" in steps["alpha"]


# --- --write never leaves a half-written file -----------------------------------------------------

def test_a_write_that_fails_part_way_leaves_the_file_as_it_was(tmp_path):
    # A disk that fills up part way through, simulated by a file-size limit of 32 KiB on the
    # writing process (Python ignores SIGXFSZ, so the write fails with EFBIG instead of killing
    # the process): the file is left whole, old, and no temporary file stays beside it.
    import resource

    path = tmp_path / "paper_errata.md"
    stale = errata.ERRATA.read_text().replace("<!-- summary:start -->\n",
                                              "<!-- summary:start -->\nstale\n", 1)
    path.write_text(stale)
    limit = 32 * 1024
    assert len(stale.encode()) > 2 * limit

    def limited():
        resource.setrlimit(resource.RLIMIT_FSIZE, (limit, limit))

    result = subprocess.run([sys.executable, str(TOOL), "--file", str(path), "--write"],
                            capture_output=True, text=True, preexec_fn=limited, timeout=120)
    assert result.returncode == 1, result.stderr
    assert f"errata: {path}: cannot be written" in result.stderr and "Traceback" not in result.stderr
    assert path.read_text() == stale, f"{len(path.read_text())} of {len(stale)} characters left"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["paper_errata.md"]
