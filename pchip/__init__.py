"""pchip: a reproduction of Fridenfalk (2014), "A Solution to Inverse
Interpolation in Computer Graphics", and a certified inverse PCHIP.

Modules
-------
paper       the paper's equations and listings, faithfully (Eqs. 1-25, Figs. 7-11)
hermite     the cubic Hermite basis and the tangent rules
spline      keyframe curves: uniform or non-uniform PCHIP, LPCHIP, their inverse
solver      the project's own inverse PCHIP (fast, or certified to 1 ulp)
reference   exact ground truth with mpmath
symbolic    the sympy derivation of Eqs. (12)-(25)
"""
from .solver import inverse
from .spline import Spline

__all__ = ["inverse", "Spline"]
__version__ = "0.1.0"
