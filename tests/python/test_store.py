"""The HDF5 file is the product's contract: it opens with h5py and with xarray
(h5netcdf, netCDF-4 dimension scales), with the documented names, dimensions and
shapes, and holds the values the Rust side computed."""
import re
import shutil
from pathlib import Path

import h5py
import numpy as np
import pytest
import xarray as xr

import stored  # tests/python/stored.py: a file's runs through scripts/tgplot.py

FIXTURE = Path(__file__).resolve().parents[1] / "fixtures" / "layout3"

SWEEP = """\
name: layout-sweep
geometry:
  - {shape: circle, radius: 1.0}
  - {shape: cosine, mean: 2, amplitude: 0.5, wavenumber: 3}
physics:
  diffusivity: [0.0001, 0.0075]
  depletion_rate: 0.1
numerics: {scheme: kt, cells: 64}
time: {end: 10, output_interval: 2.5}
"""

CIRCLE = """\
name: circle
geometry: {shape: circle, radius: 1.0}
physics: {diffusivity: 0.0001, depletion_rate: 0.1}
numerics: {scheme: kt, cells: 128}
time: {end: 20, output_interval: 5}
"""

FIELDS = ["x", "y", "rho", "eta", "kappa", "r"]
SERIES = ["N", "L", "tissue_area", "cell_number_error"]
EVENT_NUMBERS = ["event_time", "event_x", "event_y", "event_cells", "event_area"]
RUN_ATTRS = ["diffusivity", "depletion_rate", "kf0", "secretion_law", "rho0", "scheme", "integrator",
             "reconstruction", "cells", "safety", "forced_dt", "max_steps", "closure_fraction",
             "cell_error_limit", "symmetry_copies", "end_time", "outcome", "outcome_time",
             "outcome_detail", "steps", "dt_min", "dt_max", "stability_ratio_max",
             "stability_violations", "secretion_flicker_max", "secretion_flicker_time",
             "wall_seconds", "n0", "max_cell_error", "id", "shape"]
AUTO_ATTRS = ["auto_tolerance", "auto_choice", "auto_reason", "auto_error_estimate", "auto_met",
              "auto_ladder"]


def planned_ids(tool, manifest):
    out = tool("plan", manifest).stdout
    return re.findall(r"^\s+\d+\s+(r[0-9a-f]{12})\s", out, flags=re.M)


@pytest.fixture
def sweep_file(tool, tmp_path):
    manifest = tmp_path / "sweep.yaml"
    manifest.write_text(SWEEP)
    tool("run", manifest, "-o", "sweep.h5", "-j", "2")
    return tmp_path / "sweep.h5", manifest


def test_h5py_sees_the_documented_layout(sweep_file, tool):
    path, manifest = sweep_file
    ids = planned_ids(tool, manifest)
    assert len(ids) == 4
    with h5py.File(path, "r") as f:
        assert f.attrs["tool"] == "tissuegrowth"
        assert f.attrs["layout_version"] == 5
        assert f.attrs["manifest"] == SWEEP
        assert f.attrs["run_count"] == 4
        assert f.attrs["axes"] == "geometry=2 physics.diffusivity=2"
        assert re.fullmatch(r"\d{4}-\d\d-\d\dT\d\d:\d\d:\d\dZ", f.attrs["created"])
        assert "runs" not in f, "layout 4 has no group per run"
        assert [s.decode() for s in f["id"][:]] == ids
        # One grid s (the pore's θ and the trench's x both 64 cells over 2π): one block of
        # four members, in the summary's order; each run located by its block and member.
        assert list(f["blocks"]) == ["0"]
        assert list(f["block"][:]) == [0] * 4 and list(f["member"][:]) == [0, 1, 2, 3]
        names = list(f["attribute_name"].asstr()[:])
        assert names == sorted(names) and f["attribute_kind"].shape == (4, len(names))
        for name in RUN_ATTRS:
            assert name in names, name
            assert f[name].shape == (4,)
        assert not any(name in names for name in AUTO_ATTRS)
        # The summary's columns as in layout 3 (steps a float there), the others of
        # their attribute's type.
        assert f["steps"].dtype == np.float64 and f["max_steps"].dtype == np.int64
        assert h5py.check_string_dtype(f["integrator"].dtype) is not None
        for k, rid in enumerate(ids):
            g = f["blocks"][str(f["block"][k])]
            m = f["member"][k]
            assert g["id"].asstr()[m] == rid and g["outputs"][m] == 5
            assert g["s"].shape == (64,) and g["output_time"].shape == (4, 5)
            for name in FIELDS:
                assert g[name].shape == (4, 5, 64)
            for name in SERIES:
                assert g[name].shape == (4, 5)
            attrs = stored.attrs(path)[rid]
            assert attrs["id"] == rid and all(name in attrs for name in RUN_ATTRS)
            # Only tracked fronts (`curve`) have components and events.
            assert not any(name in g for name in ["component", "event"] + EVENT_NUMBERS)


