"""`tissuegrowth fit`: the error map eps(A, D) = alpha eps_PTA + eps_kappa on the shipped
synthetic data recovers the (A, D) the data were made at; data made off the grid and at
a finer resolution than the fit's runs put the minimiser in the grid cell of their truth,
and the continuous estimate far closer to it; the maps and the estimate are stored as
/fit, readable with xarray; bad data and bad fit settings are refused before anything
runs."""
import os
import shutil
import subprocess
import sys
from pathlib import Path

import h5py
import numpy as np
import pandas as pd
import pytest
import xarray as xr

import stored  # tests/python/stored.py
from conftest import ROOT

MANIFEST = ROOT / "experiments" / "bioscaffold-error-map.yaml"
DATA = ROOT / "experiments" / "data"
AREAS = DATA / "bidan-synthetic-areas.csv"
INTERFACE = DATA / "bidan-synthetic-interface.csv"
OFFGRID = ROOT / "tests" / "fixtures" / "fit"


def truth():
    """The (A, D) the shipped data state they were made at."""
    line = next(l for l in AREAS.read_text().splitlines() if l.startswith("# truth:"))
    kv = dict(p.split("=") for p in line.split(":", 1)[1].split())
    return float(kv["depletion_rate"]), float(kv["diffusivity"])


@pytest.fixture(scope="module")
def fitted(binary, tmp_path_factory):
    out = tmp_path_factory.mktemp("fit") / "map.h5"
    proc = subprocess.run(
        [binary, "fit", MANIFEST, "--data", AREAS, "--interface", INTERFACE, "-o", out, "-q"],
        capture_output=True, text=True,
    )
    assert proc.returncode == 0, proc.stderr
    return out, proc.stdout


def test_the_fit_recovers_the_parameters_the_data_were_made_at(fitted):
    out, stdout = fitted
    a, d = truth()
    with h5py.File(out, "r") as f:
        g = f["fit"]
        assert g.attrs["best_depletion_rate"] == pytest.approx(a, rel=1e-9)
        assert g.attrs["best_diffusivity"] == pytest.approx(d, rel=1e-9)
        # Each part alone: the areas pin A, the interface shapes pin D as well.
        assert g.attrs["best_pta_depletion_rate"] == pytest.approx(a, rel=1e-9)
        assert g.attrs["best_kappa_diffusivity"] == pytest.approx(d, rel=1e-9)
    assert "minimum      A = 0.1 /day, D = 1.0000e-4" in stdout, stdout
    # The manifest asks for the paper's objective: the estimate minimises eps from the
    # grid's minimiser, and its eps is no larger there.
    with h5py.File(out, "r") as f:
        g = f["fit"]
        assert g.attrs["objective"] == "epsilon"
        assert g.attrs["depletion_rate_start"] == g.attrs["best_depletion_rate"]
        assert g.attrs["diffusivity_start"] == g.attrs["best_diffusivity"]
        assert g.attrs["estimate_objective"] <= g.attrs["best_epsilon"]
        assert g.attrs["estimate_epsilon"] == g.attrs["estimate_objective"]
    assert "estimate     minimising epsilon from the grid's best point" in stdout, stdout


def test_the_map_is_a_labelled_xarray_dataset_and_adds_up(fitted):
    out, _ = fitted
    ds = xr.open_dataset(out, group="fit", engine="h5netcdf")
    assert ds.epsilon.dims == ("depletion_rate", "diffusivity")
    assert ds.sizes == {"depletion_rate": 9, "diffusivity": 9}
    alpha = ds.attrs["alpha"]
    ok = ds.excluded == 0
    np.testing.assert_allclose(
        ds.epsilon.where(ok), (alpha * ds.epsilon_pta + ds.epsilon_kappa).where(ok), rtol=1e-12
    )
    # As the paper, alpha is the ratio of the mean parts over the compared points.
    assert alpha == pytest.approx(float(ds.epsilon_kappa.where(ok).mean() / ds.epsilon_pta.where(ok).mean()))
    # The minimiser is a strict minimum against its grid neighbours.
    best = ds.epsilon.where(ok).argmin(...)
    i, j = int(best["depletion_rate"]), int(best["diffusivity"])
    e = ds.epsilon.values
    for di, dj in [(-1, 0), (1, 0), (0, -1), (0, 1)]:
        assert e[i + di, j + dj] > e[i, j]
    # The data are kept verbatim beside the map.
    assert ds.attrs["areas_csv"] == AREAS.read_text()
    assert ds.attrs["interface_csv"] == INTERFACE.read_text()
    with h5py.File(out, "r") as f:
        assert f.attrs["layout_version"] == 5


