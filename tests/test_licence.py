"""The licence: LICENSE covers the code (MIT) and the text and figures (CC BY 4.0), with
a line on the paper's quotations; README, CITATION.cff and the built wheel's metadata say so."""
import email
import pathlib
import shutil
import subprocess
import sys
import zipfile

import pytest
import yaml

ROOT = pathlib.Path(__file__).resolve().parent.parent


def test_the_licence_file_covers_code_text_figures_and_quotations():
    text = (ROOT / "LICENSE").read_text()
    assert "MIT License" in text and "Permission is hereby granted, free of charge" in text
    assert "Creative Commons Attribution 4.0 International" in text
    assert "https://creativecommons.org/licenses/by/4.0/legalcode" in text
    for covered in ("ddmr/", "code cells", "Markdown cells", "paper_errata.md", "figures/"):
        assert covered in text, f"LICENSE does not say which licence covers {covered}"
    assert "copyright stays with its authors and its publisher" in text


def test_readme_and_citation_state_it():
    readme = (ROOT / "README.md").read_text()
    section = readme.split("## Licence", 1)[1].split("\n## ", 1)[0]
    assert "MIT" in section and "CC BY 4.0" in section and "(LICENSE)" in section
    cff = yaml.safe_load((ROOT / "CITATION.cff").read_text())
    assert cff["license"] == ["MIT", "CC-BY-4.0"]


@pytest.mark.slow
def test_the_wheel_metadata_carries_the_licence(tmp_path):
    """Built offline from a copy (no build/ or egg-info in the checkout), as pip would build it."""
    source = tmp_path / "src"
    shutil.copytree(ROOT / "ddmr", source / "ddmr", ignore=shutil.ignore_patterns("__pycache__"))
    for name in ("pyproject.toml", "LICENSE"):
        shutil.copy(ROOT / name, source / name)
    built = subprocess.run([sys.executable, "-m", "pip", "wheel", "--no-deps", "--no-build-isolation", "--no-index",
                            "--quiet", "--wheel-dir", str(tmp_path / "wheel"), str(source)],
                           capture_output=True, text=True, timeout=600)
    assert built.returncode == 0, built.stderr[-2000:]
    (wheel,) = (tmp_path / "wheel").glob("ddmr-*.whl")
    with zipfile.ZipFile(wheel) as archive:
        names = archive.namelist()
        metadata = email.message_from_bytes(archive.read(next(n for n in names if n.endswith(".dist-info/METADATA"))))
        licence = next(n for n in names if n.endswith(".dist-info/licenses/LICENSE"))
        assert archive.read(licence) == (ROOT / "LICENSE").read_bytes()
    assert metadata["License-Expression"] == "MIT"
    assert metadata.get_all("License-File") == ["LICENSE"]
