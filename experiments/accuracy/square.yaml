# Work-precision, scene 3 (make charts): the square pore of figVariousShapes (perimeter
# 9 mm) at D = 0.005 against reference-square.yaml (4096 cells, SSP-RK3), every method.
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
time: {end: 13, output_times: [13]}
