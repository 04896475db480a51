"""The kernel benchmarks' table for docs/performance.md, from criterion's estimates of the
last `cargo bench --bench step` (`make bench`): nanoseconds per cell per Runge–Kutta stage
(criterion's throughput elements), the mean over its samples.

Writes results/bench.md."""
import json
from datetime import datetime, timezone
from pathlib import Path

from tgplot import RESULTS, block

CRITERION = Path(__file__).resolve().parents[1] / "target" / "criterion"
# Row order and labels of the step table; scenes and sizes are its columns.
SCHEMES = {"kt-euler": "`kt` forward Euler", "kt-ssp-rk3": "`kt` SSP-RK3",
           "kt-hj-ssp-rk3": "`kt` Hamilton–Jacobi front, SSP-RK3", "fd": "`fd` (one stage per step)"}
SCENES = {"cosine-trench": "trench", "square-pore": "pore"}


def estimates():
    """{(group, function or None, size): ns per element} of every benchmark criterion kept,
    and the day of the latest."""
    out, latest = {}, 0.0
    for bench in CRITERION.glob("**/new/benchmark.json"):
        latest = max(latest, (bench.parent / "estimates.json").stat().st_mtime)
        meta = json.loads(bench.read_text())
        mean = json.loads((bench.parent / "estimates.json").read_text())["mean"]["point_estimate"]
        elements = meta["throughput"]["Elements"]
        out[(meta["group_id"], meta["function_id"], int(meta["value_str"]))] = mean / elements
    return out, datetime.fromtimestamp(latest, timezone.utc).strftime("%Y-%m-%d %H:%M UTC")


def main():
    ns, measured = estimates()
    if not ns:
        raise SystemExit(f"no criterion estimates under {CRITERION}: run `cargo bench --bench step` first")
    sizes = sorted({size for (_, _, size) in ns})
    columns = [(scene, size) for scene in SCENES for size in sizes]
    step = ["| ns per cell per stage | " + " | ".join(f"{SCENES[s]} {n}" for s, n in columns) + " |",
            "|---|" + "---|" * len(columns)]
    for scheme, label in SCHEMES.items():
        cells = [ns.get((f"{scheme}/{scene}", None, size)) for scene, size in columns]
        step.append(f"| {label} | " + " | ".join("—" if v is None else f"{v:.1f}" for v in cells) + " |")
    runs = ["| whole run, `kt` SSP-RK3, 1024 cells | ns per cell per stage |", "|---|---|"]
    for scene, label in SCENES.items():
        v = ns.get(("run/kt-ssp-rk3", scene, 1024))
        runs.append(f"| {label} ({scene}) | {'—' if v is None else f'{v:.2f}'} |")
    lines = ["# Kernel benchmarks", "",
             f"Computed by `scripts/bench_table.py` from criterion's estimates (`make bench`), measured {measured}.", "",
             *block("step", step), "", *block("run", runs)]
    out = Path(RESULTS) / "bench.md"
    out.parent.mkdir(exist_ok=True)
    out.write_text("\n".join(lines) + "\n")
    print("\n".join(lines))
    print(f"wrote {out}")


if __name__ == "__main__":
    main()
