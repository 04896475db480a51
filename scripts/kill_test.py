"""kill -9 at three seeded-random moments of a large sweep (issue 17, "How it must be
shown"): no finished run lost, the result file always a whole one of the tool's, and the
resumed file bitwise equal to an uninterrupted run's (wall times and dates aside).

    python scripts/kill_test.py [MANIFEST] [--bin BINARY] [--dir DIR] [--seed N] [-j N]
    make kill-test-big        # experiments/timing/big-sweep-20k.yaml, a few minutes

First an uninterrupted run (`run -j 2 --force`), timed by phase: the computing ends when
the result file's temporary (`OUT.h5.tmp-PID`) appears, the writing when the process
exits. Then the same sweep into another file, killed with SIGKILL three times, resumed
after each kill with the same command:

1. at a random moment of the computing (10-60 % of the reference's computing time);
2. at another random moment of the resumed computing (10-60 % of what is left of it);
3. while the result file is being written from the journal: once `OUT.h5.tmp-PID` is
   there, after a random 5-80 % of the reference's writing time.

After each kill: (a) every run that the progress (one line per run on standard error)
had reported finished is in the journal or the result file; (b) the result file, if there
is one, passes `tissuegrowth check`. A leftover temporary of the killed process is said
and left: the next run into the same file must remove it and say so, and none may be left
after the last. Last, the resumed file is compared with the reference by
scripts/compare_results.py. Every number is printed, with the load average; exit 1 on
any failure. Not run by CI: it takes minutes."""
import argparse
import os
import random
import re
import signal
import struct
import subprocess
import sys
import time
import zlib
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
import journal  # noqa: E402
import tgplot  # noqa: E402
from compare_results import differences  # noqa: E402


def load():
    return os.getloadavg()


def show_load():
    return "load %.2f %.2f %.2f" % load()


def stored_ids(path):
    return set(tgplot.ids(path))


def journal_finished(path):
    """Ids of the runs the journal holds whole, as scripts/journal.finished says, but
    read record by record (that one reads the whole file: 1.5 GB here)."""
    ids = []
    with open(path, "rb") as f:
        head = f.read(journal.FILE_HEADER_LEN)
        if len(head) < journal.FILE_HEADER_LEN:
            return ids
        if head[:16] != journal.MAGIC:
            raise ValueError(f"{path}: not a journal")
        while True:
            h = f.read(journal.RECORD_HEADER_LEN)
            if len(h) < journal.RECORD_HEADER_LEN:
                break
            length, crc, own = struct.unpack_from("<QII", h, 4)
            if h[:4] != journal.RECORD_MAGIC or zlib.crc32(h[:16]) != own:
                break
            payload = f.read(length)
            if len(payload) < length:
                break
            if zlib.crc32(payload) == crc:
                (n,) = struct.unpack_from("<Q", payload, 0)
                ids.append(payload[8:8 + n].decode())
    return ids


def temporaries(out):
    return sorted(out.parent.glob(out.name + ".tmp-*"))


def count(pattern, text):
    m = re.search(pattern, text, re.M)
    return int(m.group(1)) if m else None


