# Work-precision, scene 1 (make charts): the circular pore of fig2 against its closed
# form R(t) = R0 sqrt(1 - 2 (v0/R0)(1 - e^{-At})/A), every method over a grid ladder.
name: accuracy-circle
geometry: {shape: circle, radius: 1.0}
physics: {diffusivity: 0.01, depletion_rate: 0.1}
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
time: {end: 20, output_times: [20]}