def test_a_second_fit_replaces_the_first_and_keeps_the_runs(binary, fitted, tmp_path):
    out, _ = fitted
    copy = tmp_path / "map.h5"
    shutil.copy(out, copy)
    proc = subprocess.run(
        [binary, "fit", MANIFEST, "--data", AREAS, "--interface", INTERFACE, "-o", copy, "-q",
         "--alpha", "549.6"],
        capture_output=True, text=True,
    )
    assert proc.returncode == 0, proc.stderr
    assert "0 computed, 324 reused" in proc.stdout
    with h5py.File(copy, "r") as f:
        assert f["fit"].attrs["alpha"] == 549.6
        assert f["fit"].attrs["alpha_rule"] == "given"
        assert len(f["id"]) == 324


def test_the_shipped_data_are_what_the_generator_makes(binary, tmp_path):
    """The synthetic data are the tool's own output plus the stated seeded noise."""
    made_files = generate(binary, tmp_path)
    for name, path in zip(["areas", "interface"], made_files):
        made = path.read_text()
        shipped = (DATA / f"bidan-synthetic-{name}.csv").read_text()
        # The header names the truth file it was made from; the rows must match.
        assert made.splitlines()[1:] == shipped.splitlines()[1:]


def generate(binary, tmp_path, seed=None):
    """Run the generator on the truth manifest into tmp_path (optionally another seed)."""
    h5 = tmp_path / "truth.h5"
    subprocess.run([binary, "run", DATA / "bidan-synthetic-truth.yaml", "-o", h5, "-q"],
                   check=True, capture_output=True)
    text = (ROOT / "scripts" / "make_synthetic_data.py").read_text().replace(
        'OUT = Path(__file__).resolve().parents[1] / "experiments" / "data"', f'OUT = Path("{tmp_path}")')
    if seed is not None:
        text = text.replace("SEED = 20171", f"SEED = {seed}")
    gen = tmp_path / "gen.py"
    gen.write_text(text)
    # It reads the runs with scripts/tgplot.py, beside it in the repository.
    env = {**os.environ, "PYTHONPATH": str(ROOT / "scripts")}
    subprocess.run([sys.executable, gen, h5], check=True, capture_output=True, env=env)
    return tmp_path / "bidan-synthetic-areas.csv", tmp_path / "bidan-synthetic-interface.csv"


@pytest.mark.parametrize("seed", [1, 2, 3])
def test_recovery_does_not_hang_on_one_noise_draw(binary, fitted, tmp_path, seed):
    areas, interface = generate(binary, tmp_path, seed)
    copy = tmp_path / "map.h5"
    shutil.copy(fitted[0], copy)  # the runs are reused; only the data differ
    proc = subprocess.run([binary, "fit", MANIFEST, "--data", areas, "--interface", interface,
                           "-o", copy, "-q"], capture_output=True, text=True)
    assert proc.returncode == 0, proc.stderr
    a, d = truth()
    with h5py.File(copy, "r") as f:
        assert f["fit"].attrs["best_depletion_rate"] == pytest.approx(a, rel=1e-9)
        assert f["fit"].attrs["best_diffusivity"] == pytest.approx(d, rel=1e-9)


AREA_COLUMNS = ["shape", "day", "area_mm2"]
INTERFACE_COLUMNS = ["shape", "day", "x_mm", "y_mm"]


