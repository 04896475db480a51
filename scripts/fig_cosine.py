"""Paper figCosine: the cosine trench at the four diffusivities, (a) interfaces every
8.33 days coloured by cell density, (b) density profiles at chosen days.
Reads results/cosine-trench.h5 (make sweep)."""
import matplotlib.pyplot as plt
import numpy as np
from matplotlib.colors import LogNorm

from tgplot import coloured_interfaces, run, save, summary

PROFILE_DAYS = [0, 8.33, 16.66, 49.98]


def main():
    table = summary("cosine-trench").sortby("diffusivity")
    runs = {float(d): run("cosine-trench", rid) for rid, d in zip(table.run.values, table.diffusivity.values)}
    rho_all = np.concatenate([ds.rho.values.ravel() for ds in runs.values()])
    norm = LogNorm(vmin=max(rho_all.min(), 1e-4), vmax=rho_all.max())
    fig, axes = plt.subplots(2, len(runs), figsize=(3.2 * len(runs), 5.6), constrained_layout=True)
    for col, (d, ds) in enumerate(runs.items()):
        ax = axes[0, col]
        lc = coloured_interfaces(ax, ds, norm)
        ax.set_title(f"D = {d:g} mm²/day")
        ax.set_xlim(0, 2 * np.pi)
        ax.set_xlabel("x (mm)")
        if col == 0:
            ax.set_ylabel("h (mm)")
        ax = axes[1, col]
        for day in PROFILE_DAYS:
            snap = ds.sel(time=day, method="nearest")
            ax.plot(ds.s, snap.rho, lw=1, label=f"t = {float(snap.time):.1f} d")
        ax.set_yscale("log")
        ax.set_xlim(0, 2 * np.pi)
        ax.set_xlabel("x (mm)")
        if col == 0:
            ax.set_ylabel("ρ (mm/day)")
            ax.legend(fontsize=7)
    fig.colorbar(lc, ax=axes[0, :], label="cell density ρ (mm/day)", shrink=0.9)
    fig.suptitle("Cosine trench h(x,0) = 2 + 0.5 cos 3x: interfaces every 8.33 days (top), density profiles (bottom)")
    save(fig, "fig_cosine")


if __name__ == "__main__":
    main()
