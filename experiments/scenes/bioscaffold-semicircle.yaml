# Paper figCompareBidan: semicircular pore. ASSUMPTION: the paper gives no size; radius
# 0.75 mm is this project's default (area comparable to the 0.5 mm circle's x 1.1).
name: bioscaffold-semicircle
geometry: {shape: semicircle, radius: 0.75}
physics: {diffusivity: 0.0001, depletion_rate: 0.1, secretion_law: concave-only}
numerics: {scheme: kt, integrator: ssp-rk3, cells: 512}
time: {end: 21, output_times: [4, 7, 14, 21]}
