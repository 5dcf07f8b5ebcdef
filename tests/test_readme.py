"""The README is one page a newcomer reads in five minutes: about 1,000 rendered words at most,
two commands in its two-commands section, each key finding linked, the key errata as the entries
record them, a place to go for each kind of reader, and nothing a user should not meet there."""
import importlib.util
import pathlib
import re

import pytest

ROOT = pathlib.Path(__file__).resolve().parent.parent
README = (ROOT / "README.md").read_text()
#: The issue's "about 1,000 rendered words".
MAX_WORDS = 1000


def _section(title):
    return README.split(f"\n## {title}\n", 1)[1].split("\n## ", 1)[0]


def rendered_words(markdown: str) -> int:
    """The words a reader reads: the rendered text (code and math included, image alt text and
    link targets not), and every HTML comment, which a reader of the source reads too."""
    from markdown_it import MarkdownIt

    tokens = MarkdownIt("commonmark").enable("table").parse(markdown)
    words = 0
    for token in tokens:
        if token.type in ("fence", "code_block"):
            words += len(token.content.split())
        elif token.type == "html_block":
            words += sum(len(c.split()) for c in re.findall(r"<!--(.*?)-->", token.content, re.S))
        for child in token.children or ():
            if child.type in ("text", "code_inline"):
                words += len(child.content.split())
            elif child.type == "html_inline":
                words += sum(len(c.split()) for c in re.findall(r"<!--(.*?)-->", child.content, re.S))
    return words


def test_the_readme_is_read_in_five_minutes():
    assert rendered_words(README) <= MAX_WORDS, rendered_words(README)


def test_rendered_words_count_text_code_and_comments_not_alt_or_links():
    text = "# A title\n\nTwo [words](very/long/target.md) ![no alt counted](x.png)\n\n" \
           "```sh\nmake test\n```\n\n<!-- a comment -->\n\n| a b | c |\n| --- | --- |\n| d | e |\n"
    assert rendered_words(text) == 2 + 2 + 2 + 2 + 5


def test_the_two_commands_section_has_two_commands():
    section = _section("Two commands")
    blocks = re.findall(r"```(\w*)\n(.*?)```", section, re.S)
    commands = [line.split("#")[0].strip() for _, block in blocks for line in block.splitlines()
                if line.split("#")[0].strip()]
    assert commands == ["make reproduce", "make test"], commands


def test_each_finding_is_linked():
    findings = _section("What the paper claims, and what this repository found")
    bullets = re.findall(r"^- \*\*.*?(?=^- \*\*|\Z)", findings, re.S | re.M)
    assert len(bullets) >= 5
    for bullet in bullets:
        assert re.search(r"\]\((paper_errata\.md#e\d+|book/[\w.]+)\)", bullet), bullet[:80]


def _errata():
    spec = importlib.util.spec_from_file_location("errata", ROOT / "tools" / "errata.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def key_list(text: str, prefix: str) -> tuple[int, int, list[str]]:
    """(entries, key entries, the key ids linked) from the paragraph that counts the key errata."""
    found = re.search(r"(\d+) entries; (\d+) are key(.*?\))\.(\s|$)", " ".join(text.split()))
    assert found, "no sentence 'The errata have N entries; K are key ...: [E1](...), ...'"
    links = re.findall(rf"\[(E\d+)\]\({re.escape(prefix)}paper_errata\.md#e\d+\)", found.group(3))
    return int(found.group(1)), int(found.group(2)), links


@pytest.mark.parametrize("page, prefix", [("README.md", ""), ("book/index.md", "../")])
def test_the_key_errata_are_the_entries_key_ones(page, prefix):
    # which errata are key is recorded once, by each entry's Impact class; the README, the book's
    # front page and the errata's summary (generated) list the same ones
    errata = _errata()
    entries = errata.parse()
    keys = [e["id"] for e in entries if errata.is_key(e)]
    assert key_list((ROOT / page).read_text(), prefix) == (len(entries), len(keys), keys)
    assert f"Key entries: {', '.join(f'[{k}](#{k.lower()})' for k in keys)}." \
        in errata.ERRATA.read_text()


def test_a_changed_key_mark_fails_the_key_lists():
    errata = _errata()
    text = errata.ERRATA.read_text()
    demoted = text.replace("- **Impact**: changes a claim: the abstract's",
                           "- **Impact**: affects the argument: the abstract's", 1)
    assert demoted != text, "E50's Impact is not where this test looks for it"
    entries = errata.parse(demoted)
    keys = [e["id"] for e in entries if errata.is_key(e)]
    assert "E50" not in keys
    assert key_list(README, "")[2] != keys


def test_each_reader_has_a_row_to_go_to():
    table = _section("Where to go")
    for reader in ("read the derivations", "cite a correction", "teach", "CI", "your own robot"):
        assert re.search(rf"^\| [^|]*{reader}", table, re.M), reader
    ci = next(line for line in table.splitlines() if line.startswith("|") and "CI" in line.split("|")[1])
    workflow = re.search(r"\]\((\.github/workflows/[\w.-]+\.ya?ml)\)", ci).group(1)
    assert (ROOT / workflow).is_file()
    assert "make test\n" in (ROOT / workflow).read_text() or "make test " in (ROOT / workflow).read_text()


def test_nothing_a_user_should_not_meet():
    # no issue number of this project, no folder outside the repository
    assert not re.findall(r"\b[Ii]ssues? \d+", README)
    assert not re.findall(r"\.\./|/work/|shared/paper", README)


@pytest.mark.slow
def test_the_python_example_runs():
    (example,) = re.findall(r"```python\n(.*?)```", README, re.S)
    exec(compile(example, "README.md", "exec"), {})
