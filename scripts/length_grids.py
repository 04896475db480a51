"""What the length sweep needs of `scheme: auto` (make length-grids): at six of its D,
the largest interface error (over the cells and the daily outputs) of what `auto`
solves on each grid of its ladder (experiments/auto/length-sweep-grids.yaml), of what
`auto` returns (experiments/auto/cosine-length-sweep.yaml) and of the sweep's fixed
choice (experiments/cosine-length-sweep.yaml), against 16896 cells at an eighth of the
step limit (length-sweep-truth.yaml), whose own error is its distance from 8448 cells.
At all 31 D of the sweep (length-sweep-every-grid.yaml against 8448 cells at half the
step, length-sweep-every-truth.yaml) it tables what a perfect `auto` would cost: one
solve of the cheapest grid whose largest error is within the tolerance (or half of it),
against the fixed choice's and `auto`'s wall times. Writes results/length-grids.md;
exits non-zero when a reference's own error is above a fifth of the tolerance (the
tables would then say little) or `auto`'s estimate is below its true error."""
import sys

import numpy as np

import tgplot
from tgplot import RESULTS, block

DIR = RESULTS / "length-grids"
TOLERANCE = 1e-3
GRIDS = [264, 528, 1056, 2112, 4224]
REFERENCE, CHECK = 16896, 8448
# The target: the length sweep's `auto` within 3× its fixed choice.
TARGET = 3.0
# How far from a kink a cell must be to count as away from it (mm): four cells of 528.
MARGIN = 0.05
# Days at which the kinks' path is tabled.
PATH_DAYS = [10, 14, 20, 30, 50, 60]


def by_d_and_cells(name):
    return {(float(ds.attrs["diffusivity"]), int(ds.attrs["cells"])): ds
            for _, ds in tgplot.runs(DIR / f"{name}.h5")}


def errors(coarse, fine):
    """[`tgplot.block_errors`] of two runs' `r` at the same outputs."""
    assert np.array_equal(coarse.time.values, fine.time.values)
    return tgplot.block_errors(coarse.r.values, fine.r.values)


def largest(coarse, diff):
    """The largest of `diff` (per output and cell of `coarse`) and where: (error, day, s)."""
    t, i = np.unravel_index(np.argmax(diff), diff.shape)
    return float(diff[t, i]), float(coarse.time[t]), float(coarse.s[i])


def worst(run, ref):
    """The largest error of `run` against `ref`."""
    return largest(run, errors(run, ref))[0]


def kinks(ref, day):
    """Where the reference is most concave at `day`: its local minima of kappa below half
    the most negative value (the concave kinks, or at large D the troughs)."""
    kappa = ref.kappa.sel(time=day).values
    low = (kappa < 0.5 * kappa.min()) & (kappa <= np.roll(kappa, 1)) & (kappa <= np.roll(kappa, -1))
    return ref.s.values[low] if kappa.min() < 0 else np.array([])


def from_kink(ref, day, s):
    """Distance along s (periodic) from each `s` to the nearest of [`kinks`] at `day`."""
    sr = ref.s.values
    period = len(sr) * (sr[1] - sr[0])
    d = np.abs(np.subtract.outer(np.atleast_1d(s), kinks(ref, day)))
    return np.min(np.minimum(d, period - d), axis=1, initial=np.inf)


def away_from_kinks(coarse, diff, ref, margin):
    """The largest of `diff` over the cells farther than `margin` from every kink of `ref`."""
    s = coarse.s.values
    return max(float(diff[t][from_kink(ref, day, s) > margin].max(initial=0.0))
               for t, day in enumerate(coarse.time.values))


def ladder(run):
    """An `auto` run's ladder (`auto_ladder`, `cells:integrator:outcome:seconds:difference`
    per solve, the difference from the solve on half its cells, NaN for the first) as
    (cells, seconds, difference) per solve."""
    return [(int(f[0]), float(f[3]), float(f[4]))
            for f in (step.split(":") for step in run.attrs["auto_ladder"].split())]


