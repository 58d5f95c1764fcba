# The two commands a user needs: `make book` and `make test`. Both set up .venv first.
.DEFAULT_GOAL := help
SHELL := /bin/bash

PYTHON ?= python3
VENV := .venv
BIN := $(VENV)/bin
UV_VERSION := 0.13.13
# The environment is rebuilt when the lock file or the package description changes. Its
# packages are compiled to bytecode as they are installed: Python need not do it at every
# import where it may not write __pycache__ (PYTHONDONTWRITEBYTECODE), which would make each
# kernel start, notebook run and test process import sympy, scipy and matplotlib from source.
STAMP := $(VENV)/.installed
HOST ?= 127.0.0.1
PORT ?= 8000
JB_FLAGS := --builder html --all -W -n --keep-going
# Notebooks execute in parallel, one per processor, before the site is rendered.
JOBS ?= $(shell nproc 2>/dev/null || echo 2)
EXECUTE := $(BIN)/python book/_ext/execute.py

.PHONY: help venv book student pdf kit publish tex check test mutants lint format serve clean lock browser

help:
	@echo "make book     build the course website into _build/html (executes every notebook)"
	@echo "make student  build the student edition (no solutions) into _build/student/_build/html"
	@echo "make pdf      the book, the student edition and the answer key as PDFs in _build/pdf"
	@echo "make kit      the student notebooks to run at home: _build/kit/lagrangian-formalism-notebooks.zip"
	@echo "make publish  both sites with the PDFs and the kit on their landing pages"
	@echo "make check    the library tests and doctests only (no site, notebooks or browser)"
	@echo "make test     the whole suite: library, nbval over every notebook, the site in a browser"
	@echo "              (installs Debian's chromium for the browser tests if it is missing)"
	@echo "make serve    preview _build/html on http://$(HOST):$(PORT)/"
	@echo "make mutants  the mutation score of the core modules (by hand: hours; resumes)"
	@echo "make lint     ruff and mypy over the library, tests, benchmarks, book/_ext and notebooks"
	@echo "make format   ruff format the Python files"
	@echo "make lock     re-resolve requirements.lock after editing pyproject.toml"
	@echo "make clean    remove _build (keeps .venv)"

venv: $(STAMP)

$(STAMP): requirements.lock pyproject.toml
	@test -x $(BIN)/python || $(PYTHON) -m venv $(VENV)
	$(BIN)/python -m pip install --quiet --disable-pip-version-check uv==$(UV_VERSION)
	$(BIN)/uv pip sync --quiet --compile-bytecode --python $(BIN)/python --require-hashes requirements.lock
	$(BIN)/uv pip install --quiet --python $(BIN)/python --no-deps --editable .
	@touch $@

# Execute what the execution cache lacks (in parallel), then render strictly. The finished site
# carries the hash of its sources; when they have not changed since, there is nothing to do.
book: $(STAMP)
	@if [ "$$($(EXECUTE) --source-hash --flags '$(JB_FLAGS)')" = "$$(cat _build/html/.source-hash 2>/dev/null)" ]; then \
	  echo "_build/html is up to date with its sources"; \
	else \
	  rm -f _build/html/.source-hash; \
	  $(EXECUTE) --jobs $(JOBS) && \
	  $(BIN)/jupyter-book build . $(JB_FLAGS) && \
	  $(EXECUTE) --stamp _build/html --flags '$(JB_FLAGS)'; \
	fi
	@echo "Open _build/html/index.html"

# The student edition: the same pages with every solution removed (sphinx-exercise's
# hide_solutions), built from a copy of _config.yml that shares the execution cache
# (book/_ext/editions.py writes it). Its .ipynb downloads have no solutions either. Like the
# full site it carries the hash of its sources and is not built again while they match.
EDITIONS := $(BIN)/python book/_ext/editions.py
STUDENT_HTML := _build/student/_build/html
STUDENT_FLAGS := student $(JB_FLAGS)

student: $(STAMP)
	@if [ "$$($(EXECUTE) --source-hash --flags '$(STUDENT_FLAGS)')" = "$$(cat $(STUDENT_HTML)/.source-hash 2>/dev/null)" ]; then \
	  echo "$(STUDENT_HTML) is up to date with its sources"; \
	else \
	  rm -f $(STUDENT_HTML)/.source-hash; \
	  $(EXECUTE) --jobs $(JOBS) && \
	  $(EDITIONS) config student && \
	  $(BIN)/jupyter-book build . --config _build/student_config.yml --path-output _build/student $(JB_FLAGS) && \
	  $(EXECUTE) --stamp $(STUDENT_HTML) --flags '$(STUDENT_FLAGS)'; \
	fi
	@echo "Open $(STUDENT_HTML)/index.html"

