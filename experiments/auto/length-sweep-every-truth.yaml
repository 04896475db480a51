# References for length-sweep-every-grid.yaml: the same front on 8448 cells at half the
# step limit, at each of the sweep's 31 D (its own error is checked against
# length-sweep-truth.yaml's 16896 cells at the six D they share). Daily outputs.
name: length-sweep-every-truth
geometry: {shape: cosine, mean: 2.0, amplitude: 0.5, wavenumber: 3}
physics:
  diffusivity: {start: 1e-5, stop: 10, count: 31, spacing: log}
  depletion_rate: 0
numerics: {scheme: kt, integrator: imex-ssp2, reconstruction: mc, front: hamilton-jacobi, symmetry: true, safety: 0.4, cells: 8448}
time: {end: 100, output_interval: 1}