def write_data(truth_h5, out, stride=4):
    """Measurements without noise from the runs of truth_h5: the tissue area on every
    output day, the interface on days 7, 14 and 21 (every stride-th point)."""
    summary = xr.open_dataset(truth_h5, engine="h5netcdf")
    areas, interfaces = [], []
    for rid, shape in zip(summary.id.values, summary.shape.values):
        run = stored.run(truth_h5, rid)
        assert run.attrs["outcome"] == "completed", (rid, shape)
        areas.append(run.tissue_area.sel(time=run.time > 0).to_dataframe().assign(shape=shape))
        traced = run[["x", "y"]].sel(time=[7, 14, 21]).isel(s=slice(None, None, stride))
        interfaces.append(traced.to_dataframe().assign(shape=shape))
    names = {"time": "day", "tissue_area": "area_mm2", "x": "x_mm", "y": "y_mm"}
    paths = out / "areas.csv", out / "interface.csv"
    for frames, path, columns in zip([areas, interfaces], paths, [AREA_COLUMNS, INTERFACE_COLUMNS]):
        pd.concat(frames).reset_index().rename(columns=names)[columns].to_csv(path, index=False)
    return paths


@pytest.fixture(scope="module")
def offgrid(binary, tmp_path_factory):
    """Data made at offgrid-truth.yaml (an (A, D) inside a grid cell, 4x the cells and a
    quarter of the step fraction of the fits' runs), and the fits of the two grids to
    them: {grid name: (its /fit dataset, its runs' summary)}, and the truth's summary."""
    tmp = tmp_path_factory.mktemp("offgrid")
    truth_h5 = tmp / "truth.h5"
    subprocess.run([binary, "run", OFFGRID / "offgrid-truth.yaml", "-o", truth_h5, "-q"],
                   check=True, capture_output=True)
    areas, interface = write_data(truth_h5, tmp)
    fits = {}
    for grid in ["offgrid-grid", "offgrid-finer-grid"]:
        out = tmp / f"{grid}.h5"
        # The profiles (tests/fit_profile.rs, test_fit_uncertainty.py) on the coarse grid
        # only: they are most of a fit's time.
        profiles = [] if grid == "offgrid-grid" else ["--profile-points", "0"]
        proc = subprocess.run([binary, "fit", OFFGRID / f"{grid}.yaml", "--data", areas,
                               "--interface", interface, "-o", out, "-q", *profiles],
                              capture_output=True, text=True)
        assert proc.returncode == 0, proc.stderr
        fits[grid] = (xr.open_dataset(out, group="fit", engine="h5netcdf"),
                      xr.open_dataset(out, engine="h5netcdf"))
    return fits, xr.open_dataset(truth_h5, engine="h5netcdf")


def cell_of(grid, value):
    """The indices of the grid values either side of value, and how far across it lies."""
    i = int(np.searchsorted(grid, value))
    return [i - 1, i], (value - grid[i - 1]) / (grid[i] - grid[i - 1])


