# Stability map (make stability): where each method fails on the cosine trench of
# figCosine, over D, the step as a multiple of the method's stability limit (`safety`;
# above 1 only to find the failures) and the grid. Every run ends with its outcome:
# completed, oscillating, negative_density, unstable, non_finite or cells_not_conserved.
name: stability-trench
geometry: {shape: cosine, mean: 2.0, amplitude: 0.5, wavenumber: 3}
physics:
  diffusivity: [0.0001, 0.001, 0.01, 0.1, 1.0]
  depletion_rate: 0
numerics:
  cells: [32, 128, 512]
  safety: [0.5, 0.8, 1.0, 1.25, 1.5, 2.0, 4.0]
cases:
  - {numerics.scheme: fd}
  - {numerics.scheme: kt, numerics.integrator: euler}
  - {numerics.scheme: kt, numerics.integrator: ssp-rk2}
  - {numerics.scheme: kt, numerics.integrator: ssp-rk3}
  - {numerics.scheme: kt, numerics.integrator: imex-ssp2}
  - {numerics.scheme: kt, numerics.integrator: imex-ssp2, numerics.reconstruction: mc}
  # The Hamilton–Jacobi front (numerics/kt_hj.rs).
  - {numerics.scheme: kt, numerics.integrator: ssp-rk3, numerics.front: hamilton-jacobi}
  - {numerics.scheme: kt, numerics.integrator: imex-ssp2, numerics.reconstruction: mc, numerics.front: hamilton-jacobi}
time: {end: 20, output_times: [5, 10, 15, 20]}
