"""The journal of an unfinished sweep (OUT.h5.journal): a torn tail and a damaged record
are detected by their checksums, said, and only their runs computed again; a sweep
resumed from a journal writes the file an uninterrupted one does; and kill -9 at random
moments of a large sweep loses no finished run and never leaves a broken result file."""
import os
import random
import re
import signal
import subprocess
import sys
import time
from pathlib import Path


sys.path.insert(0, str(Path(__file__).resolve().parents[2] / "scripts"))
import journal  # noqa: E402
import stored  # noqa: E402  (tests/python/stored.py)
from compare_results import differences  # noqa: E402

# Twelve runs of a few tenths of a second each (as in test_resume.py).
SLOW = """\
name: slow
geometry: {shape: cosine, mean: 2, amplitude: 0.5, wavenumber: 3}
physics:
  diffusivity: 1
  depletion_rate: {start: 0, stop: 0.11, count: 12}
numerics: {scheme: kt, integrator: euler, cells: 320}
time: {end: 8, output_interval: 2}
"""

# 1000 short runs (16 cells): a second or two to compute, a few seconds to write (HDF5's
# cost per run group), so that kills land while computing and while writing the file.
LARGE = """\
name: large
geometry: {shape: cosine, mean: 2, amplitude: 0.5, wavenumber: 3}
physics:
  diffusivity: {start: 1e-4, stop: 1e-2, count: 20, spacing: log}
  depletion_rate: {start: 0, stop: 0.2, count: 50}
numerics: {scheme: kt, integrator: ssp-rk3, cells: 16}
time: {end: 10, output_interval: 0.5}
"""


def count(pattern, text):
    return int(re.search(pattern, text, re.M).group(1))


def killed_with_journal(binary, tmp_path, at_least):
    """slow.yaml run with -j 2 and killed with SIGKILL once its journal holds
    `at_least` runs; the journal's path."""
    (tmp_path / "slow.yaml").write_text(SLOW)
    log = tmp_path / "slow.h5.journal"
    proc = subprocess.Popen([str(binary), "run", "slow.yaml", "-o", "slow.h5", "-j", "2"],
                            cwd=tmp_path, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    deadline = time.monotonic() + 120
    while time.monotonic() < deadline and proc.poll() is None:
        if log.exists() and len(journal.finished(log)) >= at_least:
            break
        time.sleep(0.01)
    assert proc.poll() is None, "the sweep finished before it could be killed: make the runs slower"
    os.kill(proc.pid, signal.SIGKILL)
    proc.wait()
    assert not (tmp_path / "slow.h5").exists()
    return log


def uninterrupted(tool, tmp_path, manifest="slow.yaml", name="whole.h5"):
    tool("run", manifest, "-o", name, "-j", "2", "--force")
    return tmp_path / name


def test_a_torn_tail_is_ignored_and_only_its_run_computed_again(binary, tool, tmp_path):
    log = killed_with_journal(binary, tmp_path, 4)
    recs, end = journal.records(log)
    whole = [r for r in recs if r[3]]
    # Cut the last whole record in the middle, as a kill during its write would.
    last_id, at, length, _ = whole[-1]
    with open(log, "r+b") as f:
        f.truncate(at + length // 2)
    kept = len(whole) - 1
    proc = tool("run", "slow.yaml", "-o", "slow.h5", "-j", "2")
    assert "slow.h5.journal" in proc.stderr and "cut off" in proc.stderr, proc.stderr
    assert count(r"reused (\d+)", proc.stdout) == kept, proc.stdout
    assert count(r"computed\s+(\d+)", proc.stdout) == 12 - kept
    assert not log.exists()
    stored_ids = stored.ids(tmp_path / "slow.h5")
    assert last_id in stored_ids and len(stored_ids) == 12
    assert differences(uninterrupted(tool, tmp_path), tmp_path / "slow.h5") == []


def test_a_damaged_record_is_ignored_with_a_message(binary, tool, tmp_path):
    log = killed_with_journal(binary, tmp_path, 3)
    recs, _ = journal.records(log)
    damaged_id, at, length, _ = recs[0]
    data = bytearray(log.read_bytes())
    data[at + length - 8] ^= 0x40  # a bit of the record's last number
    log.write_bytes(bytes(data))
    assert journal.records(log)[0][0][3] is False
    good = len([r for r in journal.records(log)[0] if r[3]])
    proc = tool("run", "slow.yaml", "-o", "slow.h5", "-j", "2")
    assert re.search(rf"slow\.h5\.journal: the record at byte {at} fails its checksum", proc.stderr), proc.stderr
    assert count(r"reused (\d+)", proc.stdout) == good
    assert count(r"computed\s+(\d+)", proc.stdout) == 12 - good
    assert damaged_id in stored.ids(tmp_path / "slow.h5")
    assert differences(uninterrupted(tool, tmp_path), tmp_path / "slow.h5") == []


def test_a_journal_of_another_kind_is_refused_and_left_alone(tool, tmp_path):
    (tmp_path / "slow.yaml").write_text(SLOW.replace("count: 12", "count: 1").replace("end: 8", "end: 1"))
    (tmp_path / "slow.h5.journal").write_bytes(b"something else entirely, 32 bytes")
    proc = tool("run", "slow.yaml", "-o", "slow.h5", check=False)
    assert proc.returncode == 2
    assert "slow.h5.journal: not a tissuegrowth journal" in proc.stderr, proc.stderr
    assert (tmp_path / "slow.h5.journal").read_bytes() == b"something else entirely, 32 bytes"
    assert not (tmp_path / "slow.h5").exists()


def test_kill_minus_9_at_three_random_moments_of_a_large_sweep(binary, tool, tmp_path):
    (tmp_path / "large.yaml").write_text(LARGE)
    start = time.monotonic()
    reference = uninterrupted(tool, tmp_path, "large.yaml", "reference.h5")
    whole = time.monotonic() - start
    out, log = tmp_path / "large.h5", tmp_path / "large.h5.journal"
    rng = random.Random(int(os.environ.get("KILL_SEED", "17")))
    known = set()  # runs reported finished, or found stored, before some kill
    for k in range(3):
        stderr = tmp_path / f"stderr-{k}.txt"
        with open(stderr, "w") as err:
            proc = subprocess.Popen([str(binary), "run", "large.yaml", "-o", "large.h5", "-j", "2"],
                                    cwd=tmp_path, stdout=subprocess.DEVNULL, stderr=err)
            time.sleep(rng.uniform(0.1, 0.9) * whole)
            os.kill(proc.pid, signal.SIGKILL)
            proc.wait()
        # Every run the progress reported finished (after its journal batch was
        # flushed) is still stored.
        reported = set(re.findall(r"^\[\d+/1000\] (r[0-9a-f]{12}) ", stderr.read_text(), re.M))
        known |= reported
        kept = set(journal.finished(log)) if log.exists() else set()
        if out.exists():
            # A result file is a whole one of the tool's, whatever the moment of the kill.
            assert tool("check", "large.h5").returncode == 0
            kept |= set(stored.ids(out))
        assert known <= kept, f"kill {k}: {len(known - kept)} finished runs lost"
        known = kept
    proc = tool("run", "large.yaml", "-o", "large.h5", "-j", "2")
    assert count(r"reused (\d+)", proc.stdout) >= len(known)
    assert count(r"reused (\d+)", proc.stdout) + count(r"computed\s+(\d+)", proc.stdout) == 1000
    assert not log.exists()
    assert differences(reference, out) == []
