"""`tissuegrowth fit`'s uncertainty through the command line: the profiles and their 95 %
intervals, printed as `A = 0.0927 1/day [0.0917, 0.0936]` and stored in /fit over named
dimensions that xarray opens; a held-out day's areas predicted with intervals; a bad
held-out day refused before anything runs, naming the manifest's line and column."""
import re

import h5py
import numpy as np
import pytest
import xarray as xr

import stored  # tests/python/stored.py

SCENE = """\
name: pores
geometry:
  - {shape: outline, label: SMALL, scale: 0.001, points: [[0, 0], [700, 0], [700, 700], [0, 700]]}
  - {shape: outline, label: LARGE, scale: 0.001, points: [[0, 0], [1000, 0], [1000, 1000], [0, 1000]]}
physics:
  secretion_law: constant
  depletion_rate: DEPLETION
  diffusivity: DIFFUSIVITY
numerics: {scheme: kt, front: hamilton-jacobi, integrator: imex-ssp2, cells: 64}
time: {end: 14, output_times: [7, 14]}
"""
FIT = """\
fit:
  free:
    depletion_rate: {lower: 0.04, upper: 0.2}
    diffusivity: {lower: 1e-5, upper: 1e-1, scale: log}
  hold_out: {day: 14}
"""


def scene(a, d):
    return SCENE.replace("DEPLETION", a).replace("DIFFUSIVITY", d)


@pytest.fixture(scope="module")
def fitted(binary, tmp_path_factory):
    """Data made at A = 0.093, D = 2.2e-3 with seeded Gaussian noise (areas 3e-3 mm^2,
    points 5 um in x and y), fitted on day 7 with day 14 held out."""
    import subprocess
    tmp = tmp_path_factory.mktemp("uncertainty")
    (tmp / "truth.yaml").write_text(scene("0.093", "2.2e-3"))
    (tmp / "grid.yaml").write_text(scene("[0.06, 0.1, 0.14]", "[1e-4, 1e-3, 1e-2]") + FIT)
    subprocess.run([binary, "run", "truth.yaml", "-o", "truth.h5", "-q"], cwd=tmp, check=True, capture_output=True)
    rng = np.random.default_rng(11)
    areas, traced = ["shape,day,area_mm2"], ["shape,day,x_mm,y_mm"]
    for rid in stored.ids(tmp / "truth.h5"):
        g = stored.run(tmp / "truth.h5", rid)
        label = g.attrs["label"]
        for k, t in enumerate(g["time"].values):
            if t > 0:
                areas.append(f"{label},{t:g},{float(g['tissue_area'].values[k] + rng.normal(0, 3e-3))!r}")
                for x, y in zip(g["x"].values[k][::2], g["y"].values[k][::2]):
                    traced.append(f"{label},{t:g},{float(x + rng.normal(0, 5e-3))!r},{float(y + rng.normal(0, 5e-3))!r}")
    (tmp / "areas.csv").write_text("\n".join(areas) + "\n")
    (tmp / "interface.csv").write_text("\n".join(traced) + "\n")
    proc = subprocess.run([binary, "fit", "grid.yaml", "--data", "areas.csv", "--interface", "interface.csv",
                           "-o", "fit.h5", "-q"], cwd=tmp, capture_output=True, text=True)
    assert proc.returncode == 0, proc.stderr
    return tmp, proc.stdout


def test_intervals_are_printed_with_units_and_stored(fitted):
    tmp, stdout = fitted
    out = tmp / "fit.h5"
    lines = {m.group(1): m for m in re.finditer(
        r"^  (A|D) = (\S+) (\S+) \[(\S+), (\S+)\]   \((\d+) points", stdout, re.M)}
    assert set(lines) == {"A", "D"}, stdout
    assert lines["A"].group(3) == "1/day" and lines["D"].group(3) == "mm²/day"
    fit = xr.open_dataset(out, group="fit", engine="h5netcdf")
    for symbol, name, truth in [("A", "depletion_rate", 0.093), ("D", "diffusivity", 2.2e-3)]:
        m = lines[symbol]
        lo, hi = fit.attrs[f"lower_{name}"], fit.attrs[f"upper_{name}"]
        assert fit.attrs[f"lower_{name}_open"] == 0 and fit.attrs[f"upper_{name}_open"] == 0
        # The printed ends are the stored ones, rounded.
        assert float(m.group(4)) == pytest.approx(lo, rel=1e-2)
        assert float(m.group(5)) == pytest.approx(hi, rel=1e-2)
        assert lo < fit.attrs[f"estimate_{name}"] < hi
        assert lo < truth < hi, (name, lo, hi)
        # The profile over its named dimension: at least 15 points, increasing, its
        # minimum at the estimate, the interval's ends where it crosses the threshold.
        p = xr.open_dataset(out, group=f"fit/profile/{name}", engine="h5netcdf")
        assert p.neg2_log_likelihood.dims == ("profile_point",)
        assert p.sizes["profile_point"] == int(m.group(6)) >= 15
        assert (np.diff(p.value) > 0).all()
        assert float(p.delta_neg2_log_likelihood.min()) == pytest.approx(0, abs=0.05)
        at = int(np.argmin(np.abs(p.value.values - fit.attrs[f"estimate_{name}"])))
        assert p.neg2_log_likelihood[at] == fit.attrs["estimate_neg2_log_likelihood"]
        inside = p.value.where(p.delta_neg2_log_likelihood <= fit.attrs["profile_threshold"], drop=True)
        assert lo < float(inside.min()) and float(inside.max()) < hi
        other = {"depletion_rate": "diffusivity", "diffusivity": "depletion_rate"}[name]
        assert p[other].dims == ("profile_point",) and p.attrs["lower_end"] == "closed"
    assert fit.attrs["runs_asked"] == fit.attrs["runs_computed"] + fit.attrs["cache_hits"]
    assert fit.attrs["cache_hits"] > 0
    assert re.search(r"^runs +\d+ pore runs asked for .*: \d+ made, \d+ from the cache", stdout, re.M), stdout


