"""Small helpers shared by the figure scripts: open runs with xarray, draw interfaces
coloured by cell density."""
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import xarray as xr  # noqa: E402
from matplotlib.collections import LineCollection  # noqa: E402

RESULTS = Path(__file__).resolve().parents[1] / "results"
FIGURES = RESULTS / "figures"


def result_file(name):
    """results/<name>.h5 for a manifest's name; a path to a result file as it is."""
    return Path(name) if str(name).endswith(".h5") else RESULTS / f"{name}.h5"


def summary(name):
    """The run table of results/<name>.h5 (or of the file `name`), indexed by run id."""
    return xr.open_dataset(result_file(name), engine="h5netcdf").set_index(run="id")


def grid(ds, *dims):
    """A summary's `run` (and its stacked series over (run, time)) as the named
    dimensions of a full cartesian sweep, e.g. `grid(summary("polygon-pores"), "shape",
    "diffusivity").L` over (time, shape, diffusivity)."""
    return ds.set_index(run=list(dims)).unstack("run")


def run_table(name, last=()):
    """Every run's attributes of results/<name>.h5 as a pandas table (one row per run), with
    the last value of each variable in `last` as an extra column. Read with h5py: opening
    hundreds of groups through xarray costs ~0.3 s each, this a few ms."""
    import h5py
    import pandas as pd

    rows = []
    with h5py.File(RESULTS / f"{name}.h5", "r") as f:
        for rid, g in f["runs"].items():
            row = {k: (v.decode() if isinstance(v, bytes) else v) for k, v in g.attrs.items()}
            row.update({v: g[v][-1] for v in last})
            rows.append(row)
    return pd.DataFrame(rows)


def run(name, run_id):
    return xr.open_dataset(result_file(name), group=f"runs/{run_id}", engine="h5netcdf")


def periodic_interp(s_ref, r_ref, period, s):
    """r_ref (given at s_ref, periodic with `period`) interpolated linearly to s."""
    return np.interp(s, np.concatenate([s_ref - period, s_ref, s_ref + period]), np.tile(r_ref, 3))


def loops(ds, t):
    """The interface at output `t` as (x, y, rho) per void: a `curve` run's points split by
    `component` (padding, component -1, dropped); any other run's as one."""
    x, y, rho = ds.x[t].values, ds.y[t].values, ds.rho[t].values
    if "component" not in ds:
        return [(x, y, rho)]
    c = ds.component[t].values
    return [(x[c == k], y[c == k], rho[c == k]) for k in np.unique(c[c >= 0])]


def segments(ds, t, closed=False):
    """The interface at output `t` as line segments and each one's mean rho, for a
    LineCollection: each void of a `curve` run on its own (closed if `closed`), points
    that are NaN (a run's padding) dropped."""
    segs, colours = [], []
    for x, y, rho in loops(ds, t):
        keep = np.isfinite(x) & np.isfinite(y) & np.isfinite(rho)
        x, y, rho = x[keep], y[keep], rho[keep]
        if closed and len(x):
            x, y, rho = np.append(x, x[0]), np.append(y, y[0]), np.append(rho, rho[0])
        pts = np.column_stack([x, y])
        segs.extend(np.stack([pts[:-1], pts[1:]], axis=1))
        colours.extend(0.5 * (rho[:-1] + rho[1:]))
    return segs, colours


def coloured_interfaces(ax, ds, norm, cmap="viridis", closed=False, lw=1.2):
    """Every stored interface of a run as a line coloured by rho (each void of a `curve`
    run closed on its own); returns the collection."""
    segs, colours = [], []
    for t in range(ds.sizes["time"]):
        s, c = segments(ds, t, closed)
        segs.extend(s)
        colours.extend(c)
    lc = LineCollection(segs, cmap=cmap, norm=norm, linewidths=lw)
    lc.set_array(np.asarray(colours))
    ax.add_collection(lc)
    ax.autoscale_view()
    return lc


def save(fig, name):
    FIGURES.mkdir(parents=True, exist_ok=True)
    path = FIGURES / f"{name}.png"
    fig.savefig(path, dpi=150, bbox_inches="tight")
    plt.close(fig)
    print(f"wrote {path}")
    return path


def block(name, lines):
    """`lines` marked as the table `name`, which scripts/splice_results.py copies into the
    docs that ask for it."""
    return [f"<!-- block: {name} -->", *lines, "<!-- /block -->"]
