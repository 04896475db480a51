"""`tissuegrowth check`: exit 0 within bounds, 1 past a bound or on inconsistent data,
2 for a file it cannot read — with a one-line reason and the file left as it was."""
import shutil

import h5py
import numpy as np
import pytest

import stored  # tests/python/stored.py

MANIFEST = """\
name: checked
geometry: [{shape: square, perimeter: 9}, {shape: cosine, mean: 2, amplitude: 0.5, wavenumber: 3}]
physics: {diffusivity: 0.005, depletion_rate: 0.1}
numerics: {scheme: [kt, fd], cells: 64, cell_error_limit: 1.0}  # fd runs on past 1 % for `check` to judge
time: {end: 5, output_interval: 1}
"""


@pytest.fixture
def result(tool, tmp_path):
    (tmp_path / "m.yaml").write_text(MANIFEST)
    tool("run", "m.yaml", "-o", "good.h5")
    return tmp_path / "good.h5"


def first_run(path, scheme="kt"):
    return next(r for r, a in stored.attrs(path).items() if a["scheme"] == scheme)


def copy_and_edit(result, edit):
    bad = result.with_name("bad.h5")
    shutil.copy(result, bad)
    with h5py.File(bad, "r+") as f:
        edit(stored.member(f, first_run(result)))
    return bad


def test_a_good_file_passes_and_fd_needs_its_own_bound(tool, result):
    out = tool("check", result, "--max-cell-error", "1", check=False)
    assert out.returncode == 0 and "result: ok" in out.stdout, out.stdout
    strict = tool("check", result, check=False)  # default bound 1e-8: FD loses cells
    assert strict.returncode == 1
    assert "exceeds 1.0e-8" in strict.stdout and first_run(result, "fd") in strict.stdout


def test_inconsistent_data_is_found(tool, result):
    def scale_n(g):
        g["N"][2] = g["N"][2] * 1.01

    def nan_rho(g):
        g["rho"][1, 3] = np.nan

    def time_backwards(g):
        t = g["time"][:]
        t[2], t[3] = t[3], t[2]
        g["time"][:] = t

    def eta_changed(g):
        g["eta"][4, :] = g["eta"][4, :] * 1.001

    for edit, words in [(scale_n, "differs from the recomputed"), (nan_rho, "non-finite"), (time_backwards, "not strictly increasing"),
                        (eta_changed, "N from the stored eta")]:
        bad = copy_and_edit(result, edit)
        out = tool("check", bad, "--max-cell-error", "1", check=False)
        assert out.returncode == 1, (edit.__name__, out.stdout)
        assert words in out.stdout, (edit.__name__, out.stdout)


def test_unreadable_files_exit_2_with_one_line_and_stay_unchanged(tool, result, tmp_path):
    truncated = tmp_path / "truncated.h5"
    data = result.read_bytes()
    truncated.write_bytes(data[: len(data) // 2])
    foreign = tmp_path / "foreign.h5"
    with h5py.File(foreign, "w") as f:
        f["x"] = np.arange(4)
    text = tmp_path / "text.h5"
    text.write_text("hello")
    for path in [truncated, foreign, text, tmp_path / "missing.h5"]:
        before = path.read_bytes() if path.exists() else None
        out = tool("check", path, check=False)
        assert out.returncode == 2, (path, out.stdout, out.stderr)
        assert out.stderr.count("\n") == 1 and out.stderr.startswith("tissuegrowth: "), out.stderr
        assert "panicked" not in out.stderr and "backtrace" not in out.stderr.lower()
        if before is not None:
            assert path.read_bytes() == before
