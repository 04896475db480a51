# The reference solution of cosine.yaml: the same scene at 12288 cells (12× the
# accuracy manifests' finest grid), with the most accurate method of the charts
# (IMEX-SSP2 + MC on the Hamilton–Jacobi front, second order also at kinks)
# on one period of the cosine (symmetry). Its own error is estimated by
# the 6144-cell run beside it; scripts/charts.py reports both.
name: reference-cosine
geometry: {shape: cosine, mean: 2.0, amplitude: 0.5, wavenumber: 3}
physics: {diffusivity: 0.0075, depletion_rate: 0}
numerics: {scheme: kt, integrator: imex-ssp2, reconstruction: mc, front: hamilton-jacobi, symmetry: true, cells: [6144, 12288]}
time: {end: 25, output_times: [25]}
