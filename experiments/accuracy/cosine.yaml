# Work-precision, scene 2 (make charts): the cosine trench of figCosine at D = 0.0075
# against reference-cosine.yaml (12288 cells, IMEX-SSP2 + MC, Hamilton–Jacobi front), every method over a grid ladder.
name: accuracy-cosine
geometry: {shape: cosine, mean: 2.0, amplitude: 0.5, wavenumber: 3}
physics: {diffusivity: 0.0075, depletion_rate: 0}
numerics:
  # fd loses cells beyond the default 1 % limit (outcome cells_not_conserved); here it
  # runs on so that the charts show how far.
  cells: [32, 64, 128, 256, 512, 1024]
  cell_error_limit: 1.0
cases:
  - {numerics.scheme: fd}
  - {numerics.scheme: kt, numerics.integrator: euler}
  - {numerics.scheme: kt, numerics.integrator: ssp-rk2}
  - {numerics.scheme: kt, numerics.integrator: ssp-rk3}
  - {numerics.scheme: kt, numerics.integrator: imex-ssp2}
  - {numerics.scheme: kt, numerics.integrator: imex-ssp2, numerics.reconstruction: mc}
  # The Hamilton–Jacobi front (numerics/kt_hj.rs): no notch at kinks, second order.
  - {numerics.scheme: kt, numerics.integrator: ssp-rk3, numerics.front: hamilton-jacobi}
  - {numerics.scheme: kt, numerics.integrator: imex-ssp2, numerics.reconstruction: mc, numerics.front: hamilton-jacobi}
time: {end: 25, output_times: [25]}
