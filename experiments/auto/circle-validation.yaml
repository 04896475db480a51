# `scheme: auto` version of experiments/circle-validation.yaml (make auto-cost): the same runs at a
# tolerance of 1e-3 mm (1 µm) on the interface position instead of a fixed method and grid.
# Paper fig2 and appendix B: circular pore, R0 = 1 mm, uniform cells. The closed form
# R(t) = R0 sqrt(1 - 2 (v0/R0)(1 - e^{-At})/A) holds for any D; at A = 0 the pore closes
# at t_c = R0/(2 v0) = 31.25 days, so those runs end with outcome pore_closed.
name: auto-circle-validation
geometry: {shape: circle, radius: 1.0}                 # mm
physics:
  diffusivity: [0.0001, 0.0075, 1]                     # mm^2/day
  depletion_rate: [0, 0.1]                             # 1/day
numerics: {scheme: auto, tolerance: 1e-3}
time: {end: 35, output_interval: 2.5}                  # days
