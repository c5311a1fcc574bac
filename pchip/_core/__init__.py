"""The one certified core behind every inversion of the package (private).

* :mod:`~pchip._core.tangents` -- the monotone harmonic tangent rule, once,
  in each arithmetic (doubles, ratios, double-double, integers);
* :mod:`~pchip._core.candidates` -- the candidate stage: a safeguarded Halley
  iteration on scale-free ratios (``method="fast"`` stops here);
* :mod:`~pchip._core.certificate` -- the one midpoint certificate, its one
  named bound and its one encoding of undecided inversions;
* :mod:`~pchip._core.bound` -- the bound recomputed from the error model;
* :mod:`~pchip._core.inversions` -- PCHIP, Hermite and CSS inversions, each a
  candidate and the certificate;
* :mod:`~pchip._core.compiled` (with :mod:`~pchip._core.compiled_backend`) --
  the same functions compiled with numba, element by element;
* ``hard_cases.json`` -- the committed hard cases, with their exact answers.

The public front ends are :mod:`pchip.solver`, :mod:`pchip.bezier`,
:mod:`pchip.spline` and :mod:`pchip.jax`.
"""
