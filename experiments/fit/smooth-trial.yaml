# The real-data fit of scaffold-pores.yaml under the smooth concave-only law: the same
# pores, data, grid and free parameters (v0, A, D), with `secretion_law: concave-smooth`
# (kappa0 = 2 /mm and the sensing length 0.1 mm held fixed) and the exact starting cells
# the sensed law needs. A trial, not a make target; its result is in docs/fitting.md:
#   tissuegrowth fit experiments/fit/smooth-trial.yaml \
#     --data experiments/data/scaffold-pores/areas.csv \
#     --interface experiments/data/scaffold-pores/interface.csv -o results/smooth-trial.h5
name: scaffold-pores-fit-smooth
geometry:
  - {shape: outline, label: CRS500DAY14IMAGE10PORE1, file: ../data/scaffold-pores/PORE_CRS500DAY14IMAGE10PORE1.dat, scale: 0.001}
  - {shape: outline, label: CRS500DAY14IMAGE10PORE2, file: ../data/scaffold-pores/PORE_CRS500DAY14IMAGE10PORE2.dat, scale: 0.001}
  - {shape: outline, label: CRS500DAY14IMAGE10PORE3, file: ../data/scaffold-pores/PORE_CRS500DAY14IMAGE10PORE3.dat, scale: 0.001}
  - {shape: outline, label: CRS500DAY14IMAGE10PORE4, file: ../data/scaffold-pores/PORE_CRS500DAY14IMAGE10PORE4.dat, scale: 0.001}
  - {shape: outline, label: CRS500DAY14IMAGE10PORE5, file: ../data/scaffold-pores/PORE_CRS500DAY14IMAGE10PORE5.dat, scale: 0.001}
  - {shape: outline, label: CRS500DAY14IMAGE10PORE6, file: ../data/scaffold-pores/PORE_CRS500DAY14IMAGE10PORE6.dat, scale: 0.001}
  - {shape: outline, label: CRS500DAY14IMAGE10PORE7, file: ../data/scaffold-pores/PORE_CRS500DAY14IMAGE10PORE7.dat, scale: 0.001}
  - {shape: outline, label: CRS500DAY14IMAGE11PORE1, file: ../data/scaffold-pores/PORE_CRS500DAY14IMAGE11PORE1.dat, scale: 0.001}
  - {shape: outline, label: CRS500DAY14IMAGE12PORE1, file: ../data/scaffold-pores/PORE_CRS500DAY14IMAGE12PORE1.dat, scale: 0.001}
  - {shape: outline, label: CRS500DAY14IMAGE12PORE2, file: ../data/scaffold-pores/PORE_CRS500DAY14IMAGE12PORE2.dat, scale: 0.001}
  - {shape: outline, label: CRS500DAY14IMAGE12PORE3, file: ../data/scaffold-pores/PORE_CRS500DAY14IMAGE12PORE3.dat, scale: 0.001}
  - {shape: outline, label: CRS500DAY14IMAGE12PORE4, file: ../data/scaffold-pores/PORE_CRS500DAY14IMAGE12PORE4.dat, scale: 0.001}
  - {shape: outline, label: CRS500DAY14IMAGE12PORE5, file: ../data/scaffold-pores/PORE_CRS500DAY14IMAGE12PORE5.dat, scale: 0.001}
  - {shape: outline, label: CRS500DAY14IMAGE8PORE1, file: ../data/scaffold-pores/PORE_CRS500DAY14IMAGE8PORE1.dat, scale: 0.001}
  - {shape: outline, label: CRS500DAY14IMAGE9PORE1, file: ../data/scaffold-pores/PORE_CRS500DAY14IMAGE9PORE1.dat, scale: 0.001}
  - {shape: outline, label: CRS500DAY7IMAGE2PORE1, file: ../data/scaffold-pores/PORE_CRS500DAY7IMAGE2PORE1.dat, scale: 0.001}
  - {shape: outline, label: CRS500DAY7IMAGE3PORE1, file: ../data/scaffold-pores/PORE_CRS500DAY7IMAGE3PORE1.dat, scale: 0.001}
  - {shape: outline, label: CRS500DAY7IMAGE3PORE10, file: ../data/scaffold-pores/PORE_CRS500DAY7IMAGE3PORE10.dat, scale: 0.001}
  - {shape: outline, label: CRS500DAY7IMAGE3PORE11, file: ../data/scaffold-pores/PORE_CRS500DAY7IMAGE3PORE11.dat, scale: 0.001}
  - {shape: outline, label: CRS500DAY7IMAGE3PORE12, file: ../data/scaffold-pores/PORE_CRS500DAY7IMAGE3PORE12.dat, scale: 0.001}
  - {shape: outline, label: CRS500DAY7IMAGE3PORE2, file: ../data/scaffold-pores/PORE_CRS500DAY7IMAGE3PORE2.dat, scale: 0.001}
  - {shape: outline, label: CRS500DAY7IMAGE3PORE3, file: ../data/scaffold-pores/PORE_CRS500DAY7IMAGE3PORE3.dat, scale: 0.001}
  - {shape: outline, label: CRS500DAY7IMAGE3PORE4, file: ../data/scaffold-pores/PORE_CRS500DAY7IMAGE3PORE4.dat, scale: 0.001}
  - {shape: outline, label: CRS500DAY7IMAGE3PORE5, file: ../data/scaffold-pores/PORE_CRS500DAY7IMAGE3PORE5.dat, scale: 0.001}
  - {shape: outline, label: CRS500DAY7IMAGE3PORE6, file: ../data/scaffold-pores/PORE_CRS500DAY7IMAGE3PORE6.dat, scale: 0.001}
  - {shape: outline, label: CRS500DAY7IMAGE3PORE7, file: ../data/scaffold-pores/PORE_CRS500DAY7IMAGE3PORE7.dat, scale: 0.001}
  - {shape: outline, label: CRS500DAY7IMAGE3PORE8, file: ../data/scaffold-pores/PORE_CRS500DAY7IMAGE3PORE8.dat, scale: 0.001}
  - {shape: outline, label: CRS500DAY7IMAGE3PORE9, file: ../data/scaffold-pores/PORE_CRS500DAY7IMAGE3PORE9.dat, scale: 0.001}
  - {shape: outline, label: CRS500DAY7IMAGE4PORE1, file: ../data/scaffold-pores/PORE_CRS500DAY7IMAGE4PORE1.dat, scale: 0.001}
  - {shape: outline, label: CRS500DAY7IMAGE4PORE10, file: ../data/scaffold-pores/PORE_CRS500DAY7IMAGE4PORE10.dat, scale: 0.001}
  - {shape: outline, label: CRS500DAY7IMAGE4PORE11, file: ../data/scaffold-pores/PORE_CRS500DAY7IMAGE4PORE11.dat, scale: 0.001}
  - {shape: outline, label: CRS500DAY7IMAGE4PORE12, file: ../data/scaffold-pores/PORE_CRS500DAY7IMAGE4PORE12.dat, scale: 0.001}
  - {shape: outline, label: CRS500DAY7IMAGE4PORE2, file: ../data/scaffold-pores/PORE_CRS500DAY7IMAGE4PORE2.dat, scale: 0.001}
  - {shape: outline, label: CRS500DAY7IMAGE4PORE3, file: ../data/scaffold-pores/PORE_CRS500DAY7IMAGE4PORE3.dat, scale: 0.001}
  - {shape: outline, label: CRS500DAY7IMAGE4PORE4, file: ../data/scaffold-pores/PORE_CRS500DAY7IMAGE4PORE4.dat, scale: 0.001}
  - {shape: outline, label: CRS500DAY7IMAGE4PORE5, file: ../data/scaffold-pores/PORE_CRS500DAY7IMAGE4PORE5.dat, scale: 0.001}
  - {shape: outline, label: CRS500DAY7IMAGE4PORE6, file: ../data/scaffold-pores/PORE_CRS500DAY7IMAGE4PORE6.dat, scale: 0.001}
  - {shape: outline, label: CRS500DAY7IMAGE4PORE7, file: ../data/scaffold-pores/PORE_CRS500DAY7IMAGE4PORE7.dat, scale: 0.001}
  - {shape: outline, label: CRS500DAY7IMAGE4PORE8, file: ../data/scaffold-pores/PORE_CRS500DAY7IMAGE4PORE8.dat, scale: 0.001}
  - {shape: outline, label: CRS500DAY7IMAGE4PORE9, file: ../data/scaffold-pores/PORE_CRS500DAY7IMAGE4PORE9.dat, scale: 0.001}
  - {shape: outline, label: CRS500DAY7IMAGE5PORE1, file: ../data/scaffold-pores/PORE_CRS500DAY7IMAGE5PORE1.dat, scale: 0.001}
physics:
  rho0: 0.004
  secretion_law: concave-smooth
  kappa0: 2
  sensing_length: 0.1
  depletion_rate: [0, 0.025, 0.05, 0.075, 0.1, 0.15, 0.2]
  diffusivity: {start: 1e-5, stop: 1e-2, count: 7, spacing: log}
numerics: {scheme: kt, front: hamilton-jacobi, integrator: imex-ssp2, starting_cells: exact, cells: 256}
# The data days must be output times: the fit interpolates linearly between outputs.
time: {end: 14, output_times: [7, 14]}
fit:
  objective: likelihood
  free:
    v0: {lower: 0.0005, upper: 0.05, scale: log}
    depletion_rate: {lower: 0, upper: 0.5}
    diffusivity: {lower: 1e-6, upper: 1e-1, scale: log}
  profile: {points: 15}
  hold_out: {day: 14}
  # The residuals corrected, at the estimate, to runs of 4x the cells (1024): D is read
  # from the corners at the um level, where 256 cells' own error counts (docs/fitting.md,
  # "Discretisation").
  refine: 4
