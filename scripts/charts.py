"""Work-precision charts (make charts): for three scenes, error against wall time for
every method over a grid ladder, and the observed orders of convergence.

Scenes and references (experiments/accuracy/):
* circle  -- circular pore, R0 = 1 mm, A = 0.1, D = 0.01, t = 20 d, against the closed form;
* cosine  -- cosine trench of figCosine at D = 0.0075, t = 25 d, and
* square  -- square pore of perimeter 9 mm at D = 0.005, t = 13 d, both against a
             12288- and 16384-cell IMEX-SSP2 + MC run (reference-*.yaml), whose own
             error is estimated by its difference from the run on half the cells.

Error measures at the final time:
* interface: mean over the cells of |r - r_ref| (r = h or R, mm), the reference
  interpolated linearly (periodic) to the run's cell centres -- a discrete L1 norm;
* cells: the run's largest relative cell-number error |N - N0 e^{-At}| / (N0 e^{-At});
* A_T: |A_T - A_T,ref| / A_T,ref.
Wall time: the run's own `wall_seconds` (the sweep runs with -j 1 for this).
`scheme: auto` (accuracy-auto-*.yaml, four tolerances) is drawn as stars, its wall
time the whole grid ladder's, with its true error against its tolerance in a table.

Writes results/figures/work_precision.png and results/accuracy.md."""
from pathlib import Path

import matplotlib.pyplot as plt
import numpy as np

from tgplot import RESULTS, block, periodic_interp, run, save, summary

SCENES = {"circle": "circular pore vs closed form", "cosine": "cosine trench, D = 0.0075",
          "square": "square pore, D = 0.005"}
METHODS = ["fd", "kt/euler", "kt/ssp-rk2", "kt/ssp-rk3", "kt/imex-ssp2", "kt/imex-ssp2+mc",
           "kt-hj/ssp-rk3", "kt-hj/imex-ssp2+mc"]
# What docs/validation.md states of these charts, checked here (the target exits non-zero when
# one no longer holds): the Hamilton–Jacobi front's observed order 512 → 1024 on the
# kinked scenes (measured 1.91 and 1.97 on revision 2 of the front), and its error at 1024
# cells against the best variant on the paper's slope front (measured 8.4× and 139×
# smaller).
HJ_MIN_ORDER = 1.8
HJ_MIN_GAIN = 4.0
MEASURES = [("interface", "interface error, mean |r − r_ref| (mm)"),
            ("cells", "cell-number error (relative)"), ("area", "A_T error (relative)")]
FLOOR = 1e-17  # plotted in place of an error of exactly zero


def method(ds):
    if ds.attrs["scheme"] == "fd":
        return "fd"
    mc = "+mc" if ds.attrs["reconstruction"] == "mc" else ""
    front = "kt-hj" if ds.attrs.get("front") == "hamilton-jacobi" else "kt"
    return f"{front}/{ds.attrs['integrator']}{mc}"


def reference(scene):
    """Final r(s) and A_T of the reference (callable on s), and its own error estimate."""
    if scene == "circle":
        return None, None
    table = summary(f"reference-{scene}")
    runs = {int(c): run(f"reference-{scene}", rid) for rid, c in zip(table.run.values, table.cells.values)}
    half, fine = (runs[n] for n in sorted(runs))
    period = 2 * np.pi
    r = lambda s: periodic_interp(fine.s.values, fine.r[-1].values, period, s)
    own = float(np.mean(np.abs(half.r[-1].values - r(half.s.values))))
    return (r, float(fine.tissue_area[-1])), (own, fine.sizes["s"])


