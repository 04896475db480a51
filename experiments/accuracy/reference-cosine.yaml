# The reference solution of cosine.yaml: the same scene at 4096 cells with SSP-RK3 (the
# accuracy manifests' finest grid is 1024). Its own error is estimated by the 2048-cell
# run beside it; scripts/charts.py reports both.
name: reference-cosine
geometry: {shape: cosine, mean: 2.0, amplitude: 0.5, wavenumber: 3}
physics: {diffusivity: 0.0075, depletion_rate: 0}
numerics: {scheme: kt, integrator: ssp-rk3, cells: [2048, 4096]}
time: {end: 25, output_times: [25]}
