"""fodiff_core: the numerics and control of fodiff, in numpy/scipy only (never rclpy).

Subpackages: ``fractional`` (streaming fractional operators), ``pde`` (the tempered anomalous
diffusion field, eq. 10), ``coverage`` (CVT, eqs. 11-16), ``control`` (robots and FOPI laws,
eqs. 17-26), ``scenario`` (typed scenarios and their YAML form), ``system`` (the per-node step
objects) and ``driver`` (the headless lockstep driver).
"""
