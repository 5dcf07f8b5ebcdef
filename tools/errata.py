"""Parse paper_errata.md, check every entry, and write what is generated in it.

Usage: python tools/errata.py [--file PATH]          check the file; fail if anything generated is stale
       python tools/errata.py [--file PATH] --write  check the file, then rewrite what is generated

Generated: the "How to cite", summary and index blocks, each entry's last field, its citation
line (Cite as), from the entries and CITATION.cff (the errata's title and authors, the version
and the release date), and the target of each Evidence link (the cell that checks the entry).

The check fails, with a message that names the entry, on: a heading that is not
`### En. <where>: <summary>` under its anchor `<a id="en"></a>`; a duplicate or out-of-order
ID; a missing, repeated or unknown field; a line that belongs to no field, or a continuation line
that Markdown would read as a list item of its own; a kind not in KINDS;
an Impact that does not begin with a class of IMPACTS; a conversion artefact that gives no
reason; an Evidence item that is not a link to its file; mathematics that is not typeset or would
not render (see _check_math); and a missing or repeated block marker.  Exit status 1 on any of
them.  CONTRIBUTING.md ("The errata's format") says the same for the people who write entries.
"""
from __future__ import annotations

import argparse
import collections
import json
import pathlib
import re
import sys

from ddmr.files import atomic_path

ROOT = pathlib.Path(__file__).resolve().parent.parent
ERRATA = ROOT / "paper_errata.md"

FIELDS = ("Where", "As printed", "Corrected", "Kind", "Evidence", "Impact")
#: The entry's last field, written by --write (never by hand): its ready citation line.
CITE_FIELD = "Cite as"

#: The kinds, in the order the summary lists them (the most consequential first), with what each
#: means; CONTRIBUTING.md's "The errata's format" says the same in prose.
KINDS = {
    "substantive error": "a printed equation or statement that is wrong and is not a slip of the pen",
    "unsupported claim": "a claim the paper's argument or results do not establish as stated",
    "not reproduced": "a number or figure the paper reports that no reading of the text reproduces",
    "unstated assumption": "a choice the text leaves open or never states, on which results depend",
    "missing step": "a definition, formula or step the text needs but leaves out; the result holds",
    "notation": "a symbol, name or unit used for two things, or readable two ways",
    "typo": "a slip in a sign, dot, index, label, reference or word; the intended form is clear",
    "likely conversion artefact": "damage the PDF-to-text conversion explains; Evidence says why",
}
#: Kinds whose entries must name an executable check (a notebook cell or a unit test).
NEEDS_CHECK = ("substantive error", "unsupported claim", "not reproduced", "missing step")
#: Impact classes (an Impact begins with one); the first two make an entry key.
IMPACTS = {
    "changes results": "a result the paper states is wrong, or holds only under a choice it does not state",
    "changes a claim": "a claim the paper makes is false or not established as stated",
    "changes results if followed": "a printed form, taken at its word, gives another result; "
                                   "the paper's own results used the right one",
    "affects the argument": "the printed reasoning has a gap or a wrong step; results and claims stand",
    "none": "cosmetic, or a filled-in step",
}
KEY_IMPACTS = ("changes results", "changes a claim")

MARKER = re.compile(r"^#\s*erratum\s+(E\d+|NEW-[\w-]+)\s*$", re.MULTILINE)
ANCHOR = re.compile(r'<a id="([^"]*)"></a>$')
HEADING = re.compile(r"### (E[1-9]\d*)\. (\S[^:]*?): (\S.*)$")
FIELD_START = re.compile(r"- \*\*(.+?)\*\*:(?: (.*))?$")
LIST_ITEM = re.compile(r"\s+([-+*]|\d+[.)])(\s|$)")
BLOCKS = ("citation", "summary", "index")
CITATION = ROOT / "CITATION.cff"


class ErrataError(ValueError):
    """paper_errata.md breaks its own format; the message names each entry at fault."""


def block_pattern(name: str) -> re.Pattern:
    return re.compile(rf"(<!-- {name}:start -->\n)(.*?)(<!-- {name}:end -->)", re.DOTALL)


def _entry_blocks(text: str) -> list[tuple[int, list[str]]]:
    """(line number, lines) of each entry: an anchor line and what follows up to the next one."""
    if text.count("\n## Entries\n") != 1:
        raise ErrataError("the file must have exactly one '## Entries' section")
    head, body = text.split("\n## Entries\n")
    first = head.count("\n") + 3
    blocks, problems = [], []
    for number, line in enumerate(body.split("\n"), start=first):
        if line.startswith("<a id="):
            blocks.append((number, [line]))
        elif blocks:
            blocks[-1][1].append(line)
        elif line.strip():
            problems.append(f"line {number}: text before the first entry's anchor: {line[:60]!r}")
    if problems:
        raise ErrataError("\n".join(problems))
    return blocks