def test_xarray_opens_each_run_and_the_summary_with_named_dimensions(sweep_file, tool):
    path, manifest = sweep_file
    ids = planned_ids(tool, manifest)
    summary = xr.open_dataset(path, engine="h5netcdf")
    assert summary.sizes["run"] == 4 and summary.sizes["time"] == 5  # and `attribute`: the names
    assert list(summary["id"].values) == ids
    np.testing.assert_allclose(summary["diffusivity"].values, [1e-4, 0.0075, 1e-4, 0.0075])
    assert list(summary["shape"].values) == ["circle", "circle", "cosine", "cosine"]
    assert list(summary["outcome"].values) == ["completed"] * 4
    assert (summary["max_cell_error"] < 1e-10).all()
    for rid, shape in zip(ids, ["circle", "circle", "cosine", "cosine"]):
        ds = stored.run(path, rid)
        assert ds.sizes == {"time": 5, "s": 64}
        for name in FIELDS:
            assert ds[name].dims == ("time", "s")
        for name in SERIES:
            assert ds[name].dims == ("time",)
        np.testing.assert_allclose(ds["time"].values, [0, 2.5, 5, 7.5, 10])
        assert ds.attrs["shape"] == shape
        assert ds.attrs["scheme"] == "kt" and ds.attrs["cells"] == 64
        # The documented invariant, read back: N(t) = N0 e^{-At} to round-off.
        n0 = float(ds["N"][0])
        np.testing.assert_allclose(ds["N"].values, n0 * np.exp(-0.1 * ds["time"].values), rtol=1e-12)
    # A block opens whole over (member, output, s).
    block = xr.open_dataset(path, group="blocks/0", engine="h5netcdf")
    assert block.sizes == {"member": 4, "output": 5, "s": 64}
    assert block["rho"].dims == ("member", "output", "s") and list(block["id"].values) == ids
    tree = xr.open_datatree(path, engine="h5netcdf")
    assert set(tree["blocks"].children) == {"0"}


def test_values_are_what_the_solver_reported(tool, tmp_path):
    scene = tmp_path / "circle.yaml"
    scene.write_text(CIRCLE)
    out = tool("run", scene, "-o", "circle.h5").stdout
    steps = int(float(re.search(r"^steps\s+(\S+)", out, re.M).group(1)))
    length = float(re.search(r"^L\s+(\S+) mm final", out, re.M).group(1))
    area = float(re.search(r"^A_T\s+(\S+) mm\^2 final", out, re.M).group(1))
    rid = re.search(r"^run\s+(r[0-9a-f]{12})", out, re.M).group(1)
    ds = stored.run(tmp_path / "circle.h5", rid)
    assert ds.attrs["steps"] == steps
    assert float(ds["L"][-1]) == pytest.approx(length, rel=1e-6)
    assert float(ds["tissue_area"][-1]) == pytest.approx(area, rel=1e-6)
    # Closed form of the circular pore (model notes): R(t) and rho(t), to the SSP-RK3
    # time-stepping error at 128 cells (5e-7).
    t = ds["time"].values
    radius = np.sqrt(1 - 2 * 0.016 * (1 - np.exp(-0.1 * t)) / 0.1)
    np.testing.assert_allclose(np.hypot(ds["x"], ds["y"]), radius[:, None] * np.ones((1, 128)), rtol=1e-6)
    np.testing.assert_allclose(ds["rho"], (0.016 * np.exp(-0.1 * t) / radius)[:, None] * np.ones((1, 128)), rtol=1e-6)
    np.testing.assert_allclose(ds["kappa"], -1 / np.hypot(ds["x"], ds["y"]), rtol=1e-9)


# The fixture's run whose id revisions 2 and 3 of the Hamilton-Jacobi front changed (the
# cosine under auto), and revisions 5 and 6 of auto (on kt: its assumed order; its time
# check and integrator): (its id in the fixture, its id now).
REVISED = ("r873cd85b3a56", "r580fefe861fa")


