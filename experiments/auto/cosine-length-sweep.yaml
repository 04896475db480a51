# `scheme: auto` version of experiments/cosine-length-sweep.yaml (make auto-cost): the same runs at a
# tolerance of 1e-3 mm (1 µm) on the interface position instead of a fixed method and grid.
# Paper figLength: the cosine trench over a fine diffusivity sweep (31 values, log-spaced
# from 1e-5 to 10 mm^2/day), A = 0, for the interface length L(t) and its time integral
# (paper: minimal near D = 0.0075; no oscillation above about D = 0.015).
# IMEX-SSP2 keeps the high-D runs as cheap as the low-D ones (see README, Numerics).
name: auto-cosine-length-sweep
geometry: {shape: cosine, mean: 2.0, amplitude: 0.5, wavenumber: 3}
physics:
  diffusivity: {start: 1e-5, stop: 10, count: 31, spacing: log}
  depletion_rate: 0
numerics: {scheme: auto, tolerance: 1e-3}
time: {end: 100, output_interval: 1}
