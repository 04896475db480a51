# Paper figCompareBidan: cross-shaped pore (Bidan et al. 2013). ASSUMPTION: the paper gives
# no size; arms reaching 0.75 mm from the centre, 0.5 mm wide, are this project's default.
name: bioscaffold-cross
geometry: {shape: cross, arm_length: 0.75, width: 0.5}
physics: {diffusivity: 0.0001, depletion_rate: 0.1, secretion_law: concave-only}
numerics: {scheme: kt, integrator: ssp-rk3, cells: 512}
time: {end: 21, output_times: [4, 7, 14, 21]}