# The three PDFs (the whole book, the student edition, the answer key) through Jupyter Book's
# LaTeX builder and XeLaTeX, each in its own folder under _build/print (so that no build
# shares its doctrees with a site's), then copied into _build/pdf. All three read the
# execution cache; the answer key takes equation numbers from the whole book's LaTeX. Like
# the sites, _build/pdf carries the hash of its sources and is not built again while it matches.
PDF_FLAGS := --builder pdflatex --all -W -n --keep-going
PRINT_FLAGS := print $(PDF_FLAGS)
PRINT_BUILD = $(EDITIONS) config $(1) && \
  $(BIN)/jupyter-book build . --config _build/$(1)_config.yml --path-output _build/print/$(1) $(PDF_FLAGS)

pdf: $(STAMP) tex
	@if [ "$$($(EXECUTE) --source-hash --flags '$(PRINT_FLAGS)')" = "$$(cat _build/pdf/.source-hash 2>/dev/null)" ]; then \
	  echo "_build/pdf is up to date with its sources"; \
	else \
	  rm -f _build/pdf/.source-hash; \
	  $(EXECUTE) --jobs $(JOBS) && \
	  $(call PRINT_BUILD,book) && \
	  $(call PRINT_BUILD,student) && \
	  $(call PRINT_BUILD,solutions) && \
	  $(EDITIONS) pdfs && \
	  $(EXECUTE) --stamp _build/pdf --flags '$(PRINT_FLAGS)'; \
	fi
	$(EDITIONS) downloads

# The take-home kit: the student notebooks, the library's wheel, pinned requirements, README.
kit: $(STAMP)
	$(EDITIONS) kit
	$(EDITIONS) downloads

# Everything an instructor publishes: both sites, with the PDFs and the kit on their landing
# pages. The student site ($(STUDENT_HTML)) is the one to give to students.
publish: book student pdf kit
	$(EDITIONS) downloads --all

# XeLaTeX and the fonts and packages the book needs (the smallest set of Debian's texlive
# that typesets it), latexmk, and poppler-utils (pdftotext, pdftoppm) for the PDF tests.
TEX_PACKAGES := texlive-xetex texlive-latex-recommended texlive-latex-extra texlive-fonts-recommended fonts-freefont-otf latexmk poppler-utils
tex:
	@dpkg -s $(TEX_PACKAGES) >/dev/null 2>&1 || { \
	  if [ "$$(id -u)" = 0 ]; then \
	    echo "Installing Debian's texlive (XeLaTeX) for the PDFs"; \
	    apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends $(TEX_PACKAGES) >/dev/null; \
	  else \
	    echo "The PDFs need Debian's texlive: sudo apt-get install --no-install-recommends $(TEX_PACKAGES)"; exit 1; \
	  fi; }

# The site and JupyterLab tests drive Debian's chromium; install it when it is missing.
browser:
	@command -v chromium >/dev/null 2>&1 || { \
	  if [ "$$(id -u)" = 0 ]; then \
	    echo "Installing Debian's chromium for the browser tests"; \
	    apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq chromium >/dev/null; \
	  else \
	    echo "The browser tests need Debian's chromium: sudo apt-get install chromium"; exit 1; \
	  fi; }

# The edit-test loop: the library's tests and doctests, without the site, notebooks and browsers.
check: $(STAMP)
	$(BIN)/python -m pytest lagrange_lib tests -m "not slow" -n $(JOBS)

# The whole suite. The site is built (or found up to date) first and shared by the tests that
# need it; the tests then run on every processor, each file's tests in one worker (a notebook
# is one file: nbval runs its cells in order, in one kernel; see addopts in pyproject.toml).
test: $(STAMP) browser tex book
	$(BIN)/python -m pytest -n $(JOBS) \
	  --cov=lagrange_lib --cov-report=term:skip-covered --cov-fail-under=90

# The mutation score of the core modules ([tool.mutmut] in pyproject.toml) against the fast
# library tests. Run by hand, like the benchmarks: a whole run takes hours on two cores. mutmut
# keeps its verdicts in mutants/ and runs again only what a change can alter (the mutants of an
# edited function, and those of the functions an edited test file reaches), so an interrupted
# run resumes where it stopped; `rm -rf mutants` first for a run from scratch. The report (made,
# run, killed, survived, equivalent, per module) lands in _build/mutants/report.md.
mutants: $(STAMP)
	$(BIN)/mutmut run --max-children $(JOBS)
	$(BIN)/python benchmarks/mutation_score.py

lint: $(STAMP)
	$(BIN)/ruff check .
	$(BIN)/ruff format --check .
	$(BIN)/mypy

format: $(STAMP)
	$(BIN)/ruff format .
	$(BIN)/ruff check --fix --select I .

serve:
	@test -f _build/html/index.html || { echo "No site yet: run 'make book' first."; exit 1; }
	$(PYTHON) -m http.server $(PORT) --bind $(HOST) --directory _build/html

lock: $(VENV)
	$(BIN)/python -m pip install --quiet --disable-pip-version-check uv==$(UV_VERSION)
	$(BIN)/uv pip compile pyproject.toml --all-extras --python-version 3.11 \
	  --python-platform x86_64-manylinux_2_28 --generate-hashes -o requirements.lock

$(VENV):
	$(PYTHON) -m venv $(VENV)

clean:
	rm -rf _build mutants