def test_an_off_grid_truth_in_finer_data_is_found_in_its_grid_cell(offgrid):
    fits, truth = offgrid
    (a,), (d,) = np.unique(truth.depletion_rate), np.unique(truth.diffusivity)
    for name, (fit, runs) in fits.items():
        # The data are finer than the runs: 1024 cells to 256, and 786-1763 steps to the
        # runs' 34-233 (median 62 on the coarse grid, 71 on the finer).
        (data_cells,), (run_cells,) = np.unique(truth.cells), np.unique(runs.cells)
        assert data_cells == 4 * run_cells
        assert float(truth.steps.min()) > 5 * float(runs.steps.median())  # 786 > 5 x 71 = 355
        assert (fit.excluded == 0).all()  # every grid point compared
        ia, a_frac = cell_of(fit.depletion_rate.values, a)
        jd, d_frac = cell_of(np.log10(fit.diffusivity.values), np.log10(d))
        cell = fit.isel(depletion_rate=ia, diffusivity=jd)
        a_cell, d_cell = list(cell.depletion_rate.values), list(cell.diffusivity.values)
        # The truth lies inside a cell, on no grid line and off its midpoint: 35 % of the
        # way across in A and in log D on the coarse grid, 70 % on the finer.
        for frac in a_frac, d_frac:
            assert 0.2 < frac < 0.8 and abs(frac - 0.5) > 0.1, (name, a_frac, d_frac)
        best = fit.attrs
        assert best["best_depletion_rate"] in a_cell, (name, best["best_depletion_rate"], a_cell)
        assert best["best_diffusivity"] in d_cell, (name, best["best_diffusivity"], d_cell)
        # Each part alone too: eps_PTA (independent of D under the constant law: the area
        # rate is kf0 N(t)) picks A, eps_kappa D. Not eps_kappa's A: its valley runs from
        # low A and high D to high A and low D (here it picks the cell's corners, but at
        # D = 1.5e-3 it picks A = 0.1 on the finer grid, outside [0.08, 0.09]).
        assert best["best_pta_depletion_rate"] in a_cell
        assert best["best_kappa_diffusivity"] in d_cell
        # The minimiser beats every point outside the cell by a factor: measured 1.71 on
        # the coarse grid (31.6 against 54.2 at A = 0.1, D = 1e-4), 1.22 on the finer (17.0
        # against 20.8 at A = 0.09, D = 10^-3.75).
        inside = fit.depletion_rate.isin(a_cell) & fit.diffusivity.isin(d_cell)
        ratio = float(fit.epsilon.where(~inside).min() / fit.epsilon.min())
        assert ratio > {"offgrid-grid": 1.2, "offgrid-finer-grid": 1.05}[name], (name, ratio)


def test_a_finer_fit_grid_moves_the_minimiser_closer_to_an_off_grid_truth(offgrid):
    fits, truth = offgrid
    (a,), (d,) = np.unique(truth.depletion_rate), np.unique(truth.diffusivity)

    def off(name):
        attrs = fits[name][0].attrs
        return abs(attrs["best_depletion_rate"] - a), abs(np.log10(attrs["best_diffusivity"] / d))

    (coarse_a, coarse_d), (fine_a, fine_d) = off("offgrid-grid"), off("offgrid-finer-grid")
    # Measured: A off by 0.007 then 0.003 /day; log10 D off by 0.325 then 0.075: the coarse
    # grid's minimiser (0.08, 1e-3) is its cell's far corner in D (A and D trade off in
    # eps_kappa), the finer grid's (0.09, 10^-3.25) its cell's near corner in both.
    assert fine_a < 0.6 * coarse_a  # 0.003 < 0.0042
    assert fine_d < 0.5 * coarse_d  # 0.075 < 0.16