def errors(scene, prefix="accuracy"):
    table = summary(f"{prefix}-{scene}")
    ref, own = reference(scene)
    rows = []
    for rid in table.run.values:
        ds = run(f"{prefix}-{scene}", rid)
        t = float(ds.time[-1])
        if scene == "circle":
            a, r0 = ds.attrs["depletion_rate"], ds.attrs["radius"]
            radius = r0 * np.sqrt(1 - 2 * 0.016 / r0 * (1 - np.exp(-a * t)) / a)
            r_ref, area_ref = np.full(ds.sizes["s"], radius), np.pi * (r0**2 - radius**2)
        else:
            r_ref, area_ref = ref[0](ds.s.values), ref[1]
        ok = ds.attrs["outcome"] == "completed"
        rows.append({
            "method": method(ds), "cells": int(ds.attrs["cells"]), "wall": float(ds.attrs["wall_seconds"]),
            "steps": int(ds.attrs["steps"]), "ok": ok, "outcome": str(ds.attrs["outcome"]),
            "interface": float(np.mean(np.abs(ds.r[-1].values - r_ref))) if ok else np.nan,
            "interface_max": float(np.max(np.abs(ds.r[-1].values - r_ref))) if ok else np.nan,
            "cells_err": float(ds.attrs["max_cell_error"]) if ok else np.nan,
            "area": abs(float(ds.tissue_area[-1]) - area_ref) / area_ref if ok else np.nan,
            "tolerance": float(ds.attrs.get("auto_tolerance", np.nan)),
            "estimate": float(ds.attrs.get("auto_error_estimate", np.nan)),
            "met": int(ds.attrs.get("auto_met", 0)),
        })
    return rows, own


def order(rows, m):
    """Observed order from the two finest grids, and from every halving."""
    pts = sorted((r["cells"], r["interface"]) for r in rows if r["method"] == m and r["ok"])
    ps = [np.log2(e0 / e1) for (n0, e0), (n1, e1) in zip(pts, pts[1:]) if n1 == 2 * n0 and e0 > 0 and e1 > 0]
    return ps


