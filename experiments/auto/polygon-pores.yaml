# `scheme: auto` version of experiments/polygon-pores.yaml (make auto-cost): the same runs at a
# tolerance of 1e-3 mm (1 µm) on the interface position instead of a fixed method and grid.
# Paper figVariousShapes: triangular, square and hexagonal pores of perimeter 9 mm at
# low, intermediate and high diffusivity, A = 0, interfaces every 2.6 days to day 26.
# The triangle closes near day 26 at D = 0.005 and 1 (outcome pore_closed).
name: auto-polygon-pores
geometry:
  - {shape: triangle, perimeter: 9}
  - {shape: square, perimeter: 9}
  - {shape: hexagon, perimeter: 9}
physics:
  diffusivity: [0.0001, 0.005, 1]
  depletion_rate: 0
numerics: {scheme: auto, tolerance: 1e-3}
time: {end: 26, output_interval: 2.6}
