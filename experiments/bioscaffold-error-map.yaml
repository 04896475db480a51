# Paper fig3 (appendix errorcalc): the error map eps(A, D) = alpha eps_PTA + eps_kappa over
# the four bioscaffold pores, and the estimate that minimises the paper's eps from the
# map's minimiser (`fit:` at the end; `--objective likelihood` for the likelihood of
# docs/fitting.md). `make sweep` runs it with `tissuegrowth fit` against the synthetic
# data of experiments/data/ (made by the tool at A = 0.1, D = 1e-4 with noise); bring
# your own measurements with `--data` and `--interface` (docs/fitting.md).
# Pore sizes as bioscaffold-pores.yaml (semicircle, square and cross are ASSUMPTIONS).
# Grid: A every 0.02 /day from 0.04 (below, the circular pore closes before day 21 and
# no interface is left to compare); D at 2 points per decade (ratio sqrt(10)) from 1e-6
# to 1e-2 mm^2/day, the range of the paper's map (ln D from about -14 to -4.6).
name: bioscaffold-error-map
geometry:
  - {shape: circle, radius: 0.5}
  - {shape: semicircle, radius: 0.75}
  - {shape: square, side: 1.0}
  - {shape: cross, arm_length: 0.75, width: 0.5}
physics:
  secretion_law: concave-only
  depletion_rate: [0.04, 0.06, 0.08, 0.1, 0.12, 0.14, 0.16, 0.18, 0.2]
  diffusivity: {start: 1e-6, stop: 1e-2, count: 9, spacing: log}
# safety 0.4, not the default 0.8: at 0.8 the concave-only law's flicker on the square's
# sides grows into a zigzag of rho (outcome `oscillating`) at D >= 1e-3 (the stability
# map, `make stability`); at 0.4 every run of the error map completes.
numerics: {scheme: kt, integrator: imex-ssp2, cells: 256, safety: 0.4}
# The data days must be output times: the fit interpolates linearly between outputs.
time: {end: 21, output_times: [4, 7, 10, 14, 17, 21]}
# The paper's objective. Free: the grid's A and D over its extent (D on a log scale).
# Under the concave-only law eps moves with the step on straight sides, so the estimate
# refines the grid's minimiser less than under the constant law (docs/fitting.md).
fit:
  objective: epsilon
