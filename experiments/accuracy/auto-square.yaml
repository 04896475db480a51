# `scheme: auto` on the square scene of accuracy-square.yaml, at four tolerances (mm), for the
# work-precision charts (make charts): where auto lands against the fixed methods, and
# whether the true error of what it returns is within each tolerance.
name: accuracy-auto-square
geometry: {shape: square, perimeter: 9}
physics: {diffusivity: 0.005, depletion_rate: 0}
numerics: {scheme: auto, tolerance: [1e-2, 3e-3, 1e-3, 3e-4]}
time: {end: 13, output_times: [13]}
