"""Pores that are not star-shaped (experiments/outlines/non-star.yaml, `scheme: curve`):
a C, a wavy square whose corner pockets pinch off, an hourglass that pinches into two
voids. Interfaces every day coloured by cell density, each void drawn on its own, the
pinches marked. Reads results/non-star.h5 (make sweep)."""
import matplotlib.pyplot as plt
import numpy as np
from matplotlib.colors import LogNorm

from tgplot import coloured_interfaces, run, save, summary

LABELS = ["c-shape", "wavy-square", "hourglass"]


def main():
    table = summary("non-star")
    runs = {str(ds.attrs["label"]): ds for ds in (run("non-star", rid) for rid in table.run.values)}
    rho = np.concatenate([runs[k].rho.values.ravel() for k in LABELS])
    rho = rho[np.isfinite(rho) & (rho > 0)]
    # The last few outputs of a closing void crowd far beyond the rest: clip at the 99th
    # percentile so that the crowding in the corners and pockets shows.
    norm = LogNorm(vmin=rho.min(), vmax=np.percentile(rho, 99), clip=True)
    fig, axes = plt.subplots(1, len(LABELS), figsize=(4.2 * len(LABELS), 4.0), constrained_layout=True)
    for ax, label in zip(axes, LABELS):
        ds = runs[label]
        lc = coloured_interfaces(ax, ds, norm, closed=True, lw=0.8)
        pinches = ds.event_kind.values == "pinch"
        ax.plot(ds.event_x.values[pinches], ds.event_y.values[pinches], "x", color="red", ms=9, mew=2,
                label="pinch" if pinches.any() else None)
        for t, x, y in zip(ds.event_time.values[pinches], ds.event_x.values[pinches], ds.event_y.values[pinches]):
            ax.annotate(f"{t:.2f} d", (x, y), xytext=(6, 6), textcoords="offset points", color="red", fontsize=8)
        ax.set_aspect("equal")
        ax.set_title(f"{label}: {ds.attrs['outcome']} at {ds.attrs['outcome_time']:.1f} d\n"
                     f"{int(pinches.sum())} pinch event(s), {ds.sizes['s']} points", fontsize=9)
        ax.set_xlabel("x (mm)")
        if pinches.any():
            ax.legend(loc="upper right", fontsize=8)
    axes[0].set_ylabel("y (mm)")
    fig.colorbar(lc, ax=axes, label="cell density ρ (mm/day), clipped at its 99th percentile", shrink=0.8, extend="max")
    fig.suptitle("Non-star-shaped pores (scheme: curve, D = 1e-3 mm²/day): interfaces every day")
    save(fig, "fig_outlines")


if __name__ == "__main__":
    main()
