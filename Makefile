# `make help` lists the targets (the lines starting "## " below).
## quick       the whole reproduction at small scale into build/quick/ (then open build/quick/results/REPORT.md)
## book        execute every notebook and render them, README.md, docs/ and results/*.md as HTML (build/book/html)
## check       the fast lane, for every change: lint, then every test not marked slow, over both cores
## test        everything, as CI runs it: lint, then the whole suite over both cores, notebooks and the book included
## lint        ruff over the package, tests, benchmarks, scripts and notebooks (pyproject.toml's [tool.ruff])
## reproduce   every figure and table of the paper: results/, figures/, README's generated block
## verify      regenerate everything into build/verify/ and compare with what is committed
## figures     redraw Figures 1-6 only into figures/ (a figure within its tolerance of the committed one is kept)
## readme      rewrite README.md's generated block from results/
## book-check  the book (built if out of date) loaded page by page in headless chromium
## exhaustive  every float32 input of the committed segments and of CSS's ease, through NumPy and JAX float32, on Dask (results/exhaustive.json)
## benchmark   benchmarks/run.py and float32.py, on this CPU and as one without AVX-512, and the two form benchmarks (benchmarks/results/)
## mutation    mutation testing of the whole certified core, into docs/mutation.md (MUTANTS=... runs a part)
## lab         JupyterLab (the lock's version) on notebooks/ with the project's kernel (LAB_OPTS=--no-browser: headless)
## clear-notebooks  strip outputs and timings from notebooks/*.ipynb before a commit (tests/test_notebooks.py checks)
## lock        re-resolve requirements.lock from pyproject.toml's ranges
## clean       remove what make made: .venv, build/, the test and lint caches, mutants/, *.egg-info, __pycache__
## help        this list
# They create .venv with `python3 -m venv` and install the exact versions of
# requirements.lock (the ones that made the committed results) when needed.
PYTHON ?= python3
VENV   := .venv
BIN    := $(VENV)/bin
STAMP  := $(VENV)/.installed-stamp

.PHONY: help reproduce quick check test lint verify readme figures benchmark mutation lock clean book book-check exhaustive lab clear-notebooks

help:
	@sed -n 's/^## /make /p' $(firstword $(MAKEFILE_LIST))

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

# pytest-xdist runs the tests over every core (-n auto), one test at a time
# (--dist loadgroup), except the files whose tests share module fixtures (the
# quick reproductions, the book): each such file declares an xdist_group, and
# one worker runs it, so the fixtures are computed once.  The slow marker
# (pyproject.toml) is what `check` leaves out: the reproductions, the book, render.
PYTEST := $(BIN)/python -m pytest -q -n auto --dist loadgroup

check: lint
	$(PYTEST) -m "not slow"

test: lint
	$(PYTEST)

lint: $(STAMP)
	$(BIN)/ruff check .

verify: $(STAMP)
	$(BIN)/python -m pchip verify

readme: $(STAMP)
	$(BIN)/python -m pchip readme

# The campaign step of reproduce's table: the four runs (workload, backend) one after another, shards
# kept in build/exhaustive/exhaustive_shards (an interrupted run resumes there), the result, every
# run's entry, in results/ and the report rendered again.
exhaustive: $(STAMP)
	$(BIN)/python -m pchip reproduce --only exhaustive --out .

# JupyterLab from the lock, opened on notebooks/, with the kernel the notebooks name: the
# kernelspec $(KERNEL) ("$(KERNEL_DISPLAY)", .venv's Python), installed into .venv each time
# (idempotent), and the kernel of a new notebook.  Options go to JupyterLab:
# make lab LAB_OPTS="--no-browser --port=8890"; as root (a container) it adds --allow-root,
# without which JupyterLab refuses to start.
# The notebooks are committed without outputs or timings (tests/test_notebooks.py); `make
# clear-notebooks` strips both (plain --clear-output leaves the cells' execution timings).
KERNEL         := pchip
KERNEL_DISPLAY := Python (pchip, .venv)
LAB_OPTS       ?=
lab: $(STAMP)
	$(BIN)/python -m ipykernel install --sys-prefix --name $(KERNEL) --display-name "$(KERNEL_DISPLAY)"
	$(BIN)/python -m jupyterlab --notebook-dir=notebooks --MappingKernelManager.default_kernel_name=$(KERNEL) $(if $(filter 0,$(shell id -u)),--allow-root) $(LAB_OPTS)

