# Paper fig2 / appendix: circular pore R0 = 1 mm, uniform cells, A = 0.
# Closed form R(t) = R0 sqrt(1 - 2 v0 t / R0): the pore closes at t_c = 31.25 days,
# so the run ends with outcome pore_closed just before day 31.25.
name: circle-validation
geometry: {shape: circle, radius: 1.0}           # mm
physics: {diffusivity: 0.0001, depletion_rate: 0, rho0: 0.016, kf0: 1}
numerics: {scheme: kt, integrator: ssp-rk3, cells: 256}
time: {end: 35, output_interval: 2.5}            # days
