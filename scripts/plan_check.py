"""How close `plan`'s cost estimate comes to the measured cost. Runs each manifest given
(one run at a time, recomputed) into results/plan-check/, then compares, per manifest,
the estimated seconds of its runs (`tissuegrowth plan`) summed with their measured
`wall_seconds` summed, and with the CPU seconds of the whole `run` (which other work on
the machine inflates less than wall time); then the median and the worst ratio. Writes
results/plan-check.md (make plan-check).

    python scripts/plan_check.py experiments/polygon-pores.yaml experiments/auto/*.yaml
"""
import os
import re
import resource
import subprocess
import sys
from pathlib import Path

import h5py
import numpy as np

from tgplot import RESULTS, block, run_attrs

ROOT = Path(__file__).resolve().parents[1]
BIN = os.environ.get("TISSUEGROWTH_BIN", str(ROOT / "target" / "release" / "tissuegrowth"))
DIR = RESULTS / "plan-check"


def estimated(manifest):
    """Run id -> estimated seconds, from `plan`'s table."""
    out = subprocess.run([BIN, "plan", manifest], cwd=ROOT, capture_output=True, text=True, check=True).stdout
    rows = (re.split(r"\s{2,}", line.strip()) for line in out.splitlines())
    return {r[1]: float(r[5]) for r in rows if len(r) >= 6 and re.fullmatch(r"r[0-9a-f]{12}", r[1])}


def measured(manifest):
    """Run `manifest` one run at a time: its runs' (wall_seconds, method) and the CPU
    seconds of the whole command."""
    out = DIR / (str(Path(manifest).with_suffix("")).removeprefix("experiments/").replace("/", "-") + ".h5")
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    subprocess.run([BIN, "run", manifest, "-o", out, "-j", "1", "--quiet", "--force"], cwd=ROOT,
                   check=True, stdout=subprocess.DEVNULL)
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    cpu = after.ru_utime + after.ru_stime - before.ru_utime - before.ru_stime
    runs = {}
    with h5py.File(out, "r") as f:
        for i, rid in enumerate(f["id"].asstr()[:]):
            a = run_attrs(f, i) if "blocks" in f else f["runs"][rid].attrs
            method = a["scheme"] + ("" if a["scheme"] == "curve" else f"/{a['integrator']}")
            runs[rid] = (a["wall_seconds"], f"auto ({method})" if "auto_tolerance" in a else method)
    return runs, cpu


def main(manifests):
    DIR.mkdir(parents=True, exist_ok=True)
    lines = ["| manifest | runs | method | wall (s) | CPU (s) | estimated (s) | estimated / wall | estimated / CPU |",
             "|---|---|---|---|---|---|---|---|"]
    ratios = {}
    for manifest in manifests:
        runs, cpu = measured(manifest)
        est = estimated(manifest)
        wall = sum(w for w, _ in runs.values())
        guess = sum(est[rid] for rid in runs)
        methods = ", ".join(sorted({m for _, m in runs.values()}))
        ratios[manifest] = (guess / wall, guess / cpu)
        lines.append(f"| {manifest} | {len(runs)} | {methods} | {wall:.3f} | {cpu:.3f} | {guess:.3f} | "
                     f"{guess / wall:.2f} | {guess / cpu:.2f} |")
        print(lines[-1], flush=True)
    r = np.array(list(ratios.values()))
    lines.append(f"| **median** | | | | | | {np.median(r[:, 0]):.2f} | {np.median(r[:, 1]):.2f} |")
    for k, what in enumerate(["wall", "CPU"]):
        worst = max(ratios, key=lambda m: abs(np.log(ratios[m][k])))
        lines.append(f"| **worst against {what}**: {worst} | | | | | | "
                     + ("{:.2f} | |" if k == 0 else "| {:.2f} |").format(ratios[worst][k]))
    text = "\n".join(block("ratios", lines)) + "\n"
    (RESULTS / "plan-check.md").write_text(text)
    print(text + f"wrote {RESULTS / 'plan-check.md'}")


if __name__ == "__main__":
    main(sys.argv[1:])
