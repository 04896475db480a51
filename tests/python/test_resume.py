"""Long sweeps: a sweep killed with SIGKILL mid-way leaves no broken file, and running
the same command again computes only the missing runs; --force recomputes; a changed
manifest gets new ids and never reuses stale runs."""
import os
import re
import signal
import subprocess
import time

import h5py
import numpy as np

# Twelve runs of a few tenths of a second each (explicit diffusion at D = 1 is slow).
SLOW = """\
name: slow
geometry: {shape: cosine, mean: 2, amplitude: 0.5, wavenumber: 3}
physics:
  diffusivity: 1
  depletion_rate: {start: 0, stop: 0.11, count: 12}
numerics: {scheme: kt, integrator: euler, cells: 320}
time: {end: 8, output_interval: 2}
"""


def count(pattern, text):
    return int(re.search(pattern, text, re.M).group(1))


def test_kill_minus_9_mid_sweep_then_resume(binary, tool, tmp_path):
    manifest = tmp_path / "slow.yaml"
    manifest.write_text(SLOW)
    parts = tmp_path / "slow.h5.parts"
    proc = subprocess.Popen([str(binary), "run", str(manifest), "-o", "slow.h5", "-j", "2"],
                            cwd=tmp_path, stdout=subprocess.PIPE, stderr=subprocess.PIPE)
    deadline = time.monotonic() + 120
    while time.monotonic() < deadline:
        done = list(parts.glob("*.h5")) if parts.exists() else []
        if len(done) >= 3 or proc.poll() is not None:
            break
        time.sleep(0.02)
    assert proc.poll() is None, "the sweep finished before it could be killed: make the runs slower"
    os.kill(proc.pid, signal.SIGKILL)
    proc.wait()
    # No result file yet (it is only ever written whole), and every finished part reads.
    assert not (tmp_path / "slow.h5").exists()
    finished = sorted(p.stem for p in parts.glob("*.h5"))
    assert len(finished) >= 3
    for p in parts.glob("*.h5"):
        with h5py.File(p, "r") as f:
            assert list(f["runs"]) == [p.stem]

    out = tool("run", manifest, "-o", "slow.h5", "-j", "2").stdout
    assert count(r"reused (\d+)", out) >= len(finished)
    assert count(r"computed\s+(\d+)", out) == 12 - count(r"reused (\d+)", out)
    assert not parts.exists()
    with h5py.File(tmp_path / "slow.h5", "r") as f:
        assert len(f["runs"]) == 12
        assert set(finished) <= set(f["runs"])
        resumed = {rid: f["runs"][rid]["rho"][:] for rid in finished}

    # A fresh computation of everything gives the same data bit for bit.
    out = tool("run", manifest, "-o", "slow.h5", "--force").stdout
    assert count(r"computed\s+(\d+)", out) == 12
    with h5py.File(tmp_path / "slow.h5", "r") as f:
        for rid, rho in resumed.items():
            np.testing.assert_array_equal(f["runs"][rid]["rho"][:], rho)

    # Nothing to do the second time.
    out = tool("run", manifest, "-o", "slow.h5").stdout
    assert count(r"computed\s+(\d+)", out) == 0 and count(r"reused (\d+)", out) == 12


def test_a_changed_manifest_gets_new_ids(tool, tmp_path):
    manifest = tmp_path / "slow.yaml"
    manifest.write_text(SLOW.replace("count: 12", "count: 2").replace("end: 8", "end: 1"))
    tool("run", manifest, "-o", "out.h5")
    with h5py.File(tmp_path / "out.h5", "r") as f:
        before = set(f["runs"])
    manifest.write_text(SLOW.replace("count: 12", "count: 2").replace("end: 8", "end: 1").replace("cells: 320", "cells: 96"))
    out = tool("run", manifest, "-o", "out.h5").stdout
    assert count(r"computed\s+(\d+)", out) == 2 and count(r"reused (\d+)", out) == 0
    assert "dropped      2 runs" in out
    with h5py.File(tmp_path / "out.h5", "r") as f:
        assert not before & set(f["runs"])
        assert all(f["runs"][r].attrs["cells"] == 96 for r in f["runs"])


def test_a_foreign_file_is_refused_and_left_alone(tool, tmp_path):
    manifest = tmp_path / "m.yaml"
    manifest.write_text(SLOW.replace("count: 12", "count: 1").replace("end: 8", "end: 1"))
    foreign = tmp_path / "out.h5"
    with h5py.File(foreign, "w") as f:
        f["data"] = np.arange(3)
    before = foreign.read_bytes()
    proc = tool("run", manifest, "-o", "out.h5", check=False)
    assert proc.returncode == 2
    assert "not a tissuegrowth result file" in proc.stderr
    assert foreign.read_bytes() == before
    (tmp_path / "junk.h5").write_text("not hdf5 at all")
    proc = tool("run", manifest, "-o", "junk.h5", check=False)
    assert proc.returncode == 2 and "cannot be read as HDF5" in proc.stderr
    assert (tmp_path / "junk.h5").read_text() == "not hdf5 at all"
