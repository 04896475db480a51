# Work-precision, scene 3 (make charts): the square pore of figVariousShapes (perimeter
# 9 mm) at D = 0.005 against reference-square.yaml (16384 cells, IMEX-SSP2 + MC, Hamilton–Jacobi front), every method.
name: accuracy-square
geometry: {shape: square, perimeter: 9}
physics: {diffusivity: 0.005, depletion_rate: 0}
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
time: {end: 13, output_times: [13]}
