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
	$(BIN)/python -m pip install --quiet --disable-pip-version-check -e ".[study,test]"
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