def test_the_estimate_refines_the_grids_best_point_towards_an_off_grid_truth(offgrid):
    """The continuous estimate (the likelihood, the default objective; free: the grid's A
    and D) from either grid lands far closer to the truth than the grid's best point."""
    fits, truth = offgrid
    (a, ), (d, ) = np.unique(truth.depletion_rate), np.unique(truth.diffusivity)
    searches = {name: xr.open_dataset(fit.encoding["source"], group="fit/search", engine="h5netcdf")
                for name, (fit, _) in fits.items()}
    estimates = []
    for name, (fit, _) in fits.items():
        attrs = fit.attrs
        assert attrs["objective"] == "likelihood"
        assert attrs["free_parameters"] == "depletion_rate diffusivity"
        assert attrs["diffusivity_scale"] == "log" and attrs["depletion_rate_scale"] == "linear"
        grid_a, grid_d = attrs["best_likelihood_depletion_rate"], attrs["best_likelihood_diffusivity"]
        est_a, est_d = attrs["estimate_depletion_rate"], attrs["estimate_diffusivity"]
        assert (attrs["depletion_rate_start"], attrs["diffusivity_start"]) == (grid_a, grid_d)
        # Measured (coarse grid): the grid's best point is 0.007 off in A and 0.325 in
        # log10 D, the estimate 0.00015 and 0.023.
        assert abs(est_a - a) < min(1e-3, abs(grid_a - a) / 5), (name, est_a, grid_a)
        assert abs(np.log10(est_d / d)) < min(0.05, abs(np.log10(grid_d / d)) / 2), (name, est_d, grid_d)
        assert attrs["estimate_converged"] == 1
        assert attrs["estimate_objective"] < attrs["best_neg2_log_likelihood"]
        # The grid's best point run afresh for the search gives the grid's value there,
        # to the last bit: the same runs, through the file or not.
        assert attrs["estimate_start_objective"] == attrs["best_neg2_log_likelihood"]
        # The search's points (group /fit/search): over a named dimension, inside the
        # bounds, the estimate the least of them.
        search = searches[name]
        ev = search.evaluation_objective
        assert ev.dims == ("evaluation",) and ev.size == attrs["estimate_evaluations"]
        for p in ["depletion_rate", "diffusivity"]:
            v = search[f"evaluation_{p}"].values
            assert ((v >= attrs[f"{p}_lower"]) & (v <= attrs[f"{p}_upper"])).all()
        assert float(ev.min()) == attrs["estimate_objective"]
        assert (search.evaluation_v0 == 0.016).all() and attrs["estimate_v0"] == 0.016
        # The likelihood's map is its closed form of the stored residual sums.
        n_a, n_x = attrs["n_area"], attrs["n_distance"]
        closed = (n_a * (np.log(fit.rss_area / n_a) + 1 + np.log(2 * np.pi))
                  + n_x * (np.log(fit.rss_distance / n_x) + 1 + np.log(2 * np.pi)))
        np.testing.assert_allclose(fit.neg2_log_likelihood, closed, rtol=1e-12)
        estimates.append((est_a, est_d))
    # The two grids start the search at different points and end it at the same one.
    (a1, d1), (a2, d2) = estimates
    assert abs(a1 - a2) < 1e-4 and abs(np.log10(d1 / d2)) < 0.01, estimates


@pytest.mark.parametrize("seed", [1, 2, 3])
def test_with_noise_of_the_assumed_kind_the_estimate_holds_and_the_noise_levels_are_found(
        binary, offgrid, tmp_path, seed):
    """The off-grid data plus the likelihood's own noise: areas + N(0, (3e-3 mm^2)^2), each
    traced point moved by N(0, (3 um)^2) in x and in y. The estimate stays near the truth,
    and the estimated noise levels are the noise added combined with the noise-free fit's
    (the runs' discretisation): sigma_x^2 = (3 um)^2 + sigma_x0^2."""
    fits, truth = offgrid
    (a, ), (d, ) = np.unique(truth.depletion_rate), np.unique(truth.diffusivity)
    clean = fits["offgrid-grid"][0]
    source = Path(clean.encoding["source"])
    rng = np.random.default_rng(seed)
    areas, traced = pd.read_csv(source.parent / "areas.csv"), pd.read_csv(source.parent / "interface.csv")
    sigma_a, sigma_x = 3e-3, 3e-3
    areas["area_mm2"] += rng.normal(0, sigma_a, len(areas))
    for c in ["x_mm", "y_mm"]:
        traced[c] += rng.normal(0, sigma_x, len(traced))
    areas.to_csv(tmp_path / "areas.csv", index=False)
    traced.to_csv(tmp_path / "interface.csv", index=False)
    out = tmp_path / "fit.h5"
    shutil.copy(source, out)  # the grid's runs are reused
    proc = subprocess.run([binary, "fit", OFFGRID / "offgrid-grid.yaml", "--data", tmp_path / "areas.csv",
                           "--interface", tmp_path / "interface.csv", "-o", out, "-q", "--profile-points", "0"],
                          capture_output=True, text=True)
    assert proc.returncode == 0, proc.stderr
    with h5py.File(out, "r") as f:
        g = dict(f["fit"].attrs)
    # Measured over seeds 1-5: A off by 0.00016-0.00027, log10 D by 0.008-0.027.
    assert abs(g["estimate_depletion_rate"] - a) < 1e-3, g["estimate_depletion_rate"]
    assert abs(np.log10(g["estimate_diffusivity"] / d)) < 0.06, g["estimate_diffusivity"]
    # 2304 traced points: sigma_x^2 to a few per cent (measured 3.37-3.51 um against
    # sqrt(3^2 + 1.72^2) = 3.46 um); 18 areas: sigma_A^2 only to a factor (chi-square, 18
    # degrees of freedom less those fitted; measured 0.67-1.28 of the expected).
    x0, a0 = clean.attrs["estimate_sigma_distance"], clean.attrs["estimate_sigma_area"]
    assert g["estimate_sigma_distance"] ** 2 == pytest.approx(sigma_x ** 2 + x0 ** 2, rel=0.1)
    assert 0.5 < g["estimate_sigma_area"] / np.hypot(sigma_a, a0) < 1.6, g["estimate_sigma_area"]


