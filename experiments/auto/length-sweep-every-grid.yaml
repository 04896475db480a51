# What a perfect `auto` would cost on the length sweep (make length-grids, block "budget"):
# what `auto` solves (Hamilton–Jacobi front, IMEX-SSP2 + MC, one mirror half of a sixth,
# its safety 0.8) on every grid of its ladder at each of the sweep's 31 D, against
# length-sweep-every-truth.yaml; each run's wall time is one solve of that grid.
name: length-sweep-every-grid
geometry: {shape: cosine, mean: 2.0, amplitude: 0.5, wavenumber: 3}
physics:
  diffusivity: {start: 1e-5, stop: 10, count: 31, spacing: log}
  depletion_rate: 0
numerics: {scheme: kt, integrator: imex-ssp2, reconstruction: mc, front: hamilton-jacobi, symmetry: true, cells: [132, 264, 528, 1056, 2112, 4224]}
time: {end: 100, output_interval: 1}