def accepted_solve(run):
    """The wall time of the solve an `auto` run returned: its ladder's last on its grid."""
    cells = int(run.attrs["cells"])
    return [seconds for n, seconds, _ in ladder(run) if n == cells][-1]


def wall(run):
    return float(run.attrs["wall_seconds"])


def one(runs, d):
    """The run of `runs` (by D and cells) at `d`: one per D."""
    return next(ds for (dd, _), ds in runs.items() if dd == d)


def cheapest(solves, within):
    """The first of `solves` ((cells, largest error, wall) by cells) whose error is within
    `within`, or None."""
    return next((s for s in sorted(solves) if s[1] <= within), None)


def accuracy_needed(steps, overhead, budget):
    """The least factor (in steps of 0.1, up to 20) by which every grid's largest error,
    and so its difference from the grid below, would have to shrink, at the same cost per
    solve, for `overhead` × one solve of the cheapest grid whose difference is within the
    tolerance (what revision 6's first-order bound accepts) to fit `budget` over the
    sweep (`steps`: per D, (cells, difference from the grid below, wall) of each grid
    but the first); "more than 20×" if none does."""
    for factor in np.arange(1.0, 20.05, 0.1):
        picks = [cheapest([(n, e / factor, w) for n, e, w in runs], TOLERANCE)
                 for runs in steps.values()]
        if all(picks) and overhead * sum(p[2] for p in picks) <= budget:
            return f"{factor:.1f}×"
    return "more than 20×"


