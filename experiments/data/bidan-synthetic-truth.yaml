# The "measurements" of experiments/data/bidan-synthetic-*.csv: the four bioscaffold pores
# of bioscaffold-pores.yaml run at a KNOWN (A, D) = (0.1 /day, 1e-4 mm^2/day), the paper's
# best fit, by a finer solver than the error map uses (512 cells, SSP-RK3 against 256
# cells, IMEX-SSP2) so that the fit is not handed its own discretisation. The noise is
# added by scripts/make_synthetic_data.py (`make synthetic-data`).
name: bidan-synthetic-truth
geometry:
  - {shape: circle, radius: 0.5}
  - {shape: semicircle, radius: 0.75}
  - {shape: square, side: 1.0}
  - {shape: cross, arm_length: 0.75, width: 0.5}
physics:
  secretion_law: concave-only
  depletion_rate: 0.1
  diffusivity: 0.0001
numerics: {scheme: kt, integrator: imex-ssp2, cells: 256}
time: {end: 21, output_times: [4, 7, 10, 14, 17, 21]}
