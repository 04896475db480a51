# Reference solves for checking `scheme: auto` where it accepts a grid on the
# asymptotic-range rule (estimate within the tolerance, observed order steady): the length
# sweep at D = 0.1 and 1, whose ladders converge at order 1.00 and stop at 8448 cells.
# 33792 cells (4x; one mirror half of 2816 cells per sixth of the trench), and 16896
# for the reference's own error estimate. Compared at four times only, to keep the file
# small. `make auto-cost` runs it; scripts/auto_cost.py compares.
name: reference-length-sweep
geometry: {shape: cosine, mean: 2.0, amplitude: 0.5, wavenumber: 3}
physics:
  diffusivity: [0.1, 1]
  depletion_rate: 0
numerics: {scheme: kt, integrator: imex-ssp2, reconstruction: mc, symmetry: true, cells: [16896, 33792]}
time: {end: 100, output_times: [25, 50, 75, 100]}