def main():
    fig, axes = plt.subplots(len(SCENES), len(MEASURES), figsize=(13, 10.5), constrained_layout=True)
    md = ["# Accuracy against speed", "",
          "Computed by `scripts/charts.py` from `results/accuracy-*.h5` (`make charts`). "
          "Observed order p = log2(e(N)/e(2N)) of the interface error, N = 512 → 1024 "
          "(in brackets: every halving from 32 cells).", "",
          "| scene | " + " | ".join(METHODS) + " |", "|---|" + "---|" * len(METHODS)]
    detail = ["", "| scene | method | cells | steps | wall (s) | interface (mm) | cells (rel.) | A_T (rel.) | outcome |",
              "|---|---|---|---|---|---|---|---|---|"]
    refs, failed = [], []
    finest = ["| scene | " + " | ".join(f"`{m}`" for m in METHODS) + " |", "|---|" + "---|" * len(METHODS)]
    autos = ["", "`scheme: auto`: what it picked at each tolerance, its own estimate, and its true interface "
             "error at the final time, the largest over the cells (the tolerance bounds the maximum).", "",
             "| scene | tolerance (mm) | cells | wall (s) | estimate (mm) | true error (mm) | auto_met | true error within tolerance |",
             "|---|---|---|---|---|---|---|---|"]
    for i, (scene, title) in enumerate(SCENES.items()):
        rows, own = errors(scene)
        if own is not None:
            refs.append(f"- {scene}: reference {own[1]} cells, IMEX-SSP2 + MC; its own interface error, "
                        f"estimated as the mean |r_{own[1] // 2} − r_{own[1]}|, is {own[0]:.1e} mm.")
        cells_of = {}
        for m in METHODS:
            sel = sorted((r for r in rows if r["method"] == m), key=lambda r: r["cells"])
            good = [r for r in sel if r["ok"]]
            for j, (key, label) in enumerate(MEASURES):
                k = "cells_err" if key == "cells" else key
                ax = axes[i, j]
                ax.loglog([r["wall"] for r in good], [max(r[k], FLOOR) for r in good], "o-", ms=3.5, label=m)
                ax.set_xlabel("wall time (s)")
                ax.set_ylabel(label, fontsize=8)
                ax.set_title(f"{title}: {key}", fontsize=9)
            bad = [r for r in sel if not r["ok"]]
            for r in bad:
                axes[i, 0].annotate(f"{m} {r['cells']}: {r['outcome']}", (0.02, 0.02), xycoords="axes fraction", fontsize=6)
            for r in sel:
                detail.append(f"| {scene} | {m} | {r['cells']} | {r['steps']} | {r['wall']:.2e} | {r['interface']:.2e} | "
                              f"{r['cells_err']:.1e} | {r['area']:.1e} | {r['outcome']} |")
            ps = order(rows, m)
            cells_of[m] = (f"{ps[-1]:.2f} [" + ", ".join(f"{p:.2f}" for p in ps) + "]") if ps else "—"
        md.append(f"| {scene} | " + " | ".join(cells_of[m] for m in METHODS) + " |")
        finest.append(f"| {title} | " + " | ".join(cells_of[m].split(" ")[0] for m in METHODS) + " |")
        if scene != "circle":
            hj = order(rows, "kt-hj/imex-ssp2+mc")
            if not hj or hj[-1] < HJ_MIN_ORDER:
                failed.append(f"{scene}: Hamilton–Jacobi front's order {hj} below {HJ_MIN_ORDER}")
            at = {r["method"]: r["interface"] for r in rows if r["cells"] == 1024 and r["ok"]}
            gain = at["kt/imex-ssp2+mc"] / at["kt-hj/imex-ssp2+mc"]
            refs.append(f"- {scene}: at 1024 cells the Hamilton–Jacobi front (IMEX-SSP2 + MC) is {gain:.1f}× "
                        f"more accurate than the slope front's best variant.")
            if gain < HJ_MIN_GAIN:
                failed.append(f"{scene}: Hamilton–Jacobi gain {gain:.1f}× below {HJ_MIN_GAIN}×")
        auto_rows, _ = errors(scene, "accuracy-auto")
        auto_rows.sort(key=lambda r: -r["tolerance"])
        for j, (key, _) in enumerate(MEASURES):
            k = "cells_err" if key == "cells" else key
            axes[i, j].loglog([r["wall"] for r in auto_rows], [max(r[k], FLOOR) for r in auto_rows],
                              "k*--", ms=9, lw=0.8, label="auto (tolerance 1e-2 … 3e-4 mm)")
        for r in auto_rows:
            axes[i, 0].annotate(f"{r['tolerance']:.0e}", (r["wall"], r["interface"]), fontsize=6,
                                xytext=(4, 4), textcoords="offset points")
            if r["interface_max"] > r["tolerance"]:
                failed.append(f"{scene}: auto at {r['tolerance']:.0e} has true error {r['interface_max']:.2e}")
            autos.append(f"| {scene} | {r['tolerance']:.0e} | {r['cells']} | {r['wall']:.2e} | {r['estimate']:.2e} | "
                         f"{r['interface_max']:.2e} | {'yes' if r['met'] else 'no'} | "
                         f"{'yes' if r['interface_max'] <= r['tolerance'] else 'NO'} |")
        # The cell-number panel is empty between the fd line and round-off.
        axes[i, 1].legend(fontsize=7, loc="center right")
    fig.suptitle("Work-precision: error at the final time against wall time, grids of 32 to 1024 cells "
                 "(cell-number errors of exactly 0 drawn at 1e-17)")
    save(fig, "work_precision")
    md += ["", "The orders 512 → 1024 alone:", "", *block("orders", finest)]
    md += autos + ["", "References:"] + refs + detail
    out = Path(RESULTS) / "accuracy.md"
    out.write_text("\n".join(md) + "\n")
    print("\n".join(md[:10 + len(SCENES)]))
    print(f"wrote {out}")
    if failed:
        raise SystemExit("charts: a stated result no longer holds:\n  " + "\n  ".join(failed))


if __name__ == "__main__":
    main()
