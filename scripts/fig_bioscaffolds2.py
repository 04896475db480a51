"""Paper figCompareBidan2: the semicircular (top) and cross-shaped (bottom) pores at
days 7, 14 and 21. Left: the measured interfaces (here the synthetic data the fit is
shipped with, read from the /fit group that keeps them); then the model, coloured by
cell density, at A = 0.1/day with D = 1e-4 mm²/day and D = 0.01 mm²/day. Reads
results/bioscaffold-pores.h5 and results/bioscaffold-error-map.h5 (make sweep)."""
import io

import matplotlib.pyplot as plt
import numpy as np
import pandas as pd
import xarray as xr
from matplotlib.colors import LogNorm

from tgplot import RESULTS, coloured_interfaces, run, save, summary

SHAPES = ["semicircle", "cross"]
DAYS = [7, 14, 21]
CASES = [(0.1, 1e-4), (0.1, 0.01)]
DATA_COLOURS = {7: "red", 14: "orange", 21: "gold"}


def main():
    table = summary("bioscaffold-pores")
    runs = [run("bioscaffold-pores", rid) for rid in table.run.values]
    fit = xr.open_dataset(RESULTS / "bioscaffold-error-map.h5", group="fit", engine="h5netcdf")
    traced = pd.read_csv(io.StringIO(fit.attrs["interface_csv"]), comment="#")

    def model(shape, a, d):
        return next(ds for ds in runs if ds.attrs["shape"] == shape
                    and ds.attrs["depletion_rate"] == a and ds.attrs["diffusivity"] == d)

    picked = [model(s, a, d).sel(time=DAYS) for s in SHAPES for a, d in CASES]
    norm = LogNorm(*np.percentile(np.concatenate([ds.rho.values.ravel() for ds in picked]), [1, 100]))
    fig, axes = plt.subplots(2, 3, figsize=(12, 7.5), constrained_layout=True)
    for i, shape in enumerate(SHAPES):
        start = model(shape, *CASES[0]).isel(time=0)
        for ax in axes[i]:
            ax.fill(start.x, start.y, color="0.92", zorder=0)
            ax.plot(np.append(start.x, start.x[0]), np.append(start.y, start.y[0]), color="0.5", lw=0.8)
            ax.set_aspect("equal")
            ax.set_xlabel("x (mm)")
        ax = axes[i, 0]
        for day in DAYS:
            pts = traced[(traced["shape"] == shape) & (traced["day"] == day)]
            ax.plot(np.append(pts.x_mm, pts.x_mm.iloc[0]), np.append(pts.y_mm, pts.y_mm.iloc[0]), ".-",
                    color=DATA_COLOURS[day], ms=2.5, lw=1, label=f"day {day}")
        ax.set_title(f"{shape}: traced (synthetic data)", fontsize=10)
        ax.legend(fontsize=7, loc="lower left")
        ax.set_ylabel("y (mm)")
        for j, (a, d) in enumerate(CASES):
            ax = axes[i, j + 1]
            lc = coloured_interfaces(ax, model(shape, a, d).sel(time=DAYS), norm, closed=True)
            ax.set_title(f"model: A = {a:g}/day, D = {d:g} mm²/day", fontsize=10)
    fig.colorbar(lc, ax=axes, label="cell density ρ (mm/day)", shrink=0.6)
    fig.suptitle("Tissue interfaces at days 7, 14, 21 (concave-only secretion); grey: the initial pore")
    save(fig, "fig_bioscaffolds2")


if __name__ == "__main__":
    main()