@pytest.mark.parametrize("version", [1, 2, 3])
def test_older_layouts_are_still_read_and_unknown_newer_layouts_refused(sweep_file, tool, tmp_path, version):
    """tests/fixtures/layout3/layout3.h5 was written by the binary of layout 3 (one group
    per run; layouts 1 and 2 have the same, less what 2 and 3 added): this build checks
    it, merges it and resumes from it with nothing recomputed, and what it writes holds
    every number of it bit for bit (scripts/compare_layouts.py); a file of a newer layout
    is refused by name, not misread."""
    from compare_layouts import differences

    old = tmp_path / "old.h5"
    shutil.copy(FIXTURE / "layout3.h5", old)
    shutil.copy(FIXTURE / "layout3.yaml", tmp_path / "layout3.yaml")
    with h5py.File(old, "r+") as f:
        f.attrs["layout_version"] = version
    out = tool("check", old).stdout
    assert "result: ok" in out and "4 runs" in out, out
    # Revision 2 of the Hamilton-Jacobi front changed the trench's numbers under auto, and
    # so its id (REVISED): merge, which re-expands the stored manifest, finds that run
    # missing and says which; a resume recomputes it alone.
    proc = tool("merge", old, "-o", "merged.h5", check=False)
    assert proc.returncode == 2 and f"1 of 4 runs are missing from the shards: {REVISED[1]}" in proc.stderr, proc.stderr
    out = tool("run", "layout3.yaml", "-o", old)
    assert "computed     1 runs, reused 3" in out.stdout
    with h5py.File(old, "r") as f:
        assert f.attrs["layout_version"] == 5
    diffs, counts = differences(FIXTURE / "layout3.h5", old, ignore=())
    assert stored.run_differences(diffs, [REVISED[0]], old) == [] and counts["runs"] == 3 and counts["attributes"] > 3 * 35, (diffs, counts)
    newer = tmp_path / "newer.h5"
    shutil.copy(sweep_file[0], newer)
    with h5py.File(newer, "r+") as f:
        f.attrs["layout_version"] = 6
    proc = tool("check", newer, check=False)
    assert proc.returncode == 2
    assert "written with layout version 6, this tool reads 1 to 5" in proc.stderr


def test_a_run_reads_as_its_layout_3_group_did(tool, tmp_path):
    """Layout 4 only moved the numbers: the fixture's runs, rewritten in layout 4 by a
    resume that recomputes nothing and read with scripts/tgplot.run, are what xarray gave
    of their layout-3 groups: the same variables, dimensions, dtypes, bits and
    attributes (wall times too: nothing was computed again). Among them two runs of one
    grid with different outputs (one closes), a `curve` run's components and event, and
    `scheme: auto`'s attributes."""
    new = tmp_path / "new.h5"
    shutil.copy(FIXTURE / "layout3.h5", new)
    shutil.copy(FIXTURE / "layout3.yaml", tmp_path / "layout3.yaml")
    assert "computed     1 runs, reused 3" in tool("run", "layout3.yaml", "-o", new).stdout
    with h5py.File(FIXTURE / "layout3.h5", "r") as f:
        ids = [s.decode() for s in f["id"][:]]
    assert stored.ids(new) == [REVISED[1] if i == REVISED[0] else i for i in ids]
    ids.remove(REVISED[0])
    seen = {"component": False, "event": False, "closed early": False, "auto": False}
    for rid in ids:
        a = xr.open_dataset(FIXTURE / "layout3.h5", group=f"runs/{rid}", engine="h5netcdf").load()
        b = stored.run(new, rid)
        assert set(a.variables) == set(b.variables) and a.sizes == b.sizes, rid
        for v in a.variables:
            x, y = a[v], b[v]
            assert x.dims == y.dims and x.dtype == y.dtype and x.attrs == y.attrs, (rid, v)
            if x.dtype.kind in "OU":
                assert list(x.values) == list(y.values), (rid, v)
            else:
                assert x.values.tobytes() == y.values.tobytes(), (rid, v)
        assert a.attrs.keys() == b.attrs.keys(), rid
        for k, v in a.attrs.items():
            w = b.attrs[k]
            assert type(v) is type(w), (rid, k, v, w)
            assert (v == w) if isinstance(v, str) else np.asarray(v).tobytes() == np.asarray(w).tobytes(), (rid, k)
        for case, here in [("component", "component" in a), ("event", a.sizes.get("event", 0) > 0),
                           ("closed early", a.sizes["time"] < 5), ("auto", "auto_ladder" in a.attrs)]:
            seen[case] |= here
    assert all(seen.values()), seen


