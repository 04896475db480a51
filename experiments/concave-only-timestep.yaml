# How much the concave-only secretion law's results depend on the time step (README,
# Numerics; reported by `make report`). On a pore with straight sides the sides have
# kappa = 0 and do not secrete, until a neighbouring cell moves in: then the next cell
# turns concave. The active region so spreads by about one cell per step, a speed set
# by ds/dt rather than by the model, and A_T follows. Forced steps from 0.1 to 0.001 day
# at three grids; the adaptive IMEX-SSP2 step of bioscaffold-pores.yaml is ~0.2-0.4 day.
name: concave-only-timestep
geometry:
  - {shape: square, side: 1.0}
  - {shape: cross, arm_length: 0.75, width: 0.5}
physics:
  secretion_law: concave-only
  depletion_rate: 0.1
  diffusivity: 0.0001
numerics: {scheme: kt, integrator: imex-ssp2, cells: [128, 256, 512], dt: [0.1, 0.03, 0.01, 0.003, 0.001]}
time: {end: 21, output_times: [7, 14, 21]}
