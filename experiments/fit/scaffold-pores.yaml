# The real-data fit (issue 16): the model fitted to the 41 traced square scaffold pores of
# experiments/data/scaffold-pores/ (VandenHeuvel et al. 2023, MIT licence: README and
# LICENSE there). Each pore runs from its traced outline as the fibres bound it (PORE_
# files, day 0); the data (areas.csv, interface.csv, made from the VOID_ files by
# scripts/scaffold_data.py) are the void still open on the pore's imaging day: day 7 for
# 26 pores, day 14 for 15 others (each pore was imaged once). Fitted on day 7; day 14 is
# held out and predicted. `make fit-real` runs it:
#   tissuegrowth fit experiments/fit/scaffold-pores.yaml \
#     --data experiments/data/scaffold-pores/areas.csv \
#     --interface experiments/data/scaffold-pores/interface.csv
# The constant law: the paper's concave-only law gives step-dependent answers on straight
# sides (docs/numerics.md). The Hamilton-Jacobi front: the pores are quadrilaterals, all
# corners. rho0 = 0.004 mm/day (kf0 = 1) starts the grid near the data: the day-7 tissue
# areas (0.01-0.09 mm^2) over a perimeter of about 2.1 mm are about 0.0035 mm of growth
# per day; v0 = kf0 rho0 is then fitted.
name: scaffold-pores-fit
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
  depletion_rate: [0, 0.025, 0.05, 0.075, 0.1, 0.15, 0.2]
  diffusivity: {start: 1e-5, stop: 1e-2, count: 7, spacing: log}
numerics: {scheme: kt, front: hamilton-jacobi, integrator: imex-ssp2, cells: 256}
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
