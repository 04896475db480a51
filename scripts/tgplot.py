"""Small helpers shared by the figure scripts: open runs with xarray, draw interfaces
coloured by cell density."""
from pathlib import Path

import h5py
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


def _kinds(f):
    """A layout-4 file's attribute names and their columns: (name, own, other)."""
    names = f["attribute_name"].asstr()[:] if "attribute_name" in f else []
    return [(n, f[n], f.get(f"{n}_text", f.get(f"{n}_number"))) for n in names]


def _value(kind, own, other, i):
    """Run i's attribute of `kind` (1 number, 2 integer, 3 text) from its columns."""
    def pick(ds):
        v = ds[i]
        return v.decode() if isinstance(v, bytes) else v

    is_text = h5py.check_string_dtype(own.dtype) is not None
    if kind == 3:
        return pick(own if is_text else other)
    ds = other if is_text else own
    return np.int64(pick(ds)) if kind == 2 else np.float64(pick(ds))


def run_attrs(f, i):
    """The attributes of run i (its index over `run`) of an open layout-4 file, as the
    group `runs/<id>` of layouts 1 to 3 had them."""
    kinds = f["attribute_kind"][i] if "attribute_kind" in f else []
    return {n: _value(k, own, other, i) for (n, own, other), k in zip(_kinds(f), kinds) if k}


def run_table(name, last=()):
    """Every run's attributes of results/<name>.h5 as a pandas table (one row per run), with
    the last value of each series in `last` as an extra column. Read with h5py from the
    attribute columns (layout 4) or the run groups (layouts 1 to 3)."""
    import pandas as pd

    rows = []
    with h5py.File(result_file(name), "r") as f:
        if "blocks" not in f:
            for g in f["runs"].values():
                row = {k: (v.decode() if isinstance(v, bytes) else v) for k, v in g.attrs.items()}
                row.update({v: g[v][-1] for v in last})
                rows.append(row)
            return pd.DataFrame(rows)
        columns, kinds = _kinds(f), f["attribute_kind"][:]
        values = [(n, own[:], other[:] if other is not None else None) for n, own, other in columns]
        block, member = f["block"][:], f["member"][:]
        series = {}
        for i in range(len(block)):
            row = {}
            for (n, own, other), k in zip(values, kinds[i]):
                if k:
                    row[n] = _value(k, own, other, i)
            b = str(block[i])
            if last and b not in series:
                g = f["blocks"][b]
                series[b] = (g["outputs"][:], {v: g[v][:] for v in last})
            for v in last:
                outputs, data = series[b]
                row[v] = data[v][member[i], outputs[member[i]] - 1]
            rows.append(row)
    return pd.DataFrame(rows)


def _described(ds):
    """A dataset's units and long_name, as xarray gives them."""
    return {k: (v.decode() if isinstance(v, bytes) else v) for k, v in ds.attrs.items()
            if k in ("units", "long_name")}


def run(name, run_id):
    """One run of results/<name>.h5 (or of the file `name`) over (time, s), with its
    attributes: what `xr.open_dataset(path, group=f"runs/{run_id}")` gave up to layout 3
    (the same names, dimensions, values, bit for bit, and attributes). In layout 4 its
    member of its block is read with h5py, a few milliseconds whatever the file's size;
    `xr.open_dataset(path, group=f"blocks/{b}")` gives the whole block over (member,
    output, s) for runs on one grid."""
    path = result_file(name)
    with h5py.File(path, "r") as f:
        if "blocks" not in f:
            return xr.open_dataset(path, group=f"runs/{run_id}", engine="h5netcdf")
        (where,) = np.nonzero(f["id"][:] == run_id.encode())  # bytes: no decoding of every id
        if len(where) != 1:
            raise KeyError(f"{path}: no run {run_id}")
        i = int(where[0])
        b, m = int(f["block"][i]), int(f["member"][i])
        g = f["blocks"][str(b)]
        nt = int(g["outputs"][m])
        coords = {"time": ("time", g["output_time"][m, :nt], {"units": "day", "long_name": "output time"}),
                  "s": ("s", g["s"][:], _described(g["s"]))}
        data = {}
        for v in ["x", "y", "rho", "eta", "kappa", "r", "component"]:
            if v in g:
                data[v] = (("time", "s"), g[v][m, :nt, :], _described(g[v]))
        for v in ["N", "L", "tissue_area", "cell_number_error"]:
            data[v] = (("time",), g[v][m, :nt], _described(g[v]))
        if "event" in g:
            (mine,) = np.nonzero(g["event_member"][:] == m)
            coords["event"] = ("event", np.arange(len(mine), dtype=np.int64), _described(g["event"]))
            for v in ["event_time", "event_x", "event_y", "event_cells", "event_area", "event_kind"]:
                values = g[v].asstr()[:].astype(str) if v == "event_kind" else g[v][:]
                data[v] = (("event",), values[mine], _described(g[v]))
        return xr.Dataset(data, coords=coords, attrs=run_attrs(f, i))


def ids(name):
    """The run ids of results/<name>.h5 (or of the file `name`), in the summary's order."""
    with h5py.File(result_file(name), "r") as f:
        return list(f["id"].asstr()[:]) if "id" in f else list(f["runs"])


def runs(name):
    """(id, run) for every run of results/<name>.h5 (or of the file `name`), each as `run`
    gives it."""
    for rid in ids(name):
        yield rid, run(name, rid)


def block_errors(coarse, fine):
    """|coarse − fine averaged over each coarse cell| per output and coarse cell, for
    arrays (outputs, cells) whose fine cells nest in the coarse ones."""
    k = fine.shape[1] // coarse.shape[1]
    assert k * coarse.shape[1] == fine.shape[1], (coarse.shape, fine.shape)
    return np.abs(coarse - fine.reshape(fine.shape[0], coarse.shape[1], k).mean(axis=2))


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
