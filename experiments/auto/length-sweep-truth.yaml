# References for length-sweep-grids.yaml: the same front 4x and 2x finer than its finest
# grid at an eighth of the step limit (16896 cells, and 8448 for the reference's own
# error). Daily outputs. `make length-grids` runs it.
name: length-sweep-truth
geometry: {shape: cosine, mean: 2.0, amplitude: 0.5, wavenumber: 3}
physics:
  diffusivity: [1e-5, 3.98107170553497e-5, 6.309573444801928e-05, 9.999999999999991e-05, 0.00025118864315095774, 0.0999999999999999]
  depletion_rate: 0
numerics: {scheme: kt, integrator: imex-ssp2, reconstruction: mc, front: hamilton-jacobi, symmetry: true, safety: 0.1, cells: [8448, 16896]}
time: {end: 100, output_interval: 1}
