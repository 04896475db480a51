# Paper figCosine / figLength: trench h(x,0) = 2 + 0.5 cos(3x) on [0, 2π), A = 0,
# interfaces every 8.33 days.
name: cosine-D1
geometry: {shape: cosine, mean: 2.0, amplitude: 0.5, wavenumber: 3}   # mm
physics: {diffusivity: 1, depletion_rate: 0}                        # mm^2/day, 1/day
numerics: {scheme: kt, integrator: ssp-rk3, cells: 512}
time: {end: 50, output_interval: 8.33}                                # days
