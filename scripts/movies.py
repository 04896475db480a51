"""Movies: the interface of a run coloured by its cell density ρ over time, one GIF per
run (matplotlib's PillowWriter, a frame per stored output), in results/figures/movies/.
Pores are drawn in (x, y), trenches in (x, h), each void of a `curve` run on its own; a
run that ends early (a pore that closes) stops at its last output.

    python scripts/movies.py results/polygon-pores.h5                # the default few runs
    python scripts/movies.py results/polygon-pores.h5 --where shape=square --where diffusivity=1
    python scripts/movies.py results/non-star.h5 --run r7aaff2615499 --out /tmp/movies

`make movies` runs it on the paper's scenes (make sweep's files)."""
import argparse
from pathlib import Path

import matplotlib.pyplot as plt
import numpy as np
from matplotlib.animation import FuncAnimation, PillowWriter
from matplotlib.collections import LineCollection
from matplotlib.colors import LogNorm, Normalize

from tgplot import FIGURES, run, segments, summary

# The runs drawn from a manifest's file when none are asked for (every run that has all
# these values); a manifest not named here: its first DEFAULT_COUNT runs.
DEFAULTS = {
    "circle-validation": {"diffusivity": 0.0075, "depletion_rate": 0.0},  # closes at 31.25 d
    "cosine-trench": {},  # the paper's four diffusivities
    "polygon-pores": {"diffusivity": 0.005},  # triangle, square, hexagon
    "bioscaffold-pores": {"depletion_rate": 0.1, "diffusivity": 0.0001},  # the paper's best fit
    "non-star": {},  # the C, the wavy square, the hourglass
}
DEFAULT_COUNT = 3
# Shapes given as a height h(x) over a period (the rest are pores, closed outlines).
TRENCHES = {"cosine", "flat", "piecewise-linear"}


def value(text):
    try:
        return float(text)
    except ValueError:
        return text


def select(table, ids=(), where=None):
    """Run ids of the summary `table`: those in `ids`, else those with every value of
    `where` ({column: value}; numbers compared to a relative 1e-9)."""
    if ids:
        missing = set(ids) - set(table.run.values)
        if missing:
            raise SystemExit(f"no run {', '.join(sorted(missing))} in the file")
        return list(ids)
    keep = np.ones(table.sizes["run"], bool)
    for key, v in where.items():
        col = table[key].values
        keep &= np.isclose(col.astype(float), v, rtol=1e-9) if isinstance(v, float) else col.astype(str) == v
    return list(table.run.values[keep])


def movie(path, rid, out, fps=4):
    """Write the GIF of run `rid` of the result file `path`; return its path and frames."""
    ds = run(path, rid)
    trench = ds.attrs["shape"] in TRENCHES
    frames = [t for t in range(ds.sizes["time"]) if np.isfinite(ds.x[t].values).any()]
    ended = ds.attrs["outcome"] != "completed"
    # A pore that closes crowds its cells at its last output hundreds of times beyond the
    # rest: the colour scale leaves that output out, and clips at the 99th percentile.
    rho = ds.rho.values[frames[:-1] if ended and len(frames) > 1 else frames]
    rho = rho[np.isfinite(rho) & (rho > 0)]
    lo, hi = rho.min(), np.percentile(rho, 99)
    lo = min(lo, hi / 1.01)
    # Logarithmic where ρ spans a decade or more (crowded corners, closing pores).
    norm = LogNorm(lo, hi, clip=True) if hi > 10 * lo else Normalize(lo, hi, clip=True)
    fig, ax = plt.subplots(figsize=(5.5, 4.5), constrained_layout=True)
    start, _ = segments(ds, frames[0], closed=not trench)
    t0 = ds.time.values[frames[0]]
    ax.add_collection(LineCollection(start, colors="0.75", linewidths=0.8))
    lc = ax.add_collection(LineCollection([], cmap="viridis", norm=norm, linewidths=1.8))
    x, y = ds.x.values[frames], ds.y.values[frames]
    pad = 0.04 * max(np.nanmax(x) - np.nanmin(x), np.nanmax(y) - np.nanmin(y))
    ax.set_xlim(np.nanmin(x) - pad, np.nanmax(x) + pad)
    ax.set_ylim(np.nanmin(y) - pad, np.nanmax(y) + pad)
    ax.set_aspect("equal")
    ax.set_xlabel("x (mm)")
    ax.set_ylabel("h (mm)" if trench else "y (mm)")
    fig.colorbar(lc, ax=ax, label=f"cell density ρ ({ds.rho.attrs.get('units', '')})", extend="both", shrink=0.8)
    what = ds.attrs.get("label") or ds.attrs["shape"]
    scene = f"{what}, D = {ds.attrs['diffusivity']:g}, A = {ds.attrs['depletion_rate']:g}"

    def draw(t):
        segs, colours = segments(ds, t, closed=not trench)
        lc.set_segments(segs)
        lc.set_array(np.asarray(colours))
        end = f", {ds.attrs['outcome']}" if ended and t == frames[-1] else ""
        ax.set_title(f"{scene}\nt = {ds.time.values[t]:.2f} day{end} (grey: t = {t0:g})", fontsize=10)
        return (lc,)

    out.mkdir(parents=True, exist_ok=True)
    gif = out / f"{Path(path).stem}-{what}-{rid}.gif"
    FuncAnimation(fig, draw, frames=frames).save(gif, writer=PillowWriter(fps=fps), dpi=90)
    plt.close(fig)
    return gif, len(frames)


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("files", nargs="+", type=Path, help="result files (HDF5)")
    p.add_argument("--run", action="append", default=[], metavar="ID", help="a run id (repeatable)")
    p.add_argument("--where", action="append", default=[], metavar="KEY=VALUE",
                   help="runs with this summary value, e.g. shape=square or diffusivity=0.005 (repeatable)")
    p.add_argument("--out", type=Path, default=FIGURES / "movies")
    p.add_argument("--fps", type=float, default=4)
    a = p.parse_args(argv)
    where = {k: value(v) for k, v in (w.split("=", 1) for w in a.where)}
    for path in a.files:
        table = summary(path)
        name = table.attrs["name"]
        if a.run or where:
            ids = select(table, a.run, where)
        elif name in DEFAULTS:
            ids = select(table, where=DEFAULTS[name])
        else:
            ids = list(table.run.values[:DEFAULT_COUNT])
        for rid in ids:
            gif, n = movie(path, rid, a.out, a.fps)
            print(f"wrote {gif} ({n} frames)")


if __name__ == "__main__":
    main()
