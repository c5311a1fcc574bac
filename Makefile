# make reproduce : every figure and table of the paper (results/, figures/)
# make test      : the test suite (notebooks included)
# Both create .venv with `python3 -m venv` and install the project when needed.
PYTHON ?= python3
VENV   := .venv
BIN    := $(VENV)/bin
STAMP  := $(VENV)/.installed-stamp

.PHONY: reproduce quick test figures benchmark mutation clean

$(STAMP): pyproject.toml
	$(PYTHON) -m venv $(VENV)
	$(BIN)/python -m pip install --quiet --disable-pip-version-check -e ".[test]"
	touch $(STAMP)

reproduce: $(STAMP)
	$(BIN)/python -m pchip reproduce

quick: $(STAMP)
	$(BIN)/python -m pchip reproduce --quick --out build/quick

figures: $(STAMP)
	$(BIN)/python -m pchip figures

test: $(STAMP)
	$(BIN)/python -m pytest -q

benchmark: $(STAMP)
	$(BIN)/python benchmarks/run.py

# Mutation testing of the solver (slow; the counts are in the closing note of issue 10).
mutation: $(STAMP)
	$(BIN)/python -m pip install --quiet --disable-pip-version-check "mutmut==3.8.1"
	PCHIP_TEST_BUDGET=0.05 $(BIN)/mutmut run
	$(BIN)/mutmut results

clean:
	rm -rf $(VENV) build .pytest_cache .hypothesis mutants
