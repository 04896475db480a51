# Nightly conservation check: the bioscaffold pores with the concave-only law.
# check-bound: 1e-10
name: nightly-kt-bioscaffolds
geometry:
  - {shape: circle, radius: 0.5}
  - {shape: semicircle, radius: 0.75}
  - {shape: square, side: 1.0}
  - {shape: cross, arm_length: 0.75, width: 0.5}
physics: {secretion_law: concave-only, diffusivity: [0.0001, 0.01], depletion_rate: 0.1}
numerics: {scheme: kt, integrator: [euler, ssp-rk2, ssp-rk3], cells: 128}
time: {end: 21, output_times: [4, 7, 14, 21]}
