# `scheme: auto` version of experiments/bioscaffold-pores.yaml (make auto-cost), tolerance 1e-3 mm.
# Under the concave-only law the square, cross and semicircle flicker on their straight
# sides, where the result follows the time step: auto returns its first solve there with
# auto_met = 0 and says why; auto-cost reports them apart from the total.
# Paper figCompareBidan / figCompareBidan2: the four bioscaffold pores of Bidan et al.
# with the concave-only secretion law, interfaces at days 4, 7, 14, 21.
# Sizes: the circle's R0 of about 0.5 mm is the paper's. ASSUMPTIONS (the paper gives no
# sizes): semicircle radius 0.75 mm, square side 1 mm, cross arms reaching 0.75 mm from
# the centre and 0.5 mm wide.
name: auto-bioscaffold-pores
geometry:
  - {shape: circle, radius: 0.5}
  - {shape: semicircle, radius: 0.75}
  - {shape: square, side: 1.0}
  - {shape: cross, arm_length: 0.75, width: 0.5}
physics:
  secretion_law: concave-only
  diffusivity: 0.0001
# The numerics of bioscaffold-error-map.yaml, so that the figures and the fit agree.
# IMEX-SSP2 steps at the hyperbolic limit whatever D is: under the concave-only law the
# result depends on the step (concave-only-timestep.yaml measures how much), and an
# explicit scheme's step would change with D and mix that into the D-dependence.
# safety 0.4, not the default 0.8: at 0.8 the concave-only law's flicker on the square's
# sides grows into a zigzag of rho (outcome `oscillating`) at D >= 1e-3 (the stability
# map, `make stability`); at 0.4 every run of the error map completes.
numerics: {scheme: auto, tolerance: 1e-3}
time: {end: 21, output_times: [4, 7, 14, 21]}
# The (A, D) combinations the paper compares; A = 0.1/day, D = 1e-4 mm^2/day is its best.
cases:
  - {physics.depletion_rate: 0.1, physics.diffusivity: 0.0001}
  - {physics.depletion_rate: 0.1, physics.diffusivity: 0.01}
  - {physics.depletion_rate: 0.05, physics.diffusivity: 0.0001}
  - {physics.depletion_rate: 0.0, physics.diffusivity: 0.0001}
