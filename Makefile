# The two commands of the README: `make reproduce` and `make test`.
# Both build .venv from environment.txt when it is missing or older than it.
PYTHON ?= python3
VENV := .venv
PY := $(VENV)/bin/python
STAMP := $(VENV)/.installed
NOTEBOOKS = $(sort $(wildcard derivations/*.ipynb)) $(sort $(wildcard reproduce/*.ipynb)) $(sort $(wildcard extensions/*.ipynb))

.PHONY: reproduce test bench mutate exercises clean-venv

$(STAMP): environment.txt environment-nodeps.txt pyproject.toml
	rm -rf $(VENV)
	$(PYTHON) -m venv $(VENV)
	$(PY) -m pip install --quiet --disable-pip-version-check -r environment.txt
	$(PY) -m pip install --quiet --disable-pip-version-check --no-deps -r environment-nodeps.txt
	$(PY) -m pip install --quiet --disable-pip-version-check --no-build-isolation --no-deps -e .
	touch $(STAMP)

# Execute every notebook in place, in name order, each in a fresh kernel; they write figures/.
reproduce: $(STAMP)
	$(PY) tools/run_notebooks.py $(NOTEBOOKS)

# Unit tests and every notebook under nbval (full mode), in one pytest run; notebooks are
# spread over the cores one file per worker (--dist loadfile keeps a notebook's cells in order).
test: $(STAMP)
	$(PY) -m pytest --nbval -q -n auto --dist loadfile

# Performance side by side (issue 8): writes benchmarks/results.json and prints a table (< 3 min).
bench: $(STAMP)
	$(PY) benchmarks/run.py

# Mutation testing of the derivations (issue 16): each mutation of ddmr or of a printed equation,
# in a temporary copy, must be caught by an assert in its own section's notebook (< 10 min).
mutate: $(STAMP)
	$(PY) tools/mutate.py

# Student versions of the derivation notebooks in exercises/ (not committed): nbgrader's stub in
# place of each solution region, the checks kept.
exercises: $(STAMP)
	$(PY) tools/exercises.py --out exercises

clean-venv:
	rm -rf $(VENV)
