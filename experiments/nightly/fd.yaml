# Nightly drift check, finite differences: FD does not conserve cells, so the bound is
# its measured error on these scenes (at most 3.0 % when this was written) with margin;
# a drift past it means the scheme changed.
# check-bound: 0.05
name: nightly-fd
geometry:
  - {shape: circle, radius: 1.0}
  - {shape: cosine, mean: 2.0, amplitude: 0.5, wavenumber: 3}
  - {shape: square, perimeter: 9}
  - {shape: hexagon, perimeter: 9}
physics:
  diffusivity: [0.0075, 0.1]
  depletion_rate: 0.1
numerics: {scheme: fd, cells: 256, cell_error_limit: 0.05}
time: {end: 10, output_interval: 2.5}
