"""What `scheme: auto` costs against the fixed choices of the paper manifests (make
auto-cost). Reads results/auto-cost/fixed-<name>.h5 (the manifests of experiments/ as
they are) and auto-<name>.h5 (experiments/auto/, tolerance 1e-3 mm), both run one run
at a time, and writes results/auto-cost.md: per manifest the summed wall time of each,
whether auto met its tolerance in every run (its own estimate), and how far the fixed
choice's interface is from auto's (largest |r_fixed - r_auto| over the interface, the
outputs and the runs: about the fixed choice's error wherever auto's is smaller).
Then checks auto's error estimate on the length sweep at D = 0.1 and 1 against
reference-length-sweep.h5 (4x the cells), and exits non-zero when a stated result fails:
auto not met in a run of the total, its estimate below its true error there, or the
total above TOTAL_TARGET of the fixed choices' wall time (ratios of one run, never
absolute times)."""
from pathlib import Path

import numpy as np

import tgplot
from tgplot import RESULTS, block, periodic_interp

MANIFESTS = ["circle-validation", "cosine-trench", "polygon-pores", "cosine-length-sweep",
             "bioscaffold-pores"]
# Under the concave-only law the straight-sided pores' results follow the time step, so
# no method meets a tolerance there: shown, and left out of the total.
OUTSIDE_TOTAL = {"bioscaffold-pores"}
DIR = RESULTS / "auto-cost"
# Issue 12's target for the whole table (measured 0.06 on this machine).
TOTAL_TARGET = 0.2


def runs(path):
    """(shape, D, A) -> (attrs, time, s, r) for every run of a file."""
    out = {}
    for _, g in tgplot.runs(path):
        a = g.attrs
        key = (a["shape"], float(a["diffusivity"]), float(a["depletion_rate"]))
        out[key] = (a, g["time"].values, g["s"].values, g["r"].values)
    return out


def distance(fixed, auto):
    (_, tf, sf, rf), (_, ta, sa, ra) = fixed, auto
    period = len(sa) * (sa[1] - sa[0])
    worst = 0.0
    for i, t in enumerate(tf):
        j = np.flatnonzero(np.isclose(ta, t, rtol=1e-9, atol=1e-12))
        if len(j) == 0:
            continue
        ref = periodic_interp(sa, ra[j[0]], period, sf)
        worst = max(worst, float(np.max(np.abs(rf[i] - ref))))
    return worst


def block_difference(coarse, fine):
    """Largest over the coarse cells and the given outputs of |r_coarse - r_fine averaged
    over each coarse cell| (the measure of `auto`'s estimate)."""
    return float(tgplot.block_errors(coarse, fine).max())