class Sweep:
    """One `run` of the manifest into `out`, its standard error in a file, and the
    moments its computing and its writing ended."""

    def __init__(self, args, out, extra=(), tag="run"):
        self.out = out
        self.err_path = out.parent / f"{tag}.stderr"
        self.out_path = out.parent / f"{tag}.stdout"
        cmd = [args.bin, "run", args.manifest, "-o", str(out), "-j", str(args.jobs), *extra]
        self.start = time.monotonic()
        with open(self.err_path, "w") as err, open(self.out_path, "w") as so:
            self.proc = subprocess.Popen(cmd, stdout=so, stderr=err)
        self.tmp = out.parent / f"{out.name}.tmp-{self.proc.pid}"
        self.writing_at = None

    def poll(self):
        """Whether it still runs; notes when the writing began."""
        if self.writing_at is None and self.tmp.exists():
            self.writing_at = time.monotonic()
        return self.proc.poll() is None

    def wait_until(self, moment):
        while time.monotonic() < moment and self.poll():
            time.sleep(0.005)
        return self.poll()

    def wait_writing(self, timeout):
        deadline = time.monotonic() + timeout
        while self.writing_at is None and self.poll() and time.monotonic() < deadline:
            time.sleep(0.002)
        return self.writing_at is not None and self.poll()

    def kill(self):
        writing = self.tmp.exists()
        at = time.monotonic() - self.start
        os.kill(self.proc.pid, signal.SIGKILL)
        self.proc.wait()
        return at, writing

    def finish(self):
        while self.poll():
            time.sleep(0.005)
        self.end = time.monotonic()
        return self.proc.returncode

    def reported(self):
        return set(re.findall(r"^\[\d+/\d+\] (r[0-9a-f]{12}) ", self.err_path.read_text(), re.M))

    def stdout(self):
        return self.out_path.read_text()


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("manifest", nargs="?", default="experiments/timing/big-sweep-20k.yaml")
    ap.add_argument("--bin", default="target/release/tissuegrowth")
    ap.add_argument("--dir", default=os.path.join(os.environ.get("TMPDIR", "/tmp"), "tissuegrowth-kill-test"))
    ap.add_argument("--seed", type=int, default=int(os.environ.get("KILL_SEED", "17")))
    ap.add_argument("-j", "--jobs", type=int, default=2)
    args = ap.parse_args()
    d = Path(args.dir)
    d.mkdir(parents=True, exist_ok=True)
    ref, out = d / "reference.h5", d / "killed.h5"
    log = out.with_name(out.name + ".journal")
    for p in [ref, out, log, *temporaries(ref), *temporaries(out)]:
        p.unlink(missing_ok=True)
    rng = random.Random(args.seed)
    failures = []
    t0 = time.monotonic()
    print(f"== kill test: {args.manifest} with {args.bin}, -j {args.jobs}, seed {args.seed}, "
          f"{os.cpu_count()} cores, {time.strftime('%Y-%m-%dT%H:%M:%SZ', time.gmtime())}, {show_load()}")

    # The uninterrupted reference, timed by phase.
    s = Sweep(args, ref, ["--force"], tag="reference")
    rc = s.finish()
    if rc != 0 or s.writing_at is None:
        sys.exit(f"the reference run failed (status {rc}) or its temporary was never seen")
    compute_s, write_s = s.writing_at - s.start, s.end - s.writing_at
    total = count(r"^\[\d+/(\d+)\]", s.err_path.read_text())
    print(f"reference    {s.end - s.start:.1f} s wall: computing {compute_s:.1f} s, writing the file "
          f"{write_s:.1f} s; {total} runs ({show_load()})")
    print("             " + (re.search(r"^sweep time.*$", s.stdout(), re.M) or [""])[0])

    known = set()  # runs reported finished, or found stored, before some kill
    stale, errs = [], []  # temporaries the kills left; every stderr, to find their removal
    rows = []
    killed_at_compute = None
    for k in range(3):
        tag = f"kill-{k + 1}"
        s = Sweep(args, out, tag=tag)
        if k < 2:
            left = compute_s if k == 0 else compute_s * (1 - len(known) / total)
            delay = rng.uniform(0.1, 0.6) * left
            alive = s.wait_until(s.start + delay)
            what = f"at {delay:.2f} s (random, in the computing)"
        else:
            delay = rng.uniform(0.05, 0.8) * write_s
            alive = s.wait_writing(timeout=600)
            if alive:
                alive = s.wait_until(s.writing_at + delay)
            what = f"{delay:.2f} s after OUT.h5.tmp-PID appeared (random, in the writing)"
        if not alive:
            failures.append(f"{tag}: the sweep ended (status {s.proc.returncode}) before the kill")
            print(f"{tag}: FAILED, the sweep ended before it could be killed")
            break
        at, writing = s.kill()
        reported = s.reported()
        err = s.err_path.read_text()
        reused_at_start = count(r"^(\d+) of \d+ runs already stored", err) or 0
        in_journal = set(journal_finished(log)) if log.exists() else set()
        kept = set(in_journal)
        check = "no result file"
        if out.exists():
            c = subprocess.run([args.bin, "check", str(out)], capture_output=True, text=True)
            check = f"`check` status {c.returncode}"
            if c.returncode != 0:
                failures.append(f"{tag}: `check` of the result file failed: {c.stdout}{c.stderr}")
            kept |= stored_ids(out)
        lost = (known | reported) - kept
        if lost:
            failures.append(f"{tag}: {len(lost)} finished runs lost")
        tmps = temporaries(out)
        print(f"{tag}       SIGKILL {what}, {at:.2f} s after its start, "
              f"{'while writing the file' if writing else 'while computing'} ({show_load()}):")
        print(f"             it began with {reused_at_start} runs stored, computing the other {total - reused_at_start}")
        print(f"             {len(reported)} runs reported finished by this process, "
              f"{len(known | reported)} by any so far; {len(in_journal)} in the journal; {check}; "
              f"lost {len(lost)}; leftover temporaries: {', '.join(t.name for t in tmps) or 'none'}")
        for t in tmps:
            # The next command into the same output removes it (its process is dead).
            print(f"             {t.name} ({t.stat().st_size / 1e6:.0f} MB) left by the killed process: "
                  "the next run must remove it")
            stale.append(t.name)
        errs.append(err)
        rows.append((tag, len(known | reported), len(in_journal), writing))
        known = kept
        if k == 1:
            killed_at_compute = len(known)

    # Resume: the same command, to the end.
    s = Sweep(args, out, tag="resume")
    rc = s.finish()
    errs.append(s.err_path.read_text())
    for name in stale:
        said = any(re.search(rf"removed \S*{re.escape(name)} ", e) for e in errs)
        print(f"stale        {name}: {'removed by the next run, which said so' if said else 'NOT said removed'}")
        if not said:
            failures.append(f"no run said it removed the stale temporary {name}")
    if temporaries(out):
        failures.append(f"temporaries left after the resume: {', '.join(t.name for t in temporaries(out))}")
    so = s.stdout()
    reused, computed = count(r"reused (\d+)", so), count(r"computed\s+(\d+)", so)
    print(f"resume       {s.end - s.start:.1f} s wall, status {rc}: reused {reused}, recomputed {computed} "
          f"of {total} ({show_load()})")
    if rc != 0:
        failures.append(f"the resumed sweep ended with status {rc}")
    if reused is None or reused < len(known):
        failures.append(f"resume reused {reused}, fewer than the {len(known)} runs kept")
    if log.exists():
        failures.append("the journal is still there after the resumed sweep")
    c = subprocess.run([args.bin, "check", str(out)], capture_output=True, text=True)
    if c.returncode != 0:
        failures.append(f"`check` of the resumed file failed: {c.stdout}{c.stderr}")
    diff = differences(ref, out) if out.exists() else ["no resumed file"]
    print(f"compare      {'bitwise equal to the uninterrupted run (wall times, dates, versions aside)' if not diff else f'{len(diff)} differences, first: {diff[:5]}'}")
    if diff:
        failures.append("the resumed file differs from the uninterrupted one")
    # Runs computed again over the three resumes: those a kill lost in flight (computed
    # but not yet flushed to the journal, or not finished at all) are simply computed.
    print(f"total        {time.monotonic() - t0:.1f} s for the whole test ({show_load()})")
    if failures:
        print("FAILED:\n  " + "\n  ".join(failures))
        sys.exit(1)
    print("kill test passed")


if __name__ == "__main__":
    main()