def _parse_fields(ident: str, lines: list[str], problems: list[str]) -> dict:
    fields, current = {}, None
    for line in lines:
        start = FIELD_START.match(line)
        if start:
            current = start.group(1)
            if current not in FIELDS and current != CITE_FIELD:
                problems.append(f"{ident}: unknown field {current!r} (fields: {', '.join(FIELDS)})")
            elif current in fields:
                problems.append(f"{ident}: the field {current!r} appears twice")
            fields[current] = start.group(2) or ""
        elif line.startswith(("### ", "## ")):
            problems.append(f"{ident}: a heading with no anchor of its own inside this entry: {line!r}")
        elif line.startswith("  ") and current is not None and line.strip():
            if LIST_ITEM.match(line):
                problems.append(f"{ident}: a continuation line that Markdown reads as a new list "
                                f"item: {line.strip()[:60]!r}")
            fields[current] += " " + line.strip()
        elif line.strip():
            problems.append(f"{ident}: a line that belongs to no field: {line[:60]!r}")
    return {name: " ".join(value.split()) for name, value in fields.items()}


def _parse_entry(number: int, lines: list[str], problems: list[str]) -> dict | None:
    anchor = ANCHOR.match(lines[0])
    heading = HEADING.match(lines[1]) if len(lines) > 1 else None
    if heading is None:
        shown = lines[1] if len(lines) > 1 else ""
        problems.append(f"line {number + 1}: malformed heading {shown!r} (under {lines[0]!r}); "
                        "it must read '### En. <where>: <summary>'")
        return None
    ident, where, summary = heading.groups()
    if anchor is None or anchor.group(1) != ident.lower():
        problems.append(f"{ident}: its anchor must be the line '<a id=\"{ident.lower()}\"></a>', "
                        f"not {lines[0]!r}")
    entry = {"id": ident, "anchor": ident.lower(), "title": f"{where}: {summary}",
             "where_short": where, "summary": summary, "line": number}
    entry.update(_parse_fields(ident, lines[2:], problems))
    return entry


def _check_entry(entry: dict, problems: list[str]) -> None:
    ident = entry["id"]
    for name in FIELDS:
        if not entry.get(name):
            problems.append(f"{ident}: the field {name!r} is missing or empty")
    kind = entry.get("Kind")
    if kind and kind not in KINDS:
        problems.append(f"{ident}: unknown kind {kind!r} (kinds: {', '.join(KINDS)})")
    if entry.get("Impact") and not impact_class(entry):
        problems.append(f"{ident}: the Impact must begin with one of: {', '.join(IMPACTS)}")
    evidence = entry.get("Evidence", "")
    if evidence and not evidence_items(entry) and not evidence.startswith("typographical"):
        problems.append(f"{ident}: Evidence names no check and does not say 'typographical'")
    if kind in NEEDS_CHECK and evidence and not evidence_items(entry):
        problems.append(f"{ident}: a {kind} needs an executable check in its Evidence")
    for item, target in evidence_links(entry):
        if target is None:
            problems.append(f"{ident}: Evidence: `{item}` must be a link to its file, "
                            f"[`{item}`]({item.split('::')[0]}#ANCHOR) (the cell that checks it)")
        elif target.split("#")[0] != item.split("::")[0]:
            problems.append(f"{ident}: Evidence: `{item}` links to {target}, not to its own file")
        elif item.split("::")[0].endswith(".ipynb") and "#" not in target:
            problems.append(f"{ident}: Evidence: `{item}` links to its notebook but to no cell "
                            "(add the cell's anchor, #eN or #STEP-checks)")
    if kind == "likely conversion artefact" and len(evidence.removeprefix("typographical")) < 20:
        problems.append(f"{ident}: a likely conversion artefact must say in Evidence why the "
                        "conversion, not the authors, is the likely cause")
    _check_math(entry, problems)


