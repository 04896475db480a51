# Paper figCosine and figLength: trench h(x,0) = 2 + 0.5 cos(3x) on [0, 2π), A = 0,
# the paper's four diffusivities, interfaces every 8.33 days.
name: cosine-trench
geometry: {shape: cosine, mean: 2.0, amplitude: 0.5, wavenumber: 3}   # mm
physics:
  diffusivity: [0.0001, 0.0075, 0.015, 1]                             # mm^2/day
  depletion_rate: 0
numerics: {scheme: kt, integrator: ssp-rk3, cells: 512}
time: {end: 50, output_interval: 8.33}                                # days