@pytest.mark.parametrize(
    "args, expected",
    [
        (["--free", "kf0:1:2"], "unknown free parameter \"kf0\""),
        (["--free", "depletion_rate:0.2:0.1"], "upper bound 0.1 must be above the lower bound 0.2"),
        (["--free", "diffusivity:0:1e-2:log"], "a log scale needs bounds > 0"),
        (["--free", "v0:0.01:0.02", "--free", "v0:0.01:0.03"], "--free names v0 twice"),
        (["--objective", "chi2"], "unknown objective \"chi2\""),
    ],
)
def test_bad_fit_settings_are_refused_before_anything_runs(tool, tmp_path, args, expected):
    shutil.copy(MANIFEST, tmp_path / "m.yaml")
    proc = tool("fit", "m.yaml", "--data", AREAS, "--interface", INTERFACE, "-o", "map.h5", "-q",
                *args, check=False)
    assert proc.returncode == 2, proc.stdout + proc.stderr
    assert expected in proc.stderr, proc.stderr
    assert not (tmp_path / "map.h5").exists()


def test_bad_fit_settings_in_the_manifest_name_file_line_and_key(tool, tmp_path):
    text = MANIFEST.read_text().replace("  objective: epsilon\n",
                                        "  objective: epsilon\n  free:\n    v0: {lower: 0.02, upper: 0.01}\n")
    (tmp_path / "m.yaml").write_text(text)
    line = text.splitlines().index("    v0: {lower: 0.02, upper: 0.01}") + 1
    proc = tool("fit", "m.yaml", "--data", AREAS, "--interface", INTERFACE, "-o", "map.h5", "-q",
                check=False)
    assert proc.returncode == 2
    assert f"m.yaml:{line}:" in proc.stderr and "key `fit.free.v0.upper`" in proc.stderr, proc.stderr
    assert not (tmp_path / "map.h5").exists()


AREA_HEADER = "shape,day,area_mm2\n"


@pytest.mark.parametrize(
    "areas, expected",
    [
        ("shape,day,area\ncircle,7,0.2\n", "areas.csv:1: column `area_mm2`: missing from the header"),
        (AREA_HEADER + "circle,7,big\n", "areas.csv:2: column `area_mm2`: `big` is not a number"),
        (AREA_HEADER + "circle,7,0.2\ncircle,7,0.3\n", "areas.csv:3: a second row for shape `circle` on day 7"),
        (AREA_HEADER + "hexagon,7,0.2\n", "areas.csv:2: column `shape`: shape `hexagon` has no run in the manifest"),
        (AREA_HEADER + "circle,30,0.2\n", "areas.csv:2: column `day`: day 30 is after the end time"),
        (AREA_HEADER + "circle,-7,0.2\n", "areas.csv:2: column `day`: must be ≥ 0"),
        ("# only a comment\n", "areas.csv: no header row"),
    ],
)
def test_bad_data_are_refused_naming_file_line_and_column(tool, tmp_path, areas, expected):
    (tmp_path / "areas.csv").write_text(areas)
    shutil.copy(MANIFEST, tmp_path / "m.yaml")
    proc = tool("fit", "m.yaml", "--data", "areas.csv", "--interface", INTERFACE, "-o", "map.h5", "-q",
                check=False)
    assert proc.returncode == 2, proc.stdout + proc.stderr
    assert expected in proc.stderr, proc.stderr
    # Found before anything runs, those against the manifest too.
    assert not (tmp_path / "map.h5").exists()


