# `scheme: auto` on the circle scene of accuracy-circle.yaml, at four tolerances (mm), for the
# work-precision charts (make charts): where auto lands against the fixed methods, and
# whether the true error of what it returns is within each tolerance.
name: accuracy-auto-circle
geometry: {shape: circle, radius: 1.0}
physics: {diffusivity: 0.01, depletion_rate: 0.1}
numerics: {scheme: auto, tolerance: [1e-2, 3e-3, 1e-3, 3e-4]}
time: {end: 20, output_times: [20]}
