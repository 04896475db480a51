# Stability map (make stability): the concave-only law on a pore with straight sides
# (the bioscaffold square) and on a curved one (the circle), over D, grid and step.
# Flat sides have kappa = 0; as their neighbours move in, the law can switch on and off
# from cell to cell. Runs record `secretion_flicker_max` (the largest fraction of cells
# whose state differs from both neighbours') and the time it first passed 1 %.
name: stability-flicker
geometry:
  - {shape: square, side: 1.0}
  - {shape: circle, radius: 0.5}
physics:
  secretion_law: concave-only
  depletion_rate: 0.1
  diffusivity: [0.0001, 0.01]
numerics:
  scheme: kt
  integrator: [ssp-rk3, imex-ssp2]
  cells: [64, 256, 512]
  safety: [0.1, 0.4, 0.8]
time: {end: 21, output_times: [7, 14, 21]}
