# Reference solves for checking `scheme: auto`'s estimate on the length sweep at D = 0.1
# and 1, where auto accepts 1056 cells: 4224 cells (4x; one mirror half of 352 cells per
# sixth of the trench) on the Hamilton–Jacobi front as auto, and 2112 for the reference's
# own error estimate. Compared at four times only, to keep the file small. `make
# auto-cost` runs it; scripts/auto_cost.py compares (largest over the cells).
name: reference-length-sweep
geometry: {shape: cosine, mean: 2.0, amplitude: 0.5, wavenumber: 3}
physics:
  diffusivity: [0.1, 1]
  depletion_rate: 0
numerics: {scheme: kt, integrator: imex-ssp2, reconstruction: mc, front: hamilton-jacobi, symmetry: true, cells: [2112, 4224]}
time: {end: 100, output_times: [25, 50, 75, 100]}
