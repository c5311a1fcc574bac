"""pchip: a reproduction of Fridenfalk (2014), "A Solution to Inverse
Interpolation in Computer Graphics", and a certified inverse PCHIP.

Modules
-------
paper         the paper's equations and listings, faithfully (Eqs. 1-25, Figs. 7-11)
hermite       the cubic Hermite basis and the tangent rules (Figs. 1-3)
spline        keyframe curves: uniform or non-uniform PCHIP, LPCHIP, their inverse
solver        the project's own inverse PCHIP (``pchip.inverse``): fast, or correctly rounded
backend       the solver's primitives for NumPy arrays and Python floats
exact         the solver's exact fallback: the correctly rounded root by integer arithmetic
validation    argument checks (real numbers only)
doubledouble  error-free transformations for the certified solver
jax           the JAX backend (enables float64 on import)
reference     exact ground truth with mpmath
symbolic      the sympy derivation of Eqs. (12)-(25)
sampling      the random inputs of the experiments
experiments   Section III: root selection, robustness, hypotheses, error split
timing        Section III: compiled and JAX timings
sharded       Section III counts with shard_map over all JAX devices
figures       Figures 1-6 and the study's figures
camera        the application: a keyframed target camera at any frame rate
report, reproduce, cli   ``python -m pchip reproduce`` and results/REPORT.md
"""
from .solver import inverse
from .spline import Spline

__all__ = ["inverse", "Spline"]
__version__ = "0.1.0"