HOURGLASS = """\
name: hourglass
geometry: {shape: outline, points: [[0, 0], [1, 0], [1, 0.4], [1.4, 0.4], [1.4, 0], [2.4, 0], [2.4, 1], [1.4, 1], [1.4, 0.6], [1, 0.6], [1, 1], [0, 1]]}
physics: {diffusivity: 0.001, depletion_rate: 0.05}
numerics: {scheme: curve, cells: 256}
time: {end: 30, output_interval: 0.5}
"""


def test_a_front_that_pinches_stores_its_voids_and_events(tool, tmp_path):
    """A `curve` run labels each point with its void (`component`) and lists the front's
    changes of topology over `event`; xarray opens both with named dimensions, and the
    stored events close the cell balance: N = N0 e^(-At) - sum of cells e^(-A(t - t_k))."""
    (tmp_path / "h.yaml").write_text(HOURGLASS)
    tool("run", "h.yaml", "-o", "h.h5", "-q")
    (rid,) = planned_ids(tool, tmp_path / "h.yaml")
    ds = stored.run(tmp_path / "h.h5", rid)
    assert ds["component"].dims == ("time", "s") and ds["component"].shape == ds["x"].shape
    assert ds["event_time"].dims == ("event",)
    kinds = list(ds["event_kind"].values)
    assert kinds[0] == "pinch" and set(kinds[1:]) <= {"closed"}, kinds
    assert ds.attrs["outcome"] == "pore_closed"
    # Two voids from the pinch until one is dropped as closed (or both close at once).
    voids = ds["component"].max("s") + 1
    t_pinch = float(ds["event_time"][0])
    t_closed = float(ds["event_time"][1]) if len(kinds) > 1 else ds.attrs["outcome_time"]
    np.testing.assert_array_equal(voids, np.where((ds.time >= t_pinch) & (ds.time < t_closed), 2, 1))
    assert abs(float(ds["event_y"][0]) - 0.5) < 1e-3
    t = ds["time"].values
    lost = sum(c * np.exp(-0.05 * (t - tk)) * (t >= tk)
               for tk, c in zip(ds["event_time"].values, ds["event_cells"].values))
    n0 = float(ds["N"][0])
    np.testing.assert_allclose(ds["N"].values, n0 * np.exp(-0.05 * t) - lost, rtol=1e-12)
    assert float(ds["cell_number_error"].max()) < 1e-12
    with h5py.File(tmp_path / "h.h5", "r") as f:
        assert f.attrs["layout_version"] == 5
    # `check` recomputes the balance with the stored events.
    out = tool("check", "h.h5").stdout
    assert "result: ok" in out
    assert float(re.search(r"worst cell-number error (\S+)", out).group(1)) < 1e-12


def test_a_reduced_run_stores_the_whole_interface(tool, tmp_path):
    """`numerics.symmetry: true` solves one sector, but the file holds the same datasets
    over the whole interface as the full solve, agreeing to round-off."""
    text = ("geometry: {shape: hexagon, perimeter: 9}\nphysics: {diffusivity: 0.005}\n"
            "numerics: {scheme: kt, cells: 192, symmetry: %s}\ntime: {end: 5, output_interval: 1}\n")
    for flag in ["false", "true"]:
        (tmp_path / f"{flag}.yaml").write_text(text % flag)
        tool("run", f"{flag}.yaml", "-o", f"{flag}.h5", "-q")
    runs = {}
    for flag in ["false", "true"]:
        (rid,) = stored.ids(tmp_path / f"{flag}.h5")
        g = stored.run(tmp_path / f"{flag}.h5", rid)
        runs[flag] = {k: g[k].values for k in list(FIELDS) + list(SERIES)}
        runs[flag]["copies"] = g.attrs["symmetry_copies"]
    # 6 rotational sectors, each solved as one mirror half: 12 solved sectors of 16 cells.
    assert runs["false"]["copies"] == 1 and runs["true"]["copies"] == 12
    for k in list(FIELDS) + list(SERIES):
        assert runs["true"][k].shape == runs["false"][k].shape, k
        # κ on the straight sides is round-off (±1e-13 /mm) in both.
        atol = 1e-10 if k == "kappa" else 1e-13
        np.testing.assert_allclose(runs["true"][k], runs["false"][k], rtol=1e-10, atol=atol, err_msg=k)


