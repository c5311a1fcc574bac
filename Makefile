# make reproduce : every figure and table of the paper (results/, figures/, README's block)
# make test      : the test suite (notebooks included)
# make verify    : regenerate everything into build/verify and compare with what is committed
# They create .venv with `python3 -m venv` and install the exact versions of
# requirements.lock (the ones that made the committed results) when needed.
PYTHON ?= python3
VENV   := .venv
BIN    := $(VENV)/bin
STAMP  := $(VENV)/.installed-stamp

.PHONY: reproduce quick test verify readme figures benchmark mutation lock clean

PIP := $(BIN)/python -m pip --disable-pip-version-check

$(STAMP): pyproject.toml requirements.lock
	$(PYTHON) -m venv $(VENV)
	$(PIP) install --quiet -r requirements.lock
	$(PIP) install --quiet --no-deps -e .
	touch $(STAMP)

reproduce: $(STAMP)
	$(BIN)/python -m pchip reproduce

quick: $(STAMP)
	$(BIN)/python -m pchip reproduce --quick --out build/quick

figures: $(STAMP)
	$(BIN)/python -m pchip figures

test: $(STAMP)
	$(BIN)/python -m pytest -q

verify: $(STAMP)
	$(BIN)/python -m pchip verify

readme: $(STAMP)
	$(BIN)/python -m pchip readme

# Re-resolve the lock file from pyproject.toml's ranges in a fresh environment.
lock:
	rm -rf build/lock-venv
	$(PYTHON) -m venv build/lock-venv
	build/lock-venv/bin/python -m pip install --quiet --disable-pip-version-check ".[study,test]"
	build/lock-venv/bin/python -m pip freeze --exclude-editable | grep -v "^pchip" > requirements.lock

benchmark: $(STAMP)
	$(BIN)/python benchmarks/run.py

# Mutation testing of the solver's certificate, rescaling and Hermite code
# (slow, about half an hour on 2 cores; the counts are in issue 10's closing note).
MUTATED := "pchip.solver.x__certify*" "pchip.solver.x__tangent_dd*" "pchip.solver.x__residual_dd*" \
	"pchip.solver.x__dd_pchip_tangents*" "pchip.solver.x__encode*" "pchip.solver.x_solve_hermite*" \
	"pchip.backend.xǁ_IEEEScalingǁ*" "pchip.backend.xǁScalarBackendǁrescale*" \
	"pchip.backend.xǁScalarBackendǁnormalise*"
mutation: $(STAMP)
	$(BIN)/python -m pip install --quiet --disable-pip-version-check "mutmut==3.8.1"
	PCHIP_TEST_BUDGET=0.05 $(BIN)/mutmut run --max-children 2 $(MUTATED)
	$(BIN)/mutmut results

clean:
	rm -rf $(VENV) build .pytest_cache .hypothesis mutants
