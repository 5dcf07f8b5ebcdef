# The two commands of the README: `make reproduce` and `make test`; the book: `make book`,
# `make test-book`; its PDF edition: `make pdf`, `make test-pdf`.
# Both build .venv from environment.txt when it is missing or older than it.
PYTHON ?= python3
VENV := .venv
PY := $(VENV)/bin/python
STAMP := $(VENV)/.installed
NOTEBOOKS = $(sort $(wildcard derivations/*.ipynb)) $(sort $(wildcard reproduce/*.ipynb)) $(sort $(wildcard extensions/*.ipynb))

.PHONY: reproduce test test-unit bench book test-book pdf test-pdf test-lab mutate exercises course format generate clean-venv python-version

# The interpreter is checked first, in one line: the floor is pyproject's requires-python (the pin
# that needs it is soupsieve==4.1.4: Python >= 3.11.5; Debian bookworm's 3.11.2 cannot install it).
PYTHON_FLOOR := $(shell sed -n 's/^requires-python = ">=\(.*\)"$$/\1/p' pyproject.toml)
CHECK_PYTHON = $(PYTHON) -c 'import sys; need = tuple(int(p) for p in "$(PYTHON_FLOOR)".split(".")); \
  found = tuple(sys.version_info[:3]); ok = found >= need; \
  print("%s is Python %s; ddmr needs Python >= $(PYTHON_FLOOR)%s" % (sys.executable, \
  ".".join(str(p) for p in found), "" if ok else ": set PYTHON=/path/to/a newer python3")); \
  sys.exit(0 if ok else 1)'

python-version:
	@$(CHECK_PYTHON)

# uv installs the same == pins as pip, in a few seconds instead of about 45; pip is the fallback
# (for example where uv cannot reach the index).  uv's own version is pinned in environment.txt.
# --compile-bytecode writes the packages' .pyc files once: without them every Python process
# (a pytest worker, a notebook's kernel) compiles SymPy, SciPy and matplotlib from source again,
# about 5 s each where PYTHONDONTWRITEBYTECODE is set (as on the machines this was measured on).
# rfc3987-syntax (jupyter-events' jsonschema[format-nongpl] brings it) is removed again: jsonschema
# imports it whenever it is installed, for its "iri" format checker, and it compiles a grammar as
# it is imported, about 1.6 s of CPU in every process that imports nbformat (each pytest worker,
# nbgrader's and nbconvert's commands, JupyterLab).  Nothing here checks an IRI's syntax.
# ddmr and tools/ are compiled too (the editable install writes none): ddmr/generated.py alone
# takes 0.09 s to compile in every process; an edited module's .pyc is stale and skipped.
UV_PIN := $(shell grep -i '^uv==' environment.txt)
$(STAMP): environment.txt environment-nodeps.txt pyproject.toml
	@$(CHECK_PYTHON)
	rm -rf $(VENV)
	$(PYTHON) -m venv $(VENV)
	$(PY) -m pip install --quiet --disable-pip-version-check $(UV_PIN) \
	  && $(VENV)/bin/uv pip install --quiet --compile-bytecode --python $(PY) -r environment.txt \
	  && $(VENV)/bin/uv pip install --quiet --compile-bytecode --python $(PY) --no-deps -r environment-nodeps.txt \
	  || { echo "uv did not install the environment; installing it with pip"; \
	       $(PY) -m pip install --quiet --disable-pip-version-check -r environment.txt \
	       && $(PY) -m pip install --quiet --disable-pip-version-check --no-deps -r environment-nodeps.txt; }
	$(PY) -m pip uninstall --quiet --disable-pip-version-check -y rfc3987-syntax
	$(PY) -m pip install --quiet --disable-pip-version-check --no-build-isolation --no-deps -e .
	$(PY) -m compileall -q ddmr tools
	touch $(STAMP)

# Execute every notebook in place, in name order, each in a fresh kernel; they write figures/.
reproduce: $(STAMP)
	$(PY) tools/run_notebooks.py $(NOTEBOOKS)

# Unit tests and every notebook under nbval (full mode), in one pytest run; notebooks are
# spread over the cores one file per worker (--dist loadfile keeps a notebook's cells in order).
# pytest keeps its rewritten test modules in __pycache__ (ignored by git) only where bytecode may
# be written: with PYTHONDONTWRITEBYTECODE set, as on some machines, every worker rewrote all of
# them again (3 s of CPU each).
test: $(STAMP)
	PYTHONDONTWRITEBYTECODE= $(PY) -m pytest --nbval -q -n auto --dist loadfile

# The fast tests: tests/ without those marked slow (notebooks, every step of the derivations,
# MuJoCo, nbgrader, a wheel build, and any test over about 0.3 s) and ddmr's doctests; 13-17 s
# on 2 quiet cores.  nbval is not loaded: no notebook runs here.
test-unit: $(STAMP)
	$(PY) -m pytest -q -n auto -p no:nbval -m "not slow" tests ddmr

# Performance side by side: writes benchmarks/results.json and prints a table (about 8 min).
bench: $(STAMP)
	$(PY) benchmarks/run.py

# The repository as a static site in _build/html/: the committed notebooks, not
# executed; every warning an error.  Built from scratch each time, so no warning is hidden by a
# cached page.
BOOK_OUT := _build/html
book: $(STAMP)
	rm -rf $(BOOK_OUT) _build/doctrees _build/screenshots
	$(PY) -m sphinx -b html -c book -d _build/doctrees -W --keep-going -q . $(BOOK_OUT)

# The book in a real browser: Playwright (PyPI) driving Debian's Chromium (about 2 minutes).
CHROMIUM ?= $(shell command -v chromium || echo /usr/bin/chromium)
CHECK_CHROMIUM = @test -x "$(CHROMIUM)" || { echo "make $@ needs Chromium: install Debian's package" \
		"'chromium' (apt-get install -y chromium), or set CHROMIUM=/path/to/chromium" >&2; exit 1; }
test-book: book
	$(CHECK_CHROMIUM)
	BOOK_CHROMIUM="$(CHROMIUM)" $(PY) -m pytest -q book/tests --ignore=book/tests/test_pdf.py

# The PDF edition in _build/pdf/: the errata as a standalone report (errata.pdf) and the whole
# book (book.pdf), printed by Chromium from the book's own pages once MathJax has typeset them
# (book/pdf.py; CONTRIBUTING.md says why this route).  The book in one page comes from Sphinx's
# singlehtml builder, from scratch, every warning an error.  Offline: nothing is fetched.
SINGLE_OUT := _build/singlehtml
pdf: book
	rm -rf $(SINGLE_OUT) _build/doctrees-single _build/pdf
	$(PY) -m sphinx -b singlehtml -c book -d _build/doctrees-single -W --keep-going -q . $(SINGLE_OUT)
	$(CHECK_CHROMIUM)
	$(PY) book/pdf.py --html $(BOOK_OUT) --single $(SINGLE_OUT) --out _build/pdf

# The PDFs read back by poppler's pdftotext, pdfimages and pdftoppm (Debian's poppler-utils) and
# pypdf: every erratum, the version and the date on every page, no raw TeX in the prose, every
# figure, the outline; the pages with the most mathematics rendered to _build/pdf/pages/.
test-pdf: pdf
	@command -v pdftotext >/dev/null || { echo "make test-pdf needs pdftotext: install Debian's" \
		"package 'poppler-utils' (apt-get install -y poppler-utils)" >&2; exit 1; }
	BOOK_CHROMIUM="$(CHROMIUM)" $(PY) -m pytest -q -p no:nbval book/tests/test_pdf.py

# extensions/08's sliders in a real JupyterLab, in Chromium: the test starts a server on
# 127.0.0.1 (a token, a temporary copy of the notebook) and stops it (about 30 s).  The file's
# name keeps it out of `make test`.
test-lab: $(STAMP)
	$(CHECK_CHROMIUM)
	LAB_CHROMIUM="$(CHROMIUM)" $(PY) -m pytest -q -p no:nbval tests/lab/lab_your_robot.py

# Mutation testing of the derivations: each mutation of ddmr or of a printed equation,
# in a temporary copy, must be caught by an assert in its own section's notebook (< 10 min).
# Each target is found by the function or step it lives in and its structure
# (tools/targets.py), so a reformat or a renamed local moves none; a row whose target is gone
# stops the run, named.
mutate: $(STAMP)
	$(PY) tools/mutate.py

# ddmr/generated.py written again from ddmr's symbolic model and law, after a change to them
# (tests/test_codegen.py fails while it is stale; until then ddmr builds the functions in memory).
generate: $(STAMP)
	$(PY) -m ddmr.codegen

# The notebooks' code cells formatted to 86 columns (pyproject's [tool.ruff]); outputs untouched.
# A reformat moves no target of `make mutate` (each is found by its structure, not its text).
format: $(STAMP)
	$(VENV)/bin/ruff format

# Student versions of the derivation notebooks in exercises/ (not committed): nbgrader's stub in
# place of each solution region, the checks kept.
exercises: $(STAMP)
	$(PY) tools/exercises.py --out exercises

# An nbgrader course in _build/course/: nbgrader_config.py and source/NN_name/, one
# assignment per derivation notebook.  In that folder `nbgrader generate_assignment NN_name` and
# `nbgrader autograde NN_name` need no extra flags.  Only the assignments it makes are written
# (each file atomically, after all are built); into an existing course too: the course's own
# nbgrader_config.py, its other assignments, gradebook, releases and submissions are kept, and a
# course notebook changed since it was written is refused, naming it.  COURSE_NOTEBOOKS: some
# derivation notebooks only (default: all).
COURSE_OUT := _build/course
COURSE_NOTEBOOKS :=
course: $(STAMP)
	$(PY) tools/course.py --out $(COURSE_OUT) $(COURSE_NOTEBOOKS)

clean-venv:
	rm -rf $(VENV)