def check_estimates(auto_file, reference_file):
    """Rows: D, auto's cells, its estimate, its distance to the reference, and the
    reference's own error estimate (|r_ref/2 - r_ref| / 3, order 2)."""
    refs = {}
    for _, g in tgplot.runs(reference_file):
        refs[(float(g.attrs["diffusivity"]), int(g.attrs["cells"]))] = (g["time"].values, g["r"].values)
    rows = []
    auto = runs(auto_file)
    for (d, cells) in sorted(refs):
        finest = max(c for (dd, c) in refs if dd == d)
        if cells != finest:
            continue
        t_ref, r_ref = refs[(d, cells)]
        # The sweep's log-spaced D is 0.0999999999999999 where the reference says 0.1.
        key = next(k for k in auto if np.isclose(k[1], d, rtol=1e-9))
        a, t_auto, _, r_auto = auto[key]
        rows_auto = [int(np.flatnonzero(np.isclose(t_auto, t))[0]) for t in t_ref]
        distance_ = block_difference(r_auto[rows_auto], r_ref)
        half = refs[(d, cells // 2)][1]
        own = block_difference(half, r_ref) / 3
        reason = a["auto_reason"]
        rule = ("steady order" if "p steady" in reason
                else "first-order bound" if "a bound where" in reason else "half the tolerance")
        rows.append((d, int(a["cells"]), rule, float(a["auto_error_estimate"]), distance_, own))
    return rows


def main():
    lines = ["# `scheme: auto` against the fixed choices", "",
             "Computed by `scripts/auto_cost.py` (`make auto-cost`), every run one at a time on one core.", "",
             "| manifest | runs | fixed: method, wall (s) | auto: wall (s) | auto / fixed | auto met 1e-3 mm | fixed vs auto, largest (mm) |",
             "|---|---|---|---|---|---|---|"]
    total_fixed = total_auto = 0.0
    all_met = True
    for name in MANIFESTS:
        fixed, auto = runs(DIR / f"fixed-{name}.h5"), runs(DIR / f"auto-{name}.h5")
        wf = sum(v[0]["wall_seconds"] for v in fixed.values())
        wa = sum(v[0]["wall_seconds"] for v in auto.values())
        n_met = sum(int(v[0]["auto_met"]) == 1 for v in auto.values())
        met = n_met == len(auto)
        gap = max(distance(fixed[k], auto[k]) for k in fixed)
        a0 = next(iter(fixed.values()))[0]
        method = f"{a0['scheme']}/{a0['integrator']} {a0['cells']} cells"
        label = f"{name} (not in the total)" if name in OUTSIDE_TOTAL else name
        lines.append(f"| {label} | {len(fixed)} | {method}, {wf:.2f} | {wa:.2f} | {wa / wf:.2f} | "
                     f"{'yes' if met else f'NO ({n_met} of {len(auto)})'} | {gap:.1e} |")
        if name in OUTSIDE_TOTAL:
            declined = sorted({k[0] for k, v in auto.items() if "flickers" in v[0]["auto_reason"]})
            outside = (f"{name}: auto declines {', '.join(declined)} (the concave-only law flickers "
                       "on straight sides, so the result follows the time step) and returns its first solve.")
            continue
        total_fixed += wf
        total_auto += wa
        all_met &= met
    lines.append(f"| **all in the total** | | {total_fixed:.2f} | {total_auto:.2f} | {total_auto / total_fixed:.2f} | "
                 f"{'yes' if all_met else 'NO'} | |")
    start = next(i for i, line in enumerate(lines) if line.startswith("| manifest"))
    lines[start:] = block("cost", lines[start:])
    lines += ["", outside]
    lines += ["", "## Is the estimate an upper bound where auto trusted it most?", "",
              "The length sweep at D = 0.1 and 1 against a solve on 4x the cells "
              "(experiments/auto/reference-length-sweep.yaml), at t = 25, 50, 75, 100 d. "
              "'steady order': accepted with the estimate within the tolerance because the observed "
              "order held over four grids; 'first-order bound': within the tolerance where first "
              "order is assumed and observed (revision 6); 'half the tolerance': the stricter rule.", "",
              "| D (mm²/d) | auto cells | accepted on | auto estimate (mm) | \\|auto - reference\\| (mm) | reference's own estimate (mm) | true error at most (mm) |",
              "|---|---|---|---|---|---|---|"]
    estimates = check_estimates(DIR / "auto-cosine-length-sweep.h5", DIR / "reference-length-sweep.h5")
    for d, cells, rule, est, dist, own in estimates:
        lines.append(f"| {d:g} | {cells} | {rule} | {est:.2e} | {dist:.2e} | {own:.2e} | {dist + own:.2e} |")
    start = next(i for i, line in enumerate(lines) if line.startswith("| D (mm²/d)"))
    lines[start:] = block("estimate", lines[start:])
    out = Path(RESULTS) / "auto-cost.md"
    out.write_text("\n".join(lines) + "\n")
    print("\n".join(lines))
    print(f"wrote {out}")
    failed = []
    if not all_met:
        failed.append("auto did not meet its tolerance in every run of the total")
    if total_auto > TOTAL_TARGET * total_fixed:
        failed.append(f"auto costs {total_auto / total_fixed:.2f} of the fixed choices (target {TOTAL_TARGET})")
    for d, cells, rule, est, dist, own in estimates:
        if dist + own > 1e-3:
            failed.append(f"length sweep D = {d:g}: true error up to {dist + own:.2e} mm exceeds the tolerance")
    if failed:
        raise SystemExit("auto-cost: a stated result no longer holds:\n  " + "\n  ".join(failed))


if __name__ == "__main__":
    main()
