"""Paper figVariousShapes: triangular, square and hexagonal pores of perimeter 9 mm at
D = 1e-4, 0.005, 1, interfaces every 2.6 days to day 26 coloured by cell density.
Reads results/polygon-pores.h5 (make sweep)."""
import matplotlib.pyplot as plt
import numpy as np
from matplotlib.colors import LogNorm

from tgplot import coloured_interfaces, run, save, summary

SHAPES = ["triangle", "square", "hexagon"]


def main():
    table = summary("polygon-pores")
    runs = {(str(sh), float(d)): run("polygon-pores", rid) for rid, sh, d in zip(table.run.values, table["shape"].values, table.diffusivity.values)}
    diffusivities = sorted({d for _, d in runs})
    rho_all = np.concatenate([ds.rho.values.ravel() for ds in runs.values()])
    norm = LogNorm(vmin=rho_all.min(), vmax=rho_all.max())
    fig, axes = plt.subplots(len(SHAPES), len(diffusivities), figsize=(3.0 * len(diffusivities), 3.0 * len(SHAPES)), constrained_layout=True)
    for i, shape in enumerate(SHAPES):
        for j, d in enumerate(diffusivities):
            ax = axes[i, j]
            ds = runs[(shape, d)]
            lc = coloured_interfaces(ax, ds, norm, closed=True, lw=0.9)
            ax.set_aspect("equal")
            ax.set_xlim(-1.8, 1.8)
            ax.set_ylim(-1.8, 1.8)
            outcome = ds.attrs["outcome"]
            note = "" if outcome == "completed" else f"\n{outcome} at {ds.attrs['outcome_time']:.1f} d"
            ax.set_title(f"{shape}, D = {d:g} mm²/day{note}", fontsize=9)
            if i == len(SHAPES) - 1:
                ax.set_xlabel("x (mm)")
            if j == 0:
                ax.set_ylabel("y (mm)")
    fig.colorbar(lc, ax=axes, label="cell density ρ (mm/day)", shrink=0.6)
    fig.suptitle("Pores of perimeter 9 mm: interfaces every 2.6 days to day 26")
    save(fig, "fig_polygons")


if __name__ == "__main__":
    main()
