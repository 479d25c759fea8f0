# The two Quick-start commands are `make demo` and `make test`; each sets up
# .venv from pyproject.toml on first use (Python 3.11, package registry only).
PYTHON ?= $(shell command -v python3.11 || command -v python3)
VENV   := .venv
PY     := $(VENV)/bin/python
STAMP  := $(VENV)/.installed
EXTRAS ?= test,sim,conformance,docs,ray

.PHONY: demo test lint bench docs docs-check vectors spec-index clean venv

venv: $(STAMP)

$(STAMP): pyproject.toml setup.py
	test -x $(PY) || $(PYTHON) -m venv $(VENV)
	$(PY) -m pip install --quiet --upgrade pip
	$(PY) -m pip install --quiet -e ".[$(EXTRAS)]"
	touch $(STAMP)

demo: $(STAMP)
	$(PY) -m xol.demo

test: lint
	$(PY) -m pytest -q -n 2 --dist loadgroup

# Lint and format check (ruff) over the whole tree, and a type check (mypy) of
# reference/, sim/ and conformance/ seen as the one package `xol`.
VIEW := build/typecheck
lint: $(STAMP)
	$(VENV)/bin/ruff check --quiet .
	$(VENV)/bin/ruff format --check --quiet .
	rm -rf $(VIEW)/xol && mkdir -p $(VIEW)/xol
	ln -s $(CURDIR)/reference/*.py $(CURDIR)/reference/clauses.json $(VIEW)/xol/
	ln -s $(CURDIR)/sim $(VIEW)/xol/sim
	ln -s $(CURDIR)/conformance $(VIEW)/xol/conformance
	cd $(VIEW) && $(CURDIR)/$(VENV)/bin/mypy --config-file $(CURDIR)/pyproject.toml \
		--cache-dir $(CURDIR)/build/mypy-cache -p xol
	cd $(VIEW) && $(CURDIR)/$(VENV)/bin/lint-imports --config $(CURDIR)/pyproject.toml --no-cache

bench: $(STAMP)
	$(PY) -m bench

spec-index: $(STAMP)
	$(PY) -m xol.clauses write

vectors: $(STAMP)
	$(VENV)/bin/xol vectors generate

docs: $(STAMP)
	$(PY) -m sphinx -W --keep-going -b html docs docs/_build/html

docs-check: docs
	$(PY) -m docs.check

clean:
	rm -rf $(VENV) docs/_build .pytest_cache .hypothesis build
