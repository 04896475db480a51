"""Make the synthetic measurements the fit is shipped and tested with.

The paper's measured tissue areas and traced interfaces are not published, so the tool
makes its own: the runs of experiments/data/bidan-synthetic-truth.yaml (the four
bioscaffold pores at a known A and D) plus stated, seeded noise:

* areas: A_T(day) x (1 + N(0, AREA_NOISE)) on each output day;
* interfaces: every POINT_STRIDE-th interface point on INTERFACE_DAYS, each moved by
  N(0, POINT_NOISE) mm in x and in y (a tracing error of a few micrometres).

Writes experiments/data/bidan-synthetic-areas.csv and -interface.csv, with the truth
and the noise in their header comments.

usage: python scripts/make_synthetic_data.py TRUTH.h5
"""
import sys
from pathlib import Path

import numpy as np
import xarray as xr

import tgplot

AREA_NOISE = 0.03
POINT_NOISE = 0.003  # mm
POINT_STRIDE = 4
INTERFACE_DAYS = [7, 14, 21]
SEED = 20171
OUT = Path(__file__).resolve().parents[1] / "experiments" / "data"


def main(truth_file):
    rng = np.random.default_rng(SEED)
    summary = xr.open_dataset(truth_file, engine="h5netcdf")
    (a,) = np.unique(summary.depletion_rate.values)
    (d,) = np.unique(summary.diffusivity.values)
    header = (
        f"# Synthetic measurements made by tissuegrowth: {truth_file.name} "
        f"(experiments/data/bidan-synthetic-truth.yaml)\n"
        f"# truth: depletion_rate={a:g} diffusivity={d:g}\n"
    )
    areas = [header + f"# noise: relative N(0, {AREA_NOISE}) on each area, seed {SEED}\n"
             "shape,day,area_mm2\n"]
    points = [header + f"# noise: N(0, {POINT_NOISE} mm) on x and y, every "
              f"{POINT_STRIDE}th interface point, seed {SEED}\n"
              "shape,day,x_mm,y_mm\n"]
    for rid, shape in zip(summary.id.values, summary.shape.values):
        run = tgplot.run(truth_file, rid)
        if str(run.attrs["outcome"]) != "completed":
            sys.exit(f"{truth_file}: run {rid} ({shape}) did not complete")
        for day, area in zip(run.time.values[1:], run.tissue_area.values[1:]):
            noisy = area * (1 + AREA_NOISE * rng.standard_normal())
            areas.append(f"{shape},{day:g},{noisy:.6f}\n")
        for day in INTERFACE_DAYS:
            frame = run.sel(time=day)
            x = frame.x.values[::POINT_STRIDE]
            y = frame.y.values[::POINT_STRIDE]
            x = x + POINT_NOISE * rng.standard_normal(x.size)
            y = y + POINT_NOISE * rng.standard_normal(y.size)
            points.extend(f"{shape},{day:g},{px:.6f},{py:.6f}\n" for px, py in zip(x, y))
    OUT.mkdir(parents=True, exist_ok=True)
    for name, lines in [("areas", areas), ("interface", points)]:
        path = OUT / f"bidan-synthetic-{name}.csv"
        path.write_text("".join(lines))
        print(f"wrote {path}")


if __name__ == "__main__":
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    main(Path(sys.argv[1]))