def parse(text: str | None = None) -> list[dict]:
    """The entries, in file order, each {"id", "anchor", "title", "where_short", "summary",
    fields...}; raises ErrataError, naming every entry at fault, if the file breaks its format."""
    text = ERRATA.read_text() if text is None else text
    problems, entries = [], []
    for number, lines in _entry_blocks(text):
        entry = _parse_entry(number, lines, problems)
        if entry is not None:
            _check_entry(entry, problems)
            entries.append(entry)
    seen = collections.Counter(e["id"] for e in entries)
    problems += [f"{ident}: the ID is used by {count} entries" for ident, count in seen.items() if count > 1]
    expected = [f"E{i}" for i in range(1, len(entries) + 1)]
    for entry, want in zip(entries, expected):
        if entry["id"] != want and seen[entry["id"]] == 1:
            problems.append(f"{entry['id']}: out of order, the entry at this place must be {want}")
            break
    if not entries and not problems:
        problems.append("no entries found under '## Entries'")
    if problems:
        raise ErrataError("\n".join(problems))
    return entries


def evidence_items(entry: dict) -> list[str]:
    """Backticked checks named in the Evidence field."""
    return re.findall(r"`([^`]+)`", entry.get("Evidence", ""))


#: An Evidence item as a link: [`derivations/05_error_dynamics.ipynb`](derivations/05_error_dynamics.ipynb#e24).
EVIDENCE_LINK = re.compile(r"\[`([^`]+)`\]\(([^)\s]+)\)")


def evidence_links(entry: dict) -> list[tuple[str, str | None]]:
    """(item, link target or None) for each backticked check of the Evidence field."""
    linked = dict(EVIDENCE_LINK.findall(entry.get("Evidence", "")))
    return [(item, linked.get(item)) for item in evidence_items(entry)]


def notebook_markers(path: pathlib.Path) -> list[tuple[str, str]]:
    """(marker id, cell source) for each code cell of a notebook that carries a marker."""
    cells = json.loads(path.read_text())["cells"]
    found = []
    for cell in cells:
        if cell["cell_type"] != "code":
            continue
        source = _source(cell)
        for ident in MARKER.findall(source):
            found.append((ident, source))
    return found


# --- mathematics: typeset, in a form that GitHub and the book's MathJax both render -------------

#: Display math, then inline math, in a field's text.
MATH = re.compile(r"\$\$(.+?)\$\$|\$(.+?)\$")
CODE_SPAN = re.compile(r"`[^`]*`")
LINK_TARGET = re.compile(r"\]\([^)]*\)")
#: Mathematics written as plain text, which the reader would see untypeset outside $...$.
PLAIN_MATH = (
    (re.compile(r"\b[A-Za-z]+_\w+"), "a subscript"),
    (re.compile(r"\w+\^[\w{}()+-]*"), "a superscript"),
    (re.compile(r"\b(?:v?arphi|phi|omega|theta|lambda|Lambda|tau|nu|beta|mu|pi|v?arepsilon|epsilon|"
                r"Delta|delta)\b"), "a Greek letter spelled out"),
    (re.compile(r"\b[A-Za-z]{1,2}\d?'(?![A-Za-z])"), "a prime for a derivative"),
    (re.compile(r"\b(?!E\d)(?<!Core )[A-Za-z]\d\b"), "an indexed symbol"),
    (re.compile(r"\b(?:sin|cos|tan|sqrt|exp|log|arccos|arcsin|atan2?)\b"), "a function"),
    (re.compile(r"\S*(?<![<>!=-])(?:<=|>=|!=|=|<|>)(?![<>=])\S*"), "a relation"),
)
#: The mark of the term that changes, in the As printed and Corrected displays.
CHANGE_MARK = r"\boxed{"
#: A code span in As printed or Corrected names a file, a Python object or a key of several
#: words, never an equation.
CODE_NAME = re.compile(r"[\w.]*[./][\w./-]*(::[\w-]+)?|[a-z]+(_[a-z]+){2,}")


def _outside_math(text: str) -> str:
    return MATH.sub(" ", LINK_TARGET.sub("]", CODE_SPAN.sub(" ", text)))


