# The two Quick-start commands are `make demo` and `make test`; each sets up
# .venv from pyproject.toml on first use (Python 3.11, package registry only).
PYTHON ?= $(shell command -v python3.11 || command -v python3)
VENV   := .venv
PY     := $(VENV)/bin/python
STAMP  := $(VENV)/.installed
EXTRAS ?= test,sim,conformance,docs,ray

.PHONY: demo test bench docs docs-check vectors spec-index clean venv

venv: $(STAMP)

$(STAMP): pyproject.toml setup.py
	test -x $(PY) || $(PYTHON) -m venv $(VENV)
	$(PY) -m pip install --quiet --upgrade pip
	$(PY) -m pip install --quiet -e ".[$(EXTRAS)]"
	touch $(STAMP)

demo: $(STAMP)
	$(PY) -m xol.demo

test: $(STAMP)
	$(PY) -m pytest -q -n 2 --dist loadgroup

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
	rm -rf $(VENV) docs/_build .pytest_cache .hypothesis
