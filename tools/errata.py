"""Parse paper_errata.md, check its entries, and write its summary block.

Usage: python tools/errata.py          print the summary
       python tools/errata.py --write  rewrite the summary block in paper_errata.md
"""
from __future__ import annotations

import collections
import json
import pathlib
import re
import sys

ROOT = pathlib.Path(__file__).resolve().parent.parent
ERRATA = ROOT / "paper_errata.md"

FIELDS = ("Where", "As printed", "Corrected", "Kind", "Evidence", "Impact")
KINDS = ("typo", "likely conversion artefact", "substantive error", "gap in a proof", "ambiguity")
NEEDS_CHECK = ("substantive error", "gap in a proof")
IMPACTS = ("changes results", "affects the argument", "none")
MARKER = re.compile(r"^#\s*erratum\s+(E\d+|NEW-[\w-]+)\s*$", re.MULTILINE)
ENTRY = re.compile(r'<a id="(e\d+)"></a>\n### (E\d+)\. (.+?)\n(.*?)(?=\n<a id=|\Z)', re.DOTALL)
FIELD = re.compile(r"^- \*\*(.+?)\*\*: (.*?)(?=^- \*\*|\Z)", re.MULTILINE | re.DOTALL)
SUMMARY = re.compile(r"(<!-- summary:start -->\n)(.*?)(<!-- summary:end -->)", re.DOTALL)


def parse(text: str | None = None) -> list[dict]:
    """The entries, in file order: {"id", "anchor", "title", fields...}."""
    text = ERRATA.read_text() if text is None else text
    entries = []
    for anchor, ident, title, body in ENTRY.findall(text):
        entry = {"id": ident, "anchor": anchor, "title": title.strip()}
        for name, value in FIELD.findall(body):
            entry[name] = " ".join(value.split())
        entries.append(entry)
    return entries


def evidence_items(entry: dict) -> list[str]:
    """Backticked checks named in the Evidence field."""
    return re.findall(r"`([^`]+)`", entry.get("Evidence", ""))


def notebook_markers(path: pathlib.Path) -> list[tuple[str, str]]:
    """(marker id, cell source) for each code cell of a notebook that carries a marker."""
    cells = json.loads(path.read_text())["cells"]
    found = []
    for cell in cells:
        if cell["cell_type"] != "code":
            continue
        source = "".join(cell["source"])
        for ident in MARKER.findall(source):
            found.append((ident, source))
    return found


def all_notebooks() -> list[pathlib.Path]:
    return sorted(p for p in ROOT.glob("*/*.ipynb") if ".venv" not in p.parts)


def impact_class(entry: dict) -> str:
    impact = entry.get("Impact", "")
    return next((c for c in IMPACTS if impact.startswith(c)), "")


def summary(entries: list[dict]) -> str:
    by_kind = collections.Counter(e.get("Kind") for e in entries)
    lines = [f"{len(entries)} entries. By kind:", ""]
    lines += ["| kind | entries |", "| --- | ---: |"]
    lines += [f"| {k} | {by_kind.get(k, 0)} |" for k in KINDS]
    for cls in IMPACTS[:2]:
        ids = [f"[{e['id']}](#{e['anchor']})" for e in entries if impact_class(e) == cls]
        lines += ["", f"Impact `{cls}`: " + (", ".join(ids) if ids else "none") + "."]
    rest = sum(1 for e in entries if impact_class(e) == "none")
    lines += ["", f"Impact `none` (cosmetic or a filled-in step): {rest} entries."]
    return "\n".join(lines) + "\n"


def main(argv):
    text = ERRATA.read_text()
    block = summary(parse(text))
    if "--write" in argv:
        ERRATA.write_text(SUMMARY.sub(lambda m: m.group(1) + block + m.group(3), text))
    else:
        print(block)


if __name__ == "__main__":
    main(sys.argv[1:])