def _check_math(entry: dict, problems: list[str]) -> None:
    """Every symbol typeset; math GitHub renders as the book's MathJax does; changes boxed."""
    ident = entry["id"]
    fields = {"heading": entry["title"], **{name: entry.get(name, "") for name in FIELDS}}
    for name, text in fields.items():
        rest = _outside_math(text)
        if "$" in rest:
            problems.append(f"{ident}: {name}: an unmatched $ (math is $...$ or $$...$$)")
        for pattern, what in PLAIN_MATH:
            for found in pattern.findall(rest.replace("$", " ")):
                problems.append(f"{ident}: {name}: {what} outside math: {found!r} (write it as $...$)")
        for display, inline in MATH.findall(CODE_SPAN.sub(" ", text)):
            math = display or inline
            if re.search(r"\\[!-/:-@\[-`{-~]", math):
                problems.append(f"{ident}: {name}: a backslash before punctuation in ${math}$, which "
                                "GitHub's Markdown drops (use \\cr for rows, '\\ ' for a space)")
            if re.search(r"<[A-Za-z/!?]", math):
                problems.append(f"{ident}: {name}: '<' before a letter in ${math}$ reads as HTML; "
                                "put a space after it")
            depth = 0
            for char in math:
                depth += {"{": 1, "}": -1}.get(char, 0)
                if depth < 0:
                    break
            if depth:
                problems.append(f"{ident}: {name}: unbalanced braces in ${math}$")
    for name in ("As printed", "Corrected"):
        for code in CODE_SPAN.findall(fields[name]):
            if not CODE_NAME.fullmatch(code[1:-1]):
                problems.append(f"{ident}: {name}: {code} is code font; an equation is math, $...$")
    displays = {name: [d for d, _ in MATH.findall(CODE_SPAN.sub(" ", fields[name])) if d]
                for name in ("As printed", "Corrected")}
    if displays["As printed"] and not displays["Corrected"]:
        problems.append(f"{ident}: As printed shows an equation as display math ($$...$$); "
                        "Corrected must show the corrected one the same way")
    if displays["As printed"] and displays["Corrected"]:
        for name, shown in displays.items():
            if not any(CHANGE_MARK in d for d in shown):
                problems.append(f"{ident}: {name}: no display marks the term that changes "
                                f"({CHANGE_MARK}...}})")


#: The first line of a derivation step's cells: `# step: NAME` (with `| needs: ...` or not) or
#: `# checks: NAME`.
STEP_LINE = re.compile(r"# (step|checks): ([\w-]+)(?: \|.*)?\s*$")


def _source(cell) -> str:
    source = cell.get("source", "")
    return source if isinstance(source, str) else "".join(source)


def notebook_steps(path: pathlib.Path) -> dict[str, str]:
    """{step name: the sources of its cells}: a code cell whose first line is `# step: NAME` (with
    `| needs: ...` or not) or `# checks: NAME` belongs to step NAME."""
    steps: dict[str, str] = {}
    for cell in json.loads(path.read_text())["cells"]:
        source = _source(cell) if cell["cell_type"] == "code" else ""
        head = STEP_LINE.match(source.split("\n", 1)[0])
        if head:
            steps[head.group(2)] = steps.get(head.group(2), "") + source + "\n"
    return steps


def cell_anchors(cells) -> dict[int, list[str]]:
    """{cell index: its anchors}: the ids the book gives a notebook's code cells, so that an
    Evidence item links the cell that checks the entry.  A step's answer cell is step-NAME (a
    heading's anchor may be NAME), its checks cell NAME-checks (the cell id the convention gives
    it); the first cell marked `# erratum EN` is eN, later ones eN-2, eN-3, ...
    `cells` are a notebook's cells (dicts, as in the .ipynb file, or nbformat's nodes)."""
    anchors: dict[int, list[str]] = {}
    marked = collections.Counter()
    for index, cell in enumerate(cells):
        if cell["cell_type"] != "code":
            continue
        source = _source(cell)
        head = STEP_LINE.match(source.split("\n", 1)[0])
        if head:
            kind, name = head.groups()
            anchor = f"step-{name}" if kind == "step" else f"{name}-checks"
            anchors.setdefault(index, []).append(anchor)
        for ident in dict.fromkeys(MARKER.findall(source)):
            marked[ident] += 1
            count = marked[ident]
            anchors.setdefault(index, []).append(ident.lower() + (f"-{count}" if count > 1 else ""))
    return anchors


def evidence_target(entry: dict, item: str) -> str:
    """Where an Evidence item links: a step to its checks cell (or to its one cell), a notebook to
    its first cell marked for the entry, a test to its file."""
    path, _, step = item.partition("::")
    if not path.endswith(".ipynb"):
        return path
    if not step:
        return f"{path}#{entry['anchor']}"
    cells = json.loads((ROOT / path).read_text())["cells"]
    names = {a for anchors in cell_anchors(cells).values() for a in anchors}
    return f"{path}#{step}-checks" if f"{step}-checks" in names else f"{path}#step-{step}"