def budget_tables(truth, failures):
    """What a perfect `auto` would cost on the whole sweep: per D, the cheapest grid whose
    largest error is within the tolerance and within half of it, and one solve's wall
    time of each, beside the fixed choice's and `auto`'s (with its estimate and true
    error); the sums, and their ratio to the fixed choice's. Appended to `failures`: the
    8448-cell references' own error (checked against the 16896-cell ones at the D they
    share) above a fifth of the tolerance, and an `auto` estimate below its true error by
    more than that own error."""
    every, refs = by_d_and_cells("every"), by_d_and_cells("every-truth")
    fixed, auto = by_d_and_cells("fixed"), by_d_and_cells("auto")
    # The grids and the reference's, as their manifests give them.
    grids = sorted({n for _, n in every})
    (reference,) = {n for _, n in refs}
    own = max(worst(refs[(d, reference)], truth[(d, REFERENCE)])
              for d, n in truth if n == REFERENCE)
    if own > TOLERANCE / 5:
        failures.append(f"the budget's references are {own:.1e} mm from 16896 cells, "
                        "above a fifth of the tolerance")
    ds_values = sorted({d for d, _ in every})
    solves = {d: [(n, worst(every[(d, n)], refs[(d, reference)]), wall(every[(d, n)]))
                  for n in grids] for d in ds_values}
    # Each grid's difference from the grid below, as the ladder measures it.
    steps = {d: [(n, worst(every[(d, m)], every[(d, n)]), wall(every[(d, n)]))
                 for m, n in zip(grids, grids[1:])] for d in ds_values}
    totals = {"fixed": 0.0, "auto": 0.0, TOLERANCE: 0.0, TOLERANCE / 2: 0.0, "bound": 0.0}
    finer = below = beyond = 0
    rows = []
    for d in ds_values:
        a, f = one(auto, d), one(fixed, d)
        picks = {within: cheapest(solves[d], within) for within in (TOLERANCE, TOLERANCE / 2)}
        for within, pick in picks.items():
            if pick is None:
                failures.append(f"D = {d:g}: no grid up to {grids[-1]} within {within:g} mm")
            else:
                totals[within] += pick[2]
        bound = cheapest(steps[d], TOLERANCE)
        if bound is None:
            failures.append(f"D = {d:g}: no grid up to {grids[-1]} within {TOLERANCE:g} mm "
                            "of the grid below")
        else:
            totals["bound"] += bound[2]
        half = picks[TOLERANCE / 2]
        finer += half is not None and int(a.attrs["cells"]) > half[0]
        true, estimate = worst(a, refs[(d, reference)]), float(a.attrs["auto_error_estimate"])
        below += true > estimate
        if true - own > estimate:
            beyond += 1
            failures.append(f"D = {d:g}: auto's estimate {estimate:.2e} is below its true error "
                            f"{true:.2e} by more than the reference's own error")
        totals["auto"] += wall(a)
        totals["fixed"] += wall(f)
        rows.append(f"| {d:.3g} | " + " | ".join(f"{e:.1e}" for _, e, _ in solves[d])
                    + " | " + " | ".join("none" if p is None else f"{p[0]} ({p[1]:.1e}, {1e3 * p[2]:.1f} ms)"
                                         for p in picks.values())
                    + f" | {int(a.attrs['cells'])} ({1e3 * wall(a):.0f} ms; "
                    + f"estimate {estimate:.1e}, true {true:.1e}) | {1e3 * wall(f):.1f} ms |")
    per_d = [
        "| D (mm²/d) | " + " | ".join(f"{n} cells" for n in grids)
        + f" | cheapest within {TOLERANCE:g} mm (largest error, one solve) "
        + f"| within {TOLERANCE / 2:g} mm | auto returns (whole ladder) | fixed choice |",
        "|---|" + "---|" * len(grids) + "---|---|---|---|",
        *rows]
    fx = totals["fixed"]
    overhead = float(np.median([wall(a) / accepted_solve(a) for a in auto.values()]))
    need = accuracy_needed(steps, overhead, TARGET * fx)
    budget = [
        "| the length sweep's 31 runs | wall time (s) | / fixed choice |",
        "|---|---|---|",
        f"| fixed choice (slope front, IMEX-SSP2, 256 cells) | {fx:.3f} | 1 |",
        f"| `auto` (ladder, time check and accepted solve) | {totals['auto']:.3f} "
        f"| {totals['auto'] / fx:.1f} |",
        f"| one solve of the cheapest grid within {TOLERANCE:g} mm | {totals[TOLERANCE]:.3f} "
        f"| {totals[TOLERANCE] / fx:.2f} |",
        f"| one solve of the cheapest grid within {TOLERANCE / 2:g} mm | "
        f"{totals[TOLERANCE / 2]:.3f} | {totals[TOLERANCE / 2] / fx:.2f} |",
        f"| the same with `auto`'s overhead ({overhead:.2f}× its accepted solve, the median "
        f"over the sweep's runs) | {overhead * totals[TOLERANCE / 2]:.3f} "
        f"| {overhead * totals[TOLERANCE / 2] / fx:.2f} |",
        f"| one solve of the cheapest grid whose difference from the grid below is within "
        f"{TOLERANCE:g} mm (the most revision 6's first-order bound could accept: p = 1, no "
        f"time error) | {totals['bound']:.3f} "
        f"| {totals['bound'] / fx:.2f} |",
        f"| the same with `auto`'s overhead | {overhead * totals['bound']:.3f} "
        f"| {overhead * totals['bound'] / fx:.2f} |",
        f"| (runs where `auto` returns a finer grid than the cheapest within half the "
        f"tolerance: {finer} of {len(rows)}) | | |",
        f"| (runs whose `auto` estimate is below their true error against these references: "
        f"{below} of {len(rows)}, by more than the references' own error {beyond}) | | |",
        f"| the target ({TARGET:g}× the fixed choice) | {TARGET * fx:.3f} | {TARGET:g} |",
        "| how many times smaller every grid's error must be (at the same cost per solve) for "
        "`auto` with that overhead, accepting the cheapest grid whose difference from the grid "
        f"below is within the tolerance, to meet the target | {need} | |",
        f"| (the budget's references' own error, at the D shared with 16896 cells) "
        f"| {own:.1e} mm | |",
    ]
    return budget, per_d


