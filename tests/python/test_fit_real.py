"""The real-data fit (`make fit-real`): the shipped measurements are what
scripts/scaffold_data.py makes of the traced outlines; bad data are refused against the
manifest of the 41 pores before anything runs, naming file, line and column; and the
whole chain (fit, the estimate as a manifest, its run, the figures, the report's table)
works on a few of the pores."""
import re
import shutil
import subprocess
import sys

import h5py
import numpy as np
import pandas as pd
import pytest
import xarray as xr

from conftest import ROOT

PORES = ROOT / "experiments" / "data" / "scaffold-pores"
MANIFEST = ROOT / "experiments" / "fit" / "scaffold-pores.yaml"
SCRIPTS = ROOT / "scripts"


def copy_outlines(to):
    to.mkdir()
    for f in PORES.glob("*_CRS500*.dat"):
        shutil.copy(f, to)
    return to


def test_the_shipped_measurements_are_what_the_script_makes_of_the_outlines(tmp_path):
    made = copy_outlines(tmp_path / "pores")
    subprocess.run([sys.executable, SCRIPTS / "scaffold_data.py", made], check=True, capture_output=True)
    for name in ("areas.csv", "interface.csv"):
        assert (made / name).read_text() == (PORES / name).read_text(), name


def test_the_measurements_are_the_outlines_areas_and_points():
    areas = pd.read_csv(PORES / "areas.csv", comment="#")
    assert len(areas) == 41
    assert sorted(areas.day.unique()) == [7, 14]
    assert (areas.day == 7).sum() == 26
    np.testing.assert_allclose(areas.area_mm2, areas.pore_area_mm2 - areas.void_area_mm2, atol=2e-9)
    # Against the authors' own summary (dataset.csv, "µm²"): the same outlines up to one
    # length scale. Its areas are 0.834 of the outlines' (lengths 0.913): the two use
    # different calibrations, stated in the data's README and docs/fitting.md.
    theirs = pd.read_csv(PORES / "dataset.csv")
    theirs["shape"] = [f"CRS500DAY{r.Day}IMAGE{r.imageIndex}PORE{r.poreIndex}" for r in theirs.itertuples()]
    both = areas.merge(theirs, on="shape", validate="one_to_one")
    assert len(both) == 41
    for ours, summary in (("pore_area_mm2", "poreArea"), ("void_area_mm2", "voidArea")):
        ratio = both[summary] * 1e-6 / both[ours]
        assert ratio.median() == pytest.approx(0.834, abs=0.001), summary
        assert (ratio / ratio.median() - 1).abs().max() < 0.011, summary
    rows = pd.read_csv(PORES / "interface.csv", comment="#")
    # Every VOID point once, the closing repeat dropped.
    for label in areas["shape"]:
        traced = np.loadtxt(PORES / f"VOID_{label}.dat") * 1e-3
        ours = rows[rows["shape"] == label][["x_mm", "y_mm"]].to_numpy()
        np.testing.assert_allclose(ours, traced[:-1], atol=5e-7)


def test_an_outline_that_is_not_numbers_is_refused_with_its_line(tmp_path):
    made = copy_outlines(tmp_path / "pores")
    void = made / "VOID_CRS500DAY7IMAGE3PORE1.dat"
    lines = void.read_text().splitlines()
    lines[4] = "302.8 abc"
    void.write_text("\n".join(lines) + "\n")
    proc = subprocess.run([sys.executable, SCRIPTS / "scaffold_data.py", made], capture_output=True, text=True)
    assert proc.returncode != 0
    assert f"{void}:5: expected two numbers" in proc.stderr, proc.stderr
    assert not (made / "areas.csv").exists()


def local_manifest(tmp_path, text=None):
    """The real manifest in tmp_path, its outline paths made absolute."""
    text = (text or MANIFEST.read_text()).replace("file: ../data/scaffold-pores/", f"file: {PORES}/")
    (tmp_path / "m.yaml").write_text(text)
    return tmp_path / "m.yaml"


