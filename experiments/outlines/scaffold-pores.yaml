# The 41 real square scaffold pores of experiments/data/scaffold-pores/ (VandenHeuvel et
# al. 2023, MIT licence: README and LICENSE there), traced in micrometres, each run from
# its outline as the fibres bound it (PORE_ files: day 0) to 21 days. The constant law:
# the concave-only law flickers on straight sides (docs/numerics.md). The Hamilton–Jacobi
# front: the pores are quadrilaterals, all corners. Parameters are illustrative, not
# fitted.
#   tissuegrowth run experiments/outlines/scaffold-pores.yaml
name: scaffold-pores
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
physics: {diffusivity: 0.001, depletion_rate: 0.1}
numerics: {scheme: kt, front: hamilton-jacobi, integrator: imex-ssp2, cells: 256}
time: {end: 21, output_interval: 1}