def all_notebooks() -> list[pathlib.Path]:
    # exercises/ holds the student copies `make exercises` writes (not committed): not evidence
    return sorted(p for p in ROOT.glob("*/*.ipynb") if not {".venv", "exercises"} & set(p.parts))


def impact_class(entry: dict) -> str:
    """The class an Impact begins with (the longest that matches, ending at a word's end), or ''."""
    impact = entry.get("Impact", "")
    matches = [c for c in IMPACTS if re.match(rf"{re.escape(c)}(?![\w-])", impact)]
    return max(matches, key=len, default="")


def is_key(entry: dict) -> bool:
    """A key entry changes a result or a claim of the paper."""
    return impact_class(entry) in KEY_IMPACTS


def _link(entry: dict) -> str:
    return f"[{entry['id']}](#{entry['anchor']})"


def summary(entries: list[dict]) -> str:
    by_kind = collections.Counter(e["Kind"] for e in entries)
    key_by_kind = collections.Counter(e["Kind"] for e in entries if is_key(e))
    by_impact = collections.Counter(impact_class(e) for e in entries)
    keys = [e for e in entries if is_key(e)]
    lines = [f"{len(entries)} entries, {len(keys)} of them key (they change a result or a claim "
             "of the paper: Impact `changes results` or `changes a claim`).", ""]
    lines += ["| kind | entries | key |", "| --- | ---: | ---: |"]
    lines += [f"| {k} | {by_kind.get(k, 0)} | {key_by_kind.get(k, 0)} |" for k in KINDS]
    lines += ["", "By impact: " + "; ".join(f"`{c}` {by_impact.get(c, 0)}" for c in IMPACTS) + "."]
    lines += ["", "Key entries: " + (", ".join(map(_link, keys)) if keys else "none") + "."]
    return "\n".join(lines) + "\n"


def _cell(text: str) -> str:
    return text.replace("|", "\\|")


#: The mark of a key entry in the index's first column.
KEY_MARK = "**key**"


def index(entries: list[dict]) -> str:
    """One row per entry, the key mark first (on a phone the first columns are the ones seen)."""
    lines = ["| key | entry | where: what | kind | impact |", "| --- | --- | --- | --- | --- |"]
    for e in entries:
        lines.append(f"| {KEY_MARK if is_key(e) else ''} | {_link(e)} | "
                     f"{_cell(e['where_short'])}: {_cell(e['summary'])} | {e['Kind']} "
                     f"| {impact_class(e)} |")
    return "\n".join(lines) + "\n"


# --- how to cite: the errata as a whole, and each entry ---------------------------------------

def release(path: pathlib.Path = CITATION) -> dict:
    """What a citation of the errata names, from CITATION.cff: {"authors", "title", "version",
    "date"} (the version is pyproject.toml's: tests/test_citation.py holds the two together)."""
    import yaml

    cff = yaml.safe_load(path.read_text(encoding="utf-8"))
    errata = cff["preferred-citation"]
    authors = ", ".join(a.get("name") or f"{a['given-names']} {a['family-names']}"
                        for a in errata["authors"])
    return {"authors": authors, "title": " ".join(errata["title"].split()),
            "version": str(errata["version"]), "date": str(errata["date-released"])}


def cite_line(entry: dict, cited: dict) -> str:
    """The entry's ready citation line: the errata's authors and title, the version and the date,
    the entry (number and heading) and its anchor."""
    title = entry["title"].replace('"', "'")  # a quotation inside the quoted heading
    return (f"{cited['authors']}, {cited['title']}, version {cited['version']}, {cited['date']}, "
            f"entry {entry['id']}, \"{title}\", `paper_errata.md#{entry['anchor']}`.")


def citation(cited: dict) -> str:
    """The "How to cite" block: the errata as a whole."""
    return (f"{cited['authors']}, *{cited['title']}*, version {cited['version']}, {cited['date']} "
            "(`paper_errata.md` in the repository `ddmr`; printed by `make pdf` as "
            "`_build/pdf/errata.pdf`).\n\n"
            "To cite one correction, cite the entry by its number, which never changes meaning, "
            "with the version and the date: each entry ends with its own citation line (Cite as).\n")


def generated_blocks(entries: list[dict], cited: dict) -> dict[str, str]:
    return {"citation": citation(cited), "summary": summary(entries), "index": index(entries)}


def _relinked(line: str, entry: dict) -> str:
    """An Evidence line with each item's link pointing where evidence_target says."""
    return EVIDENCE_LINK.sub(lambda m: f"[`{m[1]}`]({evidence_target(entry, m[1])})", line)


