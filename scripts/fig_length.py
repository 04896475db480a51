"""Paper figLength: interface length L(t) of the cosine trench over the fine diffusivity
sweep, and (inset) its time integral against D. Prints the diffusivity that minimises
the integral and the smallest D above which L(t) no longer oscillates (criterion: L
decreases monotonically, dL/dt never positive by more than 1e-6 of L's range).
Reads results/cosine-length-sweep.h5 (make sweep)."""
import matplotlib.pyplot as plt
import numpy as np
from matplotlib.cm import ScalarMappable
from matplotlib.colors import LogNorm

from tgplot import save, summary


def oscillates(length):
    rise = np.diff(length)
    return bool((rise > 1e-6 * np.ptp(length)).any())


def analyse(name="cosine-length-sweep"):
    """L(t) of every run, from the file's stacked series over (run, time)."""
    table = summary(name).sortby("diffusivity")
    d, length = table.diffusivity.values, table.L
    excess = (length - 2 * np.pi).integrate("time").values
    best = d[np.argmin(excess)]
    wiggly = np.array([oscillates(row) for row in length.values])
    smooth_from = next((d[k] for k in range(len(d)) if not wiggly[k:].any()), np.nan)
    return d, length, excess, best, wiggly, smooth_from


def main():
    d, length, excess, best, wiggly, smooth_from = analyse()
    norm = LogNorm(d.min(), d.max())
    fig, ax = plt.subplots(figsize=(7, 4.5), constrained_layout=True)
    for dk, row in zip(d, length):
        ax.plot(row.time, row, color=plt.cm.plasma(norm(dk)), lw=1)
    ax.axhline(2 * np.pi, color="k", ls=":", lw=0.8, label="flat interface, L = 2π")
    ax.set_xlabel("t (day)")
    ax.set_ylabel("interface length L (mm)")
    ax.legend(loc="upper right", fontsize=8)
    fig.colorbar(ScalarMappable(norm, "plasma"), ax=ax, label="D (mm²/day)")
    inset = ax.inset_axes([0.42, 0.42, 0.33, 0.45])
    inset.semilogx(d, excess, "o-", ms=3, color="k")
    inset.semilogx(d[wiggly], excess[wiggly], "o", ms=3, color="tab:red", label="L(t) oscillates")
    inset.axvline(best, color="tab:blue", ls="--", lw=0.8)
    inset.set_xlabel("D (mm²/day)", fontsize=8)
    inset.set_ylabel("∫ (L − 2π) dt (mm·day)", fontsize=8)
    inset.tick_params(labelsize=7)
    inset.legend(fontsize=7)
    inset.set_title(f"min at D = {best:.3g}; no oscillation from D = {smooth_from:.3g}", fontsize=8)
    save(fig, "fig_length")
    print(f"integral of L(t) - 2pi minimal at D = {best:.4g} mm^2/day (paper: about 0.0075)")
    print(f"L(t) no longer oscillates from D = {smooth_from:.4g} mm^2/day (paper: about 0.015)")


if __name__ == "__main__":
    main()
