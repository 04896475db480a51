# Paper figCompareBidan: square pore (Bidan et al. 2013). ASSUMPTION: the paper gives no
# size; side 1 mm is this project's default.
name: bioscaffold-square
geometry: {shape: square, side: 1.0}
physics: {diffusivity: 0.0001, depletion_rate: 0.1, secretion_law: concave-only}
numerics: {scheme: kt, integrator: ssp-rk3, cells: 512}
time: {end: 21, output_times: [4, 7, 14, 21]}
