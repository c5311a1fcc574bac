"""The reproduction of the paper's study: the layer between the library and the command line.

Everything here uses the library (:mod:`pchip`) and nothing in the library
uses it.  It needs the ``study`` extra (matplotlib, tqdm, sympy, jax).

Modules
-------
sampling        the random inputs of the experiments
experiments     Section III: root selection, robustness, hypotheses, error split
timing          Section III: compiled C++ (csrc/paper_listing.cpp) and JAX timings
sharded         Section III counts with shard_map over all JAX devices
figures         Figures 1-6 and the accuracy study's figures (style: pchip.mplstyle)
camera_figures  the camera application's figures (path, time warp, zoom GIF)
report          results/REPORT.md and README's generated block
reproduce       ``python -m pchip reproduce``: every number and figure
paths           where a run writes (OUT/results, OUT/figures, OUT/README.md)
publish         atomic file writes, used for every file written
"""