def test_a_split_interface_is_refused(tool, tmp_path):
    lines = INTERFACE.read_text().splitlines(keepends=True)
    header = [l for l in lines if l.startswith("#") or l.startswith("shape")]
    rows = [l for l in lines if l not in header]
    # Move the first point of the first interface to the end: its points are no longer together.
    (tmp_path / "i.csv").write_text("".join(header + rows[1:] + rows[:1]))
    shutil.copy(MANIFEST, tmp_path / "m.yaml")
    proc = tool("fit", "m.yaml", "--data", AREAS, "--interface", "i.csv", "-o", "map.h5", "-q", check=False)
    assert proc.returncode == 2
    assert "resume here after other rows" in proc.stderr, proc.stderr
    assert not (tmp_path / "map.h5").exists()


LABELLED = """\
name: labelled
geometry:
  - {shape: outline, label: SMALL, scale: 0.001, points: [[0, 0], [700, 0], [700, 700], [0, 700]]}
  - {shape: outline, label: LARGE, scale: 0.001, points: [[0, 0], [1000, 0], [1000, 1000], [0, 1000]]}
physics:
  depletion_rate: DEPLETION
  diffusivity: 0.001
numerics: {scheme: kt, front: hamilton-jacobi, integrator: imex-ssp2, cells: 64}
time: {end: 14, output_times: [7, 14]}
"""


def test_data_rows_name_labelled_pores(binary, tool, tmp_path):
    """Two pores of one shape type join one fit by their labels; a label no run has is
    refused with its file and line."""
    (tmp_path / "truth.yaml").write_text(LABELLED.replace("DEPLETION", "0.1"))
    (tmp_path / "grid.yaml").write_text(LABELLED.replace("DEPLETION", "[0.05, 0.1, 0.15]"))
    tool("run", "truth.yaml", "-o", "truth.h5")
    areas, traced = ["shape,day,area_mm2"], ["shape,day,x_mm,y_mm"]
    for rid in stored.ids(tmp_path / "truth.h5"):
        g = stored.run(tmp_path / "truth.h5", rid)
        label = g.attrs["label"]
        for t, a in zip(g["time"].values, g["tissue_area"].values):
            if t > 0:
                areas.append(f"{label},{t:g},{float(a)!r}")
        for x, y in zip(g["x"].values[-1], g["y"].values[-1]):
            traced.append(f"{label},14,{float(x)!r},{float(y)!r}")
    (tmp_path / "areas.csv").write_text("\n".join(areas) + "\n")
    (tmp_path / "interface.csv").write_text("\n".join(traced) + "\n")
    out = tool("fit", "grid.yaml", "--data", "areas.csv", "--interface", "interface.csv",
               "-o", "fit.h5", "-q").stdout
    with h5py.File(tmp_path / "fit.h5", "r") as f:
        assert f["fit"].attrs["best_depletion_rate"] == pytest.approx(0.1)
    labels = {a["label"] for a in stored.attrs(tmp_path / "fit.h5").values()}
    assert labels == {"SMALL", "LARGE"}, out
    (tmp_path / "areas.csv").write_text("shape,day,area_mm2\nMEDIUM,7,0.1\n")
    proc = tool("fit", "grid.yaml", "--data", "areas.csv", "--interface", "interface.csv",
                "-o", "fit.h5", "-q", check=False)
    assert proc.returncode == 2
    assert "areas.csv:2: column `shape`: shape `MEDIUM` has no run in the manifest (its shapes: LARGE, SMALL)" in proc.stderr, proc.stderr
