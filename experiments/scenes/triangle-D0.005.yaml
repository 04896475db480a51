# Paper figVariousShapes: triangle pore of perimeter 9 mm, A = 0, interfaces every 2.6 days.
name: triangle-D0.005
geometry: {shape: triangle, perimeter: 9}          # mm
physics: {diffusivity: 0.005, depletion_rate: 0}
numerics: {scheme: kt, integrator: ssp-rk3, cells: 512}
time: {end: 26, output_interval: 2.6}            # days
