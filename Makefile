# stlctl: `make demo` solves the paper's Scenario 1, `make test` runs ruff and the tests.
PYTHON ?= python3
VENV   := .venv
BIN    := $(VENV)/bin
STAMP  := $(VENV)/.installed

.PHONY: install test demo bench bench-before lint clean

install: $(STAMP)

$(STAMP): pyproject.toml
	$(PYTHON) -m venv $(VENV)
	$(BIN)/python -m pip install -q --upgrade pip
	$(BIN)/python -m pip install -q -e ".[dev,dask]"
	touch $(STAMP)

lint: $(STAMP)
	$(BIN)/ruff check stlctl tests benchmarks
	$(BIN)/ruff format --check stlctl tests benchmarks

test: $(STAMP)
	$(BIN)/ruff check stlctl tests benchmarks
	$(BIN)/python -m pytest

demo: $(STAMP)
	$(BIN)/stlctl decompose missions/paper-scenario-1.yaml
	$(BIN)/stlctl solve missions/paper-scenario-1.yaml

bench: $(STAMP)
	$(BIN)/python benchmarks/run.py

# this checkout against an earlier commit (REF, default version 1), both solving its missions
bench-before: $(STAMP)
	$(BIN)/python benchmarks/bench_before.py $(if $(REF),--ref $(REF)) $(if $(CHECKOUT),--checkout $(CHECKOUT))
	$(BIN)/python benchmarks/run.py --report-only

clean:
	rm -rf $(VENV) out .pytest_cache .ruff_cache
