"""The benchmarks' tables for docs/performance.md, from criterion's estimates of the last
`cargo bench --bench step`, `--bench sweep` and `--bench curve` (`make bench`):
nanoseconds per cell per Runge–Kutta stage (criterion's throughput elements), the
sweep's wall times and HDF5 share, and `curve` against `kt`; means over criterion's
samples.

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
    """{(group, function or None, size): ns per element} of every benchmark criterion kept
    (size None where it has none), {group/function: mean seconds}, and the day of the
    latest."""
    out, seconds, latest = {}, {}, 0.0
    for bench in CRITERION.glob("**/new/benchmark.json"):
        latest = max(latest, (bench.parent / "estimates.json").stat().st_mtime)
        meta = json.loads(bench.read_text())
        mean = json.loads((bench.parent / "estimates.json").read_text())["mean"]["point_estimate"]
        seconds[meta["full_id"]] = mean * 1e-9
        if meta.get("throughput") and meta.get("value_str"):
            elements = meta["throughput"]["Elements"]
            out[(meta["group_id"], meta["function_id"], int(meta["value_str"]))] = mean / elements
    return out, seconds, datetime.fromtimestamp(latest, timezone.utc).strftime("%Y-%m-%d %H:%M UTC")


def sweep_rows(seconds):
    """The sweep bench: eight equal runs at -j 1 and -j 2, and its HDF5 writing alone."""
    need = ["sweep/jobs-1", "sweep/jobs-2", "sweep/write-journal", "sweep/write-file"]
    if not all(k in seconds for k in need):
        return ["| measure | result |", "|---|---|", "| sweep | not measured: run `cargo bench --bench sweep` |"]
    one, two, parts, whole = (seconds[k] for k in need)
    return ["| measure | result |", "|---|---|",
            f"| sweep, `-j 1` | {one:.2f} s |",
            f"| sweep, `-j 2` | {two:.2f} s: **{one / two:.2f}× faster** |",
            f"| appending the 8 runs to the journal (concurrent with computing) | {parts * 1e3:.1f} ms |",
            f"| writing the result file (after the last run) | {whole * 1e3:.1f} ms |",
            f"| HDF5 writing as a share of the `-j 2` sweep | {100 * (parts + whole) / two:.1f} % "
            f"({100 * whole / two:.1f} % on the critical path) |"]


CURVE_STEP = {"curve": "`curve` (Strang step: two TR-BDF2 diffusions, three SSP-RK3 motion stages, "
              "area projection, remesh check)", "kt-ssp-rk3": "`kt` SSP-RK3 (three stages)",
              "kt-hj-ssp-rk3": "`kt` Hamilton–Jacobi front, SSP-RK3"}


def curve_rows(ns, seconds):
    """`cargo bench --bench curve`: one step per point on the square, each method's whole
    run at the coarsest grid within 1e-4 mm of converged `kt` (criterion's group names
    the method and grid; the ratio is `curve`'s time over it), and a traced void's run."""
    sizes = sorted({size for (group, _, size) in ns if group == "step/square-pore"})
    if not sizes:
        return ["| measure | result |", "|---|---|", "| curve | not measured: run `cargo bench --bench curve` |"]
    rows = ["| one step on the square, ns per point per step | " + " | ".join(map(str, sizes)) + " |",
            "|---|" + "---|" * len(sizes)]
    for method, label in CURVE_STEP.items():
        cells = [ns.get(("step/square-pore", method, n)) for n in sizes]
        rows.append(f"| {label} | " + " | ".join("—" if v is None else f"{v:.1f}" for v in cells) + " |")
    prefix = "accuracy/square-1e-4/"
    runs = {k[len(prefix):]: v for k, v in seconds.items() if k.startswith(prefix)}
    own = next((v for k, v in runs.items() if k.startswith("curve/")), None)
    rows += ["", "| whole run on the square to 13 days within 1e-4 mm, method/grid | criterion mean | `curve` / it |",
             "|---|---|---|"]
    for name, v in sorted(runs.items(), key=lambda kv: kv[1]):
        ratio = "—" if own is None else f"{own / v:.2f}"
        rows.append(f"| `{name}` | {v * 1e3:.2f} ms | {ratio} |")
    void = seconds.get("run/void-outline/curve-100")
    if void is not None:
        rows.append(f"| traced void of 95 points, `curve` at 100 points, to its closure | {void * 1e3:.1f} ms | |")
    return rows


def main():
    ns, seconds, measured = estimates()
    if not ns:
        raise SystemExit(f"no criterion estimates under {CRITERION}: run `cargo bench --bench step` first")
    steps = {f"{scheme}/{scene}" for scheme in SCHEMES for scene in SCENES}
    sizes = sorted({size for (group, _, size) in ns if group in steps})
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
             *block("step", step), "", *block("run", runs), "", *block("sweep", sweep_rows(seconds)),
             "", *block("curve", curve_rows(ns, seconds))]
    out = Path(RESULTS) / "bench.md"
    out.parent.mkdir(exist_ok=True)
    out.write_text("\n".join(lines) + "\n")
    print("\n".join(lines))
    print(f"wrote {out}")


if __name__ == "__main__":
    main()
