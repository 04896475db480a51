# `scheme: auto` on the cosine scene of accuracy-cosine.yaml, at four tolerances (mm), for the
# work-precision charts (make charts): where auto lands against the fixed methods, and
# whether the true error of what it returns is within each tolerance.
name: accuracy-auto-cosine
geometry: {shape: cosine, mean: 2.0, amplitude: 0.5, wavenumber: 3}
physics: {diffusivity: 0.0075, depletion_rate: 0}
numerics: {scheme: auto, tolerance: [1e-2, 3e-3, 1e-3, 3e-4]}
time: {end: 25, output_times: [25]}