def data_copy(tmp_path, edit=lambda rows: rows, name="areas.csv"):
    lines = (PORES / name).read_text().splitlines()
    (tmp_path / name).write_text("\n".join(edit(lines)) + "\n")
    return tmp_path / name


def refused(tool, tmp_path, areas, interface, manifest=None):
    manifest = manifest or local_manifest(tmp_path)
    proc = tool("fit", manifest, "--data", areas, "--interface", interface, "-o", "fit.h5", "-q", check=False)
    assert proc.returncode == 2, proc.stdout + proc.stderr
    assert not (tmp_path / "fit.h5").exists(), "refused only after running"
    return proc.stderr


def test_a_row_of_an_unknown_pore_is_refused_before_anything_runs(tool, tmp_path):
    areas = data_copy(tmp_path, lambda rows: rows + ["CRS500DAY7IMAGE9PORE99,7,0.05,0.3,0.25"])
    line = len((PORES / "areas.csv").read_text().splitlines()) + 1
    err = refused(tool, tmp_path, areas, PORES / "interface.csv")
    assert f"areas.csv:{line}: column `shape`: shape `CRS500DAY7IMAGE9PORE99` has no run in the manifest" in err, err
    assert "… (41 in all)" in err, err


def test_a_day_beyond_the_runs_end_is_refused_before_anything_runs(tool, tmp_path):
    areas = data_copy(tmp_path, lambda rows: [re.sub(r",14,", ",15,", r, count=1) for r in rows])
    err = refused(tool, tmp_path, areas, PORES / "interface.csv")
    assert re.search(r"areas\.csv:5: column `day`: day 15 is after the end time of run r[0-9a-f]+ \(14 days\)", err), err


def test_a_pore_without_data_is_refused_naming_its_line_and_column(tool, tmp_path):
    drop = "CRS500DAY7IMAGE4PORE3"
    areas = data_copy(tmp_path, lambda rows: [r for r in rows if not r.startswith(drop + ",")])
    interface = data_copy(tmp_path, lambda rows: [r for r in rows if not r.startswith(drop + ",")], "interface.csv")
    manifest = local_manifest(tmp_path)
    lines = manifest.read_text().splitlines()
    line = next(i for i, l in enumerate(lines, 1) if f"label: {drop}," in l)
    column = lines[line - 1].index("label:") + 1
    err = refused(tool, tmp_path, areas, interface, manifest)
    assert f"m.yaml:{line}:{column}: pore `{drop}` has no data" in err, err


def test_an_outline_file_that_cannot_be_read_is_refused_naming_its_line(tool, tmp_path):
    text = MANIFEST.read_text().replace("PORE_CRS500DAY7IMAGE3PORE1.dat", "PORE_CRS500DAY7IMAGE3PORE1.txt")
    manifest = local_manifest(tmp_path, text)
    line = next(i for i, l in enumerate(manifest.read_text().splitlines(), 1) if "IMAGE3PORE1.txt" in l)
    err = refused(tool, tmp_path, PORES / "areas.csv", PORES / "interface.csv", manifest)
    assert re.search(rf"m\.yaml:{line}:\d+: key `geometry\.file`: cannot read .*PORE_CRS500DAY7IMAGE3PORE1\.txt", err), err


FEW = ["CRS500DAY7IMAGE3PORE1", "CRS500DAY7IMAGE3PORE5", "CRS500DAY7IMAGE4PORE1", "CRS500DAY7IMAGE4PORE6",
       "CRS500DAY14IMAGE10PORE1", "CRS500DAY14IMAGE12PORE2"]


