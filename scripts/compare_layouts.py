"""Compare a layout-3 (or 1, 2) result file with a layout-4 one bit for bit: every run's
datasets and attributes of `runs/<id>` against where layout 4 keeps them (its member of
`blocks/<block>` and the attribute columns over `run`), and every dataset of the old
root against the new root's. Layout 4 only moved the numbers: nothing may differ.

    python scripts/compare_layouts.py OLD.h5 NEW.h5 [--ignore NAME ...] [--mask-seconds NAME ...]

Floats are compared by their bits (NaN payloads, -0), integers by value and type, texts
as texts. `--ignore` skips an attribute or root column by name (the wall time of runs
computed twice: `wall_seconds`, the default); `--mask-seconds` compares a text attribute
with its seconds blanked: `auto_ladder`'s steps `cells:integrator:outcome:SECONDS:error`. Exit 1 and a list of what
differs; the counts of what was compared on standard output.

This reads layout 4 with h5py alone, apart from the tool and from scripts/tgplot.py."""
import argparse
import sys

import h5py
import numpy as np

ROOT_VOLATILE = {"created", "git_commit", "tool_version", "layout_version"}


def seconds_masked(ladder):
    """auto_ladder with each step's seconds (its fourth field) blanked."""
    return " ".join(":".join(p[:3] + ["#"] + p[4:]) for p in (w.split(":") for w in ladder.split()))


def same(x, y) -> bool:
    x, y = np.asarray(x), np.asarray(y)
    if x.dtype.kind in "OSU" or y.dtype.kind in "OSU":
        return x.shape == y.shape and [str(v) for v in x.ravel()] == [str(v) for v in y.ravel()]
    return x.shape == y.shape and x.dtype == y.dtype and x.tobytes() == y.tobytes()


def text(v):
    return v.decode() if isinstance(v, bytes) else v


def strings(ds):
    return ds.asstr()[()] if h5py.check_string_dtype(ds.dtype) else ds[()]


class New:
    """A layout-4 file: each run's place and attributes."""

    def __init__(self, f):
        self.f = f
        self.ids = list(f["id"].asstr()[:])
        self.row = {rid: i for i, rid in enumerate(self.ids)}
        self.block, self.member = f["block"][:], f["member"][:]
        self.names = list(f["attribute_name"].asstr()[:])
        self.kinds = f["attribute_kind"][:]
        self.columns = {}
        for n in self.names:
            other = f.get(f"{n}_text", f.get(f"{n}_number"))
            self.columns[n] = (strings(f[n]), None if other is None else strings(other))

    def attrs(self, rid):
        i = self.row[rid]
        out = {}
        for n, k in zip(self.names, self.kinds[i]):
            if k == 0:
                continue
            own, other = self.columns[n]
            own_text = own.dtype.kind == "O"
            if k == 3:
                out[n] = (own if own_text else other)[i]
            else:
                v = (other if own_text else own)[i]
                out[n] = np.int64(v) if k == 2 else np.float64(v)
        return out

    def datasets(self, rid):
        """The run's datasets, by their layout-3 names."""
        i = self.row[rid]
        g = self.f["blocks"][str(self.block[i])]
        m = int(self.member[i])
        nt = int(g["outputs"][m])
        out = {"time": g["output_time"][m, :nt], "s": g["s"][:]}
        for v in g:
            ds = g[v]
            # Over (member, output, s) or (member, output).
            if ds.ndim == 3:
                out[v] = ds[m, :nt, :]
            elif ds.ndim == 2 and v != "output_time":
                out[v] = ds[m, :nt]
        if "event" in g:
            (mine,) = np.nonzero(g["event_member"][:] == m)
            out["event"] = np.arange(len(mine), dtype=g["event"].dtype)
            for v in g:
                if v.startswith("event_") and v != "event_member":
                    out[v] = strings(g[v])[mine]
        return out


def differences(old_path, new_path, ignore=("wall_seconds",), mask=()):
    out, counts = [], {"runs": 0, "datasets": 0, "attributes": 0, "root datasets": 0}
    with h5py.File(old_path, "r") as a, h5py.File(new_path, "r") as b:
        if "blocks" not in b or "runs" not in a:
            return [f"{old_path} must have runs/ (layouts 1-3), {new_path} blocks/ (layout 4)"], counts
        new = New(b)
        for k in sorted(set(a.attrs) - ROOT_VOLATILE):
            if k not in b.attrs or not same(text(a.attrs[k]), text(b.attrs[k])):
                out.append(f"/: attribute {k} differs")
        # The old root's datasets (summary, stacked series) are the new root's.
        for name, ds in a.items():
            if isinstance(ds, h5py.Dataset) and name not in ignore:
                counts["root datasets"] += 1
                if name not in b or not same(strings(ds), strings(b[name])):
                    out.append(f"/{name}: differs")
        old_ids = [text(v) for v in a["id"][:]] if "id" in a else sorted(a["runs"])
        if old_ids != new.ids:
            out.append("the run ids (or their order) differ")
        for rid in old_ids:
            if rid not in new.row:
                out.append(f"run {rid}: not in {new_path}")
                continue
            counts["runs"] += 1
            g = a["runs"][rid]
            attrs = new.attrs(rid)
            if set(g.attrs) != set(attrs):
                out.append(f"run {rid}: attributes {sorted(set(g.attrs) ^ set(attrs))} in one file only")
            for k, v in g.attrs.items():
                if k in ignore or k not in attrs:
                    continue
                counts["attributes"] += 1
                w = attrs[k]
                v = text(v)
                if k in mask:
                    v, w = seconds_masked(v), seconds_masked(w)
                if type(v) is not type(w) or not same(v, w):
                    out.append(f"run {rid}: attribute {k}: {v!r} != {w!r}")
            data = new.datasets(rid)
            if set(g) != set(data):
                out.append(f"run {rid}: datasets {sorted(set(g) ^ set(data))} in one file only")
            for k in g:
                if k in data:
                    counts["datasets"] += 1
                    if not same(strings(g[k]), data[k]):
                        out.append(f"run {rid}: {k} differs")
    return out, counts


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("old")
    p.add_argument("new")
    p.add_argument("--ignore", nargs="*", default=["wall_seconds"])
    p.add_argument("--mask-seconds", nargs="*", default=[])
    a = p.parse_args()
    diffs, counts = differences(a.old, a.new, a.ignore, a.mask_seconds)
    print(", ".join(f"{v} {k}" for k, v in counts.items()) + " compared: "
          + ("bitwise identical" if not diffs else f"{len(diffs)} differences"))
    for d in diffs:
        print(d)
    sys.exit(1 if diffs else 0)


if __name__ == "__main__":
    main()
