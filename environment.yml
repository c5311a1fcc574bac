# conda route: conda env create -f environment.yml && conda activate pchip
# conda provides Python and pip; pip installs the exact versions of requirements.lock
# (the ones that made the committed results, as `make` does), then this checkout
# without touching them (tests/test_setup.py checks both lines).
name: pchip
channels:
  - conda-forge
dependencies:
  - python=3.11
  - pip
  - pip:
      - -r requirements.lock
      - --no-deps -e .