def main():
    truth, grids = by_d_and_cells("truth"), by_d_and_cells("grids")
    fixed, auto = by_d_and_cells("fixed"), by_d_and_cells("auto")
    ds_values = sorted({d for d, _ in grids})
    failures = []
    rows, where = [], []
    for d in ds_values:
        ref = truth[(d, REFERENCE)]
        own = worst(truth[(d, CHECK)], ref)
        if own > TOLERANCE / 5:
            failures.append(f"D = {d:g}: the reference's own error {own:.1e} mm is above a fifth of the tolerance")
        diffs = {n: errors(grids[(d, n)], ref) for n in GRIDS}
        errs = [largest(grids[(d, n)], diffs[n]) for n in GRIDS]
        orders = [np.log2(a[0] / b[0]) for a, b in zip(errs, errs[1:])]
        a = one(auto, d)
        true = worst(a, ref)
        estimate = float(a.attrs["auto_error_estimate"])
        if true > estimate:
            failures.append(f"D = {d:g}: auto's estimate {estimate:.2e} is below its true error {true:.2e}")
        f = one(fixed, d)
        differences = {n: diff for n, _, diff in ladder(a)}
        ratios = " ".join(f"{differences[n] / e[0]:.1f}" for n, e in zip(GRIDS, errs)
                          if np.isfinite(differences.get(n, np.nan)))
        rows.append(f"| {d:.2g} | " + " | ".join(f"{e[0]:.1e}" for e in errs)
                    + f" | {' '.join(f'{o:.2f}' for o in orders)} | {ratios}"
                    + f" | {int(a.attrs['cells'])} (estimate {estimate:.1e}, true {true:.1e})"
                    + f" | {worst(f, ref):.1e} | {own:.1e} |")
        steps = " | ".join(str(int(grids[(d, n)].attrs["steps"])) for n in GRIDS)
        at = "; ".join(f"{n}: day {e[1]:.0f}, {from_kink(ref, e[1], e[2])[0]:.3f} mm"
                       for n, e in zip(GRIDS, errs))
        away = " | ".join(f"{away_from_kinks(grids[(d, n)], diffs[n], ref, MARGIN):.1e}"
                           for n in (528, 1056))
        where.append(f"| {d:.2g} | {steps} | {at} | {away} |")
    path = []
    for d in ds_values:
        ref = truth[(d, REFERENCE)]
        cells = []
        for day in PATH_DAYS:
            at = kinks(ref, day)
            # The troughs of 2 + 0.5 cos 3x are at x = pi/3 + 2 pi k/3.
            off = np.abs(at % (2 * np.pi / 3) - np.pi / 3)
            snap = ref.sel(time=day)
            cells.append(f"{off.max(initial=0):.2f} mm, κ {float(snap.kappa.min()):.0f} /mm, "
                         f"ρ {float(snap.rho.max()):.3f} to {float(snap.rho.min()):.3f}")
        path.append(f"| {d:.2g} | " + " | ".join(cells) + " |")
    budget, per_d = budget_tables(truth, failures)
    lines = [
        "# What the length sweep needs (make length-grids)", "",
        *block("errors", [
            f"| D (mm²/d) | {' | '.join(f'{n} cells' for n in GRIDS)} | observed orders "
            "| `auto`'s ladder: each grid's difference from the grid below / its true error "
            f"| auto returns | fixed choice (slope front, 256) | reference's own error |",
            "|---|" + "---|" * len(GRIDS) + "---|---|---|---|---|",
            *rows]),
        "",
        *block("where", [
            "| D (mm²/d) | " + " | ".join(f"steps, {n}" for n in GRIDS)
            + " | largest error at (cells: day, distance from the nearest concave kink) "
            + f"| largest farther than {MARGIN} mm from every kink, 528 cells | 1056 |",
            "|---|" + "---|" * len(GRIDS) + "---|---|---|",
            *where]),
        "",
        *block("path", [
            "| D (mm²/d): kink from its trough, least κ, ρ most to least | "
            + " | ".join(f"day {t}" for t in PATH_DAYS) + " |",
            "|---|" + "---|" * len(PATH_DAYS),
            *path]),
        "",
        *block("budget", budget),
        "",
        *block("budget-by-d", per_d),
    ]
    out = RESULTS / "length-grids.md"
    out.write_text("\n".join(lines) + "\n")
    print(f"wrote {out}")
    for f in failures:
        print(f"FAILED: {f}", file=sys.stderr)
    sys.exit(1 if failures else 0)


if __name__ == "__main__":
    main()
