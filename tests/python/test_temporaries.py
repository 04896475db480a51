"""Stale temporaries: a process killed while it writes a result file leaves the new file
under its temporary name, OUT.h5.tmp-PID. The next `run` or `merge` into the same path
removes such a temporary when its process is no longer running, and says so; one of a
running process, and every file of another name, are left alone."""
import os
import subprocess
import sys

import h5py

MANIFEST = """\
name: small
geometry: {shape: cosine, mean: 2, amplitude: 0.5, wavenumber: 3}
physics:
  diffusivity: [0.001, 0.01]
  depletion_rate: 0
numerics: {scheme: kt, cells: 32}
time: {end: 1, output_interval: 0.5}
"""


def dead_pid():
    """The id of a process that has run and ended (reaped, so no longer in /proc)."""
    proc = subprocess.Popen([sys.executable, "-c", "pass"])
    proc.wait()
    return proc.pid


def temporaries(tmp_path, out, dead, alive):
    """A temporary of `out` of the dead process and one of a running one (this test's
    parent, pytest itself), and look-alikes of other names, each with some bytes."""
    files = {
        "dead": tmp_path / f"{out}.tmp-{dead}",
        "alive": tmp_path / f"{out}.tmp-{alive}",
        "other_output": tmp_path / f"other.h5.tmp-{dead}",
        "not_a_pid": tmp_path / f"{out}.tmp-{dead}x",
    }
    for p in files.values():
        p.write_bytes(b"half a file" * 1000)
    return files


def only_the_dead_ones_removed(files, proc, dead):
    """The dead process's temporary gone and said so; the others kept, and not named."""
    assert not files["dead"].exists()
    assert files["alive"].exists() and files["other_output"].exists() and files["not_a_pid"].exists()
    assert f"removed {files['dead'].name}" in proc.stderr
    assert f"process {dead}" in proc.stderr
    assert files["alive"].name not in proc.stderr


def test_run_removes_a_dead_processes_temporary_and_keeps_a_live_ones(tool, tmp_path):
    (tmp_path / "m.yaml").write_text(MANIFEST)
    dead, alive = dead_pid(), os.getpid()
    files = temporaries(tmp_path, "out.h5", dead, alive)
    proc = tool("run", "m.yaml", "-o", "out.h5", "-q")
    only_the_dead_ones_removed(files, proc, dead)
    with h5py.File(tmp_path / "out.h5", "r") as f:
        assert f.attrs["run_count"] == 2
    # Nothing stale left: a second run says nothing of temporaries.
    again = tool("run", "m.yaml", "-o", "out.h5", "-q")
    assert "temporary" not in again.stderr
    assert files["alive"].exists()


def test_run_removes_a_stale_temporary_of_the_set_aside_file(tool, tmp_path):
    (tmp_path / "m.yaml").write_text(MANIFEST)
    stale = tmp_path / f"out.set-aside.h5.tmp-{dead_pid()}"
    stale.write_bytes(b"x" * 100)
    proc = tool("run", "m.yaml", "-o", "out.h5", "-q")
    assert not stale.exists()
    assert f"removed {stale.name}" in proc.stderr


def test_merge_removes_a_dead_processes_temporary_and_keeps_a_live_ones(tool, tmp_path):
    (tmp_path / "m.yaml").write_text(MANIFEST)
    for i in (1, 2):
        tool("run", "m.yaml", "--shard", f"{i}/2", "-o", f"s{i}.h5", "-q")
    dead, alive = dead_pid(), os.getpid()
    files = temporaries(tmp_path, "merged.h5", dead, alive)
    proc = tool("merge", "s1.h5", "s2.h5", "-o", "merged.h5")
    only_the_dead_ones_removed(files, proc, dead)
    with h5py.File(tmp_path / "merged.h5", "r") as f:
        assert f.attrs["run_count"] == 2