def test_an_auto_run_says_what_it_picked(tool, tmp_path):
    """`scheme: auto` runs carry the documented auto_* attributes; fixed runs do not."""
    (tmp_path / "a.yaml").write_text(
        "geometry: {shape: square, perimeter: 9}\nphysics: {diffusivity: 0.005}\n"
        "numerics: {scheme: auto, tolerance: 1e-2}\ntime: {end: 2, output_interval: 1}\n")
    tool("run", "a.yaml", "-o", "a.h5", "-q")
    (a,) = stored.attrs(tmp_path / "a.h5").values()
    for name in RUN_ATTRS + AUTO_ATTRS:
        assert name in a, name
    assert a["auto_tolerance"] == 1e-2 and a["auto_met"] == 1
    assert 0 < a["auto_error_estimate"] <= 1e-2
    # A square: 4 rotational sectors, each solved as a mirror half.
    assert a["symmetry_copies"] == 8
    assert a["cells"] == int(a["auto_ladder"].split()[-1].split(":")[0])


def test_a_hamilton_jacobi_run_says_so(tool, tmp_path):
    """`front: hamilton-jacobi` runs carry `front`; runs on the paper's front do not (their
    attributes, like their ids, are those of earlier versions)."""
    (tmp_path / "f.yaml").write_text(
        "geometry: {shape: square, perimeter: 9}\nphysics: {diffusivity: 0.005}\n"
        "numerics: {scheme: kt, cells: 64, front: [slope, hamilton-jacobi]}\n"
        "time: {end: 2, output_interval: 1}\n")
    tool("run", "f.yaml", "-o", "f.h5", "-q")
    attrs = stored.attrs(tmp_path / "f.h5").values()
    assert sorted(a.get("front", "absent") for a in attrs) == ["absent", "hamilton-jacobi"]
    for a in attrs:
        for name in RUN_ATTRS:
            assert name in a, name


def test_the_summary_stacks_every_runs_series_over_run_and_time(sweep_file, tool, tmp_path):
    """One open gives every run's N, L, tissue_area and cell_number_error over (run, time),
    the varying parameters and the outcome as coordinates on `run`, the final values in the
    summary, and (scripts/tgplot.grid) named dimensions for a full grid."""
    import sys
    from pathlib import Path

    path, manifest = sweep_file
    summary = xr.open_dataset(path, engine="h5netcdf")
    for name in SERIES:
        assert summary[name].dims == ("run", "time")
    assert {"diffusivity", "shape", "outcome"} <= set(summary.coords)
    assert "depletion_rate" not in summary.coords, "the same for every run: no coordinate"
    for k, rid in enumerate(summary["id"].values):
        ds = stored.run(path, rid)
        for name in SERIES:
            np.testing.assert_array_equal(summary[name][k].sel(time=ds.time).values, ds[name].values)
        for name in ["L", "N", "tissue_area"]:
            assert float(summary[f"{name}_final"][k]) == float(ds[name][-1])
    sys.path.insert(0, str(Path(__file__).resolve().parents[2] / "scripts"))
    from tgplot import grid

    g = grid(summary, "shape", "diffusivity")
    assert g["L"].sizes == {"time": 5, "shape": 2, "diffusivity": 2}
    # Runs with different output times: the union, NaN where a run has no output.
    (tmp_path / "two.yaml").write_text(
        "geometry: {shape: circle, radius: [0.2, 1.0]}\nphysics: {diffusivity: 0.001}\n"
        "numerics: {scheme: kt, cells: 64}\ntime: {end: 20, output_interval: 5}\n")
    tool("run", "two.yaml", "-o", "two.h5", "-q")
    two = xr.open_dataset(tmp_path / "two.h5", engine="h5netcdf").sortby("outcome_time")
    # Its last output: the last state that passed every check, just before closure.
    closes = float(two["time"].where(np.isfinite(two["L"][0])).max())
    # The small circle closes at R0 / (2 v0) = 6.25 days (R² = R0² − 2 v0 R0 t).
    assert list(two["outcome"].values) == ["pore_closed", "completed"] and 5 < closes < 10
    np.testing.assert_allclose(two["time"].values, [0, 5, closes, 10, 15, 20])
    assert np.isnan(two["L"].sel(time=[10, 15, 20])[0]).all() and np.isnan(two["L"].sel(time=closes)[1])
    assert np.isfinite(two["L"][1].sel(time=[0, 5, 10, 15, 20])).all()