def test_the_held_out_days_areas_are_predicted_with_intervals(fitted):
    tmp, stdout = fitted
    fit = xr.open_dataset(tmp / "fit.h5", group="fit", engine="h5netcdf")
    pred = xr.open_dataset(tmp / "fit.h5", group="fit/prediction", engine="h5netcdf")
    assert pred.measured.dims == ("held_out",) and pred.sizes["held_out"] == 2
    assert sorted(pred.shape.values) == ["LARGE", "SMALL"]
    assert (pred.day == 14).all() and fit.attrs["hold_out_day"] == 14
    # Only day 7 was fitted.
    assert fit.attrs["area_days"] == "LARGE:7 SMALL:7"
    assert (pred.confidence_lower <= pred.predicted).all() and (pred.predicted <= pred.confidence_upper).all()
    assert (pred.confidence_upper > pred.confidence_lower).all()
    noise = pred.attrs["z"] * fit.attrs["estimate_sigma_area"]
    np.testing.assert_allclose(pred.prediction_upper - pred.confidence_upper, noise, rtol=1e-12)
    inside = (pred.measured >= pred.prediction_lower) & (pred.measured <= pred.prediction_upper)
    assert (inside == pred.inside).all()
    n = int(inside.sum())
    assert fit.attrs["held_out_inside"] == n == pred.attrs["n_inside"]
    assert f"held out     day 14: {n} of 2 measured areas inside their 95 % prediction intervals" in stdout


@pytest.mark.parametrize("fit, expected", [
    ("fit:\n  hold_out: {day: 21}\n",
     "grid.yaml:12:14: key `fit.hold_out.day`: no measured area of areas.csv is on day 21 to hold out (its days: 7, 14)"),
    ("fit:\n  hold_out:\n    day: -1\n", "grid.yaml:13:5: key `fit.hold_out.day`: expected a day ≥ 0, got -1"),
    ("fit:\n  profile: {points: 2}\n", "grid.yaml:12:13: key `fit.profile.points`: a profile needs at least 5 points"),
])
def test_bad_uncertainty_settings_are_refused_before_anything_runs(fitted, tool, tmp_path, fit, expected):
    data = fitted[0]
    for name in ["areas.csv", "interface.csv"]:
        (tmp_path / name).write_text((data / name).read_text())
    (tmp_path / "grid.yaml").write_text(scene("[0.06, 0.1, 0.14]", "[1e-4, 1e-3, 1e-2]") + fit)
    proc = tool("fit", "grid.yaml", "--data", "areas.csv", "--interface", "interface.csv", "-o", "fit.h5", "-q",
                check=False)
    assert proc.returncode == 2, proc.stdout + proc.stderr
    assert expected in proc.stderr, proc.stderr
    assert not (tmp_path / "fit.h5").exists()


def test_the_command_line_holds_out_and_sizes_the_profiles(fitted, tool, tmp_path):
    data = fitted[0]
    for name in ["areas.csv", "interface.csv"]:
        (tmp_path / name).write_text((data / name).read_text())
    (tmp_path / "grid.yaml").write_text(scene("[0.06, 0.1, 0.14]", "[1e-4, 1e-3, 1e-2]"))
    proc = tool("fit", "grid.yaml", "--data", "areas.csv", "--interface", "interface.csv", "-o", "fit.h5", "-q",
                "--hold-out-day", "7", "--profile-points", "0")
    assert "\nintervals " not in proc.stdout and "held out     day 7: " in proc.stdout, proc.stdout
    with h5py.File(tmp_path / "fit.h5", "r") as f:
        assert "profile" not in f["fit"] and f["fit/prediction"].attrs["hold_out_day"] == 7
        # Without profiles the band is the estimate alone: the interval is the noise's.
        p = f["fit/prediction"]
        np.testing.assert_array_equal(p["confidence_lower"][:], p["confidence_upper"][:])
    bad = tool("fit", "grid.yaml", "--data", "areas.csv", "--interface", "interface.csv", "-o", "f2.h5", "-q",
               "--profile-points", "4", check=False)
    assert bad.returncode == 2 and "--profile-points: a profile needs at least 5 points" in bad.stderr