def few_pores(tmp_path):
    """The real manifest cut to six pores (four of day 7, two of day 14), cheap numerics,
    small grid and profiles, and the data of those pores."""
    text = MANIFEST.read_text()
    kept = [l for l in text.splitlines() if not l.startswith("  - {shape: outline") or any(f"label: {p}," in l for p in FEW)]
    text = "\n".join(kept).replace("cells: 256", "cells: 64").replace("profile: {points: 15}", "profile: {points: 5}")
    text = re.sub(r"^  depletion_rate: \[.*\]$", "  depletion_rate: [0.05, 0.1]", text, flags=re.M)
    text = re.sub(r"^  diffusivity: \{.*\}$", "  diffusivity: [1e-4, 1e-3]", text, flags=re.M)
    manifest = local_manifest(tmp_path, text)
    keep = lambda rows: [r for r in rows if not re.match(r"CRS500", r) or r.split(",")[0] in FEW]  # noqa: E731
    return manifest, data_copy(tmp_path, keep), data_copy(tmp_path, keep, "interface.csv")


def test_the_whole_chain_runs_on_a_few_pores(tool, binary, tmp_path):
    manifest, areas, interface = few_pores(tmp_path)
    out = tool("fit", manifest, "--data", areas, "--interface", interface, "-o", "fit.h5", "-q").stdout
    assert "held out     day 14:" in out, out
    with h5py.File(tmp_path / "fit.h5", "r") as f:
        assert f["fit/prediction"].attrs["n_held_out"] == 2
        assert f["fit"].attrs["n_area"] == 4
        assert f["fit"].attrs["free_parameters"] == "v0 depletion_rate diffusivity"
    est = tmp_path / "estimate.yaml"
    subprocess.run([sys.executable, SCRIPTS / "fit_real.py", "manifest", tmp_path / "fit.h5", est],
                   check=True, capture_output=True, cwd=tmp_path)
    text = est.read_text()
    assert "fit:" not in text and "output_interval: 1" in text
    tool("run", est, "-o", "estimate.h5", "-q")
    # With the fit's own output times the estimate's runs are the runs the fit predicted
    # with (outputs shorten the adaptive steps: daily ones move A_T by up to 5 % at these
    # 64 cells, by 4e-5 at the real fit's 256).
    same = tmp_path / "same-outputs.yaml"
    same.write_text(text.replace("time: {end: 14, output_interval: 1}", "time: {end: 14, output_times: [7, 14]}"))
    tool("run", same, "-o", "same-outputs.h5", "-q")
    fit = xr.open_dataset(tmp_path / "fit.h5", group="fit", engine="h5netcdf")
    pred = xr.open_dataset(tmp_path / "fit.h5", group="fit/prediction", engine="h5netcdf")
    for name, rel in (("same-outputs.h5", 1e-12), ("estimate.h5", 0.1)):
        table = xr.open_dataset(tmp_path / name, engine="h5netcdf")
        assert table.sizes["run"] == len(FEW)
        np.testing.assert_allclose(table.kf0 * table.rho0, fit.attrs["estimate_v0"], rtol=1e-12)
        np.testing.assert_allclose(table.depletion_rate, fit.attrs["estimate_depletion_rate"], rtol=1e-12)
        np.testing.assert_allclose(table.diffusivity, fit.attrs["estimate_diffusivity"], rtol=1e-12)
        labels = list(table.label.values)
        for label, predicted in zip(pred["shape"].values, pred.predicted.values):
            at14 = float(table.tissue_area.isel(run=labels.index(label)).sel(time=14.0))
            assert at14 == pytest.approx(predicted, rel=rel), (name, label)
    figures = tmp_path / "results" / "figures"
    script = (SCRIPTS / "fit_real.py").read_text()
    assert "from tgplot import" in script
    env_code = (f"import sys; sys.path.insert(0, {str(SCRIPTS)!r}); import tgplot; "
                f"tgplot.FIGURES = __import__('pathlib').Path({str(figures)!r}); "
                f"import fit_real; fit_real.save = tgplot.save; "
                f"fit_real.figures({str(tmp_path / 'fit.h5')!r}, {str(tmp_path / 'estimate.h5')!r})")
    subprocess.run([sys.executable, "-c", env_code], check=True, capture_output=True, cwd=tmp_path)
    for name in ("fronts", "profiles", "prediction"):
        assert (figures / f"fig_fit_real_{name}.png").stat().st_size > 10_000, name
