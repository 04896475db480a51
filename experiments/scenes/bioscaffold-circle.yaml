# Paper figCompareBidan: circular bioscaffold pore (R0 about 0.5 mm, Bidan et al. 2012),
# concave-only secretion, the paper's best fit A = 0.1/day, D = 1e-4 mm^2/day.
name: bioscaffold-circle
geometry: {shape: circle, radius: 0.5}
physics: {diffusivity: 0.0001, depletion_rate: 0.1, secretion_law: concave-only}
numerics: {scheme: kt, integrator: ssp-rk3, cells: 512}
time: {end: 21, output_times: [4, 7, 14, 21]}
