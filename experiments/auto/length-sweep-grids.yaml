# What the length sweep needs at six of its D (its own values, to the bit): the largest
# interface error of what `auto` solves (Hamilton–Jacobi front, IMEX-SSP2 + MC, one
# mirror half of a sixth, its safety 0.8) on each grid of its ladder, against
# length-sweep-truth.yaml; daily outputs. `make length-grids` runs both and
# scripts/length_grids.py tables them (docs/validation.md, "What the 3× target needs").
name: length-sweep-grids
geometry: {shape: cosine, mean: 2.0, amplitude: 0.5, wavenumber: 3}
physics:
  diffusivity: [1e-5, 3.98107170553497e-5, 6.309573444801928e-05, 9.999999999999991e-05, 0.00025118864315095774, 0.0999999999999999]
  depletion_rate: 0
numerics: {scheme: kt, integrator: imex-ssp2, reconstruction: mc, front: hamilton-jacobi, symmetry: true, cells: [264, 528, 1056, 2112, 4224]}
time: {end: 100, output_interval: 1}
