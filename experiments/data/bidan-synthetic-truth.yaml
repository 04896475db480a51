# The "measurements" of experiments/data/bidan-synthetic-*.csv: the four bioscaffold pores
# of bioscaffold-pores.yaml run at a KNOWN (A, D) = (0.1 /day, 1e-4 mm^2/day), the paper's
# best fit, with the numerics of the error map (bioscaffold-error-map.yaml). Not a finer
# solver: under the concave-only law the cornered pores' A_T(21 d) depends on the time
# step as much as on A (square, 512 cells: 0.24 mm^2 with IMEX-SSP2's steps, 0.31 with
# SSP-RK3's, 0.52 at dt = 0.001 day; see README, Numerics), so data from another
# discretisation would test that, not the fit. The noise is added by
# scripts/make_synthetic_data.py (`make synthetic-data`).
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
# safety 0.4, not the default 0.8: at 0.8 the concave-only law's flicker on the square's
# sides grows into a zigzag of rho (outcome `oscillating`) at D >= 1e-3 (the stability
# map, `make stability`); at 0.4 every run of the error map completes.
numerics: {scheme: kt, integrator: imex-ssp2, cells: 256, safety: 0.4}
time: {end: 21, output_times: [4, 7, 10, 14, 17, 21]}
