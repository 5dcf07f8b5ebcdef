# CI for a fork of this repository on GitHub Actions: the README's test command, the book's
# browser tests and the PDF edition's tests, in Debian's python:3.11 image (its Python meets the
# 3.11.5 floor; Debian has the chromium and poppler-utils packages the book and the PDFs need).
# `make test` lints this file (tests/test_workflow.py, actionlint).  .ci/run does the same steps
# on a plain machine.
name: CI

on:
  push:
  pull_request:
  workflow_dispatch:

permissions:
  contents: read

jobs:
  test:
    runs-on: ubuntu-latest
    container:
      image: python:3.11
    timeout-minutes: 90
    env:
      DEBIAN_FRONTEND: noninteractive
    steps:
      - uses: actions/checkout@v5
        with:
          # the whole history: tests/test_citation.py compares the errata with release 0.1.0's
          fetch-depth: 0

      - name: Debian's packages for the book and the PDFs
        run: |
          apt-get update -q
          apt-get install -y -q chromium poppler-utils

      # The environment: uv's and pip's caches of the pinned packages (the venv itself is rebuilt,
      # in seconds from a warm cache: make rebuilds it whenever environment.txt is newer).
      - name: Cache the environment
        uses: actions/cache@v5
        with:
          path: |
            ~/.cache/uv
            ~/.cache/pip
          key: env-${{ runner.os }}-py311-${{ hashFiles('environment.txt', 'environment-nodeps.txt', 'pyproject.toml') }}

      - name: The README's test command
        run: make test

      - name: The book in Chromium
        run: make test-book

      - name: The PDF edition
        run: make test-pdf
