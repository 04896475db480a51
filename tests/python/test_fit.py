"""`tissuegrowth fit`: the error map eps(A, D) = alpha eps_PTA + eps_kappa on the shipped
synthetic data recovers the (A, D) the data were made at; the map is stored as /fit,
readable with xarray; bad data are refused before anything runs."""
import shutil
import subprocess
import sys

import h5py
import numpy as np
import pytest
import xarray as xr

from conftest import ROOT

MANIFEST = ROOT / "experiments" / "bioscaffold-error-map.yaml"
DATA = ROOT / "experiments" / "data"
AREAS = DATA / "bidan-synthetic-areas.csv"
INTERFACE = DATA / "bidan-synthetic-interface.csv"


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
        assert f.attrs["layout_version"] == 2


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
        assert len(f["runs"]) == 324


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
    subprocess.run([sys.executable, gen, h5], check=True, capture_output=True)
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


AREA_HEADER = "shape,day,area_mm2\n"


@pytest.mark.parametrize(
    "areas, expected",
    [
        ("shape,day,area\ncircle,7,0.2\n", "areas.csv:1: column `area_mm2`: missing from the header"),
        (AREA_HEADER + "circle,7,big\n", "areas.csv:2: column `area_mm2`: `big` is not a number"),
        (AREA_HEADER + "circle,7,0.2\ncircle,7,0.3\n", "areas.csv:3: a second row for shape `circle` on day 7"),
        (AREA_HEADER + "hexagon,7,0.2\n", "areas.csv:2: shape `hexagon` has no run in the manifest"),
        (AREA_HEADER + "circle,30,0.2\n", "areas.csv:2: day 30 is after the end time"),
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
    # Problems the data show on their own are found before anything runs.
    if "no run in the manifest" not in expected and "end time" not in expected:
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