NOTEBOOKS ?= notebooks/*.ipynb
clear-notebooks: $(STAMP)
	$(BIN)/jupyter nbconvert --clear-output --inplace \
		--ClearOutputPreprocessor.remove_metadata_fields="['collapsed','scrolled','execution']" $(NOTEBOOKS)

# Re-resolve the lock file from pyproject.toml's ranges in a fresh environment.
lock:
	rm -rf build/lock-venv
	$(PYTHON) -m venv build/lock-venv
	build/lock-venv/bin/python -m pip install --quiet --disable-pip-version-check ".[study,test,book,lab]"
	build/lock-venv/bin/python -m pip freeze --exclude-editable | grep -v "^pchip" > requirements.lock

# Both platforms in one go: this CPU as it is, then computing as one without
# AVX-512 (NumPy's dispatch and XLA's instruction set capped at AVX2).
benchmark: $(STAMP)
	$(BIN)/python benchmarks/run.py --out benchmarks/results/this-cpu.txt
	NPY_DISABLE_CPU_FEATURES="X86_V4 AVX512_ICL AVX512_SPR" XLA_FLAGS=--xla_cpu_max_isa=AVX2 NUMBA_CPU_NAME=haswell \
		$(BIN)/python benchmarks/run.py --out benchmarks/results/without-avx512.txt
	$(BIN)/python benchmarks/float32.py --out benchmarks/results/float32-this-cpu.txt
	NPY_DISABLE_CPU_FEATURES="X86_V4 AVX512_ICL AVX512_SPR" XLA_FLAGS=--xla_cpu_max_isa=AVX2 NUMBA_CPU_NAME=haswell \
		$(BIN)/python benchmarks/float32.py --out benchmarks/results/float32-without-avx512.txt
	$(BIN)/python benchmarks/two_product_forms.py --out benchmarks/results/two-product-forms-this-cpu.txt
	$(BIN)/python benchmarks/certificate_forms.py --out benchmarks/results/certificate-forms-this-cpu.txt

# Mutation testing of the whole core (pyproject.toml's [tool.mutmut] lists its
# files): `make mutation MUTANTS="pchip._core.certificate.x_certify*"`
# runs a part, by mutmut's names (module, then x_function or xǁClassǁmethod).
# Run with PCHIP_NO_NUMBA=1: mutmut changes the interpreted functions, which the
# compiled kernel would not see; and with JAX off (tests/conftest.py says why):
# the mutants are judged by the NumPy and Python-float tests, the same core.
MUTANTS ?=
MUTATION_ENV := PCHIP_NO_NUMBA=1 PCHIP_TEST_BUDGET=0.05 HYPOTHESIS_PROFILE=mutation JAX_PLATFORMS=mutation-without-jax
mutation: $(STAMP)
	$(BIN)/python -m pip install --quiet --disable-pip-version-check "mutmut==3.8.1"
	$(MUTATION_ENV) $(BIN)/mutmut run --max-children 2 $(MUTANTS)
	$(MUTATION_ENV) $(BIN)/python scripts/mutation_report.py --out docs/mutation.md

# The book's packages (Sphinx, myst-nb, the theme, MathJax) are pinned in
# requirements.lock with the rest, so $(STAMP) installs them and the book has no
# stamp of its own: `make test` builds the book too (tests/test_book.py), and
# one environment keeps one set of versions.  `make book` always renders (every
# notebook executed again); `make book-check` renders only when an input is newer
# than the last build.  The build and the check need no network; book-check
# needs a headless Chromium and, without one, says how to install it (it installs nothing).
BOOK        := build/book
BOOK_STAMP  := $(BOOK)/.built
BOOK_INPUTS := README.md $(wildcard docs/*.md benchmarks/results/*.txt notebooks/*.ipynb results/*.md results/*.json figures/* book/*.py book/extra/*) \
	$(shell find pchip -name '*.py' -o -name '*.json' -o -name '*.mplstyle' -o -name '*.cpp')
CHROMIUM    ?= chromium

# The stamp goes first: a failed build leaves none, so book-check rebuilds.
book: $(STAMP)
	rm -f $(BOOK_STAMP)
	$(BIN)/python book/build.py $(BOOK)
	touch $(BOOK_STAMP)

$(BOOK_STAMP): $(STAMP) $(BOOK_INPUTS)
	rm -f $(BOOK_STAMP)
	$(BIN)/python book/build.py $(BOOK)
	touch $(BOOK_STAMP)

book-check: $(BOOK_STAMP)
	@command -v $(CHROMIUM) >/dev/null 2>&1 || { echo "make book-check: no $(CHROMIUM) here. It installs nothing itself: \
	install Debian's chromium (as root: apt-get install --no-install-recommends chromium, which adds its libraries and \
	can upgrade installed ones), or name a Chromium or Chrome: make book-check CHROMIUM=/path/to/chromium" >&2; exit 1; }
	CHROMIUM=$(CHROMIUM) $(BIN)/python book/check.py --html $(BOOK)/html --screenshots $(BOOK)/screenshots

clean:
	rm -rf $(VENV) build .pytest_cache .hypothesis .ruff_cache mutants
	find . \( -name __pycache__ -o -name '*.egg-info' -o -name .ipynb_checkpoints \) -type d -prune -exec rm -rf {} +
