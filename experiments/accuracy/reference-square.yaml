# The reference solution of square.yaml: the same scene at 16384 cells (16× the
# accuracy manifests' finest grid), with the most accurate method of the charts
# (IMEX-SSP2 + MC on the Hamilton–Jacobi front, second order also at kinks)
# on one quarter of the square (symmetry). Its own error is estimated by
# the 8192-cell run beside it; scripts/charts.py reports both.
name: reference-square
geometry: {shape: square, perimeter: 9}
physics: {diffusivity: 0.005, depletion_rate: 0}
numerics: {scheme: kt, integrator: imex-ssp2, reconstruction: mc, front: hamilton-jacobi, symmetry: true, cells: [8192, 16384]}
time: {end: 13, output_times: [13]}
