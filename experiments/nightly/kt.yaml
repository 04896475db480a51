# Nightly conservation check, finite volumes: short versions of every scene of the
# paper. `make nightly` runs this and then `tissuegrowth check` with the bound below.
# check-bound: 1e-10
name: nightly-kt
geometry:
  - {shape: circle, radius: 1.0}
  - {shape: cosine, mean: 2.0, amplitude: 0.5, wavenumber: 3}
  - {shape: triangle, perimeter: 9}
  - {shape: square, perimeter: 9}
  - {shape: hexagon, perimeter: 9}
physics:
  diffusivity: [0.0001, 0.0075, 1]
  depletion_rate: [0, 0.1]
numerics: {scheme: kt, integrator: ssp-rk3, cells: 128}
time: {end: 10, output_interval: 2.5}
