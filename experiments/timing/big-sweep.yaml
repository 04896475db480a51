# Issue 17's large sweep: 5000 runs (100 diffusivities x 50 depletion rates), a cosine
# trench on 64 cells to 10 days with 21 outputs; about 376 MB of data. Timed by
# scripts/time_big_sweep.sh (docs/performance.md, "Large sweeps").
name: big
geometry: {shape: cosine, mean: 2, amplitude: 0.5, wavenumber: 3}
physics:
  diffusivity: {start: 1e-4, stop: 1e-2, count: 100, spacing: log}
  depletion_rate: {start: 0, stop: 0.2, count: 50}
numerics: {scheme: kt, integrator: ssp-rk3, cells: 64}
time: {end: 10, output_interval: 0.5}
