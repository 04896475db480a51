# The reference solution of square.yaml: the same scene at 4096 cells with SSP-RK3 (the
# accuracy manifests' finest grid is 1024). Its own error is estimated by the 2048-cell
# run beside it; scripts/charts.py reports both.
name: reference-square
geometry: {shape: square, perimeter: 9}
physics: {diffusivity: 0.005, depletion_rate: 0}
numerics: {scheme: kt, integrator: ssp-rk3, cells: [2048, 4096]}
time: {end: 13, output_times: [13]}
