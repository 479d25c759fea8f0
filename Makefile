# The two Quick-start commands are `make demo` and `make test`; each sets up
# .venv from pyproject.toml on first use (Python 3.11, package registry only).
PYTHON ?= $(shell command -v python3.11 || command -v python3)
VENV   := .venv
PY     := $(VENV)/bin/python
STAMP  := $(VENV)/.installed
EXTRAS ?= test,sim,conformance,docs,ray

.PHONY: demo test wheel-test lint bench docs docs-check vectors spec-index clean venv

venv: $(STAMP)

# The install's own output (pip -v: the build backend's too) goes to $(INSTALL_LOG), which
# tests/packaging reads: it must hold no packaging warning.  A SOURCES.txt left in xol.egg-info/
# by an older install would still list files that are no longer package data: it goes first.
INSTALL_LOG := $(VENV)/install.log
$(STAMP): pyproject.toml setup.py MANIFEST.in
	test -x $(PY) || $(PYTHON) -m venv $(VENV)
	@echo "installing xol with the extras $(EXTRAS) into $(VENV) (the first time takes minutes; log: $(INSTALL_LOG))"
	rm -rf xol.egg-info
	$(PY) -m pip install --quiet --upgrade pip
	$(PY) -m pip install -v -e ".[$(EXTRAS)]" > $(INSTALL_LOG) 2>&1 || { tail -n 40 $(INSTALL_LOG); exit 1; }
	touch $(STAMP)

demo: $(STAMP)
	$(PY) -m xol.demo

# The times are measured on 2 cores (README, Quick start); pytest's last line says how long it took.
test: lint
	@echo "make test: about 2,000 tests on 2 workers: about 5 minutes on an idle 2-core machine, 20 or more on a busy one"
	$(PY) -m pytest -q -n 2 --dist loadgroup -m "not wheel"

# The built wheel installed into a fresh venv runs `xol demo --no-reproduce` and `xol conform`
# (tests/packaging; a few minutes, and the package registry for the wheel's dependencies).
wheel-test: $(STAMP)
	$(PY) -m pytest -q -n 0 -m wheel tests/packaging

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
	cd $(VIEW) && $(CURDIR)/$(VENV)/bin/lint-imports --no-cache --no-logo $(CURDIR)/pyproject.toml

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
