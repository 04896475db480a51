"""Paper figCompareBidan: the four bioscaffold pores with the concave-only secretion law.
(a) interfaces at days 4, 7, 14, 21 coloured by cell density at the paper's best fit
A = 0.1/day, D = 1e-4 mm²/day; (b) tissue area A_T(t) for every (A, D) case, normalised
by the initial pore area for the circle and the semicircle as in the paper. Prints the
initial tissue production rate of the circular pore, kf0·N(0) (all of it is concave, so
dA_T/dt = kf0 N at t = 0). Reads results/bioscaffold-pores.h5 (make sweep)."""
import matplotlib.pyplot as plt
import numpy as np
from matplotlib.colors import LogNorm

from tgplot import coloured_interfaces, run, save, summary

SHAPES = ["circle", "semicircle", "square", "cross"]
NORMALISED = {"circle": lambda r: np.pi * r**2, "semicircle": lambda r: np.pi * r**2 / 2}


def main():
    table = summary("bioscaffold-pores")
    runs = [run("bioscaffold-pores", rid) for rid in table.run.values]
    best = [ds for ds in runs if ds.attrs["depletion_rate"] == 0.1 and ds.attrs["diffusivity"] == 1e-4]
    norm = LogNorm(*np.percentile(np.concatenate([ds.rho.values.ravel() for ds in best]), [1, 100]))
    fig, axes = plt.subplots(2, 4, figsize=(13, 6.4), constrained_layout=True)
    for j, shape in enumerate(SHAPES):
        ds = next(ds for ds in best if ds.attrs["shape"] == shape)
        ax = axes[0, j]
        lc = coloured_interfaces(ax, ds, norm, closed=True)
        ax.set_aspect("equal")
        ax.set_title(f"{shape}: days 0, 4, 7, 14, 21", fontsize=9)
        ax.set_xlabel("x (mm)")
        ax.set_ylabel("y (mm)") if j == 0 else None
        ax = axes[1, j]
        for ds in (d for d in runs if d.attrs["shape"] == shape):
            scale = NORMALISED[shape](ds.attrs["radius"]) if shape in NORMALISED else 1.0
            label = f"A = {ds.attrs['depletion_rate']:g}, D = {ds.attrs['diffusivity']:g}"
            ax.plot(ds.time, ds.tissue_area / scale, "o-", ms=3, lw=1, label=label)
        ax.set_xlabel("t (day)")
        ax.set_ylabel("A_T / initial pore area" if shape in NORMALISED else "A_T (mm²)")
        ax.legend(fontsize=6)
    fig.colorbar(lc, ax=axes[0, :], label="cell density ρ (mm/day)", shrink=0.8)
    fig.suptitle("Bioscaffold pores, concave-only secretion: interfaces at A = 0.1/day, D = 1e-4 mm²/day (top); tissue area (bottom)")
    save(fig, "fig_bioscaffolds")
    circle = next(ds for ds in runs if ds.attrs["shape"] == "circle")
    rate = circle.attrs["kf0"] * float(circle.N[0])
    print(f"initial tissue production rate in the circular pore (R0 = {circle.attrs['radius']} mm): {rate:.4f} mm^2/day (paper: about 0.051)")


if __name__ == "__main__":
    main()
