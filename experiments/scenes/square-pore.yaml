# One scene (a manifest of one run): square pore of perimeter 9 mm at intermediate
# diffusivity (paper, figVariousShapes). `tissuegrowth run` prints its summary.
name: square-pore
geometry: {shape: square, perimeter: 9}          # mm
physics:
  diffusivity: 0.005                             # mm^2/day
  depletion_rate: 0                              # 1/day
  secretion_law: constant
numerics: {scheme: kt, integrator: ssp-rk3, cells: 512}
time: {end: 26, output_interval: 2.6}            # days
