"""Seconds to read one run's (time, s) data through xarray in a result file (issue 17
part 2), for its first, middle and last run: layout 3's `xr.open_dataset(path,
group="runs/<id>")`, or layout 4's `tgplot.run(path, id)`, its block opened whole with
xarray and one member selected, and the summary with the stacked L over (run, time).

    python scripts/time_open_run.py FILE.h5       # scripts/time_big_sweep.sh runs it
"""
import sys
import time

import h5py
import xarray as xr

import tgplot


def main(path):
    with h5py.File(path, "r") as f:
        version = int(f.attrs["layout_version"])
        ids = list(f["id"].asstr()[:])
    picks = [ids[0], ids[len(ids) // 2], ids[-1]]
    for rid in picks:
        start = time.perf_counter()
        if version <= 3:
            ds = xr.open_dataset(path, group=f"runs/{rid}", engine="h5netcdf")
            how = "xr.open_dataset(group=runs/<id>)"
        else:
            ds = tgplot.run(path, rid)
            how = "tgplot.run"
        ds.rho.values, ds.L.values
        print(f"{how:34s} {rid}  {time.perf_counter() - start:8.3f} s", flush=True)
    if version >= 4:
        with h5py.File(path, "r") as f:
            i = ids.index(picks[1])
            b, m = int(f["block"][i]), int(f["member"][i])
        start = time.perf_counter()
        block = xr.open_dataset(path, group=f"blocks/{b}", engine="h5netcdf")
        opened = time.perf_counter()
        block.isel(member=m).rho.values
        print(f"xr.open_dataset(group=blocks/{b})   {opened - start:8.3f} s, then one member's rho "
              f"{time.perf_counter() - opened:.4f} s")
    start = time.perf_counter()
    xr.open_dataset(path, engine="h5netcdf").L.values
    print(f"summary, stacked L (run, time)     {time.perf_counter() - start:8.3f} s")


if __name__ == "__main__":
    main(sys.argv[1])
