# conda route: conda env create -f environment.yml && conda activate pchip
# The same packages as pyproject.toml (tests/test_setup.py checks it).
name: pchip
channels:
  - conda-forge
dependencies:
  - python>=3.11
  - pip
  - numpy>=2.0,<3
  - mpmath>=1.3,<2
  - numba>=0.61,<1
  # study extra (includes the jax and symbolic extras)
  - jax>=0.10,<0.11
  - sympy>=1.12,<2
  - matplotlib==3.11.2
  - tqdm>=4.60
  - gmpy2>=2.1,<3
  # test extra
  - pytest>=8
  - hypothesis>=6.100
  - scipy>=1.11
  - nbclient>=0.10
  - nbformat>=5.9
  - ipykernel>=6.29
  - pip:
      - -e ".[study,test]"
      # the book extra (make book), from PyPI, the same ranges as pyproject.toml's
      - sphinx>=8.2,<10
      - myst-nb>=1.3,<2
      - myst-parser>=4,<6
      - sphinx-book-theme>=1.1,<2
      - sphinx-mathjax-offline>=0.0.2,<0.1
