# `scheme: auto` version of experiments/cosine-trench.yaml (make auto-cost): the same runs at a
# tolerance of 1e-3 mm (1 µm) on the interface position instead of a fixed method and grid.
# Paper figCosine and figLength: trench h(x,0) = 2 + 0.5 cos(3x) on [0, 2π), A = 0,
# the paper's four diffusivities, interfaces every 8.33 days.
name: auto-cosine-trench
geometry: {shape: cosine, mean: 2.0, amplitude: 0.5, wavenumber: 3}   # mm
physics:
  diffusivity: [0.0001, 0.0075, 0.015, 1]                             # mm^2/day
  depletion_rate: 0
numerics: {scheme: auto, tolerance: 1e-3}
time: {end: 50, output_interval: 8.33}                                # days
