"""Paper fig3 (appendix errorcalc): the error map eps(A, D) = alpha eps_PTA + eps_kappa
over ln D and A, with its two parts beside it; the green dot is the minimum, the white
cross the (A, D) the data were made at when the data say so (a `# truth:` line, as the
shipped synthetic data have). Reads the /fit group of results/bioscaffold-error-map.h5
(`make sweep` runs `tissuegrowth fit`)."""
import io

import matplotlib.pyplot as plt
import numpy as np
import xarray as xr

from tgplot import RESULTS, save

NAME = "bioscaffold-error-map"


def truth(csv_text):
    for line in io.StringIO(csv_text):
        if line.startswith("# truth:"):
            kv = dict(p.split("=") for p in line.split(":", 1)[1].split())
            return float(kv["depletion_rate"]), float(kv["diffusivity"])
    return None


def main():
    fit = xr.open_dataset(RESULTS / f"{NAME}.h5", group="fit", engine="h5netcdf")
    ok = fit.excluded == 0
    parts = [
        (fit.epsilon, "ε = α ε_PTA + ε_κ (1/mm)"),
        (fit.attrs["alpha"] * fit.epsilon_pta, f"α ε_PTA (1/mm), α = {fit.attrs['alpha']:.1f} mm⁻³"),
        (fit.epsilon_kappa, "ε_κ (1/mm)"),
    ]
    lnd = np.log(fit.diffusivity)
    known = truth(fit.attrs["areas_csv"])
    fig, axes = plt.subplots(1, 3, figsize=(13, 4), constrained_layout=True, sharey=True)
    for ax, (field, label) in zip(axes, parts):
        mesh = ax.pcolormesh(lnd, fit.depletion_rate, np.log10(field.where(ok)), shading="nearest", cmap="viridis")
        fig.colorbar(mesh, ax=ax, label="log10 of the panel's quantity")
        if (~ok).any():
            ax.pcolormesh(lnd, fit.depletion_rate, np.where(ok, np.nan, 1.0), shading="nearest",
                          cmap="Greys", vmin=0, vmax=2)
        best = field.where(ok).argmin(...)
        ax.plot(lnd[int(best["diffusivity"])], fit.depletion_rate[int(best["depletion_rate"])], "o",
                color="lime", ms=9, mec="k", label="minimum")
        if known:
            ax.plot(np.log(known[1]), known[0], "x", color="white", ms=10, mew=2, label="data made at")
        ax.set_xlabel("ln D (D in mm²/day)")
        ax.set_title(label, fontsize=10)
    axes[0].set_ylabel("A (1/day)")
    axes[0].legend(fontsize=8, loc="upper right")
    a, d = fit.attrs["best_depletion_rate"], fit.attrs["best_diffusivity"]
    grey = "; grey: excluded (a pore closed before day 21)" if (~ok).any() else ""
    fig.suptitle(f"Error map over the four bioscaffold pores: minimum at A = {a:g}/day, "
                 f"D = {d:.3g} mm²/day (ln D = {np.log(d):.2f}){grey}")
    save(fig, "fig_error_map")


if __name__ == "__main__":
    main()