def _with_generated_fields(text: str, entries: list[dict], cited: dict) -> str:
    """The text with each entry's Cite as field (its last) written anew from `cited`, and its
    Evidence links pointing at the cells that check it."""
    head, body = text.split("\n## Entries\n")
    blocks, block = [], []
    for line in body.split("\n"):
        if line.startswith("<a id=") and block:
            blocks.append(block)
            block = []
        block.append(line)
    blocks.append(block)
    lines_by_id = {e["anchor"]: cite_line(e, cited) for e in entries}
    out = [blocks[0]] if not blocks[0][0].startswith("<a id=") else []
    for block in blocks[len(out):]:
        anchor = ANCHOR.match(block[0]).group(1)
        kept, skipping, evidence = [], False, False
        for line in block:
            if line.startswith(f"- **{CITE_FIELD}**:"):
                skipping = True
                continue
            if skipping and line.startswith("  ") and line.strip():
                continue
            skipping = False
            if line.startswith("- **"):
                evidence = line.startswith("- **Evidence**:")
            kept.append(_relinked(line, {"anchor": anchor}) if evidence else line)
        end = len(kept)
        while end and not kept[end - 1].strip():
            end -= 1
        kept[end:end] = [f"- **{CITE_FIELD}**: {lines_by_id[anchor]}"]
        out.append(kept)
    return head + "\n## Entries\n" + "\n".join("\n".join(b) for b in out)


def _block(text: str, name: str) -> re.Match:
    found = list(block_pattern(name).finditer(text))
    if len(found) != 1 or text.count(f"<!-- {name}:start -->") != 1 or text.count(f"<!-- {name}:end -->") != 1:
        raise ErrataError(f"the {name} block needs exactly one '<!-- {name}:start -->' line followed "
                          f"by one '<!-- {name}:end -->' line (found {len(found)} such blocks)")
    return found[0]


def stale_blocks(text: str, cited: dict | None = None) -> list[str]:
    """The names of the generated parts whose text differs from what the entries and
    CITATION.cff give: blocks, and "citation lines or Evidence links" for the entries' fields."""
    cited = release() if cited is None else cited
    entries = parse(text)
    blocks = generated_blocks(entries, cited)
    stale = [name for name in BLOCKS if _block(text, name).group(2) != blocks[name]]
    if _with_generated_fields(text, entries, cited) != text:
        stale.append("citation lines or Evidence links")
    return stale


def rewrite(text: str, cited: dict | None = None) -> str:
    """The file's text with every generated part made current."""
    cited = release() if cited is None else cited
    entries = parse(text)
    blocks = generated_blocks(entries, cited)
    for name in BLOCKS:
        _block(text, name)
        text = block_pattern(name).sub(lambda m: m.group(1) + blocks[name] + m.group(3), text)
    return _with_generated_fields(text, entries, cited)


def _fail(path: pathlib.Path, why: str) -> int:
    print(f"errata: {path}: {why}", file=sys.stderr)
    return 1


def main(argv) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--file", type=pathlib.Path, default=ERRATA)
    parser.add_argument("--write", action="store_true",
                        help="rewrite the generated parts (blocks, citation lines, Evidence links)")
    args = parser.parse_args(argv)
    try:
        text = args.file.read_text(encoding="utf-8")
    except FileNotFoundError:
        return _fail(args.file, "no such file")
    except IsADirectoryError:
        return _fail(args.file, "a folder, not the errata file")
    except UnicodeDecodeError:
        return _fail(args.file, "not a text file (not valid UTF-8)")
    except OSError as error:
        return _fail(args.file, f"cannot be read ({error.strerror})")
    try:
        if args.write:
            new = rewrite(text)
            if new != text:
                try:  # whole or not at all: a full disk leaves the old file as it was
                    with atomic_path(args.file) as tmp:
                        tmp.write_text(new, encoding="utf-8")
                except OSError as error:
                    return _fail(args.file, f"cannot be written ({error.strerror})")
            print(f"{args.file.name}: {len(parse(new))} entries; generated parts written")
            return 0
        stale = stale_blocks(text)
    except ErrataError as error:
        print(f"{args.file.name}: {error}".replace("\n", f"\n{args.file.name}: "), file=sys.stderr)
        return 1
    if stale:
        print(f"{args.file.name}: stale ({', '.join(stale)}): run "
              "python tools/errata.py --write", file=sys.stderr)
        return 1
    print(f"{args.file.name}: {len(parse(text))} entries; generated parts current")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
